// core/aabb.h: the axis-aligned box: empty until extended, its extent, centre and diagonal,
// and closed (inclusive) containment and overlap.
#include <gtest/gtest.h>

#include "core/aabb.h"

namespace lsb {
namespace {

TEST(Aabb, IsEmptyUntilExtendedAndThenHoldsWhatItWasExtendedBy) {
    Aabb b;
    EXPECT_TRUE(b.is_empty());
    EXPECT_TRUE(Aabb::empty().is_empty());
    EXPECT_EQ(b.diagonal(), 0.0f);
    b.extend(Vec3(1, 2, 3));
    EXPECT_FALSE(b.is_empty()) << "a point is a box";
    EXPECT_EQ(b.extent(), Vec3(0));
    b.extend(Vec3(-1, 4, 3));
    EXPECT_EQ(b.lo, Vec3(-1, 2, 3));
    EXPECT_EQ(b.hi, Vec3(1, 4, 3));
    EXPECT_EQ(b.center(), Vec3(0, 3, 3));
    EXPECT_EQ(b.extent(), Vec3(2, 2, 0));
    Aabb other{Vec3(0, 0, 0), Vec3(0, 3, 4)};
    b.extend(other);
    EXPECT_EQ(b.lo, Vec3(-1, 0, 0));
    EXPECT_EQ(b.hi, Vec3(1, 4, 4));
    b.extend(Aabb::empty());
    EXPECT_EQ(b.hi, Vec3(1, 4, 4)) << "an empty box adds nothing";
    EXPECT_FLOAT_EQ(Aabb({Vec3(0), Vec3(3, 4, 12)}).diagonal(), 13.0f);
}

TEST(Aabb, ContainsAndOverlapsAreInclusive) {
    const Aabb b{Vec3(0), Vec3(1)};
    EXPECT_TRUE(b.contains(Vec3(0.5f)));
    EXPECT_TRUE(b.contains(Vec3(1, 0, 1))) << "the corners are inside";
    EXPECT_FALSE(b.contains(Vec3(1.0001f, 0.5f, 0.5f)));
    EXPECT_TRUE(b.overlaps({Vec3(1), Vec3(2)})) << "boxes touching at a corner overlap";
    EXPECT_TRUE(b.overlaps({Vec3(0.2f), Vec3(0.3f)}));
    EXPECT_FALSE(b.overlaps({Vec3(0, 0, 1.5f), Vec3(1, 1, 2)}));
    EXPECT_FALSE(b.overlaps(Aabb::empty()));
}

}  // namespace
}  // namespace lsb
