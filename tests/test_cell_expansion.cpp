// linespace/cell_expansion.h (`expand=1`): the walk with cell expansion answers bit for bit as
// without and reaches the same leaves, its boxes are empty and cannot grow on any face, and it
// steps fewer cells than the walk, with and without a line space.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "harness/registry.h"
#include "linespace/cell_expansion.h"
#include "linespace/linespace_accel.h"
#include "linespace/ntree_builder.h"
#include "tests/support/bit_exact.h"
#include "tests/support/ntree_cases.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// Rays that tie crossings: from vertices of the root's child grid, along the diagonals of
/// its cells (every crossing of one axis meets one of another), and along face diagonals.
std::vector<Ray> tie_rays(const Scene& scene, int n) {
    std::vector<Ray> rays;
    if (scene.bounds.is_empty()) return rays;
    const Aabb root = ntree_root_box(scene.bounds);
    const Vec3 cell = root.extent() / float(n);
    Rng rng(7);
    for (int i = 0; i < 400; ++i) {
        Vec3 o;
        for (int a = 0; a < 3; ++a) o[a] = split_coordinate(root.lo[a], root.hi[a], int(rng() % unsigned(n + 1)), n);
        Vec3 d = cell;
        for (int a = 0; a < 3; ++a) {
            if (rng() % 2) d[a] = -d[a];
            if (i % 4 == 3 && a == i % 3) d[a] = 0.0f;  // a face diagonal
        }
        rays.push_back({o, 0.0f, d});
    }
    return rays;
}

/// Answers and counters of closest and any hit, traced apart.
struct Traced {
    Answers answers;
    TraceCounters closest, any;
};
Traced trace_apart(const Accel& accel, const std::vector<Ray>& rays) {
    Traced t;
    t.answers.hits.resize(rays.size());
    t.answers.occluded.resize(rays.size());
    accel.intersect(rays, t.answers.hits, &t.closest);
    accel.occluded(rays, t.answers.occluded, &t.any);
    return t;
}

TEST(CellExpansion, AgreesBitForBitAndWalksToTheSameLeaves) {
    std::uint64_t jumps = 0;
    for (const NTreeCase& c : ntree_cases()) {
        auto brute = make_bruteforce_accel();
        brute->build(c.scene, {});
        for (int n : {2, 3, 4, 7, 16}) {
            std::vector<Ray> rays = c.rays;
            const std::vector<Ray> ties = tie_rays(c.scene, n);
            rays.insert(rays.end(), ties.begin(), ties.end());
            const Answers ref = trace_answers(*brute, rays);
            for (int d : {1, 2, 3}) {
                if (n == 16 && d == 3) continue;  // 16^3 cells per node: the other sizes cover depth
                for (std::uint32_t leaf : {1u, kDefaultMaxLeafPrims}) {
                    for (int mode : {0, 1, 2}) {  // plain, the paper's line space, the shaft table
                        if (mode == 1 && n == 16) continue;  // its atlas alone takes seconds to build
                        NTreeAccelConfig config;
                        config.n = n, config.max_depth = d, config.max_leaf_prims = leaf;
                        config.with_linespace = mode > 0;
                        config.mode = mode == 2 ? LineSpaceMode::kTable : LineSpaceMode::kPaper;
                        auto walked = make_ntree_accel(config);
                        config.expand = true;
                        auto expanded = make_ntree_accel(config);
                        walked->build(c.scene, {});
                        expanded->build(c.scene, {});
                        const std::string what = c.name + " " + expanded->spec();
                        const Traced w = trace_apart(*walked, rays), e = trace_apart(*expanded, rays);
                        expect_bit_exact(ref, e.answers, rays, what + " (counting)");
                        expect_bit_exact(ref, trace_answers(*expanded, rays), rays, what);
                        // A jump lands where the steps would: any hit meets the same leaves in the
                        // same order; closest hit can only meet more (a walk a jump ends is popped
                        // where the steps would have stopped the ray).
                        EXPECT_EQ(e.any.leaf_visits, w.any.leaf_visits) << what;
                        EXPECT_EQ(e.any.prim_tests, w.any.prim_tests) << what;
                        EXPECT_EQ(e.any.ls_lookups, w.any.ls_lookups) << what;
                        EXPECT_GE(e.closest.leaf_visits, w.closest.leaf_visits) << what;
                        EXPECT_LE(e.any.node_visits, w.any.node_visits) << what;
                        EXPECT_EQ(w.any.expansion_jumps + w.closest.expansion_jumps, 0u) << what;
                        jumps += e.any.expansion_jumps + e.closest.expansion_jumps;
                    }
                }
            }
        }
    }
    EXPECT_GT(jumps, 0u) << "the cases never jumped: the test tests nothing";
}

