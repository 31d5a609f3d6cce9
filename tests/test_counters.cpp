// The walk's counters (HARNESS.md, "Counters") against walks counted by hand on tiny scenes:
// [0,1]^3 set by two corner triangles, rays along an axis through known cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "baselines/grid_accel.h"
#include "core/accel.h"
#include "core/cache_sim.h"
#include "harness/trace.h"
#include "linespace/linespace_accel.h"
#include "linespace/ntree_builder.h"
#include "linespace/ntree_traversal.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// Two corner triangles: cell (0,0,0) holds one in the plane z = 0 near the origin (plus
/// `extra` copies just above it), the far corner the other; everything else is empty.
Scene corners(int extra = 0) {
    Scene s;
    add_triangle(s, Vec3(0.0f), Vec3(0.05f, 0.0f, 0.0f), Vec3(0.0f, 0.05f, 0.0f));
    for (int k = 1; k <= extra; ++k) {
        const float z = 0.01f * float(k);
        add_triangle(s, Vec3(0.0f, 0.0f, z), Vec3(0.05f, 0.0f, z), Vec3(0.0f, 0.05f, z));
    }
    add_triangle(s, Vec3(1.0f), Vec3(0.95f, 1.0f, 1.0f), Vec3(1.0f, 0.95f, 1.0f));
    return finalized(s, "corners");
}

/// Up the z axis through x = y = `xy`, from below the box to above it.
Ray up_at(float xy) { return {Vec3(xy, xy, -1.0f), 0.0f, Vec3(0.0f, 0.0f, 1.0f), 3.0f}; }
/// Along +x through y = z = 0.6: the cells (x, 2, 2) of a 4^3 grid, all empty.
const Ray kAcross{Vec3(-1.0f, 0.6f, 0.6f), 0.0f, Vec3(1.0f, 0.0f, 0.0f), 3.0f};

TraceCounters closest(const Accel& accel, const Ray& ray, Hit* hit = nullptr) {
    TraceCounters c;
    Hit h;
    accel.intersect(std::span(&ray, 1), std::span(&h, 1), &c);
    if (hit) *hit = h;
    return c;
}

std::unique_ptr<Accel> built(std::unique_ptr<Accel> accel, const Scene& s) {
    accel->build(s, {});
    return accel;
}

std::unique_ptr<Accel> ntree(const Scene& s, int n, int d, std::uint32_t leaf, bool linespace = false) {
    NTreeAccelConfig config;
    config.n = n, config.max_depth = d, config.max_leaf_prims = leaf, config.with_linespace = linespace;
    return built(make_ntree_accel(config), s);
}

std::vector<std::uint64_t> entries(const TraceCounters& c) {
    std::vector<std::uint64_t> out(std::begin(c.node_entries), std::end(c.node_entries));
    while (!out.empty() && out.back() == 0) out.pop_back();
    return out;
}

TEST(Counters, AWalkThroughEmptyCellsIsAllSkippable) {
    const Scene s = corners();
    const TraceCounters c = closest(*ntree(s, 4, 1, 8), kAcross);
    EXPECT_EQ(c.node_visits, 5u) << "the root and its 4 cells";
    EXPECT_EQ(c.empty_cells, 4u);
    EXPECT_EQ(c.leaf_visits, 0u);
    EXPECT_EQ(c.blocks, 0u);
    EXPECT_EQ(c.exact_tests, 0u);
    EXPECT_EQ(entries(c), std::vector<std::uint64_t>({1}));
    EXPECT_EQ(c.skippable_cells, 4u) << "a perfect skip saves the whole walk";
    EXPECT_EQ(c.skippable_walks, 1u);
    EXPECT_EQ(c.tail_cells, 0u);
}

TEST(Counters, ALeafWhosePrimitiveIsMissedIsPreTestedAndRejected) {
    // Up through (0.1, 0.1): cell (0,0,0) holds the triangle x + y <= 0.05 at z = 0, which the
    // line misses, so the pre-test rejects its lane; then 3 empty cells, after the leaf.
    const Scene s = corners();
    const TraceCounters c = closest(*ntree(s, 4, 1, 8), up_at(0.1f));
    EXPECT_EQ(c.node_visits, 5u);
    EXPECT_EQ(c.leaf_visits, 1u);
    EXPECT_EQ(c.blocks, 1u);
    EXPECT_EQ(c.lanes_kept, 0u);
    EXPECT_EQ(c.exact_tests, 0u);
    EXPECT_EQ(c.prim_tests, 1u) << "a candidate met, whatever the pre-test says";
    EXPECT_EQ(c.empty_cells, 3u);
    EXPECT_EQ(c.skippable_cells, 0u);
    EXPECT_EQ(c.tail_cells, 3u) << "the empty cells after the walk's last non-empty one";
}

