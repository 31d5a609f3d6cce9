// `ntree` and `linespace` against the brute-force reference, bit for bit (HARNESS.md,
// "Exactness"), on small synthetic scenes and rays chosen to hit the corner cases of the
// traversal: origins inside, on the root boundary and on child-cell planes, axis-parallel
// directions, tnear > 0 and finite tfar.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "core/error.h"
#include "harness/registry.h"
#include "harness/trace.h"
#include "linespace/cell_expansion.h"
#include "linespace/expansion_jump.h"
#include "linespace/linespace_accel.h"
#include "linespace/linespace_builder.h"
#include "linespace/mask_atlas.h"
#include "linespace/ntree_builder.h"
#include "tests/support/bit_exact.h"
#include "tests/support/test_scenes.h"

#include <tbb/task_arena.h>

namespace lsb {
namespace {

using namespace lsb::testing;
using Rng = std::mt19937;

float uniform(Rng& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
Vec3 uniform_in(Rng& rng, const Aabb& b) {
    return {uniform(rng, b.lo.x, b.hi.x), uniform(rng, b.lo.y, b.hi.y), uniform(rng, b.lo.z, b.hi.z)};
}
/// A random vector in the unit ball, not too short: directions of every length.
Vec3 random_vector(Rng& rng) {
    for (;;) {
        const Vec3 d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
        if (dot(d, d) > 1e-4f && dot(d, d) <= 1.0f) return d;
    }
}

struct Case {
    std::string name;
    Scene scene;
    std::vector<Ray> rays;
    bool rays_from_inside_must_hit = false;  ///< the first `inside_rays` rays
    std::size_t inside_rays = 0;
};

/// Child-cell planes of the root at depth 1 and 2 along an axis, with the builder's floats.
std::vector<float> cell_planes(const Aabb& root, int axis, int n) {
    std::vector<float> planes;
    for (int k = 0; k <= n; ++k) planes.push_back(split_coordinate(root.lo[axis], root.hi[axis], k, n));
    for (int k = 0; k < n; k += 2) {
        const float lo = planes[k], hi = planes[k + 1];
        for (int j = 1; j < n; ++j) planes.push_back(split_coordinate(lo, hi, j, n));
    }
    return planes;
}

/// Rays of every kind the traversal must handle, for a scene and the root box of N.
std::vector<Ray> make_rays(const Scene& scene, Rng& rng, int count) {
    std::vector<Ray> rays;
    if (scene.bounds.is_empty()) {
        for (int i = 0; i < count; ++i) rays.push_back({Vec3(uniform(rng, -1, 1)), 0.0f, random_vector(rng)});
        return rays;
    }
    const Aabb root = ntree_root_box(scene.bounds);
    const float diag = root.diagonal();
    const Vec3 center = root.center();
    auto pick = [&](const std::vector<float>& v) { return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)]; };
    std::vector<float> planes[3];
    for (int a = 0; a < 3; ++a) {
        for (int n : {2, 3, 4, 7}) {
            const auto p = cell_planes(root, a, n);
            planes[a].insert(planes[a].end(), p.begin(), p.end());
        }
    }
    for (int i = 0; i < count; ++i) {
        Ray r;
        const int kind = i % 6;
        if (kind == 0) {  // from outside towards the scene
            r.org = center + normalize(random_vector(rng)) * diag * uniform(rng, 0.6f, 2.0f);
            r.dir = uniform_in(rng, scene.bounds) - r.org;
        } else if (kind == 1) {  // from inside the root
            r.org = uniform_in(rng, root);
            r.dir = random_vector(rng);
        } else if (kind == 2) {  // on the root boundary: a face, an edge or a corner
            r.org = uniform_in(rng, root);
            const int fixed = 1 + i % 3;
            for (int k = 0; k < fixed; ++k) {
                const int a = (i / 3 + k) % 3;
                r.org[a] = (rng() & 1) ? root.lo[a] : root.hi[a];
            }
            r.dir = random_vector(rng);
        } else if (kind == 3) {  // on child-cell planes of the first two levels
            r.org = uniform_in(rng, root);
            for (int a = 0; a < 3; ++a)
                if (rng() % 3 != 0) r.org[a] = pick(planes[a]);
            r.dir = random_vector(rng);
        } else {  // axis-parallel, often inside a cell plane
            r.org = (kind == 4) ? uniform_in(rng, root) : center + normalize(random_vector(rng)) * diag;
            for (int a = 0; a < 3; ++a)
                if (rng() % 2 == 0) r.org[a] = pick(planes[a]);
            const int zeros = 1 + int(rng() % 2);
            r.dir = (kind == 4) ? random_vector(rng) : center - r.org + random_vector(rng) * (0.2f * diag);
            for (int k = 0; k < zeros; ++k) r.dir[(i + k) % 3] = 0.0f;
            if (r.dir.x == 0 && r.dir.y == 0 && r.dir.z == 0) r.dir.x = 1.0f;
        }
        if (rng() % 4 == 0) r.tnear = uniform(rng, 0.0f, 0.5f * diag / length(r.dir));
        if (rng() % 4 == 0) r.tfar = r.tnear + uniform(rng, 0.0f, diag / length(r.dir));
        rays.push_back(r);
    }
    return rays;
}

std::vector<Case> make_cases() {
    std::vector<Case> cases;
    Rng rng(2016);
    {
        Case c;
        c.name = "soup";
        c.scene = triangle_soup(1, 400, 0.15f);
        cases.push_back(std::move(c));
    }
    {
        Case c;
        c.name = "closed mesh";
        c.scene = uv_sphere(Vec3(0.1f, -0.2f, 0.05f), 0.9f, 12, 16);
        append(c.scene, triangle_soup(2, 40, 0.1f, {Vec3(-0.3f), Vec3(0.3f)}));
        c.rays_from_inside_must_hit = true;
        cases.push_back(std::move(c));
    }
    {
        Case c;
        c.name = "triangles and spheres";
        c.scene = triangle_soup(3, 150, 0.2f);
        append(c.scene, random_spheres(9, 120, 0.15f));
        cases.push_back(std::move(c));
    }
    {
        Case c;
        c.name = "clusters";  // dense corners, empty middle: where the line space skips
        c.scene = triangle_soup(4, 150, 0.03f, {Vec3(-1), Vec3(-0.8f)});
        append(c.scene, triangle_soup(5, 150, 0.03f, {Vec3(0.8f), Vec3(1)}));
        append(c.scene, triangle_soup(6, 30, 0.03f, {Vec3(0.8f, -1, -1), Vec3(1, -0.8f, -0.8f)}));
        for (int i = 0; i < 20; ++i) c.scene.spheres.push_back({uniform_in(rng, {Vec3(-1, 0.8f, 0.8f), Vec3(-0.8f, 1, 1)}), 0.02f});
        cases.push_back(std::move(c));
    }
    {
        Case c;
        c.name = "flat";  // zero extent along z
        for (int i = 0; i < 200; ++i) {
            const Vec3 p(uniform(rng, -1, 1), uniform(rng, -1, 1), 0.25f);
            add_triangle(c.scene, p, p + Vec3(uniform(rng, -0.2f, 0.2f), uniform(rng, -0.2f, 0.2f), 0),
                         p + Vec3(uniform(rng, -0.2f, 0.2f), uniform(rng, -0.2f, 0.2f), 0));
        }
        cases.push_back(std::move(c));
    }
    {
        Case c;
        c.name = "far from the origin";  // two clusters in opposite corners of [1000, 1001]^3
        c.scene = triangle_soup(7, 100, 0.05f, {Vec3(1000.0f), Vec3(1000.3f)});
        append(c.scene, triangle_soup(8, 100, 0.05f, {Vec3(1000.7f), Vec3(1001.0f)}));
        cases.push_back(std::move(c));
    }
    {
        Case c;
        c.name = "one triangle";
        add_triangle(c.scene, Vec3(-0.5f, -0.4f, 0.1f), Vec3(0.6f, -0.3f, 0.2f), Vec3(0.0f, 0.7f, -0.1f));
        cases.push_back(std::move(c));
    }
    {
        Case c;
        c.name = "degenerate only";
        add_triangle(c.scene, Vec3(0), Vec3(1, 0, 0), Vec3(2, 0, 0));
        cases.push_back(std::move(c));
    }
    cases.emplace_back();
    cases.back().name = "empty";
    for (Case& c : cases) {
        c.scene.name = c.name;
        c.scene.finalize();
        if (c.rays_from_inside_must_hit) {
            for (int i = 0; i < 300; ++i)
                c.rays.push_back({Vec3(0.1f, -0.2f, 0.05f) + random_vector(rng) * 0.3f, 0.0f, random_vector(rng)});
            c.inside_rays = c.rays.size();
        }
        const auto more = make_rays(c.scene, rng, 1200);
        c.rays.insert(c.rays.end(), more.begin(), more.end());
    }
    return cases;
}

const std::vector<Case>& cases() {
    static const std::vector<Case> all = make_cases();
    return all;
}

/// The case of that name, for the tests that need its particular layout.
const Case& ntree_case(const std::string& name) {
    for (const Case& c : cases())
        if (c.name == name) return c;
    throw std::invalid_argument("test_ntree: no case '" + name + "'");
}

TEST(NTree, AgreesBitForBitWithBruteForce) {
    for (const Case& c : cases()) {
        auto brute = make_bruteforce_accel();
        brute->build(c.scene, {});
        const Answers ref = trace_answers(*brute, c.rays);
        for (std::size_t i = 0; i < c.inside_rays; ++i) ASSERT_TRUE(ref.hits[i].found()) << c.name << " leaks";
        for (int n : {2, 3, 4, 7}) {
            for (int d : {1, 2, 3}) {
                for (bool ls : {false, true}) {
                    for (std::uint32_t leaf : {1u, kDefaultMaxLeafPrims}) {  // deep trees, and the default
                        auto accel = make_ntree_accel(n, d, ls, leaf);
                        accel->build(c.scene, {});
                        const std::string what = c.name + " " + accel->spec() + " leaf>" + std::to_string(leaf);
                        TraceCounters counters;
                        expect_bit_exact(ref, trace_answers(*accel, c.rays), c.rays, what);
                        expect_bit_exact(ref, trace_answers(*accel, c.rays, &counters), c.rays, what + " (counting)");
                        if (c.scene.prim_count() > 0 && c.name != "degenerate only") {
                            EXPECT_GT(counters.node_visits, 0u) << what;
                        }
                        if (!ls) {
                            EXPECT_EQ(counters.ls_lookups, 0u) << what;
                        }
                        EXPECT_LE(counters.ls_skips, counters.ls_lookups) << what;
                    }
                }
            }
        }
    }
}

TEST(NTreeBuilder, FlattenedTreeIsConsistent) {
    for (const Case& c : cases()) {
        for (std::uint32_t leaf : {1u, kDefaultMaxLeafPrims}) {
            NTreeBuildConfig config;
            config.n = 3;
            config.max_depth = 3;
            config.max_leaf_prims = leaf;
            const NTree tree = build_ntree(c.scene, config);
            if (tree.empty()) continue;
            const std::string what = c.name + " leaf>" + std::to_string(leaf);
            EXPECT_GT(min_component(tree.root_box.extent()), 0.0f) << what;  // flat scenes are padded
            std::uint32_t deepest = 0;
            for (std::uint32_t i = 0; i < tree.nodes.size(); ++i) {
                const NTreeNode& node = tree.nodes[i];
                deepest = std::max(deepest, node.depth);
                EXPECT_LT(int(node.depth), config.max_depth) << what;
                const OccupancyWord* occ = tree.occupancy_of(i);
                std::uint32_t rank = 0;
                for (std::uint32_t cell = 0; cell < tree.cells_per_node(); ++cell) {
                    if ((cell & 63u) == 0) {
                        ASSERT_EQ(occ[cell >> 6].rank, rank) << what;
                    }
                    if (!NTree::is_occupied(occ, cell)) continue;
                    const std::uint32_t slot = tree.slot_of(node, occ, cell);
                    ASSERT_EQ(slot, node.first_child + rank++) << what;
                    const NTreeChild& child = tree.children[slot];
                    if (child.count == kInnerChild) {
                        const NTreeNode& sub = tree.nodes[child.first];
                        EXPECT_EQ(sub.depth, node.depth + 1) << what;
                        const Aabb box = child_box(node, tree.n, int(cell % 3), int(cell / 3 % 3), int(cell / 9));
                        EXPECT_TRUE(sub.lo == box.lo && sub.hi == box.hi) << what;
                    } else {
                        EXPECT_GT(child.count, 0u) << what;
                        EXPECT_LE(std::uint64_t(child.first) + child.count, tree.prim_ids.size()) << what;
                    }
                }
                const std::size_t end = i + 1 < tree.nodes.size() ? tree.nodes[i + 1].first_child : tree.children.size();
                EXPECT_EQ(end - node.first_child, rank) << what;
            }
            if (leaf == 1 && c.scene.prim_count() >= 100) {
                EXPECT_EQ(deepest, 2u) << what << ": deep tree expected";
            }
        }
    }
}

TEST(LineSpace, SkipsEmptyShaftsWhereTheSceneLeavesSpace) {
    const Case& c = ntree_case("clusters");
    for (int n : {3, 4, 7}) {
        for (int d : {1, 2, 3}) {
            auto accel = make_ntree_accel(n, d, true);
            accel->build(c.scene, {});
            TraceCounters counters;
            trace_answers(*accel, c.rays, &counters);
            EXPECT_GT(counters.ls_lookups, 0u) << accel->spec();
            EXPECT_GT(counters.ls_skips, 0u) << accel->spec();
            // Skips save work: fewer nodes and primitive tests than without the line space.
            auto plain = make_ntree_accel(n, d, false);
            plain->build(c.scene, {});
            TraceCounters plain_counters;
            trace_answers(*plain, c.rays, &plain_counters);
            EXPECT_LE(counters.prim_tests, plain_counters.prim_tests) << accel->spec();
            EXPECT_LT(counters.node_visits, plain_counters.node_visits) << accel->spec();
        }
    }
}

TEST(ShaftTable, SkipsTheRestOfWalksAndSavesMoreThanThePaperSkip) {
    const Case& c = ntree_case("clusters");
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

TEST(NTree, DenseTreeHasEveryChildRecordAndTheSparseTreesCells) {
    const Case& c = ntree_case("clusters");
    NTreeBuildConfig sparse_config;
    sparse_config.n = 5;
    sparse_config.max_depth = 3;
    sparse_config.max_leaf_prims = 4;
    NTreeBuildConfig dense_config = sparse_config;
    dense_config.dense = true;
    const NTree sparse = build_ntree(c.scene, sparse_config), dense = build_ntree(c.scene, dense_config);
    ASSERT_EQ(dense.nodes.size(), sparse.nodes.size());
    EXPECT_EQ(dense.children.size(), dense.nodes.size() * dense.cells_per_node());
    EXPECT_LT(sparse.children.size(), dense.children.size());
    for (std::uint32_t i = 0; i < dense.nodes.size(); ++i) {
        const OccupancyWord* occ = dense.occupancy_of(i);
        for (std::uint32_t cell = 0; cell < dense.cells_per_node(); ++cell) {
            const NTreeChild& d = dense.children[dense.nodes[i].first_child + cell];
            ASSERT_EQ(d.count != 0, NTree::is_occupied(occ, cell)) << "node " << i << " cell " << cell;
            if (!NTree::is_occupied(occ, cell)) continue;
            const NTreeChild& s = sparse.children[sparse.slot_of(sparse.nodes[i], sparse.occupancy_of(i), cell)];
            EXPECT_EQ(d.count, s.count);
        }
    }
}

TEST(ApproximateShadows, NeverMissAnOccluderAndStopAtTheirDepth) {
    // The bits are conservative: an approximate answer may call a visible segment blocked,
    // never a blocked one visible; and approx deeper than every node answers exactly.
    const Case& c = ntree_case("soup");
    auto exact = make_ntree_accel(4, 3, true, 4);
    exact->build(c.scene, {});
    std::vector<Ray> segments;  // finite segments between random points: some blocked, some not
    std::mt19937 rng(5);
    for (int i = 0; i < 3000; ++i) {
        const Vec3 a = testing::random_point(rng, Vec3(-1.2f), Vec3(1.2f)), b = testing::random_point(rng, Vec3(-1.2f), Vec3(1.2f));
        segments.push_back({a, 0.0f, normalize(b - a), length(b - a)});
    }
    auto occluded = [&](const Accel& accel, TraceCounters* counters) {
        std::vector<std::uint8_t> out(segments.size());
        accel.occluded(segments, out, counters);
        return out;
    };
    const std::vector<std::uint8_t> truth = occluded(*exact, nullptr);
    std::size_t blocked = 0;
    for (std::uint8_t o : truth) blocked += o;
    ASSERT_GT(blocked, 300u);
    ASSERT_LT(blocked, 2700u);
    std::size_t previous_false = ~std::size_t(0);
    for (int depth : {1, 2, 3}) {
        NTreeAccelConfig config;
        config.n = 4;
        config.max_depth = 3;
        config.max_leaf_prims = 4;
        config.with_linespace = true;
        config.approx_depth = depth;
        auto approx = make_ntree_accel(config);
        approx->build(c.scene, {});
        EXPECT_TRUE(approx->approximate());
        TraceCounters counters;
        const std::vector<std::uint8_t> a = occluded(*approx, &counters);
        std::size_t false_occlusions = 0;
        for (std::size_t i = 0; i < segments.size(); ++i) {
            ASSERT_FALSE(truth[i] && !a[i]) << "approx=" << depth << " missed an occluder, ray " << i;
            false_occlusions += a[i] && !truth[i];
        }
        EXPECT_LE(false_occlusions, previous_false) << "deciding deeper is no coarser, approx=" << depth;
        previous_false = false_occlusions;
        if (depth == 1) {
            EXPECT_GT(false_occlusions, 0u);
        }
    }
    Hit h;
    EXPECT_THROW(make_accel(parse_accel_spec("linespace:N=4,d=3,approx=1"))->intersect(std::span(&segments[0], 1),
                                                                                         std::span(&h, 1), nullptr),
                 std::logic_error);
}

/// Which of `rays` a line space with N = 2, depth d, leaf threshold `leaf` and `approx` built
/// over `scene` calls occluded (1) or not (0); approx = 0 is exact.
std::vector<std::uint8_t> occluded_at(const Scene& scene, int d, std::uint32_t leaf, int approx, std::span<const Ray> rays) {
    NTreeAccelConfig config;
    config.n = 2, config.max_depth = d, config.max_leaf_prims = leaf, config.with_linespace = true;
    config.approx_depth = approx;
    auto accel = make_ntree_accel(config);
    accel->build(scene, {});
    std::vector<std::uint8_t> out(rays.size(), 9);
    accel->occluded(rays, out, nullptr);
    return out;
}

TEST(ApproximateShadows, DecideLeavesFromDepthApproxOnAndWalkTheEndsExactly) {
    // N = 2, d = 2 and a threshold above the scene: the root's children are leaves at depth 1.
    // A tiny triangle in the corner of cell (0,0,0); a segment crossing that cell from face to
    // face at x = y = 0.3 misses it. "From depth L on" (README): approx = 1 decides the leaf at
    // depth 1 and calls the segment blocked; approx = 2 is deeper than every node and traces it
    // exactly. A segment starting inside the cell is walked exactly at any approx.
    Scene s;
    add_triangle(s, Vec3(0.0f), Vec3(0.05f, 0.0f, 0.0f), Vec3(0.0f, 0.05f, 0.0f));
    add_triangle(s, Vec3(1.0f), Vec3(0.9f, 1.0f, 1.0f), Vec3(1.0f, 0.9f, 1.0f));
    s = finalized(s, "corners");
    const Ray crossing{Vec3(0.3f, 0.3f, 0.75f), 0.0f, Vec3(0.0f, 0.0f, -1.0f), 0.85f};  // to z = -0.1
    const Ray starting_inside{Vec3(0.3f, 0.3f, 0.2f), 0.0f, Vec3(0.0f, 0.0f, -1.0f), 0.3f};
    const Ray both[] = {crossing, starting_inside};
    auto occluded = [&](int approx) {
        const std::vector<std::uint8_t> out = occluded_at(s, 2, 100, approx, both);
        return std::pair<bool, bool>(out[0] != 0, out[1] != 0);
    };
    auto exact = make_bruteforce_accel();
    exact->build(s, {});
    const Ray rays[] = {crossing, starting_inside};
    std::uint8_t truth[2] = {9, 9};
    exact->occluded(rays, truth, nullptr);
    ASSERT_EQ(truth[0], 0) << "the crossing segment must miss the triangle: the test tests nothing";
    ASSERT_EQ(truth[1], 0);
    EXPECT_EQ(occluded(1), std::pair(true, false)) << "approx=1: the leaf at depth 1 is decided by the bits";
    EXPECT_EQ(occluded(2), std::pair(false, false)) << "approx=2: deeper than every node, exact";
}

TEST(ApproximateShadows, DecideInnerNodesFromDepthApproxOnByTheirShaft) {
    // N = 2, d = 3, leaf = 1 over [0,1]^3 (two corner triangles set the bounds): the root's cell
    // (0,0,0) is an inner node at depth 1, and its only non-empty child is (1,0,0), which two
    // tiny triangles fill. The segment enters that node through top patch (1,1) and leaves
    // through bottom patch (0,0); the hull of those patches touches child (1,0,0), so the
    // shaft's bit is set, but the segment itself crosses only empty children: (1,1,1), then
    // (0,1,0), then (0,0,0). approx = 1 decides the depth-1 node by its bit: blocked;
    // approx = 2 walks it and finds nothing: visible, as the brute force says.
    Scene s;
    add_triangle(s, Vec3(0.0f, 1.0f, 0.0f), Vec3(0.0f, 0.95f, 0.0f), Vec3(0.05f, 1.0f, 0.0f));
    add_triangle(s, Vec3(1.0f, 0.0f, 1.0f), Vec3(0.95f, 0.0f, 1.0f), Vec3(1.0f, 0.05f, 1.0f));
    for (float z : {0.05f, 0.15f})
        add_triangle(s, Vec3(0.40f, 0.05f, z), Vec3(0.45f, 0.05f, z), Vec3(0.40f, 0.10f, z));
    s = finalized(s, "shaft");
    const Vec3 from(0.292f, 0.44f, 0.6f), to(0.208f, 0.16f, -0.1f);  // z = 0.5 at (0.28, 0.40), z = 0 at (0.22, 0.20)
    const Ray segment{from, 0.0f, normalize(to - from), length(to - from)};
    auto blocked = [&](int approx) { return occluded_at(s, 3, 1, approx, std::span(&segment, 1))[0] != 0; };
    ASSERT_FALSE(blocked(0)) << "the segment must miss every triangle: the test tests nothing";
    EXPECT_TRUE(blocked(1)) << "approx=1: the depth-1 node is decided by its shaft's bit";
    EXPECT_FALSE(blocked(2)) << "approx=2: the depth-1 node is walked; its crossed children are empty";
}

TEST(LineSpace, FarFromTheOriginTheSkipIsOnlyUsedWhereItIsProvablySafe) {
    // |origin| + |root box| is about 2000 here, so the error bound of a float point is about
    // 2000 * 32 ulp = 0.004: the 1/16-cell atlas margin covers three of them in the root's
    // children for N = 2 (cells of 0.5) but not for N = 7 (cells of 0.14).
    const Case& c = ntree_case("far from the origin");
    for (int n : {2, 7}) {
        auto accel = make_ntree_accel(n, 3, true);
        accel->build(c.scene, {});
        TraceCounters counters;
        trace_answers(*accel, c.rays, &counters);
        if (n == 2) {
            EXPECT_GT(counters.ls_lookups, 0u);
        } else {
            EXPECT_EQ(counters.ls_lookups, 0u);
        }
    }
}

TEST(NTree, ReportsSpecCountersAndMemoryByPart) {
    // spec() is the registry's canonical form, so CSV rows of both name the same structure.
    for (const char* text : {"linespace:N=9,d=3", "linespace:share=10,N=9", "ntree:N=9,d=3", "ntree:leaf=4",
                             "linespace:mode=table", "linespace:M=3,mode=table,leaf=8", "linespace:leaf=16", "ntree:dense=1",
                             "linespace:dense=1,share=10"}) {
        const AccelSpec parsed = parse_accel_spec(text);
        EXPECT_EQ(make_accel(parsed)->spec(), parsed.canonical()) << text;
    }
    auto spec = parse_accel_spec("linespace:N=9,d=3");
    auto accel = make_accel(spec);
    EXPECT_EQ(accel->spec(), "linespace:N=9,d=3");
    EXPECT_EQ(make_ntree_accel(9, 3, true, kDefaultMaxLeafPrims, 10)->spec(), "linespace:N=9,d=3,share=10");
    EXPECT_EQ(make_ntree_accel(9, 3, false)->spec(), "ntree:N=9,d=3");
    const Scene& scene = ntree_case("soup").scene;
    accel->build(scene, {});
    // The atlas is set-up data: freed once the line spaces are built, not reported.
    const MemoryReport m = accel->memory();
    ASSERT_EQ(m.parts.size(), 5u);
    EXPECT_EQ(m.parts[0].first, "nodes");
    EXPECT_EQ(m.parts[1].first, "primitive ids");
    EXPECT_EQ(m.parts[2].first, "leaf blocks");
    EXPECT_EQ(m.parts[3].first, "line-space bits");
    EXPECT_EQ(m.parts[4].first, "line-space index");
    for (const auto& p : m.parts) EXPECT_GT(p.second, 0u) << p.first;
    const CounterSupport cs = accel->counter_support();
    EXPECT_TRUE(cs.node_visits && cs.prim_tests && cs.linespace);
    EXPECT_FALSE(make_ntree_accel(4, 2, false)->counter_support().linespace);
    EXPECT_THROW(make_ntree_accel(1, 2, false), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(17, 2, true), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(4, 9, true), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(4, 2, true, kDefaultMaxLeafPrims, 1001), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(4, 2, true, kDefaultMaxLeafPrims, -1), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(4, 2, false, kDefaultMaxLeafPrims, 10), std::invalid_argument);  // no line space to share
}

TEST(NTree, MemoryBudgetRefusesWithTheEstimate) {
    const Scene& scene = ntree_case("soup").scene;
    BuildOptions options;
    options.memory_budget_bytes = 100000;  // below the N = 8 mask atlas alone (3.9 MB)
    auto ls = make_ntree_accel(8, 3, true);
    try {
        ls->build(scene, options);
        FAIL() << "built over the budget";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("needs at least"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("budget"), std::string::npos) << e.what();
    }
    // The tree alone: refused while growing, with the same kind of message.
    options.memory_budget_bytes = 20000;
    EXPECT_THROW(make_ntree_accel(4, 3, false, 1)->build(scene, options), InputError);
    // Within a generous budget both build.
    options.memory_budget_bytes = 1ull << 30;
    EXPECT_NO_THROW(make_ntree_accel(4, 3, false)->build(scene, options));
    EXPECT_NO_THROW(make_ntree_accel(4, 3, true)->build(scene, options));
    EXPECT_NO_THROW(make_ntree_accel(4, 3, true, kDefaultMaxLeafPrims, 10)->build(scene, options));
}

TEST(NTree, MemoryBudgetChargesTheAtlasAndTheShareAtTheSetUpPeak) {
    const Scene& scene = ntree_case("soup").scene;
    BuildOptions options;
    options.memory_budget_bytes = 100000;  // below the N = 8 atlas, which is held while the share is built
    EXPECT_THROW(make_ntree_accel(8, 3, true, kDefaultMaxLeafPrims, 10)->build(scene, options), InputError);
    // Room for the tree and the atlas but not for the line spaces of a 1000 % share.
    auto plain = make_ntree_accel(4, 3, false, 1);
    plain->build(scene, {});
    options.memory_budget_bytes = plain->memory().total() + MaskAtlas::bytes_for(4) + 1000;
    try {
        make_ntree_accel(4, 3, true, 1, 1000)->build(scene, options);
        FAIL() << "built over the budget";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("line spaces"), std::string::npos) << e.what();
    }
    options.memory_budget_bytes += 1ull << 24;
    EXPECT_NO_THROW(make_ntree_accel(4, 3, true, 1, 1000)->build(scene, options));
}

std::uint64_t part(const MemoryReport& m, const std::string& name) {
    for (const auto& p : m.parts)
        if (p.first == name) return p.second;
    ADD_FAILURE() << "no memory part '" << name << "'";
    return 0;
}

constexpr int kShares[] = {1, 10, 100};
constexpr int kModerateShare = 25;

TEST(LineSpaceShare, AgreesBitForBitWithBruteForce) {
    for (const Case& c : cases()) {
        auto brute = make_bruteforce_accel();
        brute->build(c.scene, {});
        const Answers ref = trace_answers(*brute, c.rays);
        for (int n : {3, 4, 7}) {
            for (int d : {2, 3}) {
                for (std::uint32_t leaf : {1u, kDefaultMaxLeafPrims}) {
                    for (int share : kShares) {
                        auto accel = make_ntree_accel(n, d, true, leaf, share);
                        accel->build(c.scene, {});
                        const std::string what = c.name + " " + accel->spec() + " leaf>" + std::to_string(leaf);
                        TraceCounters counters;
                        expect_bit_exact(ref, trace_answers(*accel, c.rays), c.rays, what);
                        expect_bit_exact(ref, trace_answers(*accel, c.rays, &counters), c.rays, what + " (counting)");
                        EXPECT_LE(counters.ls_skips, counters.ls_lookups) << what;
                    }
                }
            }
        }
    }
}

/// The trees the share tests select from: every non-empty case, shallow and deep.
template <class F>
void for_each_tree(F&& f) {
    for (const Case& c : cases()) {
        for (int n : {3, 4, 7}) {
            for (std::uint32_t leaf : {1u, kDefaultMaxLeafPrims}) {
                NTreeBuildConfig config;
                config.n = n;
                config.max_depth = 3;
                config.max_leaf_prims = leaf;
                const NTree tree = build_ntree(c.scene, config);
                if (tree.empty()) continue;
                f(tree, c.name + " N=" + std::to_string(n) + " leaf>" + std::to_string(leaf));
            }
        }
    }
}

TEST(LineSpaceShare, StoresAtMostTheShareAndZeroStoresEveryInnerNode) {
    for_each_tree([](const NTree& tree, const std::string& what) {
        const MaskAtlas atlas(tree.n);
        const LineSpaces all = build_line_spaces(tree, atlas, 0);
        ASSERT_EQ(all.stored(), tree.nodes.size()) << what;
        for (std::uint32_t i = 0; i < tree.nodes.size(); ++i)
            ASSERT_EQ(all.of(i), all.bits.data() + std::size_t(i) * all.words_per_node) << what;
        const std::uint64_t tree_bytes = tree.bytes();
        std::uint32_t previous = 0;
        for (int share : {1, 5, 10, 25, 100, 1000}) {
            const LineSpaces ls = build_line_spaces(tree, atlas, share);
            const std::string at = what + " share=" + std::to_string(share);
            EXPECT_LE(ls.bytes() + ls.index_bytes(), tree_bytes * std::uint64_t(share) / 100) << at;
            EXPECT_GE(ls.stored(), previous) << at << ": a larger share keeps the nodes of a smaller one";
            previous = ls.stored();
            if (ls.stored() == 0) {
                EXPECT_EQ(ls.index_bytes(), 0u) << at;
                continue;
            }
            // A selected node's line space is the paper's, bit for bit.
            std::uint32_t stored = 0;
            for (std::uint32_t i = 0; i < tree.nodes.size(); ++i) {
                const std::uint64_t* bits = ls.of(i);
                if (!bits) continue;
                ++stored;
                ASSERT_TRUE(std::equal(bits, bits + ls.words_per_node, all.of(i))) << at << " node " << i;
            }
            EXPECT_EQ(stored, ls.stored()) << at;
        }
    });
}

TEST(LineSpaceShare, SelectionDoesNotDependOnTheThreadCount) {
    for_each_tree([](const NTree& tree, const std::string& what) {
        const MaskAtlas atlas(tree.n);
        LineSpaces one, two;
        tbb::task_arena(1).execute([&] { one = build_line_spaces(tree, atlas, 10); });
        tbb::task_arena(2).execute([&] { two = build_line_spaces(tree, atlas, 10); });
        EXPECT_EQ(one.slot_of_node, two.slot_of_node) << what;
        EXPECT_EQ(one.bits, two.bits) << what;
    });
    // And through the Accel: same memory and the same answers and counters.
    const Case& c = ntree_case("clusters");
    for (int share : kShares) {
        auto a = make_ntree_accel(4, 3, true, 1, share), b = make_ntree_accel(4, 3, true, 1, share);
        build_accel(*a, c.scene, BuildOptions{1, 0});
        build_accel(*b, c.scene, BuildOptions{2, 0});
        const MemoryReport ma = a->memory(), mb = b->memory();
        ASSERT_EQ(ma.parts, mb.parts) << a->spec();
        TraceCounters ca, cb;
        const Answers ra = trace_answers(*a, c.rays, &ca), rb = trace_answers(*b, c.rays, &cb);
        expect_bit_exact(ra, rb, c.rays, a->spec() + " built with 1 and 2 threads");
        EXPECT_EQ(ca.ls_lookups, cb.ls_lookups) << a->spec();
        EXPECT_EQ(ca.ls_skips, cb.ls_skips) << a->spec();
        EXPECT_EQ(ca.node_visits, cb.node_visits) << a->spec();
    }
}

TEST(LineSpaceShare, ATinyShareStoresNothingAndTracesAsThePlainNTree) {
    const Case& c = ntree_case("soup");
    auto brute = make_bruteforce_accel();
    brute->build(c.scene, {});
    const Answers ref = trace_answers(*brute, c.rays);
    auto accel = make_ntree_accel(7, 2, true, kDefaultMaxLeafPrims, 1);
    accel->build(c.scene, {});
    const MemoryReport m = accel->memory();
    ASSERT_EQ(part(m, "line-space bits"), 0u) << "1 % of this tree should not fit one N = 7 line space";
    EXPECT_EQ(part(m, "line-space index"), 0u);
    TraceCounters counters;
    expect_bit_exact(ref, trace_answers(*accel, c.rays, &counters), c.rays, accel->spec());
    EXPECT_EQ(counters.ls_lookups, 0u);
    EXPECT_EQ(counters.ls_skips, 0u);
    auto plain = make_ntree_accel(7, 2, false);
    plain->build(c.scene, {});
    TraceCounters plain_counters;
    trace_answers(*plain, c.rays, &plain_counters);
    EXPECT_EQ(counters.node_visits, plain_counters.node_visits);
    EXPECT_EQ(counters.prim_tests, plain_counters.prim_tests);
}

TEST(LineSpaceShare, AModerateShareStillSkipsWhereTheSceneLeavesSpace) {
    const Case& c = ntree_case("clusters");
    // Trees large enough for a quarter to hold some line spaces (one is 4.5 KB at N = 7).
    const struct {
        int n, d;
        std::uint32_t leaf;
    } configs[] = {{3, 2, kDefaultMaxLeafPrims}, {3, 3, kDefaultMaxLeafPrims}, {4, 2, kDefaultMaxLeafPrims},
                   {4, 3, kDefaultMaxLeafPrims}, {5, 3, 1},                    {7, 3, 1}};
    for (const auto [n, d, leaf] : configs) {
        auto accel = make_ntree_accel(n, d, true, leaf, kModerateShare);
        accel->build(c.scene, {});
        const MemoryReport m = accel->memory();
        EXPECT_LE(part(m, "line-space bits") + part(m, "line-space index"),
                  (part(m, "nodes") + part(m, "primitive ids") + part(m, "leaf blocks")) * kModerateShare / 100) << accel->spec();
        TraceCounters counters;
        trace_answers(*accel, c.rays, &counters);
        EXPECT_GT(counters.ls_lookups, 0u) << accel->spec();
        EXPECT_GT(counters.ls_skips, 0u) << accel->spec();
        auto plain = make_ntree_accel(n, d, false, leaf);
        plain->build(c.scene, {});
        TraceCounters plain_counters;
        trace_answers(*plain, c.rays, &plain_counters);
        EXPECT_LT(counters.node_visits, plain_counters.node_visits) << accel->spec();
    }
}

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
    for (const Case& c : cases()) {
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

TEST(CellExpansion, CountsCrossingsWithAVX2AsTheScalarLoopDoes) {
    // The jump's AVX2 count against the scalar reference, on crossings of both directions,
    // parallel axes (t_base = inf, t_delta = 0), every extent, and exits on a crossing (ties).
    Rng rng(21);
    const float inf = std::numeric_limits<float>::infinity();
    int checked = 0, ties_met = 0;
    for (int i = 0; i < 200000; ++i) {
        const int step = int(rng() % 3) - 1, ext = int(rng() % 16), far0 = int(rng() % 17);
        const float scale = std::ldexp(1.0f, int(rng() % 40) - 20);
        const float base = step == 0 ? inf : uniform(rng, -4.0f, 4.0f) * scale;
        const float delta = step == 0 ? 0.0f : float(step) * uniform(rng, 1e-3f, 2.0f) * scale;
        // An exit on one of the crossings (a tie), or between them.
        const int k = int(rng() % 17);
        float t_exit = base + float(far0 + k * step) * delta;
        if (step == 0 || rng() % 2) t_exit = uniform(rng, -4.0f, 40.0f) * scale;
        const bool ties = rng() % 2;
        const int want = crossings_before_scalar(base, delta, far0, step, ext, t_exit, ties);
        ASSERT_EQ(crossings_before(base, delta, far0, step, ext, t_exit, ties), want)
            << "base " << base << " delta " << delta << " far0 " << far0 << " step " << step << " ext " << ext
            << " t_exit " << t_exit << " ties " << ties;
        ++checked;
        ties_met += ties && want > 0 && t_exit == base + float(far0 + (want - 1) * step) * delta;
    }
    EXPECT_GT(ties_met, 1000) << "the exits on a crossing were not met: the test tests less than it says";
    EXPECT_EQ(checked, 200000);
}

TEST(CellExpansion, BoxesAreEmptyAndCannotGrowOnAnyFace) {
    const Case& c = ntree_case("clusters");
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
    const Case& c = ntree_case("clusters");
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
