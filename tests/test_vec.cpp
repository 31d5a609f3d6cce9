// core/vec.h: the vector arithmetic every structure's geometry is written in, component by
// component, with the tie rule of max_axis (the lower axis).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/vec.h"

namespace lsb {
namespace {

TEST(Vec3, ArithmeticIsComponentWise) {
    const Vec3 a(1, -2, 3), b(4, 5, -6);
    EXPECT_EQ(a + b, Vec3(5, 3, -3));
    EXPECT_EQ(a - b, Vec3(-3, -7, 9));
    EXPECT_EQ(-a, Vec3(-1, 2, -3));
    EXPECT_EQ(a * b, Vec3(4, -10, -18));
    EXPECT_EQ(a * 2.0f, Vec3(2, -4, 6));
    EXPECT_EQ(2.0f * a, a * 2.0f);
    EXPECT_EQ(b / 2.0f, Vec3(2, 2.5f, -3));
    EXPECT_EQ(b / a, Vec3(4, -2.5f, -2));
    EXPECT_EQ(a[0], 1.0f);
    EXPECT_EQ(a[2], 3.0f);
    EXPECT_EQ(Vec3(7), Vec3(7, 7, 7));
}

TEST(Vec3, DotCrossLengthAndNormalize) {
    const Vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    EXPECT_EQ(cross(x, y), z);
    EXPECT_EQ(cross(y, z), x);
    EXPECT_EQ(cross(y, x), -z);
    EXPECT_EQ(dot(Vec3(1, 2, 3), Vec3(4, -5, 6)), 12.0f);
    EXPECT_EQ(length(Vec3(3, 4, 12)), 13.0f);
    const Vec3 n = normalize(Vec3(0, 3, 4));
    EXPECT_FLOAT_EQ(n.y, 0.6f);
    EXPECT_FLOAT_EQ(n.z, 0.8f);
    EXPECT_FLOAT_EQ(length(n), 1.0f);
}

TEST(Vec3, MinMaxAbsComponentsAndTheLargestAxis) {
    const Vec3 a(1, -7, 3), b(2, -8, 0);
    EXPECT_EQ(min(a, b), Vec3(1, -8, 0));
    EXPECT_EQ(max(a, b), Vec3(2, -7, 3));
    EXPECT_EQ(abs(a), Vec3(1, 7, 3));
    EXPECT_EQ(max_component(a), 3.0f);
    EXPECT_EQ(min_component(a), -7.0f);
    EXPECT_EQ(max_axis(Vec3(1, 5, 2)), 1);
    EXPECT_EQ(max_axis(Vec3(1, 2, 5)), 2);
    EXPECT_EQ(max_axis(Vec3(4, 4, 4)), 0) << "ties go to the lower axis";
    EXPECT_EQ(max_axis(Vec3(1, 4, 4)), 1) << "ties go to the lower axis";
    EXPECT_TRUE(is_finite(a));
    EXPECT_FALSE(is_finite(Vec3(0, std::numeric_limits<float>::infinity(), 0)));
    EXPECT_FALSE(is_finite(Vec3(0, 0, std::nanf(""))));
}

}  // namespace
}  // namespace lsb