TEST(Counters, AHitIsOneKeptLaneAndOneExactTest) {
    const Scene s = corners();
    Hit hit;
    const TraceCounters c = closest(*ntree(s, 4, 1, 8), up_at(0.01f), &hit);
    ASSERT_TRUE(hit.found());
    EXPECT_EQ(c.node_visits, 2u) << "the root and the cell of the hit";
    EXPECT_EQ(c.blocks, 1u);
    EXPECT_EQ(c.lanes_kept, 1u);
    EXPECT_EQ(c.exact_tests, 1u);
    EXPECT_EQ(c.empty_cells, 0u);
    EXPECT_EQ(c.tail_cells, 0u);
}

TEST(Counters, NodeEntriesAndTailsCountPerDepth) {
    // N = 2, d = 2, leaf = 1: the corner cell (0,0,0) of the root holds 2 triangles and is an
    // inner node. Up through (0.1, 0.1): root cells (0,0,0) [inner] and (0,0,1) [empty]; in the
    // inner node, its cell (0,0,0) [the leaf of both triangles, one block] and (0,0,1) [empty].
    const Scene s = corners(1);
    const TraceCounters c = closest(*ntree(s, 2, 2, 1), up_at(0.1f));
    EXPECT_EQ(entries(c), std::vector<std::uint64_t>({1, 1}));
    EXPECT_EQ(c.node_visits, 5u);
    EXPECT_EQ(c.empty_cells, 2u);
    EXPECT_EQ(c.leaf_visits, 1u);
    EXPECT_EQ(c.blocks, 1u);
    EXPECT_EQ(c.prim_tests, 2u);
    EXPECT_EQ(c.tail_cells, 2u) << "one empty cell after the last non-empty one in each walk";
    EXPECT_EQ(c.skippable_walks, 0u);
}

TEST(Counters, ALineSpaceSkipBeginsNoWalk) {
    // N = 8: the root's shaft from x- to x+ at (0.45, 0.45) runs through the cells (x, 3, 3),
    // far from both corners even with the atlas's margin of a cell: empty.
    const Scene s = corners();
    const Ray across{Vec3(-1.0f, 0.45f, 0.45f), 0.0f, Vec3(1.0f, 0.0f, 0.0f), 3.0f};
    const TraceCounters plain = closest(*ntree(s, 8, 1, 8), across);
    EXPECT_EQ(plain.skippable_cells, 8u);
    const TraceCounters c = closest(*ntree(s, 8, 1, 8, true), across);
    EXPECT_EQ(c.ls_lookups, 1u);
    EXPECT_EQ(c.ls_skips, 1u);
    EXPECT_EQ(c.node_visits, 1u) << "the root only";
    EXPECT_TRUE(entries(c).empty());
    EXPECT_EQ(c.empty_cells, 0u);
    EXPECT_EQ(c.skippable_cells, 0u) << "nothing was walked, so nothing was left to skip";
}

TEST(Counters, TheGridIsOneWalk) {
    const Scene s = corners();
    const auto grid = built(make_grid_accel(4), s);
    const TraceCounters c = closest(*grid, up_at(0.1f));
    EXPECT_EQ(c.node_visits, 4u);
    EXPECT_EQ(entries(c), std::vector<std::uint64_t>({1}));
    EXPECT_EQ(c.leaf_visits, 1u);
    EXPECT_EQ(c.empty_cells, 3u);
    EXPECT_EQ(c.tail_cells, 3u);
    const TraceCounters across = closest(*grid, kAcross);
    EXPECT_EQ(across.skippable_cells, 4u);
    EXPECT_EQ(across.skippable_walks, 1u);
}

/// The distinct 64-byte lines of the given byte ranges.
std::uint64_t lines_of(std::initializer_list<std::pair<const void*, std::size_t>> ranges) {
    std::set<std::uintptr_t> lines;
    for (const auto& [p, bytes] : ranges) {
        const auto a = reinterpret_cast<std::uintptr_t>(p);
        for (std::uintptr_t l = a / 64; l <= (a + bytes - 1) / 64; ++l) lines.insert(l);
    }
    return lines.size();
}

TEST(Counters, CacheLinesAreTheDistinctLinesTheWalkReads) {
    const Scene s = corners();
    NTreeBuildConfig config;
    config.n = 4, config.max_depth = 1, config.max_leaf_prims = 8;
    const NTree tree = build_ntree(s, config);
    const NTreeView view{&tree, &s};
    TraceCounters across;
    Hit hit;
    ntree_intersect(view, std::span(&kAcross, 1), std::span(&hit, 1), &across);
    // 64 cells: one occupancy word; the walk reads the root's record and that word only.
    EXPECT_EQ(across.cache_lines, lines_of({{&tree.nodes[0], sizeof(NTreeNode)}, {&tree.occupancy[0], 16}}));
    TraceCounters up;
    const Ray ray = up_at(0.1f);
    ntree_intersect(view, std::span(&ray, 1), std::span(&hit, 1), &up);
    const NTreeChild& leaf = tree.children[0];  // the only non-empty cell on the way: the first slot
    const PrimBlock& block = tree.leaf_data().blocks[leaf.first / kBlockLanes];
    EXPECT_EQ(up.cache_lines, lines_of({{&tree.nodes[0], sizeof(NTreeNode)},
                                        {&tree.occupancy[0], 16},
                                        {&leaf, sizeof leaf},
                                        {&block, 32 + 9 * 32}}));
}

