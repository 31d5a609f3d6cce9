// core/scene.h: finalize refuses bad indices and NaN, and primitive ids put triangles first.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "core/scene.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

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

}  // namespace
}  // namespace lsb
