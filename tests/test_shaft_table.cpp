// linespace/shaft_table.h (`linespace:mode=table`): the table's resolution and size, its rows
// and the cells ahead of a cell, and the walk that asks it again after a non-empty cell.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "baselines/bruteforce_accel.h"
#include "linespace/linespace_accel.h"
#include "linespace/ntree_builder.h"
#include "linespace/shaft_table.h"
#include "tests/support/bit_exact.h"
#include "tests/support/ntree_cases.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(ShaftTable, SkipsTheRestOfWalksAndSavesMoreThanThePaperSkip) {
    const NTreeCase& c = ntree_case("clusters");
    for (int n : {3, 4, 7}) {
        NTreeAccelConfig config;
        config.n = n;
        config.max_depth = 3;
        config.with_linespace = true;
        config.mode = LineSpaceMode::kTable;
        config.table_resolution = n;
        auto table = make_ntree_accel(config);
        table->build(c.scene, {});
        auto paper = make_ntree_accel(n, 3, true);
        paper->build(c.scene, {});
        TraceCounters t, p;
        trace_answers(*table, c.rays, &t);
        trace_answers(*paper, c.rays, &p);
        EXPECT_GT(t.ls_skips, 0u) << table->spec();
        // Asked again after a ray leaves a non-empty cell: more lookups, fewer cells stepped.
        EXPECT_GT(t.ls_lookups, p.ls_lookups) << table->spec();
        EXPECT_LT(t.node_visits, p.node_visits) << table->spec();
        EXPECT_LE(t.prim_tests, p.prim_tests) << table->spec();
    }
}


/// The table of `m` over the tree of the "clusters" case with N = n.
ShaftTable clusters_table(int n, int m) {
    NTreeBuildConfig config;
    config.n = n;
    config.max_depth = 2;
    return build_shaft_table(build_ntree(ntree_case("clusters").scene, config), m);
}

TEST(ShaftTable, ResolutionIsTheLargestWithinTheShareOfTheTree) {
    for (int n : {2, 3, 5, 8, 10}) {
        for (int m = 2; m < n; ++m) EXPECT_LT(shaft_table_bytes(n, m), shaft_table_bytes(n, m + 1)) << n << " " << m;
        for (std::uint64_t tree_bytes : {0ull, 1000ull, 100000ull, 10000000ull, 1ull << 40}) {
            const int m = shaft_table_resolution(n, tree_bytes);
            const std::string at = "N=" + std::to_string(n) + " tree " + std::to_string(tree_bytes);
            ASSERT_GE(m, 2) << at;
            ASSERT_LE(m, n) << at;
            const double budget = kShaftTableShare * double(tree_bytes);
            if (m > 2) {
                EXPECT_LE(double(shaft_table_bytes(n, m)), budget) << at;
            }
            if (m < n) {
                EXPECT_GT(double(shaft_table_bytes(n, m + 1)), budget) << at;
            }
        }
        EXPECT_EQ(shaft_table_resolution(n, 0), 2) << "no budget: the coarsest table";
        EXPECT_EQ(shaft_table_resolution(n, 1ull << 40), n) << "any budget: the full resolution";
    }
}

TEST(ShaftTable, HoldsTheBytesItsSizeFunctionSays) {
    for (int n : {3, 4}) {
        for (int m = 2; m <= n; ++m) {
            const ShaftTable t = clusters_table(n, m);
            EXPECT_EQ(t.n, n);
            EXPECT_EQ(t.m, m);
            EXPECT_EQ(t.rows.words_per_row(), cell_words(n));
            EXPECT_EQ(t.bytes(), shaft_table_bytes(n, m)) << "N=" << n << " M=" << m;
        }
    }
}

TEST(ShaftTable, CoarsePatchesAreTheFineOnesScaledDown) {
    const ShaftTable t = clusters_table(7, 3);
    ASSERT_EQ(t.coarse.size(), 7u);
    const int want[7] = {0, 0, 0, 1, 1, 2, 2};  // floor(u * 3 / 7)
    for (int u = 0; u < 7; ++u) EXPECT_EQ(int(t.coarse[std::size_t(u)]), want[u]) << "u=" << u;
}

TEST(ShaftTable, CellsAheadAreThoseAtOrBeyondTheCoordinateInTheRaysDirection) {
    const int n = 5;
    const ShaftTable t = clusters_table(n, 3);
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            for (int i = 0; i < n; ++i) {
                const std::uint64_t* ahead = t.ahead_of(axis, side, i);
                for (int z = 0; z < n; ++z)
                    for (int y = 0; y < n; ++y)
                        for (int x = 0; x < n; ++x) {
                            const int c[3] = {x, y, z};
                            const std::uint32_t cell = cell_index(n, x, y, z);
                            const bool want = side == 0 ? c[axis] >= i : c[axis] <= i;
                            ASSERT_EQ(bool((ahead[cell >> 6] >> (cell & 63u)) & 1u), want)
                                << "axis " << axis << " side " << side << " i " << i << " cell " << x << y << z;
                        }
            }
}

TEST(ShaftTable, TracesBitForBitAsTheBruteForce) {
    for (const NTreeCase& c : ntree_cases()) {
        auto brute = make_bruteforce_accel();
        brute->build(c.scene, {});
        const Answers ref = trace_answers(*brute, c.rays);
        for (int n : {3, 5}) {
            NTreeAccelConfig config;
            config.n = n;
            config.max_depth = 3;
            config.with_linespace = true;
            config.mode = LineSpaceMode::kTable;
            auto table = make_ntree_accel(config);
            table->build(c.scene, {});
            expect_bit_exact(ref, trace_answers(*table, c.rays), c.rays, c.name + " " + table->spec());
        }
    }
}

}  // namespace
}  // namespace lsb