TEST(Counters, TheSimulatedCacheHoldsWhatFitsAndForgetsTheLeastRecent) {
    SetAssociativeLru lru(32u << 10);  // 512 lines
    EXPECT_TRUE(lru.miss(7));
    EXPECT_FALSE(lru.miss(7)) << "held";
    for (std::uint64_t l = 1000; l < 1000 + 256; ++l) lru.miss(l);
    EXPECT_FALSE(lru.miss(7)) << "half the capacity later, still held";
    for (std::uint64_t l = 5000; l < 5000 + 100000; ++l) lru.miss(l);
    EXPECT_TRUE(lru.miss(7)) << "evicted by a stream far beyond the capacity";
}

TEST(Counters, ABlocksLinesMissOnceAndARereadHits) {
    // One ray through a leaf: its block's 5 lines are one run, so they miss once per level;
    // the same ray again, in the same counting pass, finds them held.
    const Scene s = corners();
    const auto tree = ntree(s, 4, 1, 8);
    const Ray ray = up_at(0.1f);
    const Ray twice[] = {ray, ray};
    std::vector<Hit> hits(2);
    TraceCounters one, two;
    begin_counting_pass();
    tree->intersect(std::span(&ray, 1), std::span(hits.data(), 1), &one);
    begin_counting_pass();
    tree->intersect(twice, hits, &two);
    EXPECT_LT(one.misses_32k, one.cache_lines) << "adjacent lines are counted as prefetched";
    EXPECT_EQ(one.misses_32k, one.misses_512k);
    EXPECT_EQ(one.misses_512k, one.misses_16m);
    EXPECT_EQ(two.misses_32k, one.misses_32k) << "the second ray hits every line";
    EXPECT_EQ(two.cache_lines, 2 * one.cache_lines);
}

TEST(Counters, ColdCountingEmptiesTheCachesBeforeEveryChunk) {
    // The same ray over three chunks: cold, each chunk misses what one ray alone misses; warm,
    // the steady state misses nothing. Every other counter is the same.
    const Scene s = corners();
    const auto tree = ntree(s, 4, 1, 8);
    const Ray ray = up_at(0.1f);
    std::vector<Hit> hit(1);
    TraceCounters one;
    begin_counting_pass();
    tree->intersect(std::span(&ray, 1), hit, &one);
    ASSERT_GT(one.misses_16m, 0u);
    const std::vector<Ray> rays(2 * kChunkRays + 1, ray);
    const TraceCounters cold = count_trace(*tree, rays, BatchKind::primary, 1, CacheState::cold);
    const TraceCounters warm = count_trace(*tree, rays, BatchKind::primary, 1);
    EXPECT_EQ(cold.misses_32k, 3 * one.misses_32k);
    EXPECT_EQ(cold.misses_16m, 3 * one.misses_16m);
    EXPECT_EQ(warm.misses_16m, 0u);
    EXPECT_EQ(cold.cache_lines, warm.cache_lines);
    EXPECT_EQ(cold.leaf_visits, warm.leaf_visits);
    EXPECT_EQ(cold.node_visits, warm.node_visits);
}

TEST(Counters, TheCountingPassCountsMissesInSteadyState) {
    // A batch that fits in 32 KiB misses nothing once the simulated caches have seen it: the
    // timed pass traces it over and over, so cold misses are not what it pays.
    const Scene s = corners();
    const auto tree = ntree(s, 4, 1, 8);
    const Ray rays[] = {up_at(0.1f), up_at(0.01f), kAcross};
    const TraceCounters c = count_trace(*tree, rays, BatchKind::primary, 1);
    EXPECT_GT(c.cache_lines, 0u);
    EXPECT_EQ(c.misses_32k, 0u);
    EXPECT_EQ(c.leaf_visits, 2u) << "the other counters are those of one pass";
}

