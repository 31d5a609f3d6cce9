// core/splitmix.h: splitmix64 gives the reference sequence (so generated scenes and workloads
// are the same on every platform), and below/between stay in their ranges and reach both ends.
#include <gtest/gtest.h>

#include <cstdint>

#include "core/splitmix.h"

namespace lsb {
namespace {

TEST(SplitMix64, GivesTheReferenceSequence) {
    // Vigna's splitmix64.c from state 0 and from state 1234567.
    SplitMix64 zero(0);
    EXPECT_EQ(zero.next(), 0xe220a8397b1dcdafull);
    EXPECT_EQ(zero.next(), 0x6e789e6aa1b965f4ull);
    EXPECT_EQ(zero.next(), 0x06c45d188009454full);
    SplitMix64 seeded(1234567);
    EXPECT_EQ(seeded.next(), 6457827717110365317ull);
    EXPECT_EQ(seeded.next(), 3203168211198807973ull);
}

TEST(SplitMix64, BelowAndBetweenStayInRangeAndReachBothEnds) {
    SplitMix64 rng(7);
    bool low = false, high = false;
    for (int i = 0; i < 10000; ++i) {
        const std::int64_t b = rng.below(10);
        ASSERT_GE(b, 0);
        ASSERT_LT(b, 10);
        const std::int64_t v = rng.between(-3, 3);
        ASSERT_GE(v, -3);
        ASSERT_LE(v, 3);
        low = low || v == -3;
        high = high || v == 3;
    }
    EXPECT_TRUE(low && high);
    EXPECT_EQ(SplitMix64(5).below(1), 0);
}

}  // namespace
}  // namespace lsb
