// io/sphereflake.h: the SPD sphereflake (sphereflake:L): sphere counts, the union of the spheres
// against the reference, the SPD positions, depth-first order, the floor square, the SPD camera
// and lights, views that frame the spheres, and level 7.
#include <gtest/gtest.h>

#include <string>

#include "baselines/embree_accel.h"
#include "io/scene_loader.h"
#include "io/sphereflake.h"
#include "tests/support/scene_checks.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// Union of the sphere bounds only (the scene bounds also hold the floor square).
Aabb sphere_union(const Scene& scene) {
    Aabb box;
    for (const Sphere& s : scene.spheres) box.extend(sphere_bounds(s));
    return box;
}

TEST(Sphereflake, SphereCountsAreSumsOfPowersOfNine) {
    const std::pair<int, std::size_t> expected[] = {{0, 1}, {1, 10}, {2, 91}, {3, 820}, {4, 7381}, {6, 597871}};
    for (const auto& [level, count] : expected) {
        const Scene scene = load_scene("sphereflake:" + std::to_string(level));
        EXPECT_EQ(scene.sphere_count(), count) << "level " << level;
        EXPECT_EQ(sphereflake_sphere_count(level), count);
        EXPECT_EQ(scene.name, "sphereflake:" + std::to_string(level));
    }
}

TEST(Sphereflake, Level6UnionOfSpheresMatchesTheReference) {
    const Scene scene = load_scene("sphereflake");
    EXPECT_EQ(scene.name, "sphereflake");
    EXPECT_EQ(scene.sphere_count(), 597871u);
    const Aabb box = sphere_union(scene);
    expect_vec_near(box.lo, Vec3(-0.941988f, -0.941988f, -0.5f), 1e-5, "level 6 lo");
    expect_vec_near(box.hi, Vec3(0.955161f, 0.955161f, 0.834781f), 1e-5, "level 6 hi");
}

TEST(Sphereflake, Level4UnionOfSpheresMatchesTheReference) {
    const Aabb box = sphere_union(load_scene("sphereflake:4"));
    expect_vec_near(box.lo, Vec3(-0.937166f, -0.937166f, -0.5f), 1e-5, "level 4 lo");
    expect_vec_near(box.hi, Vec3(0.950805f, 0.950805f, 0.830567f), 1e-5, "level 4 hi");
}

TEST(Sphereflake, RootThenFirstChildAtTheSpdPosition) {
    const Scene scene = load_scene("sphereflake:1");
    expect_vec_near(scene.spheres[0].center, Vec3(0, 0, 0), 1e-7, "root");
    EXPECT_FLOAT_EQ(scene.spheres[0].radius, 0.5f);
    expect_vec_near(scene.spheres[1].center, Vec3(0.272166f, 0.272166f, 0.544331f), 1e-6, "first child");
    EXPECT_FLOAT_EQ(scene.spheres[1].radius, 1.0f / 6.0f);
    for (std::size_t i = 1; i < 10; ++i) {
        // Every child touches its parent: distance 2/3 from the origin.
        EXPECT_NEAR(length(scene.spheres[i].center), 2.0 / 3.0, 1e-6) << "child " << i;
        EXPECT_FLOAT_EQ(scene.spheres[i].radius, 1.0f / 6.0f);
    }
}

TEST(Sphereflake, IsDepthFirstWithEachSphereBeforeItsChildren) {
    const Scene scene = load_scene("sphereflake:2");
    // root, child 0, its 9 children, child 1, ...
    EXPECT_FLOAT_EQ(scene.spheres[1].radius, 1.0f / 6.0f);
    for (std::size_t i = 2; i < 11; ++i) EXPECT_FLOAT_EQ(scene.spheres[i].radius, 1.0f / 18.0f) << i;
    EXPECT_FLOAT_EQ(scene.spheres[11].radius, 1.0f / 6.0f);
    // Grandchildren touch their parent, child 0.
    for (std::size_t i = 2; i < 11; ++i)
        EXPECT_NEAR(length(scene.spheres[i].center - scene.spheres[1].center), 1.0 / 6.0 + 1.0 / 18.0, 1e-6) << i;
}

TEST(Sphereflake, HasTheSpdFloorSquareAsTwoTriangles) {
    const Scene scene = load_scene("sphereflake:0");
    ASSERT_EQ(scene.triangle_count(), 2u);
    for (const Triangle& t : scene.triangles)
        for (Vec3 p : {t.a, t.b, t.c}) {
            EXPECT_EQ(p.z, -0.5f);
            EXPECT_EQ(std::fabs(p.x), 12.0f);
            EXPECT_EQ(std::fabs(p.y), 12.0f);
        }
    EXPECT_EQ(degenerate_count(scene), 0u);
    EXPECT_GT(triangle_normal(scene.triangles[0]).z, 0.0f);  // counter-clockwise seen from above
    expect_vec_near(scene.bounds.lo, Vec3(-12, -12, -0.5f), 1e-7, "bounds lo");
}

TEST(Sphereflake, UsesTheSpdCameraAndLightsAtEveryLevel) {
    for (const char* arg : {"sphereflake", "sphereflake:3"}) {
        const Scene scene = load_scene(arg);
        ASSERT_EQ(scene.views.size(), 3u);
        EXPECT_EQ(scene.views[0].eye, Vec3(2.1f, 1.3f, 1.7f));
        EXPECT_EQ(scene.views[0].target, Vec3(0, 0, 0));
        EXPECT_EQ(scene.views[0].up, Vec3(0, 0, 1));
        EXPECT_EQ(scene.views[0].fov_y_deg, 45.0f);
        ASSERT_EQ(scene.lights.size(), 3u);
        EXPECT_EQ(scene.lights[0], Vec3(4, 3, 2));
        EXPECT_EQ(scene.lights[1], Vec3(1, -4, 4));
        EXPECT_EQ(scene.lights[2], Vec3(-3, 1, 5));
    }
}

TEST(Sphereflake, ViewsFrameTheSpheres) {
    const Scene scene = load_scene("sphereflake");
    auto accel = make_embree_accel();
    accel->build(scene, {});
    for (std::size_t v = 0; v < scene.views.size(); ++v) {
        // The floor fills most views, so framing is judged on the spheres.
        const ViewCoverage c = trace_view(scene, *accel, scene.views[v]);
        std::printf("[ view     ] sphereflake view %zu: %.1f%% of the pixels hit a sphere, %.1f%% anything\n", v,
                    100.0 * c.sphere, 100.0 * c.hit);
        EXPECT_GE(c.sphere, 0.20) << "view " << v;
        EXPECT_GE(1.0 - c.sphere, 0.05) << "view " << v;
    }
}

TEST(Sphereflake, Level7IsAccepted) {  // the levels refused: test_bad_scene_files.cpp
    EXPECT_EQ(load_scene("sphereflake:7").sphere_count(), 5380840u);
}

}  // namespace
}  // namespace lsb
