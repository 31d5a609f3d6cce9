// core/budget.h: the one message of a build refused over the memory budget, and the capacity
// a structure that grows in place gives back.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/budget.h"

namespace lsb {
namespace {

TEST(Budget, OverBudgetNamesTheStructureTheEstimateItsPartsAndTheBudget) {
    const std::string m = over_budget("linespace:N=8", 3ull << 20, "atlas 2.00 MiB", 100000).what();
    EXPECT_EQ(m, "structure 'linespace:N=8' needs at least 3.00 MiB (atlas 2.00 MiB) but the memory budget is "
                 "97.7 KiB (100000 bytes)");
    EXPECT_EQ(std::string(over_budget("grid", 2048, "", 1000).what()),
              "structure 'grid' needs at least 2.00 KiB but the memory budget is 1000 bytes");
}

TEST(Budget, TrimCapacityGivesBackMoreThanAQuarterOverTheSize) {
    std::vector<int> v(100);
    v.reserve(125);
    const std::size_t within = v.capacity();
    trim_capacity(v);
    EXPECT_EQ(v.capacity(), within) << "a quarter over is kept";
    v.reserve(1000);
    trim_capacity(v);
    EXPECT_LT(v.capacity(), 125u);
    EXPECT_EQ(v.size(), 100u);
}

}  // namespace
}  // namespace lsb
