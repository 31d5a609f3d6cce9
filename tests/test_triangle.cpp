// core/triangle.h: the watertight ray-triangle test (interior, edges, vertices, shared edges,
// zero area, rays in the plane, the inclusive interval) and rays from inside a closed mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "core/primitive.h"
#include "core/triangle.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

constexpr float kInf = std::numeric_limits<float>::infinity();

bool hit_triangle(const Triangle& tri, Ray r, float& t) { return intersect_triangle(WatertightRay(r), tri, t); }
Ray ray(Vec3 o, Vec3 d) { return {o, 0.0f, d, kInf}; }
const Triangle kTri{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

TEST(Triangle, HitsInteriorWithExactT) {
    float t = 0;
    ASSERT_TRUE(hit_triangle(kTri, ray({0.25f, 0.25f, 2}, {0, 0, -1}), t));
    EXPECT_FLOAT_EQ(t, 2.0f);
    ASSERT_TRUE(hit_triangle(kTri, ray({0.25f, 0.25f, -3}, {0, 0, 1}), t));  // back face too
    EXPECT_FLOAT_EQ(t, 3.0f);
}

TEST(Triangle, MissesOutside) {
    float t;
    EXPECT_FALSE(hit_triangle(kTri, ray({0.75f, 0.75f, 1}, {0, 0, -1}), t));
    EXPECT_FALSE(hit_triangle(kTri, ray({-0.01f, 0.5f, 1}, {0, 0, -1}), t));
    EXPECT_FALSE(hit_triangle(kTri, ray({0.25f, 0.25f, 1}, {1, 0, 0}), t));  // parallel to the plane
}

TEST(Triangle, EdgesAndVerticesAreHit) {
    float t;
    EXPECT_TRUE(hit_triangle(kTri, ray({0.5f, 0.0f, 1}, {0, 0, -1}), t));   // on an edge
    EXPECT_TRUE(hit_triangle(kTri, ray({0.5f, 0.5f, 1}, {0, 0, -1}), t));   // on the hypotenuse
    EXPECT_TRUE(hit_triangle(kTri, ray({0.0f, 0.0f, 1}, {0, 0, -1}), t));   // on a vertex
    EXPECT_TRUE(hit_triangle(kTri, ray({1.0f, 0.0f, 1}, {0, 0, -1}), t));
}

TEST(Triangle, SharedEdgeIsWatertight) {
    // Two triangles sharing the diagonal of a quad: a ray through a point of the diagonal
    // hits at least one of them, from any direction.
    const Triangle other{{1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    std::mt19937 rng(11);
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (int i = 1; i < 1000; ++i) {
        const float s = float(i) / 1000.0f;
        const Vec3 on_edge(s, 1.0f - s, 0.0f);
        Vec3 d(n(rng), n(rng), n(rng));
        if (std::fabs(d.z) < 0.05f) d.z = 0.5f;
        const Ray r = ray(on_edge - d * 3.0f, d);
        float t;
        EXPECT_TRUE(hit_triangle(kTri, r, t) || hit_triangle(other, r, t)) << "s=" << s;
    }
}

TEST(Triangle, ZeroAreaIsNeverHit) {
    Scene s;
    s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
    s.indices = {0, 1, 1, 0, 1, 3};  // repeated corner, and three collinear points
    s.finalize();
    EXPECT_EQ(s.degenerate[0], 1);
    EXPECT_EQ(s.degenerate[1], 1);
    const PreparedRay pr(ray({0.5f, 0.0f, 1}, {0, 0, -1}));
    float t;
    EXPECT_FALSE(intersect_primitive(s, 0, pr, 0, kInf, t));
    EXPECT_FALSE(intersect_primitive(s, 1, pr, 0, kInf, t));
    // Coincident corners give an exactly zero determinant even without the flag.
    EXPECT_FALSE(hit_triangle({{0, 0, 0}, {0, 0, 0}, {1, 0, 0}}, ray({0.5f, 0, 1}, {0, 0, -1}), t));
}

TEST(Triangle, ARayInItsPlaneIsNotDecidedBySubnormalNoise) {
    // From the scene-trace fuzzer: a vertical triangle and a ray down its plane, outside it,
    // whose x component is a subnormal. Sheared by it the degenerate projection became a hit
    // at t = 0 (the origin, 12 below the triangle); counted as 0, as the walks count it, the
    // ray misses as the same ray with x = 0 does.
    const Triangle tri{{1, 0, 0}, {0, 1, 0}, {0.5f, 0.5f, 1.25f}};
    float t = 0;
    for (const float x : {2.80259693e-45f, 0.0f, -1e-30f}) {
        EXPECT_FALSE(hit_triangle(tri, {{0.5f, 0.5f, -12.0f}, 0.0f, {x, 0.0f, -1.0f}, 10.0f}, t)) << x;
        EXPECT_FALSE(hit_triangle(tri, {{0.5f, 0.5f, 12.0f}, 0.0f, {x, 0.0f, -1.0f}, 100.0f}, t)) << x;
    }
    // Across the plane the triangle is hit, with or without a negligible component, and with
    // one above 2^-40 of the largest (it shears as before).
    for (const float z : {0.0f, 1e-20f, 1e-6f}) {
        ASSERT_TRUE(hit_triangle(tri, {{0.0f, 0.0f, 0.5f}, 0.0f, {1.0f, 1.0f, z}, 10.0f}, t)) << z;
        EXPECT_EQ(t, 0.5f) << z;
    }
}

TEST(Triangle, IntervalIsInclusive) {
    Scene s;
    s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    s.indices = {0, 1, 2};
    s.finalize();
    const PreparedRay pr(ray({0.25f, 0.25f, 2}, {0, 0, -1}));
    float t;
    EXPECT_TRUE(intersect_primitive(s, 0, pr, 2.0f, 2.0f, t));
    EXPECT_FALSE(intersect_primitive(s, 0, pr, 0.0f, 1.999f, t));
    EXPECT_FALSE(intersect_primitive(s, 0, pr, 2.001f, kInf, t));
}

TEST(Watertight, RaysFromInsideAClosedMeshAlwaysHit) {
    const Scene sphere = icosphere(3, Vec3(0.1f, -0.2f, 0.3f), 1.0f);
    auto bf = make_bruteforce_accel();
    bf->build(sphere, {});
    std::mt19937 rng(5);
    std::normal_distribution<float> n(0.0f, 1.0f);
    std::vector<Ray> rays;
    for (int i = 0; i < 4000; ++i) {
        Vec3 d(n(rng), n(rng), n(rng));
        // Some directions aimed at vertices, where watertightness is hardest.
        if (i % 4 == 0) d = sphere.vertices[std::size_t(i) % sphere.vertices.size()] - Vec3(0.1f, -0.2f, 0.3f);
        rays.push_back(ray(Vec3(0.1f, -0.2f, 0.3f) + Vec3(n(rng), n(rng), n(rng)) * 0.05f, d));
    }
    std::vector<Hit> hits(rays.size());
    bf->intersect(rays, hits, nullptr);
    int missed = 0;
    for (const Hit& h : hits) missed += h.found() ? 0 : 1;
    EXPECT_EQ(missed, 0);
}

}  // namespace
}  // namespace lsb
