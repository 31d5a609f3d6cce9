// grid[:res=R]: per ray, bit for bit against brute force on small synthetic scenes.
#include <gtest/gtest.h>

#include <random>

#include "baselines/bruteforce_accel.h"
#include "baselines/grid.h"
#include "baselines/grid_accel.h"
#include "baselines/grid_builder.h"
#include "baselines/grid_traversal.h"
#include "core/leaf_loop.h"
#include "core/error.h"
#include "tests/support/bit_exact.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// Cell vertices of the grid the builder makes for (scene, res), a random sample, plus
/// points on single cell planes: rays start on and pass through exactly these.
std::vector<Vec3> grid_corners(const Scene& scene, int res, std::uint32_t seed) {
    std::vector<Vec3> out;
    if (scene.bounds.is_empty()) return out;
    const UniformGrid g = build_uniform_grid(scene, res, BuildOptions{});
    std::mt19937 rng(seed);
    auto plane = [&](int axis) { return g.plane(axis, std::uniform_int_distribution<int>(0, g.res[axis])(rng)); };
    for (int i = 0; i < 60; ++i) out.push_back({plane(0), plane(1), plane(2)});
    for (int i = 0; i < 30; ++i) {  // on one plane only
        Vec3 p = random_point(rng, g.domain.lo, g.domain.hi);
        p[i % 3] = plane(i % 3);
        out.push_back(p);
    }
    return out;
}

void check_grid(const Scene& scene, int res, std::uint32_t seed = 7) {
    auto grid = make_grid_accel(res);
    const int r = res > 0 ? res : auto_grid_resolution(scene.prim_count());
    const auto rays = adversarial_rays(scene, seed, grid_corners(scene, r, seed));
    const int hits = build_and_compare(*grid, scene, rays);
    if (scene.prim_count() > 0) {
        EXPECT_GT(hits, int(rays.size()) / 20) << grid->spec() << " on " << scene.name;
    }
}

const int kResolutions[] = {1, 2, 7, 32, 0};

TEST(Grid, MatchesBruteForceOnTriangleSoups) {
    for (int res : kResolutions) {
        check_grid(triangle_soup(1, 300, 0.3f), res, 11);
        check_grid(triangle_soup(2, 120, 1.5f), res, 12);  // long triangles spanning many cells
    }
}

TEST(Grid, MatchesBruteForceOnClosedMeshes) {
    for (int res : kResolutions) {
        check_grid(subdivided_cube(5, Vec3(-1.0f), Vec3(1.0f)), res);
        check_grid(icosphere(2, Vec3(0.1f, -0.2f, 0.3f), 0.9f), res);
    }
}

TEST(Grid, RaysFromInsideAClosedMeshAllHit) {
    const Scene cube = subdivided_cube(6, Vec3(-1.0f, -0.5f, -2.0f), Vec3(1.5f, 0.5f, 2.0f));
    const Scene ball = icosphere(3, Vec3(0.0f), 1.0f);
    for (int res : {1, 7, 32}) {
        for (const Scene* s : {&cube, &ball}) {
            const auto rays = rays_from_inside(5, 800, s->bounds.lo * 0.6f, s->bounds.hi * 0.6f);
            auto grid = make_grid_accel(res);
            EXPECT_EQ(build_and_compare(*grid, *s, rays), int(rays.size())) << grid->spec() << " on " << s->name;
        }
    }
}

TEST(Grid, MatchesBruteForceWithGeometryOnCellPlanes) {
    const Scene frame = triangle_soup(8, 100, 0.3f);
    for (int res : {3, 7, 32}) {  // at least two interior planes per axis
        const UniformGrid g = build_uniform_grid(frame, res, BuildOptions{});
        std::vector<float> planes[3];
        for (int a = 0; a < 3; ++a)
            for (int i = 1; i < g.res[a]; ++i) planes[a].push_back(g.plane(a, i));
        std::vector<Vec3> targets;
        const Scene s = with_geometry_on_planes(frame, std::uint32_t(res), planes, targets);
        ASSERT_TRUE(s.bounds.lo == frame.bounds.lo && s.bounds.hi == frame.bounds.hi) << "the cells must not move";
        ASSERT_GT(s.prim_count(), frame.prim_count() + 10);
        std::vector<Vec3> corners = grid_corners(s, res, 3);
        corners.insert(corners.end(), targets.begin(), targets.end());
        auto grid = make_grid_accel(res);
        build_and_compare(*grid, s, adversarial_rays(s, std::uint32_t(res), corners));
    }
}

TEST(Grid, MatchesBruteForceOnSpheresAndMixedScenes) {
    for (int res : kResolutions) {
        check_grid(random_spheres(3, 400, 0.08f), res);
        check_grid(mixed_scene(4), res);
    }
}

TEST(Grid, MatchesBruteForceOnAFlatScene) {
    const Scene flat = flat_scene(5);
    int r[3];
    grid_axis_resolution(flat.bounds, 32, r);
    EXPECT_EQ(r[0], 32);
    EXPECT_EQ(r[2], 1) << "a flat axis gets one cell, not 32 copies of the same one";
    for (int res : kResolutions) check_grid(flat, res);
}

TEST(Grid, MatchesBruteForceOnASingleTriangle) {
    for (int res : kResolutions) check_grid(single_triangle(), res);
}

