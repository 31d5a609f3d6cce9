// linespace/ntree_traversal.h (and the single-ray walk of linespace/ntree_walk.h): `ntree` and
// `linespace` against the brute-force reference, bit for bit (HARNESS.md, "Exactness"), on the
// N-tree cases (tests/support/ntree_cases.h); the line-space skip where the scene leaves space
// and far from the origin; approximate shadows (approx=L) never miss an occluder.
#include <gtest/gtest.h>

#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "harness/registry.h"
#include "linespace/linespace_accel.h"
#include "linespace/ntree_traversal.h"
#include "linespace/ntree_walk.h"
#include "tests/support/bit_exact.h"
#include "tests/support/ntree_cases.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(NTree, AgreesBitForBitWithBruteForce) {
    for (const NTreeCase& c : ntree_cases()) {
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

TEST(LineSpace, SkipsEmptyShaftsWhereTheSceneLeavesSpace) {
    const NTreeCase& c = ntree_case("clusters");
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

TEST(LineSpace, FarFromTheOriginTheSkipIsOnlyUsedWhereItIsProvablySafe) {
    // |origin| + |root box| is about 2000 here, so the error bound of a float point is about
    // 2000 * 32 ulp = 0.004: the 1/16-cell atlas margin covers three of them in the root's
    // children for N = 2 (cells of 0.5) but not for N = 7 (cells of 0.14).
    const NTreeCase& c = ntree_case("far from the origin");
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

TEST(ApproximateShadows, NeverMissAnOccluderAndStopAtTheirDepth) {
    // The bits are conservative: an approximate answer may call a visible segment blocked,
    // never a blocked one visible; and approx deeper than every node answers exactly.
    const NTreeCase& c = ntree_case("soup");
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

}  // namespace
}  // namespace lsb
