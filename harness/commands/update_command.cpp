// lsbench update: structures that follow moving primitives in place (Accel::updatable), step
// by step against a full rebuild of the same structure and of Embree. Every step checks every
// ray of every batch against the rebuilt Embree (the exactness rule) and against the rebuilt
// structure itself (bit for bit); after the last step the updated and the rebuilt structure
// are timed in interleaved rounds.
#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <memory>

#include "core/error.h"
#include "core/units.h"
#include "harness/batch_set.h"
#include "harness/trace_timer.h"
#include "harness/built_accel.h"
#include "harness/commands/commands.h"
#include "harness/exactness.h"
#include "harness/results_csv.h"
#include "harness/scene_motion.h"
#include "harness/trace.h"
#include "harness/verify_batch.h"
#include "io/scene_loader.h"

namespace lsb {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// How many rays `got` answers differently from `want`: another primitive or other t bits
/// (closest hit), another flag (any hit).
std::uint64_t differences(const Accel& want, const Accel& got, const LoadedBatch& b, int threads) {
    std::uint64_t n = 0;
    const Coherence coherence = coherence_of(b.batch.kind);
    if (is_any_hit(b.batch.kind)) {
        std::vector<std::uint8_t> x, y;
        trace_occluded(want, b.traceable, threads, x, nullptr, coherence);
        trace_occluded(got, b.traceable, threads, y, nullptr, coherence);
        for (std::size_t i = 0; i < x.size(); ++i) n += x[i] != y[i];
        return n;
    }
    std::vector<Hit> x, y;
    trace_closest(want, b.traceable, threads, x, nullptr, coherence);
    trace_closest(got, b.traceable, threads, y, nullptr, coherence);
    for (std::size_t i = 0; i < x.size(); ++i)
        n += x[i].prim != y[i].prim || std::memcmp(&x[i].t, &y[i].t, sizeof(float)) != 0;
    return n;
}

bool is_in_house(const AccelSpec& spec) { return spec.name != "embree"; }

}  // namespace

