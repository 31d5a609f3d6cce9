#include "harness/result_rows.h"

#include <fmt/format.h>

#include "core/fp_state.h"
#include "harness/trace.h"

namespace lsb {
namespace {

std::optional<double> per_ray(bool supported, std::uint64_t value, std::size_t rays) {
    if (!supported || rays == 0) return std::nullopt;
    return double(value) / double(rays);
}

std::string cell(const std::optional<double>& v, const char* format_spec = "{:.2f}") {
    return v ? fmt::format(fmt::runtime(format_spec), *v) : std::string("-");
}

}  // namespace

std::string row_settings(const Accel& accel) {
    const std::string settings = accel.settings();
    return settings + (settings.empty() ? "" : ",") + fp_state_setting();
}

ResultRow batch_row(const Scene& scene, const BuiltAccel& built, const LoadedBatch& batch, int threads,
                    const RunContext& context) {
    ResultRow row;
    row.scene = scene.name;
    row.prims = scene.prim_count();
    row.structure = built.spec.name;
    row.params = params_of(built.spec);
    row.batch = batch_name(batch.batch.kind);
    row.rays = batch.batch.rays.size();
    row.threads = resolve_threads(threads);
    row.build_s = built.build_s;
    row.memory_bytes = double(built.accel->memory().total());
    row.context = context;
    row.view = int(batch.batch.view);
    row.untraceable = batch.traceable.untraceable();
    row.coherence = batch.coherence;
    row.accel_settings = row_settings(*built.accel);
    row.order = ray_order_name(batch.order);
    for (const auto& [what, count] : built.accel->shape())
        row.shape += fmt::format("{}{}={}", row.shape.empty() ? "" : ";", what, count);
    return row;
}

void set_counters(ResultRow& row, const CounterSupport& support, const TraceCounters& counters, std::size_t traced) {
    row.node_visits_per_ray = per_ray(support.node_visits, counters.node_visits, traced);
    row.prim_tests_per_ray = per_ray(support.prim_tests, counters.prim_tests, traced);
    row.ls_lookups_per_ray = per_ray(support.linespace, counters.ls_lookups, traced);
    row.ls_skips_per_ray = per_ray(support.linespace, counters.ls_skips, traced);
    row.empty_cells_per_ray = per_ray(support.parts, counters.empty_cells, traced);
    row.leaf_visits_per_ray = per_ray(support.parts, counters.leaf_visits, traced);
    row.blocks_per_ray = per_ray(support.parts, counters.blocks, traced);
    row.lanes_kept_per_ray = per_ray(support.parts, counters.lanes_kept, traced);
    row.exact_tests_per_ray = per_ray(support.parts, counters.exact_tests, traced);
    row.sphere_blocks_per_ray = per_ray(support.parts, counters.sphere_blocks, traced);
    row.sphere_exact_tests_per_ray = per_ray(support.parts, counters.sphere_exact_tests, traced);
    row.cache_lines_per_ray = per_ray(support.parts, counters.cache_lines, traced);
    row.misses_32k_per_ray = per_ray(support.parts, counters.misses_32k, traced);
    row.misses_512k_per_ray = per_ray(support.parts, counters.misses_512k, traced);
    row.misses_16m_per_ray = per_ray(support.parts, counters.misses_16m, traced);
    row.skippable_cells_per_ray = per_ray(support.skip_bound, counters.skippable_cells, traced);
    row.skippable_walks_per_ray = per_ray(support.skip_bound, counters.skippable_walks, traced);
    row.tail_cells_per_ray = per_ray(support.skip_bound, counters.tail_cells, traced);
    row.jumps_per_ray = per_ray(support.expansion, counters.expansion_jumps, traced);
    row.packet_ray_share = per_ray(support.packets, counters.packet_rays, traced);
    row.shared_shaft_share = support.packets && support.linespace && counters.shaft_groups > 0
                                 ? std::optional<double>(double(counters.shared_shafts) / double(counters.shaft_groups))
                                 : std::nullopt;
    row.tile_skip_share = support.packets && support.linespace && counters.tile_tests > 0
                              ? std::optional<double>(double(counters.tile_skips) / double(counters.tile_tests))
                              : std::nullopt;
    row.node_entries_per_ray.clear();
    int deepest = -1;
    for (int d = 0; d < kEntryDepths; ++d)
        if (counters.node_entries[d]) deepest = d;
    if (support.parts && traced > 0)
        for (int d = 0; d <= deepest; ++d) row.node_entries_per_ray.push_back(double(counters.node_entries[d]) / double(traced));
}

void set_throughput(ResultRow& row, const std::optional<Throughput>& t) {
    if (!t) return;
    row.mrays_per_s = t->mrays_per_s;
    row.mrays_per_s_stddev = t->stddev;
    row.repetitions = t->repetitions;
    row.mrays_per_s_median = t->median;
    row.mrays_per_s_min = t->min;
    row.mrays_per_s_max = t->max;
    row.round_mrays_per_s = t->rounds;
    row.ci_halfwidth = t->ci_halfwidth;
}

void print_bench_table(std::FILE* out, const std::vector<ResultRow>& rows) {
    fmt::print(out, "{:<28} {:<9} {:>9} {:>20} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n", "structure", "batch",
               "rays", "Mrays/s", "build s", "MiB", "nodes/ray", "prims/ray", "ls look", "ls skip", "peak MiB");
    for (const ResultRow& r : rows) {
        const std::string spec = r.params.empty() ? r.structure : r.structure + ":" + r.params;
        std::string rate = cell(r.mrays_per_s, "{:.3f}");
        if (r.mrays_per_s_stddev) rate += fmt::format(" ± {:.3f}", *r.mrays_per_s_stddev);
        const auto mib = [](const std::optional<double>& b) {
            return b ? std::optional<double>(*b / double(1u << 20)) : std::nullopt;
        };
        fmt::print(out, "{:<28} {:<9} {:>9} {:>20} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n", spec, r.batch, r.rays,
                   rate, cell(r.build_s, "{:.3f}"), cell(mib(r.memory_bytes), "{:.1f}"), cell(r.node_visits_per_ray),
                   cell(r.prim_tests_per_ray), cell(r.ls_lookups_per_ray), cell(r.ls_skips_per_ray),
                   cell(mib(r.peak_rss_bytes), "{:.0f}"));
    }
    std::fflush(out);
}

}  // namespace lsb
