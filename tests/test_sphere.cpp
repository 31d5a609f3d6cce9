// core/sphere.h: the ray-sphere test from outside, inside, tangent and behind, with an
// unnormalised direction and tnear, and stable for a small sphere far away.
#include <gtest/gtest.h>

#include <limits>

#include "core/sphere.h"

namespace lsb {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
Ray ray(Vec3 o, Vec3 d) { return {o, 0.0f, d, kInf}; }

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

}  // namespace
}  // namespace lsb