/// The cells a ray steps through the root's child grid, by the walk's definition (ntree_walk.h,
/// Walk) written out plainly: every crossing computed from its plane number, the nearest taken
/// (the first axis on ties), until the ray leaves the node or its interval. Empty when it
/// misses; cell_index order.
std::vector<std::uint32_t> reference_cells(const NTreeNode& node, int n, const Ray& r) {
    const Vec3 inv(1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z);
    float t0 = r.tnear, t1 = r.tfar;
    for (int a = 0; a < 3; ++a) {
        const float lo = (node.lo[a] - r.org[a]) * inv[a], hi = (node.hi[a] - r.org[a]) * inv[a];
        t0 = std::max(t0, std::min(lo, hi));
        t1 = std::min(t1, std::max(lo, hi));
    }
    std::vector<std::uint32_t> cells;
    if (!(t0 <= t1)) return cells;
    int cell[3], plane[3];
    float base[3], delta[3];
    for (int a = 0; a < 3; ++a) {
        const float f = (r.org[a] + t0 * r.dir[a] - node.lo[a]) * node.inv_cell[a];
        cell[a] = int(std::clamp(f, 0.0f, float(n - 1)));
        base[a] = (node.lo[a] - r.org[a]) * inv[a];
        delta[a] = node.cell[a] * inv[a];
        plane[a] = cell[a] + (r.dir[a] > 0.0f ? 1 : 0);
    }
    while (true) {
        cells.push_back(cell_index(n, cell[0], cell[1], cell[2]));
        float t[3];
        for (int a = 0; a < 3; ++a) t[a] = base[a] + float(plane[a]) * delta[a];
        const int a = t[0] <= t[1] && t[0] <= t[2] ? 0 : (t[1] <= t[2] ? 1 : 2);
        const int step = r.dir[a] > 0.0f ? 1 : -1;
        cell[a] += step, plane[a] += step;
        if (cell[a] < 0 || cell[a] >= n || t[a] > t1) return cells;
    }
}

TEST(Counters, TheWalkStepsTheCellsOfTheReferenceDda) {
    // Two occupied corner cells; rays across the box in every direction, none axis-parallel.
    // Rays through an occupied cell may stop at a hit: left out, so every counted walk is whole.
    const Scene s = corners();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-0.5f, 1.5f), d(-1.0f, 1.0f);
    for (int n : {3, 8, 16}) {
        NTreeBuildConfig config;
        config.n = n, config.max_depth = 1;
        const NTree tree = build_ntree(s, config);
        const NTreeView view{&tree, &s};
        int walks = 0, long_walks = 0;
        for (int i = 0; i < 4000; ++i) {
            Vec3 dir(d(rng), d(rng), d(rng));
            if (std::fabs(dir.x) < 0.05f || std::fabs(dir.y) < 0.05f || std::fabs(dir.z) < 0.05f) continue;
            const Ray r{Vec3(u(rng), u(rng), u(rng)) - dir * 2.0f, 0.0f, dir, 4.0f};
            const std::vector<std::uint32_t> cells = reference_cells(tree.nodes[0], n, r);
            if (cells.empty() || std::any_of(cells.begin(), cells.end(), [&](std::uint32_t c) {
                    return NTree::is_occupied(tree.occupancy_of(0), c);
                }))
                continue;
            TraceCounters c;
            Hit h;
            ntree_intersect(view, std::span(&r, 1), std::span(&h, 1), &c);
            ASSERT_EQ(c.node_visits, 1 + cells.size()) << "N=" << n << " ray " << i;
            ASSERT_EQ(c.empty_cells, cells.size()) << "N=" << n << " ray " << i;
            ++walks;
            long_walks += cells.size() >= std::size_t(n);
        }
        EXPECT_GT(walks, 1000) << "N=" << n;
        EXPECT_GT(long_walks, 100) << "N=" << n << ": walks that step along more than one axis";
    }
}

TEST(Counters, CountingNeverChangesAnAnswerAndTheTimedPassCountsNothing) {
    const Scene s = triangle_soup(3, 400, 0.2f);
    const auto tree = ntree(s, 4, 3, 4, true);
    std::vector<Ray> rays;
    for (int i = 0; i < 64; ++i) rays.push_back({Vec3(-2.0f, -1.0f + 0.03f * float(i), 0.1f), 0.0f, Vec3(1.0f, 0.01f, 0.02f), 10.0f});
    std::vector<Hit> counted(rays.size()), timed(rays.size());
    TraceCounters c;
    tree->intersect(rays, counted, &c);
    tree->intersect(rays, timed, nullptr);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(counted[i].prim, timed[i].prim);
        EXPECT_EQ(counted[i].t, timed[i].t);
    }
    EXPECT_GT(c.cache_lines, 0u);
    EXPECT_LE(c.exact_tests, c.lanes_kept) << "an exact test is a kept lane met for the first time";
    EXPECT_LE(c.lanes_kept, c.blocks * kBlockLanes);
    EXPECT_LE(c.empty_cells + c.leaf_visits, c.node_visits);
}

}  // namespace
}  // namespace lsb