TEST(CellExpansion, BoxesAreEmptyAndCannotGrowOnAnyFace) {
    const NTreeCase& c = ntree_case("clusters");
    for (int n : {2, 4, 7}) {
        NTreeBuildConfig config;
        config.n = n, config.max_depth = 2, config.max_leaf_prims = 4;
        const NTree tree = build_ntree(c.scene, config);
        const CellExpansion e = build_cell_expansion(tree);
        ASSERT_EQ(e.words.size(), tree.nodes.size() * tree.cells_per_node());
        int grown = 0;
        for (std::uint32_t node = 0; node < tree.nodes.size(); ++node) {
            const OccupancyWord* occ = tree.occupancy_of(node);
            auto empty = [&](const int lo[3], const int hi[3]) {
                for (int z = lo[2]; z <= hi[2]; ++z)
                    for (int y = lo[1]; y <= hi[1]; ++y)
                        for (int x = lo[0]; x <= hi[0]; ++x)
                            if (NTree::is_occupied(occ, cell_index(n, x, y, z))) return false;
                return true;
            };
            for (int z = 0; z < n; ++z)
                for (int y = 0; y < n; ++y)
                    for (int x = 0; x < n; ++x) {
                        const std::uint32_t cell = cell_index(n, x, y, z);
                        const ExpansionWord word = e.of(node)[cell];
                        if (NTree::is_occupied(occ, cell)) {
                            EXPECT_EQ(word, 0u) << "an occupied cell has no box";
                            continue;
                        }
                        const int at[3] = {x, y, z};
                        int lo[3], hi[3];
                        for (int a = 0; a < 3; ++a) {
                            lo[a] = at[a] - int((word >> expansion_shift(a, -1)) & 15u);
                            hi[a] = at[a] + int((word >> expansion_shift(a, 1)) & 15u);
                            ASSERT_GE(lo[a], 0);
                            ASSERT_LT(hi[a], n);
                        }
                        ASSERT_TRUE(empty(lo, hi)) << "node " << node << " cell " << cell;
                        grown += word != 0;
                        for (int face = 0; face < 6; ++face) {  // maximal: every face is blocked
                            int l[3] = {lo[0], lo[1], lo[2]}, h[3] = {hi[0], hi[1], hi[2]};
                            const int a = face / 2;
                            if (face % 2 ? ++h[a] >= n : --l[a] < 0) continue;
                            EXPECT_FALSE(empty(l, h)) << "node " << node << " cell " << cell << " face " << face;
                        }
                    }
        }
        EXPECT_GT(grown, 0) << n;
    }
}

TEST(CellExpansion, StepsFewerCellsThanTheWalkWithAndWithoutALineSpace) {
    const NTreeCase& c = ntree_case("clusters");
    for (const char* spec : {"ntree:N=8,d=2", "linespace:N=8,d=2", "linespace:N=8,d=2,mode=table"}) {
        auto walked = make_accel(parse_accel_spec(spec));
        auto expanded = make_accel(parse_accel_spec(std::string(spec) + ",expand=1"));
        EXPECT_EQ(expanded->spec(), std::string(spec) + ",expand=1");
        walked->build(c.scene, {});
        expanded->build(c.scene, {});
        TraceCounters w, e;
        trace_answers(*walked, c.rays, &w);
        trace_answers(*expanded, c.rays, &e);
        EXPECT_GT(e.expansion_jumps, 0u) << spec;
        EXPECT_LT(e.node_visits, w.node_visits) << spec;
        EXPECT_LE(e.node_visits + e.expansion_jumps, w.node_visits + e.expansion_jumps) << spec;
        EXPECT_GT(expanded->memory().total(), walked->memory().total()) << "the boxes are charged: " << spec;
        EXPECT_TRUE(expanded->counter_support().expansion);
        EXPECT_FALSE(walked->counter_support().expansion);
        EXPECT_FALSE(expanded->updatable()) << "the boxes are not updated";
    }
    EXPECT_THROW(make_accel(parse_accel_spec("linespace:count=1,expand=1")), InputError);
}

}  // namespace
}  // namespace lsb