TEST(Grid, MailboxTestsAPrimitiveOncePerRay) {
    // The mailbox of core/leaf_loop.h: a second meeting is reported as seen.
    Mailbox box;
    EXPECT_FALSE(box.seen(5));
    EXPECT_TRUE(box.seen(5));
    EXPECT_FALSE(box.seen(5 + 16));  // same slot, another primitive: evicts 5
    EXPECT_FALSE(box.seen(5));

    // A ray just above a large triangle, parallel to it, crosses a row of cells that all hold
    // the triangle and never hits it: prim_tests counts the first meeting only.
    Scene s;
    add_triangle(s, Vec3(-1.0f, -1.0f, 0.0f), Vec3(3.0f, -1.0f, 0.0f), Vec3(-1.0f, 3.0f, 0.0f));
    add_triangle(s, Vec3(0.0f, 0.0f, 1.0f), Vec3(0.1f, 0.0f, 1.0f), Vec3(0.0f, 0.1f, 1.0f));
    s = finalized(std::move(s), "mailbox");
    auto grid = make_grid_accel(8);
    grid->build(s, BuildOptions{});
    const std::vector<Ray> rays = {{Vec3(-0.99f, 0.05f, 0.01f), 0.0f, Vec3(1.0f, 0.0f, 0.0f), 2.5f}};
    std::vector<Hit> hits(1);
    TraceCounters closest;
    grid->intersect(rays, hits, &closest);
    EXPECT_FALSE(hits[0].found());
    EXPECT_GE(closest.node_visits, 4u) << "the ray should cross several cells holding the triangle";
    EXPECT_EQ(closest.prim_tests, 1u);
    std::vector<std::uint8_t> occluded(1);
    TraceCounters any;
    grid->occluded(rays, occluded, &any);
    EXPECT_EQ(occluded[0], 0);
    EXPECT_EQ(any.prim_tests, 1u);
}

TEST(Grid, EmptySceneMissesEverything) {
    Scene empty;
    empty.finalize();
    auto grid = make_grid_accel(16);
    const auto rays = adversarial_rays(empty, 3, {});
    EXPECT_EQ(build_and_compare(*grid, empty, rays), 0);
    EXPECT_EQ(grid->memory().total(), sizeof(UniformGrid));
}

TEST(Grid, CoarsestGridStillMatches) {
    // One cell holding everything: the walk is brute force with a clip, and must agree.
    check_grid(mixed_scene(9), 1, 21);
    check_grid(subdivided_cube(3, Vec3(-1.0f), Vec3(1.0f)), 1, 22);
}

TEST(Grid, RefusesAGridAboveTheMemoryBudget) {
    const Scene s = triangle_soup(1, 300, 0.3f);
    auto grid = make_grid_accel(256);  // 256^3 offsets are 64 MiB
    BuildOptions options;
    options.memory_budget_bytes = 8u << 20;
    EXPECT_THROW(grid->build(s, options), InputError);
    auto small = make_grid_accel(8);
    EXPECT_NO_THROW(small->build(s, options));
}

TEST(Grid, ReportsSpecCountersAndExactMemory) {
    EXPECT_EQ(make_grid_accel(128)->spec(), "grid:res=128");
    EXPECT_EQ(make_grid_accel(0)->spec(), "grid:res=0");
    EXPECT_THROW(make_grid_accel(513), std::invalid_argument);
    EXPECT_THROW(make_grid_accel(-1), std::invalid_argument);
    const auto support = make_grid_accel(4)->counter_support();
    EXPECT_TRUE(support.node_visits && support.prim_tests && !support.linespace);

    const Scene s = triangle_soup(1, 300, 0.3f);
    const UniformGrid g = build_uniform_grid(s, 16, BuildOptions{});
    auto grid = make_grid_accel(16);
    grid->build(s, BuildOptions{});
    EXPECT_EQ(grid->memory().total(), (g.cell_begin.size() + g.prim_ids.size()) * sizeof(std::uint32_t) +
                                          g.prim_ids.size() / kBlockLanes * sizeof(PrimBlock) + sizeof(UniformGrid));
    EXPECT_EQ(g.cell_begin.size(), 16u * 16u * 16u + 1u);
    EXPECT_EQ(g.cell_begin.back(), g.prim_ids.size());
    EXPECT_EQ(g.prim_ids.size() % kBlockLanes, 0u);  // whole blocks
}

TEST(Grid, AutomaticResolutionFollowsThePrimitiveCount) {
    EXPECT_EQ(auto_grid_resolution(0), 1);
    EXPECT_EQ(auto_grid_resolution(1000), 20);     // cbrt(8 * 1000)
    EXPECT_EQ(auto_grid_resolution(871306), 191);  // the Dragon
    EXPECT_EQ(auto_grid_resolution(4000000000u), 512);
}

TEST(Grid, BuildIsDeterministicAcrossThreadCounts) {
    const Scene s = mixed_scene(6);
    BuildOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const UniformGrid a = build_uniform_grid(s, 13, one), b = build_uniform_grid(s, 13, two);
    EXPECT_EQ(a.cell_begin, b.cell_begin);
    EXPECT_EQ(a.prim_ids, b.prim_ids);
}


/// The traversal's own entry points (grid_traversal.h), without the Accel around them: both answers,
/// with and without counters, bit for bit the brute force's.
TEST(GridTraversal, AnswersAsTheBruteForceWithAndWithoutCounters) {
    const Scene scene = mixed_scene(11);
    const UniformGrid structure = build_uniform_grid(scene, 12, BuildOptions{});
    const std::vector<Ray> rays = aimed_rays(scene, 12, 2000);
    const int hits = lsb::testing::expect_entry_points_match_bruteforce(
        scene, rays, [&](auto r, auto h, TraceCounters* c) { grid_intersect(structure, scene, r, h, c); },
        [&](auto r, auto o, TraceCounters* c) { grid_occluded(structure, scene, r, o, c); }, "grid entry points");
    EXPECT_GT(hits, 200) << "the rays must hit something: the test tests little";
}

}  // namespace
}  // namespace lsb
