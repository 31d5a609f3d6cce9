// lsbench's command line: one program, one subcommand per job (HARNESS.md, "Commands").
#include "harness/cli.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "core/error.h"
#include "harness/commands/commands.h"
#include "harness/registry.h"
#include "harness/result_columns.h"

namespace {

constexpr const char* kSceneHelp =
    "scene: bunny, dragon, sphereflake, sponza, conference, sphereflake:L, sparse:F, or a .obj/.ply[.gz] path";

void add_record(CLI::App& app, lsb::RecordOptions& o) {
    auto* c = app.add_subcommand("record", "Record the ray batches of a scene view into a folder");
    c->add_option("--scene", o.scene, kSceneHelp)->required();
    c->add_option("--out", o.out, "output folder (created); one <batch>.rays file per batch")->required();
    c->add_option("--res", o.resolution, "image resolution of the primary rays (R x R)")->capture_default_str();
    c->add_option("--bounces", o.bounces, "mirror bounces to record, 0..10")->capture_default_str();
    c->add_option("--lights", o.lights, "lights that get shadow rays")->capture_default_str();
    c->add_option("--view", o.view, "camera view of the scene (0..2 for the manifest scenes)")->capture_default_str();
    c->add_option("--threads", o.threads, "threads (0: all)")->capture_default_str();
    c->add_option("--tracer", o.tracer, "structure that traces while recording")->capture_default_str();
    c->add_option("--workload", o.workload,
                  "paper: primary, bounce1..B (mirror), shadow; diffuse: primary, diffuse1..D, ao, random; all: both")
        ->capture_default_str();
    c->add_option("--diffuse-bounces", o.diffuse_bounces, "diffuse bounces D to record, 1..10")->capture_default_str();
    c->add_option("--ao-rays", o.ao_rays, "ambient-occlusion rays per primary hit, 1..64")->capture_default_str();
    c->add_option("--ao-distance", o.ao_distance, "tfar of an ao ray as a fraction of the scene diagonal, (0, 10]")
        ->capture_default_str();
    c->add_option("--seed", o.seed, "seed of the counter-based generator of the diffuse, ao and random rays")
        ->capture_default_str();
}

void add_verify(CLI::App& app, lsb::VerifyOptions& o) {
    auto* c = app.add_subcommand("verify", "Compare every ray of every batch against Embree; exit 1 on any mismatch");
    c->add_option("--scene", o.scene, kSceneHelp)->required();
    c->add_option("--rays", o.rays, "folder written by 'lsbench record'")->required();
    c->add_option("--accel", o.accels, "structure NAME[:key=value,...], repeatable")->required();
    c->add_option("--batch", o.batches,
                  "batch name (primary, bounce1..bounce10, shadow, diffuse1..diffuse10, ao, random); default all present");
    c->add_option("--csv", o.csv, "append comparison rows to this CSV file");
    c->add_option("--threads", o.threads, "threads (0: all)")->capture_default_str();
    c->add_option("--tolerance", o.relative_tolerance, "t tolerance relative to the scene diagonal")->capture_default_str();
    c->add_option("--memory-budget", o.memory_budget_bytes, "refuse --accel structures above this many bytes (0: half the RAM; Embree's reference keeps that default)");
}

void add_trace(CLI::App& app, lsb::TraceOptions& o) {
    auto* c = app.add_subcommand("trace", "Write one structure's answers to every batch as hit files (HARNESS.md, \"Hit files\")");
    c->add_option("--scene", o.scene, kSceneHelp)->required();
    c->add_option("--rays", o.rays, "folder written by 'lsbench record'")->required();
    c->add_option("--accel", o.accel, "structure NAME[:key=value,...] (exact ones only)")->required();
    c->add_option("--out", o.out, "output folder (created); one <batch>.hits file per batch")->required();
    c->add_option("--batch", o.batches, "batch name; default all present");
    c->add_option("--threads", o.threads, "threads (0: all)")->capture_default_str();
    c->add_option("--memory-budget", o.memory_budget_bytes, "refuse the structure above this many bytes (0: half the RAM)");
}

void add_check(CLI::App& app, lsb::CheckOptions& o) {
    auto* c = app.add_subcommand("check",
                                 "Compare the hit files of any tracer (HARNESS.md, \"Hit files\") with Embree ray by ray, "
                                 "as 'verify' does; exit 1 on any mismatch, 2 on a hit file that does not answer the batch");
    c->add_option("--scene", o.scene, kSceneHelp)->required();
    c->add_option("--rays", o.rays, "folder written by 'lsbench record': the rays the hits answer")->required();
    c->add_option("--hits", o.hits, "folder of <batch>.hits files, one per batch checked")->required();
    c->add_option("--batch", o.batches, "batch name; default every batch of --rays (each needs its hit file)");
    c->add_option("--csv", o.csv, "append one comparison row per batch to this CSV file (structure 'hits', params the folder)");
    c->add_option("--threads", o.threads, "threads of Embree's reference (0: all)")->capture_default_str();
    c->add_option("--tolerance", o.relative_tolerance, "t tolerance relative to the scene diagonal")->capture_default_str();
}

void add_bench(CLI::App& app, lsb::BenchOptions& o) {
    auto* c = app.add_subcommand("bench", "Measure throughput, memory, build time and cost counters");
    c->add_option("--scene", o.scene, kSceneHelp)->required();
    c->add_option("--rays", o.rays, "folder written by 'lsbench record'")->required();
    c->add_option("--accel", o.accels, "structure NAME[:key=value,...], repeatable")->required();
    c->add_option("--batch", o.batches, "batch name; default all present");
    c->add_option("--order", o.order,
                  "ray order traced: recorded; sorted (per batch by direction octant, then by the Morton code of "
                  "the origin); or tile8 (8x8 pixel tiles, Morton order inside, the rays that follow a pixel in its "
                  "place; needs the folder's .pixels files). The same for every structure")
        ->capture_default_str();
    c->add_flag("--cold", o.cold,
                "time cold caches: before every chunk of 256 rays write a buffer of twice the last-level cache "
                "(at least 64 MiB), time only the chunks, count misses on emptied caches; needs --threads 1");
    c->add_option("--csv", o.csv, "append comparison rows to this CSV file");
    c->add_option("--json", o.json, "also write Google Benchmark's JSON here");
    c->add_option("--threads", o.threads, "threads (0: all)")->capture_default_str();
    c->add_option("--repetitions", o.repetitions, "timed repetitions per benchmark")->capture_default_str();
    c->add_option("--min-time", o.min_time_s, "minimum seconds per repetition")->capture_default_str();
    c->add_option("--memory-budget", o.memory_budget_bytes, "refuse --accel structures above this many bytes (0: half the RAM; Embree's reference keeps that default)");
}

void add_sweep(CLI::App& app, lsb::SweepOptions& o) {
    auto* c = app.add_subcommand("sweep",
                                 "Run a plan of scene x structure x batch rows into DIR/results.csv: record once, "
                                 "verify against Embree, time. Exit 1 when a row mismatches; a structure that "
                                 "refuses (memory budget) is a 'failed' row and the sweep goes on");
    c->add_option("--plan", o.plan, "plan CSV (see harness/plans/)")->required();
    c->add_option("--out", o.out, "output folder: rays/<scene>-r<res>-b<bounces>-v<view>/ and results.csv")->required();
    c->add_flag("--resume", o.resume, "skip rows already in the output CSV");
    c->add_option("--threads", o.threads,
                  "threads (0: all); a plan's threads column wins for its rows (not for recording and Embree's "
                  "reference answers)")
        ->capture_default_str();
    c->add_option("--repetitions", o.repetitions, "timed rounds: every structure and batch of a scene once per round")->capture_default_str();
    c->add_option("--until-ci", o.until_ci,
                  "W > 0: after --repetitions rounds, add rounds to a group until the 95 % interval of every paired "
                  "frame ratio of its rows is within +-W of its median (e.g. 0.03), or --max-repetitions")
        ->capture_default_str();
    c->add_option("--max-repetitions", o.max_repetitions, "the rounds --until-ci may reach")->capture_default_str();
    c->add_option("--ci-pairs", o.ci_pairs,
                  "the rows --until-ci and ci_halfwidth pair: params (rows of the same parameters, e.g. a line "
                  "space and its N-tree; a row without such a partner is not waited for) or all")
        ->capture_default_str();
    c->add_option("--min-time", o.min_time_s, "minimum seconds per repetition")->capture_default_str();
    c->add_option("--tolerance", o.relative_tolerance, "t tolerance relative to the scene diagonal")->capture_default_str();
    c->add_option("--memory-budget", o.memory_budget_bytes,
                  "refuse structures above this many bytes (0: half the RAM; a plan's memory_budget column wins; Embree's reference keeps the default)");
    c->add_option("--json", o.json,
                  "also write Google Benchmark's JSON here: one entry per row and round, named "
                  "scene/structure/batch/threads:T, real_time per trace of the batch, the row's counters as user "
                  "counters (compare.py reads two)");
    c->add_option("--shard", o.shard,
                  "K/N: run plan rows K, K+N, K+2N, ... (1-based), e.g. one CI job per shard; scripts/lsb merge joins the "
                  "shards' results");
    c->add_option("--order", o.order,
                  "ray order of the rows whose plan has no order column or leaves it empty: recorded, sorted or tile8 "
                  "(as bench --order)")
        ->capture_default_str();
}

void add_structures(CLI::App& app, lsb::StructuresOptions& o) {
    auto* c = app.add_subcommand("structures",
                                 "Print every structure with its keys, accepted values and defaults, and whether "
                                 "its canonical name writes a key at its default");
    c->add_flag("--json", o.json, "as JSON (for scripts: scripts/lsb/registry.py)");
}

void add_stats(CLI::App& app, lsb::StatsOptions& o) {
    auto* c = app.add_subcommand("stats", "Build structures and print their build time, memory by part and shape");
    c->add_option("--scene", o.scene, kSceneHelp)->required();
    c->add_option("--accel", o.accels, "structure NAME[:key=value,...], repeatable")->required();
    c->add_option("--threads", o.threads, "threads (0: all)")->capture_default_str();
    c->add_option("--memory-budget", o.memory_budget_bytes, "refuse structures above this many bytes (0: half the RAM)");
}

void add_update(CLI::App& app, lsb::UpdateOptions& o) {
    auto* c = app.add_subcommand(
        "update",
        "Move a band of the scene (the vertices nearest the middle of its longest axis) by 1 % of its diagonal and "
        "back, step by step (or vertices chosen at random, or rotate or scale the band); update the structures in "
        "place and compare with rebuilding them and Embree. Exit 1 when a ray mismatches Embree or an in-house "
        "structure differs from its rebuild");
    c->add_option("--scene", o.scene, kSceneHelp)->required();
    c->add_option("--rays", o.rays, "folder written by 'lsbench record' on the unmoved scene")->required();
    c->add_option("--accel", o.accels,
                  "structure that updates in place, repeatable: linespace:...,count=1, ntree:...,dense=1, "
                  "embree:refit=1")
        ->required();
    c->add_option("--batch", o.batches, "batch name; default all present");
    c->add_option("--move", o.move_fraction, "fraction of the primitives that move, (0, 1]")->capture_default_str();
    c->add_option("--motion", o.motion,
                  "band: the band translated by 1 % of the diagonal along the longest axis; random: as many vertices "
                  "chosen at random, translated; rotate: the band turned by 5 degrees about its centre; scale: the "
                  "band scaled by 1.1 from its centre")
        ->capture_default_str();
    c->add_option("--steps", o.steps, "update steps, 1..1000 (odd ones move, even ones move back)")
        ->capture_default_str();
    c->add_option("--csv", o.csv, "append update rows to this CSV file (HARNESS.md, \"Update CSV\")");
    c->add_option("--threads", o.threads, "threads of rebuilds and traces (0: all); updates run on one")
        ->capture_default_str();
    c->add_option("--repetitions", o.repetitions, "timed rounds after the last step")->capture_default_str();
    c->add_option("--min-time", o.min_time_s, "minimum seconds per repetition")->capture_default_str();
    c->add_option("--tolerance", o.relative_tolerance, "t tolerance relative to the scene diagonal")->capture_default_str();
    c->add_option("--memory-budget", o.memory_budget_bytes, "refuse structures above this many bytes (0: half the RAM)");
}

void add_render(CLI::App& app, lsb::RenderOptions& o) {
    auto* c = app.add_subcommand("render", "Render a shaded image (or a cost heat map) of a scene view");
    c->add_option("--scene", o.scene, kSceneHelp)->required();
    c->add_option("--accel", o.accel, "structure NAME[:key=value,...]")->capture_default_str();
    c->add_option("--out", o.out, "output PNG file")->required();
    c->add_option("--heatmap", o.heatmap, "per-pixel cost instead of shading: nodes or prims");
    c->add_option("--res", o.resolution, "image resolution")->capture_default_str();
    c->add_option("--view", o.view, "camera view")->capture_default_str();
    c->add_option("--threads", o.threads, "threads (0: all)")->capture_default_str();
}

void add_calibrate(CLI::App& app, lsb::CalibrateOptions& o) {
    auto* c = app.add_subcommand(
        "calibrate",
        "Measure the unit cost of each part of a walk on this machine (a ray, a cell step, a node walk, a leaf, a "
        "pre-tested block, an exact test, a line-space lookup, a line missed by a 32 KiB, a 512 KiB and a 16 MiB cache): "
        "generated workloads, each checked against the brute force, counted and timed on one thread in "
        "interleaved rounds, then fitted (non-negative least squares on relative error)");
    c->add_option("--out", o.out, "the calibration file to write (read by 'lsbench explain')")->required();
    c->add_option("--repetitions", o.repetitions, "timed rounds")->capture_default_str();
    c->add_option("--min-time", o.min_time_s, "minimum seconds per workload and round")->capture_default_str();
}

void add_explain(CLI::App& app, lsb::ExplainOptions& o) {
    auto* c = app.add_subcommand(
        "explain",
        "Price every 1-thread row of a comparison CSV with the cost model (counts per ray x unit costs of a "
        "calibration) beside its measured time, with the time a free and perfect node skip would save, and each "
        "line space's ratio over its N-tree, predicted and measured");
    c->add_option("--results", o.results, "comparison CSV (lsbench bench or sweep) with the walk's counters")->required();
    c->add_option("--calibration", o.calibration, "file written by 'lsbench calibrate'")->required();
    c->add_option("--csv", o.csv, "append the priced rows to this CSV file (HARNESS.md, \"Cost model\")");
    c->add_option("--what-if", o.what_if,
                  "PART=F[,PART=F...]: also price every row with those parts' unit costs times F (e.g. "
                  "leaf=0.5,block=0.5,exact=0.5: a leaf stage twice as fast), with T_ntree/T_LS and the bound of a "
                  "perfect skip under it");
}

/// The options of every subcommand; parsing fills those of the one argv names.
struct CommandOptions {
    lsb::RecordOptions record;
    lsb::VerifyOptions verify;
    lsb::TraceOptions trace;
    lsb::CheckOptions check;
    lsb::BenchOptions bench;
    lsb::SweepOptions sweep;
    lsb::RenderOptions render;
    lsb::StatsOptions stats;
    lsb::StructuresOptions structures;
    lsb::UpdateOptions update;
    lsb::CalibrateOptions calibrate;
    lsb::ExplainOptions explain;
};

/// `lsbench columns`, left out of --help: prints the comparison CSV's column table as HARNESS.md
/// holds it (harness/result_columns.h), so the document is remade from, and checked against, it.
void add_columns(CLI::App& app) {
    app.add_subcommand("columns", "Print the comparison CSV's columns with their meanings (a Markdown table)")->group("");
}

void add_commands(CLI::App& app, CommandOptions& o) {
    app.footer("Structures (--accel / --tracer):\n" + lsb::accel_help() +
               "Exit status: 0 success, 1 a mismatch against Embree, 2 bad input.");
    app.require_subcommand(1);
    add_record(app, o.record);
    add_verify(app, o.verify);
    add_trace(app, o.trace);
    add_check(app, o.check);
    add_bench(app, o.bench);
    add_sweep(app, o.sweep);
    add_render(app, o.render);
    add_stats(app, o.stats);
    add_structures(app, o.structures);
    add_update(app, o.update);
    add_calibrate(app, o.calibrate);
    add_explain(app, o.explain);
    add_columns(app);
}

/// False (with the error printed) when argv[1] is neither an option nor a subcommand.
bool command_is_known(CLI::App& app, int argc, char** argv) {
    bool known = argc < 2 || argv[1][0] == '-';
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        known |= argc > 1 && sub->get_name() == argv[1];
    if (!known)
        fmt::print(stderr, "lsbench: error: unknown command '{}' (accepted: record, verify, trace, check, bench, sweep, render, stats, structures, update, calibrate, explain)\n",
                   argv[1]);
    return known;
}

/// Runs the parsed subcommand.
int run_command(const CLI::App& app, const CommandOptions& o) {
    if (app.got_subcommand("record")) return lsb::run_record(o.record);
    if (app.got_subcommand("verify")) return lsb::run_verify(o.verify);
    if (app.got_subcommand("trace")) return lsb::run_trace(o.trace);
    if (app.got_subcommand("check")) return lsb::run_check(o.check);
    if (app.got_subcommand("bench")) return lsb::run_bench(o.bench);
    if (app.got_subcommand("sweep")) return lsb::run_sweep(o.sweep);
    if (app.got_subcommand("render")) return lsb::run_render(o.render);
    if (app.got_subcommand("stats")) return lsb::run_stats(o.stats);
    if (app.got_subcommand("structures")) return lsb::run_structures(o.structures);
    if (app.got_subcommand("update")) return lsb::run_update(o.update);
    if (app.got_subcommand("calibrate")) return lsb::run_calibrate(o.calibrate);
    if (app.got_subcommand("explain")) return lsb::run_explain(o.explain);
    if (app.got_subcommand("columns")) return fmt::print("{}", lsb::result_columns_markdown()), 0;
    return 2;
}

}  // namespace

namespace lsb {

int lsbench_main(int argc, char** argv) {
    CLI::App app{"lsbench: the line-space N-tree benchmark (WSCG 2016) against Embree, a grid and an octree"};
    CommandOptions options;
    add_commands(app, options);
    if (!command_is_known(app, argc, argv)) return 2;
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        fmt::print(stderr, "lsbench: error: {} (see 'lsbench --help')\n", e.what());
        return 2;
    }
    // A subcommand's errors become one line on stderr and the exit status.
    try {
        return run_command(app, options);
    } catch (const InputError& e) {
        fmt::print(stderr, "lsbench: error: {}\n", e.what());
        return 2;
    } catch (const std::bad_alloc&) {
        fmt::print(stderr, "lsbench: error: out of memory\n");
        return 2;
    } catch (const std::exception& e) {
        fmt::print(stderr, "lsbench: internal error: {}\n", e.what());
        return 3;
    }
}

}  // namespace lsb
