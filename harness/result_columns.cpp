// The comparison CSV's column table: name, getter and meaning of every column, in order.
#include "harness/result_columns.h"

#include <fmt/format.h>

#include <array>

namespace lsb {
namespace {

// Getters by the field's kind: text is quoted (RFC 4180), numbers take 6 significant digits,
// an empty optional is an empty cell, a list is `;`-separated.
template <auto Field>
std::string text(const ResultRow& r) {
    return csv_quote(r.*Field);
}
template <auto Field>
std::string whole(const ResultRow& r) {
    return fmt::format("{}", r.*Field);
}
template <auto Field>
std::string optional(const ResultRow& r) {
    const auto& v = r.*Field;
    if (!v) return {};
    if constexpr (std::is_floating_point_v<typename std::decay_t<decltype(v)>::value_type>)
        return fmt::format("{:.6g}", *v);
    else return fmt::format("{}", *v);
}
template <auto Field>
std::string numbers(const ResultRow& r) {
    std::string out;
    for (const double v : r.*Field) out += fmt::format("{}{:.6g}", out.empty() ? "" : ";", v);
    return out;
}
template <auto Field>
std::string context(const ResultRow& r) {
    return csv_quote(r.context.*Field);
}

using R = ResultRow;
constexpr const char* kCounter = "per traced ray, see \"Counters\"";

// long by design: the table itself, one line per column
constexpr std::array kColumns = {
    ResultColumn{"scene", text<&R::scene>, "the scene's name (\"Scenes\")"},
    ResultColumn{"prims", whole<&R::prims>, "its primitives, triangles and spheres"},
    ResultColumn{"structure", text<&R::structure>, "the structure's name (\"Structures\"); `hits` for `check`'s rows"},
    ResultColumn{"params", text<&R::params>,
                 "its keys as the canonical form writes them, `key=value,...` (empty for `embree`'s single mode); "
                 "`check`: the folder of hit files"},
    ResultColumn{"batch", text<&R::batch>, "the batch kind (\"Ray batches\")"},
    ResultColumn{"rays", whole<&R::rays>, "the batch's rays, untraceable ones included"},
    ResultColumn{"threads", whole<&R::threads>, "threads that traced it"},
    ResultColumn{"build_s", optional<&R::build_s>, "seconds to build the structure"},
    ResultColumn{"memory_bytes", optional<&R::memory_bytes>, "the structure's bytes once built, by its own count"},
    ResultColumn{"mrays_per_s", optional<&R::mrays_per_s>,
                 "millions of traceable rays per second, the mean over the repetitions; empty when not timed"},
    ResultColumn{"node_visits_per_ray", optional<&R::node_visits_per_ray>, kCounter, true},
    ResultColumn{"prim_tests_per_ray", optional<&R::prim_tests_per_ray>, kCounter, true},
    ResultColumn{"ls_lookups_per_ray", optional<&R::ls_lookups_per_ray>, kCounter, true},
    ResultColumn{"ls_skips_per_ray", optional<&R::ls_skips_per_ray>, kCounter, true},
    ResultColumn{"mismatches", optional<&R::mismatches>, "rays whose answer Embree's does not match (\"Exactness\")", true},
    ResultColumn{"ties", optional<&R::ties>, "rays that match Embree's answer by a tie (\"Exactness\")", true},
    ResultColumn{"git_sha", context<&RunContext::git_sha>,
                 "the commit of the source tree lsbench was built from, `-dirty` with uncommitted changes"},
    ResultColumn{"cpu", context<&RunContext::cpu>, "the CPU model"},
    ResultColumn{"date", context<&RunContext::date>, "when the row was measured, UTC, `YYYY-MM-DDTHH:MM:SSZ`: when its timing ended (a sweep: its "
                 "timing group's rounds), or for a row not timed (`verify`, `check`, a `mismatch` or `failed` row) "
                 "when it was verified or refused"},
    ResultColumn{"view", whole<&R::view>, "camera view of the batch"},
    ResultColumn{"mrays_per_s_stddev", optional<&R::mrays_per_s_stddev>,
                 "sample standard deviation of the rate over the repetitions"},
    ResultColumn{"repetitions", optional<&R::repetitions>, "timed repetitions"},
    ResultColumn{"peak_rss_bytes", optional<&R::peak_rss_bytes>,
                 "the process's peak resident set since the structure's build began"},
    ResultColumn{"untraceable", whole<&R::untraceable>,
                 "rays no structure is handed: NaN/Inf, zero direction, tnear > tfar"},
    ResultColumn{"status", text<&R::status>, "`ok`, `mismatch` or `failed`"},
    ResultColumn{"mrays_per_s_median", optional<&R::mrays_per_s_median>, "the median rate over the repetitions"},
    ResultColumn{"mrays_per_s_min", optional<&R::mrays_per_s_min>, "the lowest rate over the repetitions"},
    ResultColumn{"mrays_per_s_max", optional<&R::mrays_per_s_max>,
                 "the highest: on a shared machine noise only slows a run down, so this is the least disturbed figure"},
    ResultColumn{"coherence", optional<&R::coherence>, "of the batch's rays (\"Ray batches\")"},
    ResultColumn{"shape", text<&R::shape>,
                 "what the structure is once built, `what=count` pairs separated by `;` (e.g. "
                 "`inner nodes=214;leaves=25816;...`); empty for structures without one; `lsbench stats` prints the same"},
    ResultColumn{"accel_settings", text<&R::accel_settings>,
                 "how the structure was built beyond `params`, `key=value,...`: Embree's "
                 "`isa=avx2,quality=medium,flags=robust,threads=N,version=V`, the grid's `cells=RxRxR`, "
                 "`linespace:mode=table`'s `M=m`, then the floating-point state every trace runs in (`fp=ftz+daz`)"},
    ResultColumn{"order", text<&R::order>,
                 "the ray order traced: `recorded`, `sorted` or `tile8` (8x8 pixel tiles; HARNESS.md, \"Ray order\"), "
                 "from `bench --order` or a plan's `order` column (else `sweep --order`); `verify` rows are `recorded`"},
    ResultColumn{"false_occlusions", optional<&R::false_occlusions>,
                 "`linespace:...,approx=A`: visible rays it calls occluded, counted instead of mismatches and ties "
                 "(which stay empty); empty for exact structures", true},
    ResultColumn{"false_visibilities", optional<&R::false_visibilities>,
                 "`approx=A`: occluded rays it calls visible; empty for exact structures", true},
    ResultColumn{"round_mrays_per_s", numbers<&R::round_mrays_per_s>,
                 "the rate of every repetition in the order they ran, `;`-separated, so a ratio can pair rounds"},
    ResultColumn{"timing_group", text<&R::timing_group>,
                 "rows with the same value were timed in the same interleaved rounds of one sweep (a scene and ray "
                 "folder), `START#K`: the sweep's start and the group's number; empty when not interleaved, as `bench`"},
    ResultColumn{"ci_halfwidth", optional<&R::ci_halfwidth>,
                 "a sweep row's widest relative half-width (0.05 = +-5 %) of the 95 % paired intervals of its frame "
                 "against the other rows of its timing group when timing stopped, max(high / median, median / low) - 1; "
                 "empty below 6 rounds or alone in its group (\"Paired ratios\")"},
    ResultColumn{"empty_cells_per_ray", optional<&R::empty_cells_per_ray>, kCounter, true},
    ResultColumn{"leaf_visits_per_ray", optional<&R::leaf_visits_per_ray>, kCounter, true},
    ResultColumn{"blocks_per_ray", optional<&R::blocks_per_ray>, kCounter, true},
    ResultColumn{"lanes_kept_per_ray", optional<&R::lanes_kept_per_ray>, kCounter, true},
    ResultColumn{"exact_tests_per_ray", optional<&R::exact_tests_per_ray>, kCounter, true},
    ResultColumn{"sphere_blocks_per_ray", optional<&R::sphere_blocks_per_ray>, kCounter, true},
    ResultColumn{"sphere_exact_tests_per_ray", optional<&R::sphere_exact_tests_per_ray>, kCounter, true},
    ResultColumn{"cache_lines_per_ray", optional<&R::cache_lines_per_ray>, kCounter, true},
    ResultColumn{"misses_32k_per_ray", optional<&R::misses_32k_per_ray>, kCounter, true},
    ResultColumn{"misses_512k_per_ray", optional<&R::misses_512k_per_ray>, kCounter, true},
    ResultColumn{"misses_16m_per_ray", optional<&R::misses_16m_per_ray>, kCounter, true},
    ResultColumn{"node_entries_per_ray", numbers<&R::node_entries_per_ray>,
                 "per traced ray by depth, root first, `;`-separated, see \"Counters\""},
    ResultColumn{"skippable_cells_per_ray", optional<&R::skippable_cells_per_ray>, kCounter, true},
    ResultColumn{"skippable_walks_per_ray", optional<&R::skippable_walks_per_ray>, kCounter, true},
    ResultColumn{"tail_cells_per_ray", optional<&R::tail_cells_per_ray>, kCounter, true},
    ResultColumn{"cache", text<&R::cache>,
                 "`warm`, or `cold` from `bench --cold` or a plan's `cache` column (\"Cold caches\")"},
    ResultColumn{"jumps_per_ray", optional<&R::jumps_per_ray>, "cell expansion's jumps, see \"Counters\"", true},
    ResultColumn{"packet_ray_share", optional<&R::packet_ray_share>, "`packet=8`, see \"Counters\"", true},
    ResultColumn{"shared_shaft_share", optional<&R::shared_shaft_share>, "`packet=8`, see \"Counters\"", true},
    ResultColumn{"tile_skip_share", optional<&R::tile_skip_share>, "`lookup=tile`, see \"Counters\"", true},
};

}  // namespace

std::span<const ResultColumn> result_column_table() { return kColumns; }

std::map<std::string, double> result_user_counters(const ResultRow& row) {
    std::map<std::string, double> out;
    for (const ResultColumn& c : kColumns)
        if (const std::string cell = c.cell(row); c.user_counter && !cell.empty()) out[c.name] = std::stod(cell);
    return out;
}

std::string result_columns_markdown() {
    std::string out = "| column | meaning | JSON |\n|---|---|---|\n";
    for (const ResultColumn& c : kColumns)
        out += fmt::format("| `{}` | {} | {}|\n", c.name, c.meaning, c.user_counter ? "counter " : "");
    return out;
}

}  // namespace lsb
