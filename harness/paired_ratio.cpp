#include "harness/paired_ratio.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lsb {

std::optional<std::pair<int, int>> median_interval_ranks(int n, double confidence) {
    if (n < 1) return std::nullopt;
    const double tail = (1 - confidence) / 2;
    // P(B < k) for B ~ Binomial(n, 1/2), summed term by term in logs (n up to a few thousand).
    double below = 0;
    int k = 0;
    for (int j = 0; j < n; ++j) {
        const double term = std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) -
                                     n * std::log(2.0));
        if (below + term > tail) break;
        below += term;
        k = j + 1;  // P(B < j + 1) <= tail
    }
    if (k < 1 || 2 * k > n + 1) return std::nullopt;
    return std::make_pair(k, n + 1 - k);
}

std::optional<double> RatioInterval::half_width() const {
    if (!low || !high || !(median > 0)) return std::nullopt;
    return std::max(*high / median, median / *low) - 1;
}

RatioInterval paired_ratio(const std::vector<double>& a, const std::vector<double>& b, double confidence) {
    const std::size_t n = std::min(a.size(), b.size());
    if (n == 0) throw std::invalid_argument("paired_ratio: no rounds");
    std::vector<double> r(n);
    for (std::size_t k = 0; k < n; ++k) {
        if (!(a[k] > 0) || !(b[k] > 0)) throw std::invalid_argument("paired_ratio: a sample <= 0");
        r[k] = a[k] / b[k];
    }
    std::sort(r.begin(), r.end());
    RatioInterval out;
    out.rounds = int(n);
    out.median = n % 2 ? r[n / 2] : 0.5 * (r[n / 2 - 1] + r[n / 2]);
    if (const auto ranks = median_interval_ranks(int(n), confidence)) {
        out.low = r[std::size_t(ranks->first - 1)];
        out.high = r[std::size_t(ranks->second - 1)];
    }
    return out;
}

}  // namespace lsb
