#pragma once
/// Paired ratios of rows timed in the same rounds (HARNESS.md, "Paired ratios"): the median of
/// the per-round ratios and its distribution-free 95 % interval, the order statistics of ranks
/// k and n + 1 - k of the n ratios. scripts/lsb/paired.py computes the same for the report.
#include <optional>
#include <utility>
#include <vector>

namespace lsb {

/// The confidence of every interval lsbench reports.
inline constexpr double kConfidence = 0.95;

/// Ranks (1-based) k and n + 1 - k of the smallest order-statistic interval of the median of n
/// samples that covers it with at least `confidence`: k is the largest with
/// P(Binomial(n, 1/2) < k) <= (1 - confidence) / 2. Empty for n < 6 at 95 %: none exists.
std::optional<std::pair<int, int>> median_interval_ranks(int n, double confidence = kConfidence);

/// The median of a / b over paired samples and its interval (empty low and high when the
/// rounds are too few for one).
struct RatioInterval {
    double median = 0;
    std::optional<double> low, high;
    int rounds = 0;
    /// The interval's larger distance from the median as a factor, max(high / median, median /
    /// low) - 1 (0.03: within ±3 %), the same for a / b and b / a; empty without an interval.
    std::optional<double> half_width() const;
};

/// The paired ratio a[k] / b[k] over the rounds both have (the shorter length). Throws
/// std::invalid_argument for an empty input or a sample <= 0.
RatioInterval paired_ratio(const std::vector<double>& a, const std::vector<double>& b,
                           double confidence = kConfidence);

}  // namespace lsb
