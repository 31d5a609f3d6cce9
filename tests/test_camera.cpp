// core/camera.h: primary rays start at the eye, are unit length, go through pixel centres
// (the middle of an even image straddles the view axis), py = 0 is the top row, and the
// image spans the vertical field of view.
#include <gtest/gtest.h>

#include <cmath>

#include "core/camera.h"

namespace lsb {
namespace {

TEST(Camera, PrimaryRaysGoThroughPixelCentresTopRowFirst) {
    const Camera cam{Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3(0, 1, 0), 90.0f};
    const Ray centre = cam.primary_ray(1, 1, 3);  // the middle pixel of a 3 x 3 image
    EXPECT_EQ(centre.org, cam.eye);
    EXPECT_NEAR(centre.dir.x, 0.0f, 1e-6f);
    EXPECT_NEAR(centre.dir.y, 0.0f, 1e-6f);
    EXPECT_NEAR(centre.dir.z, -1.0f, 1e-6f);
    const Ray top_left = cam.primary_ray(0, 0, 2), bottom_right = cam.primary_ray(1, 1, 2);
    EXPECT_GT(top_left.dir.y, 0.0f) << "py = 0 is the top row";
    EXPECT_LT(top_left.dir.x, 0.0f) << "px = 0 is the left column";
    EXPECT_NEAR(top_left.dir.x, -bottom_right.dir.x, 1e-6f);
    EXPECT_NEAR(top_left.dir.y, -bottom_right.dir.y, 1e-6f);
    EXPECT_NEAR(length(top_left.dir), 1.0f, 1e-6f);
    // 90 degrees: the centre of the top pixel of a tall column is near 45 degrees up.
    const Ray top = cam.primary_ray(0, 0, 1000);
    EXPECT_NEAR(std::atan2(top.dir.y, -top.dir.z), 3.14159265f / 4.0f, 2e-3f);
}

}  // namespace
}  // namespace lsb
