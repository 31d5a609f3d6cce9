// The comparison CSV (harness/results_csv.h) and its column table (harness/result_columns.h):
// the header and every row's line come from the one table, in its formats, and HARNESS.md's
// column table is the table's own (tests/python/test_lsbresults.py checks the Python reader's list).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "harness/result_columns.h"
#include "harness/results_csv.h"

namespace {

/// A row with every field set, text that needs quoting and numbers that need rounding.
lsb::ResultRow full_row() {
    lsb::ResultRow r;
    r.scene = "a,b \"q\"", r.prims = 12345678901ull, r.structure = "linespace", r.params = "N=4,d=3", r.batch = "ao";
    r.rays = 77, r.threads = 2, r.build_s = 0.000123456789, r.memory_bytes = 1e12 + 3, r.mrays_per_s = 12.3456789;
    r.node_visits_per_ray = 1.0 / 3, r.prim_tests_per_ray = 2e-9, r.ls_lookups_per_ray = 0, r.ls_skips_per_ray = 1e7;
    r.mismatches = 3, r.ties = 0, r.context = {"abc-dirty", "CPU, model", "2026-01-01T00:00:00Z"}, r.view = 2;
    r.mrays_per_s_stddev = 0.5, r.repetitions = 9, r.peak_rss_bytes = 123456789, r.untraceable = 4;
    r.status = "mismatch", r.mrays_per_s_median = 1, r.mrays_per_s_min = 0.1, r.mrays_per_s_max = 99.99999;
    r.coherence = 0.25, r.shape = "inner nodes=2;leaves=3", r.accel_settings = "isa=avx2,fp=ftz+daz";
    r.order = "sorted", r.false_occlusions = 5, r.false_visibilities = 6, r.round_mrays_per_s = {1.5, 2.25, 1e-7};
    r.timing_group = "D#1", r.ci_halfwidth = 0.05, r.empty_cells_per_ray = 1.1, r.leaf_visits_per_ray = 2.2;
    r.blocks_per_ray = 3.3, r.lanes_kept_per_ray = 4.4, r.exact_tests_per_ray = 5.5, r.sphere_blocks_per_ray = 6.6;
    r.sphere_exact_tests_per_ray = 7.7, r.cache_lines_per_ray = 8.8, r.misses_32k_per_ray = 9.9;
    r.misses_512k_per_ray = 10.1, r.misses_16m_per_ray = 11.1, r.node_entries_per_ray = {1, 0.5, 0.125};
    r.skippable_cells_per_ray = 12.1, r.skippable_walks_per_ray = 13.1, r.tail_cells_per_ray = 14.1, r.cache = "cold";
    r.jumps_per_ray = 15.1, r.packet_ray_share = 0.9, r.shared_shaft_share = 0.8, r.tile_skip_share = 0.7;
    return r;
}

TEST(ResultColumns, TheHeaderIsTheTablesNamesInOrderEachOnce) {
    std::string header;
    std::set<std::string> seen;
    for (const lsb::ResultColumn& c : lsb::result_column_table()) {
        if (!header.empty()) header += ',';
        header += c.name;
        EXPECT_TRUE(seen.insert(c.name).second) << c.name << " twice";
        EXPECT_EQ(std::string(c.meaning).find('|'), std::string::npos) << c.name << ": a '|' breaks the Markdown table";
    }
    EXPECT_EQ(lsb::csv_header(), header);
    EXPECT_EQ(lsb::result_columns().size(), lsb::result_column_table().size());
    // The contract's minimum (HARNESS.md) opens the table.
    EXPECT_EQ(header.rfind("scene,prims,structure,params,batch,rays,threads,build_s,memory_bytes,mrays_per_s,"
                           "node_visits_per_ray,prim_tests_per_ray,ls_lookups_per_ray,ls_skips_per_ray,mismatches,"
                           "ties,git_sha,cpu,date,",
                           0),
              0u)
        << header;
}

// The lines the two hand-kept lists wrote before the table (commit 03ccf33), byte for byte.
TEST(ResultColumns, RowsAreWrittenInTheirFormatsByteForByte) {
    EXPECT_EQ(lsb::csv_line(full_row()),
              "\"a,b \"\"q\"\"\",12345678901,linespace,\"N=4,d=3\",ao,77,2,0.000123457,1e+12,12.3457,0.333333,2e-09,0,"
              "1e+07,3,0,abc-dirty,\"CPU, model\",2026-01-01T00:00:00Z,2,0.5,9,1.23457e+08,4,mismatch,1,0.1,100,0.25,"
              "inner nodes=2;leaves=3,\"isa=avx2,fp=ftz+daz\",sorted,5,6,1.5;2.25;1e-07,D#1,0.05,1.1,2.2,3.3,4.4,5.5,"
              "6.6,7.7,8.8,9.9,10.1,11.1,1;0.5;0.125,12.1,13.1,14.1,cold,15.1,0.9,0.8,0.7");
    EXPECT_EQ(lsb::csv_line(lsb::ResultRow{}),
              ",0,,,,0,0,,,,,,,,,,,,,0,,,,0,ok,,,,,,,recorded,,,,,,,,,,,,,,,,,,,,,warm,,,,");
    EXPECT_EQ(lsb::split_csv_line(lsb::csv_line(full_row())).size(), lsb::result_column_table().size());
}

/// HARNESS.md's column table: the lines from its `| column | meaning | JSON |` header to the next blank line.
std::string harness_md_column_table() {
    std::ifstream in(LSB_SOURCE_DIR "/HARNESS.md");
    std::string line, table;
    bool inside = false;
    while (std::getline(in, line)) {
        if (line == "| column | meaning | JSON |") inside = true;
        if (inside && line.empty()) break;
        if (inside) table += line + "\n";
    }
    return table;
}

TEST(ResultColumns, HarnessMdShowsTheTableAsLsbenchColumnsPrintsIt) {
    const std::string documented = harness_md_column_table();
    ASSERT_FALSE(documented.empty()) << "no '| column | meaning | JSON |' table in HARNESS.md";
    EXPECT_EQ(documented, lsb::result_columns_markdown())
        << "HARNESS.md's \"Comparison CSV\" table differs from harness/result_columns.cpp: paste `lsbench columns`";
}

}  // namespace
