// octree[:depth=D,leaf=L]: per ray, bit for bit against brute force on small synthetic scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "baselines/bruteforce_accel.h"
#include "baselines/octree.h"
#include "baselines/octree_accel.h"
#include "baselines/octree_builder.h"
#include "baselines/octree_traversal.h"
#include "core/error.h"
#include "tests/support/bit_exact.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// The split planes of an octree over `root` down to `depth`, per axis, computed as the
/// builder does (octree_child_box), ascending, without the root's faces.
void octree_planes(float lo, float hi, int depth, std::vector<float>& out) {
    if (depth == 0) return;
    const float mid = (lo + hi) * 0.5f;
    octree_planes(lo, mid, depth - 1, out);
    out.push_back(mid);
    octree_planes(mid, hi, depth - 1, out);
}

struct Planes {
    std::vector<float> axis[3];
};

Planes planes_of(const Scene& scene, int depth) {
    Planes p;
    if (scene.bounds.is_empty()) return p;
    const Octree tree = build_octree(scene, {depth, 1}, BuildOptions{});
    for (int a = 0; a < 3; ++a) octree_planes(tree.root.lo[a], tree.root.hi[a], depth, p.axis[a]);
    return p;
}

/// Node vertices (three split planes) and points on one split plane.
std::vector<Vec3> octree_corners(const Scene& scene, int depth, std::uint32_t seed) {
    std::vector<Vec3> out;
    const Planes p = planes_of(scene, depth);
    if (p.axis[0].empty()) return out;
    std::mt19937 rng(seed);
    auto pick = [&](int a) {
        return p.axis[a][std::uniform_int_distribution<std::size_t>(0, p.axis[a].size() - 1)(rng)];
    };
    for (int i = 0; i < 60; ++i) out.push_back({pick(0), pick(1), pick(2)});
    for (int i = 0; i < 30; ++i) {
        Vec3 q = random_point(rng, scene.bounds.lo, scene.bounds.hi);
        q[i % 3] = pick(i % 3);
        out.push_back(q);
    }
    return out;
}

void check_octree(const Scene& scene, int depth, int leaf, std::uint32_t seed = 7) {
    auto tree = make_octree_accel(depth, leaf);
    const auto rays = adversarial_rays(scene, seed, octree_corners(scene, depth, seed));
    const int hits = build_and_compare(*tree, scene, rays);
    if (scene.prim_count() > 0) {
        EXPECT_GT(hits, int(rays.size()) / 20) << tree->spec() << " on " << scene.name;
    }
}

struct Params {
    int depth, leaf;
};
const Params kParams[] = {{1, 1}, {1, 8}, {3, 1}, {3, 8}, {6, 1}, {6, 8}};

TEST(Octree, MatchesBruteForceOnTriangleSoups) {
    for (const auto& p : kParams) {
        check_octree(triangle_soup(1, 300, 0.3f), p.depth, p.leaf, 11);
        check_octree(triangle_soup(2, 120, 1.5f), p.depth, p.leaf, 12);
    }
}

TEST(Octree, MatchesBruteForceOnClosedMeshes) {
    for (const auto& p : kParams) {
        check_octree(subdivided_cube(5, Vec3(-1.0f), Vec3(1.0f)), p.depth, p.leaf);
        check_octree(icosphere(2, Vec3(0.1f, -0.2f, 0.3f), 0.9f), p.depth, p.leaf);
    }
}

TEST(Octree, RaysFromInsideAClosedMeshAllHit) {
    const Scene cube = subdivided_cube(6, Vec3(-1.0f, -0.5f, -2.0f), Vec3(1.5f, 0.5f, 2.0f));
    const Scene ball = icosphere(3, Vec3(0.0f), 1.0f);
    for (int depth : {1, 3, 6}) {
        for (const Scene* s : {&cube, &ball}) {
            const auto rays = rays_from_inside(5, 800, s->bounds.lo * 0.6f, s->bounds.hi * 0.6f);
            auto tree = make_octree_accel(depth, 2);
            EXPECT_EQ(build_and_compare(*tree, *s, rays), int(rays.size())) << tree->spec() << " on " << s->name;
        }
    }
}

TEST(Octree, MatchesBruteForceWithGeometryOnSplitPlanes) {
    const Scene frame = triangle_soup(8, 100, 0.3f);
    for (int depth : {2, 3, 6}) {
        const Planes planes = planes_of(frame, depth);
        std::vector<Vec3> targets;
        const Scene s = with_geometry_on_planes(frame, std::uint32_t(depth), planes.axis, targets);
        ASSERT_TRUE(s.bounds.lo == frame.bounds.lo && s.bounds.hi == frame.bounds.hi) << "the nodes must not move";
        ASSERT_GT(s.prim_count(), frame.prim_count() + 10);
        std::vector<Vec3> corners = octree_corners(s, depth, 3);
        corners.insert(corners.end(), targets.begin(), targets.end());
        for (int leaf : {1, 8}) {
            auto tree = make_octree_accel(depth, leaf);
            build_and_compare(*tree, s, adversarial_rays(s, std::uint32_t(depth), corners));
        }
    }
}

TEST(Octree, MatchesBruteForceOnSpheresAndMixedScenes) {
    for (const auto& p : kParams) {
        check_octree(random_spheres(3, 400, 0.08f), p.depth, p.leaf);
        check_octree(mixed_scene(4), p.depth, p.leaf);
    }
}

