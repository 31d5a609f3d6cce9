// Paired ratios (harness/paired_ratio.h): the order-statistic ranks, and intervals over made-up
// timing streams of known ratio with drift, outliers and a neighbour's burst, which must hold
// the true ratio at least about 95 % of the time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "harness/paired_ratio.h"

namespace {

TEST(PairedRatio, RanksAreTheBinomialOrderStatistics) {
    for (int n = 1; n <= 5; ++n) EXPECT_FALSE(lsb::median_interval_ranks(n)) << "no 95 % interval from " << n;
    EXPECT_EQ(lsb::median_interval_ranks(6), std::make_pair(1, 6));
    EXPECT_EQ(lsb::median_interval_ranks(8), std::make_pair(1, 8));
    EXPECT_EQ(lsb::median_interval_ranks(9), std::make_pair(2, 8));
    EXPECT_EQ(lsb::median_interval_ranks(20), std::make_pair(6, 15));
    EXPECT_EQ(lsb::median_interval_ranks(100), std::make_pair(40, 61));
}

TEST(PairedRatio, MedianAndIntervalOfTheRoundRatios) {
    const lsb::RatioInterval r = lsb::paired_ratio({2, 4, 6, 8, 10, 12, 14, 16, 18}, {1, 2, 3, 4, 5, 6, 7, 8, 9});
    EXPECT_DOUBLE_EQ(r.median, 2.0);
    EXPECT_DOUBLE_EQ(*r.low, 2.0);
    EXPECT_DOUBLE_EQ(*r.half_width(), 0.0);
    const lsb::RatioInterval s = lsb::paired_ratio({1, 2, 3, 4}, {1, 1, 1, 1, 1});  // the rounds both have
    EXPECT_EQ(s.rounds, 4);
    EXPECT_DOUBLE_EQ(s.median, 2.5);
    EXPECT_FALSE(s.low) << "4 rounds: no interval";
    EXPECT_FALSE(s.half_width());
    // The half-width is the same whichever side is on top: 0.83..1.006 around 0.959 is ±15.5 %.
    const std::vector<double> a = {0.83, 0.95, 0.959, 0.959, 0.98, 1.006},  // 6 rounds: min..max
                              one(a.size(), 1.0);
    const lsb::RatioInterval up = lsb::paired_ratio(a, one), down = lsb::paired_ratio(one, a);
    EXPECT_NEAR(*up.half_width(), 0.959 / 0.83 - 1, 1e-12);
    EXPECT_NEAR(*down.half_width(), *up.half_width(), 1e-12);
    EXPECT_THROW(lsb::paired_ratio({}, {}), std::invalid_argument);
    EXPECT_THROW(lsb::paired_ratio({1, 0}, {1, 1}), std::invalid_argument);
}

/// A timing stream pair of true ratio `truth` (A's time over B's), with a slow drift shared by
/// both, independent jitter, rare outliers that slow one trace and, in some trials, a
/// neighbour's burst over consecutive rounds that slows both.
struct Stream {
    std::vector<double> a, b;
};
Stream noisy_stream(std::mt19937_64& rng, double truth, int rounds) {
    std::normal_distribution<double> jitter(0, 0.04);
    std::uniform_real_distribution<double> u(0, 1);
    Stream s;
    const int burst_at = u(rng) < 0.5 ? int(u(rng) * rounds) : -10;
    for (int k = 0; k < rounds; ++k) {
        const double drift = 1 + 0.3 * double(k) / rounds;
        const double burst = (k >= burst_at && k < burst_at + 3) ? 1.8 : 1.0;
        const double out_a = u(rng) < 0.05 ? 2.5 : 1.0, out_b = u(rng) < 0.05 ? 2.5 : 1.0;
        s.a.push_back(truth * drift * burst * out_a * std::exp(jitter(rng)));
        s.b.push_back(drift * burst * out_b * std::exp(jitter(rng)));
    }
    return s;
}

TEST(PairedRatio, IntervalsOverNoisyStreamsHoldTheTrueRatio) {
    std::mt19937_64 rng(20161);
    for (const int rounds : {6, 9, 15, 30}) {
        int held = 0;
        const int trials = 4000;
        for (int t = 0; t < trials; ++t) {
            const Stream s = noisy_stream(rng, 1.22, rounds);
            const lsb::RatioInterval r = lsb::paired_ratio(s.a, s.b);
            ASSERT_TRUE(r.low && r.high);
            held += *r.low <= 1.22 && 1.22 <= *r.high;
        }
        // The interval's coverage is >= 95 % for a symmetric noise around the true median; the
        // outliers skew it a little. 93 % leaves room for 4000 trials' sampling error (±0.7 %).
        EXPECT_GE(double(held) / trials, 0.93) << rounds << " rounds";
    }
}

TEST(PairedRatio, PairingRemovesTheSharedDrift) {
    // A drift of 2x over the run is invisible to the paired ratio.
    std::vector<double> a, b;
    for (int k = 0; k < 9; ++k) {
        a.push_back(1.1 * (1 + k / 8.0));
        b.push_back(1 + k / 8.0);
    }
    const lsb::RatioInterval r = lsb::paired_ratio(a, b);
    EXPECT_NEAR(r.median, 1.1, 1e-12);
    EXPECT_LT(*r.half_width(), 1e-12);
}

}  // namespace
