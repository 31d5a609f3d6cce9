// core/far_ray.h: which origins are far (beyond kFarOriginScale scene magnitudes), and a far
// ray's near frame: the same direction from a point before the scene's box, whose parameter
// plus the shift is the original's, and none when the segment misses the box.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/far_ray.h"

namespace lsb {
namespace {

const Aabb kBox{Vec3(-1), Vec3(1)};  // magnitude: its diagonal, 2 sqrt(3)

TEST(FarRays, FarIsBeyondEightSceneMagnitudes) {
    const FarRays far(kBox);
    const float threshold = kFarOriginScale * kBox.diagonal();
    EXPECT_FLOAT_EQ(far.threshold(), threshold);
    EXPECT_FALSE(far.is_far(Ray{Vec3(0, 0, threshold), 0.0f, Vec3(0, 0, -1)}));
    EXPECT_TRUE(far.is_far(Ray{Vec3(0, 0, -threshold * 1.01f), 0.0f, Vec3(0, 0, 1)}));
    EXPECT_FALSE(FarRays().is_far(Ray{Vec3(1e30f), 0.0f, Vec3(0, 0, 1)})) << "no scene: nothing is far";
    EXPECT_FALSE(FarRays(Aabb::empty()).is_far(Ray{Vec3(1e30f), 0.0f, Vec3(0, 0, 1)}));
}

TEST(FarRays, TheNearFrameStartsBeforeTheBoxOnTheSameLine) {
    const FarRays far(kBox);
    const Ray r{Vec3(0.25f, -0.5f, 1e6f), 0.0f, Vec3(0, 0, -2), std::numeric_limits<float>::infinity()};
    const auto frame = far.near_frame(r);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->ray.dir, r.dir);
    EXPECT_EQ(frame->ray.tnear, 0.0f);
    EXPECT_EQ(frame->ray.org.x, 0.25f);
    EXPECT_EQ(frame->ray.org.y, -0.5f);
    // A quarter of the magnitude before the box's face z = 1, on the original's line.
    EXPECT_GT(frame->ray.org.z, 1.0f);
    EXPECT_LT(frame->ray.org.z, 1.0f + 0.5f * kBox.diagonal());
    EXPECT_FLOAT_EQ(r.org.z + frame->shift * r.dir.z, frame->ray.org.z);
    EXPECT_TRUE(std::isinf(frame->ray.tfar));
}

TEST(FarRays, ASegmentThatMissesTheBoxHasNoFrame) {
    const FarRays far(kBox);
    EXPECT_FALSE(far.near_frame(Ray{Vec3(0, 0, 1e6f), 0.0f, Vec3(0, 0, 1)})) << "pointing away";
    EXPECT_FALSE(far.near_frame(Ray{Vec3(5, 0, 1e6f), 0.0f, Vec3(0, 0, -1)})) << "parallel, beside the box";
    EXPECT_FALSE(far.near_frame(Ray{Vec3(0, 0, 1e6f), 0.0f, Vec3(0, 0, -1), 1000.0f})) << "ends before it";
    const auto finite = far.near_frame(Ray{Vec3(0, 0, 1e6f), 0.0f, Vec3(0, 0, -1), 1e6f + 0.5f});
    ASSERT_TRUE(finite);
    EXPECT_GE(double(finite->shift) + double(finite->ray.tfar), 1e6 + 0.5) << "the frame covers the segment";
}

TEST(FarRays, FloatBoundsAreTheNearestFloatsOnEachSide) {
    const double x = 1.0 + 0x1p-30;  // between two floats
    EXPECT_EQ(FarRays::float_at_most(x), 1.0f);
    EXPECT_EQ(FarRays::float_at_least(x), std::nextafter(1.0f, 2.0f));
    EXPECT_EQ(FarRays::float_at_most(2.0), 2.0f);
    EXPECT_EQ(FarRays::float_at_least(2.0), 2.0f);
}

}  // namespace
}  // namespace lsb