TEST(Octree, MatchesBruteForceOnAFlatScene) {
    for (const auto& p : kParams) check_octree(flat_scene(5), p.depth, p.leaf);
}

TEST(Octree, MatchesBruteForceOnASingleTriangle) {
    for (const auto& p : kParams) check_octree(single_triangle(), p.depth, p.leaf);
}

TEST(Octree, EmptySceneMissesEverything) {
    Scene empty;
    empty.finalize();
    auto tree = make_octree_accel(6, 1);
    EXPECT_EQ(build_and_compare(*tree, empty, adversarial_rays(empty, 3, {})), 0);
    EXPECT_EQ(tree->memory().total(), sizeof(Octree));
}

TEST(Octree, CoarsestOctreeStillMatches) {
    // depth 1: the root and at most 8 leaves; a huge leaf size: the root is the only leaf.
    check_octree(mixed_scene(9), 1, 1, 21);
    check_octree(mixed_scene(9), 6, 1000, 23);
    check_octree(subdivided_cube(3, Vec3(-1.0f), Vec3(1.0f)), 1, 1, 22);
}

TEST(Octree, DeepTreesStillMatch) {
    check_octree(triangle_soup(4, 200, 0.2f), 12, 1, 31);  // the maximum depth
}

TEST(Octree, SplitsOnlyAboveTheLeafSizeAndBelowTheDepth) {
    const Scene s = triangle_soup(1, 300, 0.3f);
    const Octree root_only = build_octree(s, {6, 1000}, BuildOptions{});
    ASSERT_EQ(root_only.nodes.size(), 1u);
    const std::uint32_t count = root_only.nodes[0].count;  // the soup's non-degenerate triangles
    EXPECT_EQ(count, std::count_if(root_only.prim_ids.begin(), root_only.prim_ids.end(),
                                   [](std::uint32_t id) { return id != kNoHit; }));
    EXPECT_EQ(root_only.prim_ids.size(), (count + kBlockLanes - 1) / kBlockLanes * kBlockLanes);
    const Octree shallow = build_octree(s, {1, 1}, BuildOptions{});
    EXPECT_EQ(shallow.nodes.size(), 9u);
    const Octree deep = build_octree(s, {6, 8}, BuildOptions{});
    for (const OctreeNode& n : deep.nodes) {
        if (n.is_inner()) EXPECT_LT(n.first, deep.nodes.size());
        else EXPECT_LE(std::uint64_t(n.first) + n.count, deep.prim_ids.size());
    }
}

TEST(Octree, RefusesATreeAboveTheMemoryBudget) {
    const Scene s = triangle_soup(1, 300, 0.3f);
    BuildOptions options;
    options.memory_budget_bytes = 4096;
    auto deep = make_octree_accel(10, 1);
    EXPECT_THROW(deep->build(s, options), InputError);
    options.memory_budget_bytes = 64u << 20;
    EXPECT_NO_THROW(deep->build(s, options));
}

TEST(Octree, ReportsSpecCountersAndExactMemory) {
    EXPECT_EQ(make_octree_accel(9, 8)->spec(), "octree:depth=9,leaf=8");
    EXPECT_THROW(make_octree_accel(0, 8), std::invalid_argument);
    EXPECT_THROW(make_octree_accel(13, 8), std::invalid_argument);
    EXPECT_THROW(make_octree_accel(5, 0), std::invalid_argument);
    const auto support = make_octree_accel(4, 4)->counter_support();
    EXPECT_TRUE(support.node_visits && support.prim_tests && !support.linespace);

    const Scene s = mixed_scene(2);
    const Octree t = build_octree(s, {5, 4}, BuildOptions{});
    auto tree = make_octree_accel(5, 4);
    tree->build(s, BuildOptions{});
    EXPECT_EQ(tree->memory().total(), t.nodes.size() * sizeof(OctreeNode) + t.prim_ids.size() * sizeof(std::uint32_t) +
                                          t.prim_ids.size() / kBlockLanes * sizeof(PrimBlock) + sizeof(Octree));
}

TEST(Octree, BuildIsDeterministicAcrossThreadCounts) {
    const Scene s = triangle_soup(3, 5000, 0.1f);  // large enough for the parallel paths
    BuildOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const Octree a = build_octree(s, {7, 4}, one), b = build_octree(s, {7, 4}, two);
    ASSERT_EQ(a.nodes.size(), b.nodes.size());
    for (std::size_t i = 0; i < a.nodes.size(); ++i)
        ASSERT_TRUE(a.nodes[i].first == b.nodes[i].first && a.nodes[i].count == b.nodes[i].count) << i;
    EXPECT_EQ(a.prim_ids, b.prim_ids);
}


/// The traversal's own entry points (octree_traversal.h), without the Accel around them: both answers,
/// with and without counters, bit for bit the brute force's.
TEST(OctreeTraversal, AnswersAsTheBruteForceWithAndWithoutCounters) {
    const Scene scene = mixed_scene(11);
    const Octree structure = build_octree(scene, {5, 4}, BuildOptions{});
    const std::vector<Ray> rays = aimed_rays(scene, 12, 2000);
    const int hits = lsb::testing::expect_entry_points_match_bruteforce(
        scene, rays, [&](auto r, auto h, TraceCounters* c) { octree_intersect(structure, scene, r, h, c); },
        [&](auto r, auto o, TraceCounters* c) { octree_occluded(structure, scene, r, o, c); }, "octree entry points");
    EXPECT_GT(hits, 200) << "the rays must hit something: the test tests little";
}

}  // namespace
}  // namespace lsb
