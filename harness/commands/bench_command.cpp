// lsbench bench: throughput (Google Benchmark), memory, build time and cost counters of
// every structure on every batch of a recorded ray folder.
#include <fmt/format.h>

#include <memory>

#include "core/error.h"
#include "core/units.h"
#include "harness/batch_set.h"
#include "harness/commands/commands.h"
#include "harness/result_rows.h"
#include "harness/results_csv.h"
#include "harness/trace.h"
#include "harness/trace_timer.h"
#include "harness/verify_batch.h"
#include "io/scene_loader.h"

namespace lsb {
namespace {

/// Times `built` on every batch (one Google Benchmark each), counts in a separate pass and
/// measures the peak RSS: one row per batch, without verification (mismatches, ties empty).
std::vector<ResultRow> bench_structure(const Scene& scene, const BuiltAccel& built,
                                       const std::vector<const LoadedBatch*>& batches, TraceTimer& timer,
                                       int threads, CacheState cache, const RunContext& context) {
    for (const LoadedBatch* b : batches) check_answerable(*built.accel, built.spec.canonical(), b->batch.kind);
    std::vector<TimedTrace> traces;
    for (const LoadedBatch* b : batches)
        traces.push_back({benchmark_name(scene.name, built.spec, b->batch.kind, b->order) +
                              (cache == CacheState::cold ? "/cold" : ""),
                          built.accel.get(), b, threads, -1, {}, cache});
    const std::vector<std::optional<Throughput>> times = timer.time(traces);
    const RunContext timed = context.now();  // the rows' date: when their timing ended
    const CounterSupport support = built.accel->counter_support();
    std::vector<ResultRow> rows;
    for (std::size_t i = 0; i < batches.size(); ++i) {
        const LoadedBatch& b = *batches[i];
        ResultRow row = batch_row(scene, built, b, threads, timed);
        set_throughput(row, times[i]);
        set_counters(row, support, count_trace(*built.accel, b.traceable.rays, b.batch.kind, threads, cache),
                     b.traceable.rays.size());
        row.cache = cache_state_name(cache);
        row.peak_rss_bytes = double(peak_rss_bytes());
        row.mismatches.reset();  // bench does not verify; 'lsbench verify' and 'sweep' do
        row.ties.reset();
        rows.push_back(std::move(row));
    }
    return rows;
}

}  // namespace

int run_bench(const BenchOptions& o) {
    // Every argument is checked before any work.
    if (o.accels.empty()) throw InputError("bench needs at least one --accel");
    std::vector<AccelSpec> specs;
    for (const auto& a : o.accels) specs.push_back(parse_accel_spec(a));
    const RayOrder order = parse_ray_order(o.order);
    const TimingSettings settings{o.threads, o.repetitions, o.min_time_s};
    check_timing_settings(settings);
    const CacheState cache = o.cold ? CacheState::cold : CacheState::warm;
    if (o.cold && resolve_threads(o.threads) != 1)
        throw InputError(fmt::format("--cold times one thread; add --threads 1 (asked for {})", resolve_threads(o.threads)));
    const std::vector<BatchKind> kinds = select_batches(o.rays, o.batches);
    std::unique_ptr<ResultsCsvWriter> csv;
    if (!o.csv.empty()) csv = std::make_unique<ResultsCsvWriter>(o.csv);
    TraceTimer timer(settings, o.json);

    const Scene scene = load_scene(o.scene);
    std::vector<LoadedBatch> batches = load_batches(o.rays, kinds, scene.hash);
    for (LoadedBatch& b : batches) put_in_order(b, order, scene.bounds);
    std::vector<const LoadedBatch*> batch_ptrs;
    for (const LoadedBatch& b : batches) batch_ptrs.push_back(&b);
    const BuildOptions options{o.threads, o.memory_budget_bytes};
    const RunContext context = RunContext::current();

    // One structure at a time: its peak RSS is its own (plus the scene and the rays), and
    // the machine never holds two structures at once.
    std::vector<ResultRow> rows;
    for (const AccelSpec& spec : specs) {
        const BuiltAccel built = build_structure(spec, scene, options);
        fmt::print(stderr, "built {} in {:.3f} s, {}\n", spec.canonical(), built.build_s,
                   format_bytes(built.accel->memory().total()));
        for (ResultRow& row : bench_structure(scene, built, batch_ptrs, timer, o.threads, cache, context)) {
            if (csv) csv->write(row);
            rows.push_back(std::move(row));
        }
    }
    fmt::print("bench {}: {} primitives, {} threads, {} repetitions of at least {} s, {} order, {} caches\n",
               scene.name, scene.prim_count(), resolve_threads(o.threads), o.repetitions, o.min_time_s,
               ray_order_name(order), cache_state_name(cache));
    print_bench_table(stdout, rows);
    return 0;
}

}  // namespace lsb
