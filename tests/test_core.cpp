#include <gtest/gtest.h>
#include "harness/core/primitive.h"
TEST(Core, Builds) { lsb::Scene s; s.finalize(); EXPECT_EQ(s.prim_count(), 0u); }
