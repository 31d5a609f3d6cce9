// core/ray.h: which rays are traceable, and the tie rule (equal t goes to the smaller id,
// whatever the order the primitives are tested in).
#include <gtest/gtest.h>

#include <limits>

#include "core/primitive.h"
#include "core/ray.h"

namespace lsb {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
Ray ray(Vec3 o, Vec3 d) { return {o, 0.0f, d, kInf}; }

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

}  // namespace
}  // namespace lsb
