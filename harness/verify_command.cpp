// lsbench verify: every ray of every batch against Embree (HARNESS.md, "Exactness").
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <unistd.h>

#include "harness/batch_set.h"
#include "harness/built_accel.h"
#include "harness/commands.h"
#include "harness/core/error.h"
#include "harness/exactness.h"
#include "harness/io/scene_loader.h"
#include "harness/results_csv.h"
#include "harness/trace.h"

namespace lsb {
namespace {

constexpr int kReportedMismatches = 3;  ///< per structure and batch, on stderr

struct Tally {
    std::uint64_t mismatches = 0, ties = 0;
};

Tally compare_closest_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch,
                            const std::vector<Hit>& ours, const std::vector<Hit>& ref, const std::string& who) {
    Tally tally;
    for (std::size_t i = 0; i < batch.rays.size(); ++i) {
        const Verdict v = compare_closest(scene, rule, batch.rays[i], ours[i], ref[i]);
        if (v == Verdict::tie) ++tally.ties;
        if (v != Verdict::mismatch) continue;
        if (++tally.mismatches <= kReportedMismatches)
            fmt::print(stderr, "  mismatch {} {} ray {}: prim {} t {:.9g}, embree prim {} t {:.9g}\n", who,
                       batch_name(batch.kind), i, ours[i].found() ? std::int64_t(ours[i].prim) : -1, ours[i].t,
                       ref[i].found() ? std::int64_t(ref[i].prim) : -1, ref[i].t);
    }
    return tally;
}

/// Occlusion answers; where they differ, the occluding side's closest hit decides a tie.
Tally compare_occluded_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch,
                             const std::vector<std::uint8_t>& ours, const std::vector<std::uint8_t>& ref,
                             const Accel& accel, const Accel& reference, const std::string& who) {
    Tally tally;
    for (std::size_t i = 0; i < batch.rays.size(); ++i) {
        if (ours[i] == ref[i]) continue;
        Hit occluder;
        const Accel& occluding = ours[i] ? accel : reference;
        occluding.intersect(std::span(&batch.rays[i], 1), std::span(&occluder, 1), nullptr);
        const Verdict v = compare_occluded(scene, rule, batch.rays[i], ours[i] != 0, ref[i] != 0, occluder);
        if (v == Verdict::tie) ++tally.ties;
        if (v != Verdict::mismatch) continue;
        if (++tally.mismatches <= kReportedMismatches)
            fmt::print(stderr, "  mismatch {} shadow ray {}: occluded {}, embree {}\n", who, i, int(ours[i]), int(ref[i]));
    }
    return tally;
}

std::optional<double> per_ray(bool supported, std::uint64_t value, std::size_t rays) {
    if (!supported || rays == 0) return std::nullopt;
    return double(value) / double(rays);
}

}  // namespace

int run_verify(const VerifyOptions& o) {
    if (o.accels.empty()) throw InputError("verify needs at least one --accel");
    std::vector<AccelSpec> specs;
    for (const auto& a : o.accels) specs.push_back(parse_accel_spec(a));
    const std::vector<BatchKind> kinds = select_batches(o.rays, o.batches);
    std::unique_ptr<ResultsCsvWriter> csv;
    if (!o.csv.empty()) csv = std::make_unique<ResultsCsvWriter>(o.csv);

    const Scene scene = load_scene(o.scene);
    const ExactnessRule rule = ExactnessRule::for_scene(scene, o.relative_tolerance);
    const BuildOptions options{o.threads, o.memory_budget_bytes ? o.memory_budget_bytes : default_memory_budget()};
    const RunContext context = RunContext::current();
    const BuiltAccel reference = build_timed(parse_accel_spec("embree"), scene, options);
    std::vector<BuiltAccel> built;
    for (const auto& s : specs) {
        built.push_back(build_timed(s, scene, options));
        fmt::print(stderr, "built {} in {:.2f} s, {:.1f} MB\n", s.canonical(), built.back().build_s,
                   double(built.back().accel->memory().total()) / 1e6);
    }

    bool any_mismatch = false;
    for (BatchKind kind : kinds) {
        const RayBatch batch = read_batch(batch_path(o.rays, kind), scene.hash);
        const TraceableRays traceable = select_traceable(batch.rays);
        std::vector<Hit> ref_hits, hits;
        std::vector<std::uint8_t> ref_occ, occ;
        if (is_shadow(kind)) trace_occluded(*reference.accel, traceable, o.threads, ref_occ, nullptr);
        else trace_closest(*reference.accel, traceable, o.threads, ref_hits, nullptr);

        for (const BuiltAccel& b : built) {
            TraceCounters counters;
            const std::string who = b.spec.canonical();
            Tally tally;
            if (is_shadow(kind)) {
                trace_occluded(*b.accel, traceable, o.threads, occ, &counters);
                tally = compare_occluded_batch(scene, rule, batch, occ, ref_occ, *b.accel, *reference.accel, who);
            } else {
                trace_closest(*b.accel, traceable, o.threads, hits, &counters);
                tally = compare_closest_batch(scene, rule, batch, hits, ref_hits, who);
            }
            any_mismatch |= tally.mismatches > 0;
            fmt::print("verify {} {}: {} rays, {} mismatches, {} ties\n", who, batch_name(kind), batch.rays.size(),
                       tally.mismatches, tally.ties);
            std::fflush(stdout);
            if (!csv) continue;
            const CounterSupport support = b.accel->counter_support();
            const std::size_t n = traceable.rays.size();
            ResultRow row;
            row.scene = scene.name;
            row.prims = scene.prim_count();
            row.structure = b.spec.name;
            row.params = params_of(b.spec);
            row.batch = batch_name(kind);
            row.rays = batch.rays.size();
            row.threads = resolve_threads(o.threads);
            row.build_s = b.build_s;
            row.memory_bytes = double(b.accel->memory().total());
            row.node_visits_per_ray = per_ray(support.node_visits, counters.node_visits, n);
            row.prim_tests_per_ray = per_ray(support.prim_tests, counters.prim_tests, n);
            row.ls_lookups_per_ray = per_ray(support.linespace, counters.ls_lookups, n);
            row.ls_skips_per_ray = per_ray(support.linespace, counters.ls_skips, n);
            row.mismatches = tally.mismatches;
            row.ties = tally.ties;
            row.context = context;
            row.view = int(batch.view);
            row.untraceable = traceable.untraceable();
            row.status = tally.mismatches ? "mismatch" : "ok";
            csv->write(row);
        }
    }
    return any_mismatch ? 1 : 0;
}

std::uint64_t default_memory_budget() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return 8ull << 30;
    return std::uint64_t(pages) * std::uint64_t(page) / 2;
}

}  // namespace lsb