int run_update(const UpdateOptions& o) {
    if (o.accels.empty()) throw InputError("update needs at least one --accel");
    if (o.steps < 1 || o.steps > 1000) throw InputError(fmt::format("--steps {} is out of range (1..1000)", o.steps));
    if (!(o.relative_tolerance >= 0) || !std::isfinite(o.relative_tolerance))
        throw InputError(fmt::format("--tolerance {} must be a number >= 0", o.relative_tolerance));
    std::vector<AccelSpec> specs;
    for (const auto& a : o.accels) specs.push_back(parse_accel_spec(a));
    const TimingSettings timing{o.threads, o.repetitions, o.min_time_s, true};
    check_timing_settings(timing);
    const std::vector<BatchKind> kinds = select_batches(o.rays, o.batches);
    std::unique_ptr<UpdateCsvWriter> csv;
    if (!o.csv.empty()) csv = std::make_unique<UpdateCsvWriter>(o.csv);

    Scene scene = load_scene(o.scene);
    const SceneMotion motion = select_motion(scene, o.move_fraction);
    // Recorded on the scene as loaded; traced on it as it moves.
    const std::vector<LoadedBatch> batches = load_batches(o.rays, kinds, scene.hash);
    const BuildOptions options{o.threads, o.memory_budget_bytes, motion_room(scene, motion)};
    const RunContext context = RunContext::current();
    std::vector<BuiltAccel> updated;
    for (const AccelSpec& s : specs) {
        updated.push_back(build_structure(s, scene, options));
        const Accel& a = *updated.back().accel;
        if (!a.updatable())
            throw InputError("structure '" + s.canonical() +
                             "' does not update in place (updatable: linespace:...,count=1, ntree:...,dense=1, "
                             "embree:refit=1)");
        for (BatchKind kind : kinds) check_answerable(a, s.canonical(), kind);
    }
    const double moved = double(motion.prims.size()) / scene.prim_count();
    const int threads = resolve_threads(o.threads);
    fmt::print("update {}: {} of {} primitives ({:.2f} %) move by {:.4g} along {} and back, {} steps, {} thread{}\n",
               scene.name, motion.prims.size(), scene.prim_count(), 100.0 * moved, motion.offset, "xyz"[motion.axis],
               o.steps, threads, threads == 1 ? "" : "s");
    std::fflush(stdout);

    auto write = [&](const UpdateRow& r) {
        if (csv) csv->write(r);
    };
    auto row_of = [&](const BuiltAccel& b, int step) {
        UpdateRow r;
        r.scene = scene.name;
        r.prims = scene.prim_count();
        r.structure = b.spec.name;
        r.params = params_of(b.spec);
        r.accel_settings = b.accel->settings();
        r.threads = threads;
        r.step = step;
        r.move_fraction = o.move_fraction;
        r.moved_prims = motion.prims.size();
        r.context = context;
        return r;
    };

    bool failed = false;
    for (int step = 1; step <= o.steps; ++step) {
        std::vector<double> remove_s, insert_s;
        for (BuiltAccel& b : updated) {
            const auto start = std::chrono::steady_clock::now();
            b.accel->remove(motion.prims);
            remove_s.push_back(seconds_since(start));
        }
        apply_motion(scene, motion, step);
        for (BuiltAccel& b : updated) {
            const auto start = std::chrono::steady_clock::now();
            b.accel->insert(motion.prims);
            insert_s.push_back(seconds_since(start));
        }
        const BuiltAccel reference = build_structure(parse_accel_spec("embree"), scene, {o.threads, 0});
        const ExactnessRule rule = ExactnessRule::for_scene(scene, o.relative_tolerance);
        std::vector<ReferenceAnswers> answers;
        for (const LoadedBatch& b : batches)
            answers.push_back(trace_reference(*reference.accel, b.batch, b.traceable, o.threads));

        for (std::size_t i = 0; i < updated.size(); ++i) {
            const BuiltAccel& u = updated[i];
            const BuiltAccel rebuilt = build_structure(u.spec, scene, options);
            UpdateRow r = row_of(u, step);
            r.remove_s = remove_s[i], r.insert_s = insert_s[i], r.rebuild_s = rebuilt.build_s;
            r.embree_rebuild_s = reference.build_s;
            r.memory_bytes = double(u.accel->memory().total());
            r.rebuilt_memory_bytes = double(rebuilt.accel->memory().total());
            r.mismatches = r.ties = r.rebuild_differences = 0;
            for (std::size_t k = 0; k < batches.size(); ++k) {
                const LoadedBatch& b = batches[k];
                TraceCounters counters;
                const Tally t = verify_batch(scene, rule, b.batch, b.traceable, *u.accel, *reference.accel,
                                             answers[k], o.threads, counters, u.spec.canonical());
                *r.mismatches += t.mismatches, *r.ties += t.ties;
                *r.rebuild_differences += differences(*rebuilt.accel, *u.accel, b, o.threads);
                r.rays += b.batch.rays.size();
            }
            // In-house structures must answer as their rebuild does; Embree's refitted BVH may
            // break ties otherwise.
            const bool bad = *r.mismatches > 0 || (is_in_house(u.spec) && *r.rebuild_differences > 0);
            if (bad) r.status = "mismatch";
            failed |= bad;
            const double update = *r.remove_s + *r.insert_s;
            fmt::print("step {} {}: update {:.3f} ms (remove {:.3f}, insert {:.3f}), rebuild {:.3f} ms ({:.1f}x), "
                       "Embree rebuild {:.3f} ms; {} rays, {} mismatches, {} ties, {} differ from the rebuild; "
                       "memory {} (rebuilt {})\n",
                       step, u.spec.canonical(), 1e3 * update, 1e3 * *r.remove_s, 1e3 * *r.insert_s,
                       1e3 * *r.rebuild_s, update > 0 ? *r.rebuild_s / update : 0.0, 1e3 * reference.build_s, r.rays,
                       *r.mismatches, *r.ties, *r.rebuild_differences, format_bytes(std::uint64_t(*r.memory_bytes)),
                       format_bytes(std::uint64_t(*r.rebuilt_memory_bytes)));
            std::fflush(stdout);
            write(r);
        }
    }

    // Throughput after the last step: each updated structure and its rebuild, in rounds.
    TraceTimer timer(timing);
    for (const BuiltAccel& u : updated) {
        const BuiltAccel rebuilt = build_structure(u.spec, scene, options);
        std::vector<TimedTrace> traces;
        for (const LoadedBatch& b : batches) {
            const std::string name = benchmark_name(scene.name, u.spec, b.batch.kind);
            traces.push_back({name + "/updated", u.accel.get(), &b, {}});
            traces.push_back({name + "/rebuilt", rebuilt.accel.get(), &b, {}});
        }
        const std::vector<std::optional<Throughput>> rates = timer.time(traces);
        for (std::size_t k = 0; k < batches.size(); ++k) {
            UpdateRow r = row_of(u, o.steps);
            r.batch = batch_name(batches[k].batch.kind);
            r.rays = batches[k].batch.rays.size();
            if (rates[2 * k]) r.mrays_per_s = rates[2 * k]->median;
            if (rates[2 * k + 1]) r.rebuilt_mrays_per_s = rates[2 * k + 1]->median;
            fmt::print("after {} steps {} {}: {:.2f} Mrays/s updated, {:.2f} rebuilt (medians of {} rounds)\n",
                       o.steps, u.spec.canonical(), r.batch, r.mrays_per_s.value_or(0), r.rebuilt_mrays_per_s.value_or(0),
                       o.repetitions);
            std::fflush(stdout);
            write(r);
        }
    }
    return failed ? 1 : 0;
}

}  // namespace lsb
