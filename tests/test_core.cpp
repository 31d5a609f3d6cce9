// The shared intersectors and the tie rule: what every in-house structure's exactness rests on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "baselines/bruteforce_accel.h"
#include "core/primitive.h"
#include "harness/trace.h"
#include "tests/support/test_scenes.h"

using namespace lsb;
using namespace lsb::testing;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

bool hit_triangle(const Triangle& tri, Ray r, float& t) { return intersect_triangle(WatertightRay(r), tri, t); }
Ray ray(Vec3 o, Vec3 d) { return {o, 0.0f, d, kInf}; }
const Triangle kTri{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
}  // namespace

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

TEST(Ray, UntraceableRaysAreRecognised) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_TRUE(is_traceable(ray({0, 0, 0}, {0, 0, 1})));
    EXPECT_FALSE(is_traceable(ray({0, 0, 0}, {0, 0, 0})));
    EXPECT_FALSE(is_traceable(ray({0, 0, 0}, {nan, 0, 1})));
    EXPECT_FALSE(is_traceable(ray({kInf, 0, 0}, {0, 0, 1})));
    EXPECT_FALSE(is_traceable({{0, 0, 0}, 2.0f, {0, 0, 1}, 1.0f}));
    EXPECT_FALSE(is_traceable({{0, 0, 0}, nan, {0, 0, 1}, 1.0f}));
    EXPECT_FALSE(is_traceable({{0, 0, 0}, -1.0f, {0, 0, 1}, 1.0f}));
}

TEST(Sphere, OutsideInsideTangentBehind) {
    const Sphere s{{0, 0, 0}, 1.0f};
    float t;
    ASSERT_TRUE(intersect_sphere(ray({0, 0, -5}, {0, 0, 1}), s, 0, kInf, t));
    EXPECT_FLOAT_EQ(t, 4.0f);
    ASSERT_TRUE(intersect_sphere(ray({0, 0, 0}, {0, 0, 1}), s, 0, kInf, t));  // inside: far side
    EXPECT_FLOAT_EQ(t, 1.0f);
    EXPECT_FALSE(intersect_sphere(ray({0, 0, 5}, {0, 0, 1}), s, 0, kInf, t));  // behind
    EXPECT_FALSE(intersect_sphere(ray({0, 1.001f, -5}, {0, 0, 1}), s, 0, kInf, t));
    ASSERT_TRUE(intersect_sphere(ray({0, 0, -5}, {0, 0, 2}), s, 0, kInf, t));  // unnormalised direction
    EXPECT_FLOAT_EQ(t, 2.0f);
    ASSERT_TRUE(intersect_sphere(ray({0, 0, -5}, {0, 0, 1}), s, 4.5f, kInf, t));  // tnear past the front
    EXPECT_FLOAT_EQ(t, 6.0f);
}

TEST(Sphere, SmallSphereFarAwayIsStable) {
    // Sphereflake level 6 has radius 0.5 / 3^6; the stable form keeps t accurate far away.
    const Sphere s{{0.3f, 0.2f, 0.1f}, 0.5f / 729.0f};
    const Vec3 org(30.0f, 20.0f, 10.0f);
    float t;
    ASSERT_TRUE(intersect_sphere(ray(org, normalize(s.center - org)), s, 0, kInf, t));
    EXPECT_NEAR(t, length(s.center - org) - s.radius, 1e-4f);
}

TEST(TieRule, EqualTGoesToSmallerId) {
    Hit h{1.0f, 7};
    EXPECT_TRUE(is_closer(1.0f, 3, h));
    EXPECT_FALSE(is_closer(1.0f, 9, h));
    EXPECT_TRUE(is_closer(0.5f, 9, h));
    // Two coincident triangles: the smaller id wins whatever the test order.
    Scene s;
    s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    s.indices = {0, 1, 2, 0, 1, 2};
    s.finalize();
    const PreparedRay pr(ray({0.2f, 0.2f, 1}, {0, 0, -1}));
    Hit a, b;
    update_closest(s, 1, pr, a);
    update_closest(s, 0, pr, a);
    update_closest(s, 0, pr, b);
    update_closest(s, 1, pr, b);
    EXPECT_EQ(a.prim, 0u);
    EXPECT_EQ(b.prim, 0u);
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

TEST(Scene, RejectsBadIndicesAndNaN) {
    Scene s;
    s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    s.indices = {0, 1, 3};
    EXPECT_THROW(s.finalize(), std::runtime_error);
    s.indices = {0, 1, 2};
    s.vertices[1].x = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(s.finalize(), std::runtime_error);
}

TEST(Scene, PrimitiveIdsPutTrianglesFirst) {
    Scene s = triangle_soup(1, 10, 0.1f, kUnitCube);
    append(s, random_spheres(2, 5, 0.1f, kUnitCube));
    s.finalize();
    EXPECT_EQ(s.prim_count(), 15u);
    EXPECT_FALSE(s.is_sphere(9));
    EXPECT_TRUE(s.is_sphere(10));
    EXPECT_EQ(&s.sphere(10), &s.spheres[0]);
}

TEST(TraceLoop, SameAnswersForOneAndTwoThreads) {
    Scene s = triangle_soup(3, 300, 0.08f, kUnitCube);
    append(s, random_spheres(4, 50, 0.05f, kUnitCube));
    s.finalize();
    auto bf = make_bruteforce_accel();
    bf->build(s, {});
    const auto rays = select_traceable(random_rays(6, 3000));
    std::vector<Hit> one, two;
    TraceCounters c1, c2;
    trace_closest(*bf, rays, 1, one, &c1);
    trace_closest(*bf, rays, 2, two, &c2);
    for (std::size_t i = 0; i < one.size(); ++i) {
        EXPECT_EQ(one[i].prim, two[i].prim);
        EXPECT_EQ(one[i].t, two[i].t);
    }
    EXPECT_EQ(c1.prim_tests, c2.prim_tests);
}
