"""Paired ratios (HARNESS.md, "Paired ratios"): the median of per-round ratios of rows timed in
the same rounds, its distribution-free 95 % interval (order statistics k and n + 1 - k), and how
many rounds an interval of a given width would need at the noise measured. The same rule as
harness/paired_ratio.h. Python 3 standard library only."""
import math
from collections import namedtuple
from statistics import NormalDist

CONFIDENCE = 0.95
MIN_ROUNDS = 6  # the fewest rounds with a 95 % interval of the median


def median_interval_ranks(n, confidence=CONFIDENCE):
    """(k, n + 1 - k), 1-based, k the largest with P(Binomial(n, 1/2) < k) <= (1 - confidence) / 2;
    None when no such k >= 1 exists (n < 6 at 95 %)."""
    tail, below, k = (1 - confidence) / 2, 0.0, 0
    for j in range(n):
        term = math.exp(math.lgamma(n + 1) - math.lgamma(j + 1) - math.lgamma(n - j + 1) - n * math.log(2))
        if below + term > tail:
            break
        below += term
        k = j + 1
    return (k, n + 1 - k) if k >= 1 and 2 * k <= n + 1 else None


def median(values):
    v = sorted(values)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


class PairedRatio(namedtuple("PairedRatio", "value low high rounds ratios")):
    """The median of the per-round ratios `ratios` (value), its 95 % interval (low, high; None
    below 6 rounds) and the number of rounds."""

    @property
    def half_width(self):
        """The interval's larger distance from the median as a factor, max(high / value, value / low)
        - 1 (0.05: ±5 %), the same for a / b and b / a; None without one."""
        if self.low is None or self.high is None or self.value <= 0:
            return None
        return max(self.high / self.value, self.value / self.low) - 1

    def rounds_needed(self, width, most=1000):
        """The fewest rounds (>= 6) whose 95 % interval would be within ±width at the spread of
        these ratios: the order statistics k and n + 1 - k of log ratios of spread sigma lie about
        sigma z(k / (n + 1)) from the median, z the normal quantile; sigma is the MAD's, or what
        the interval seen implies where that is wider. None from fewer than 3 rounds, or when
        not even `most` rounds would do."""
        if len(self.ratios) < 3:
            return None
        logs = [math.log(r) for r in self.ratios]
        mid = median(logs)
        sigma = 1.4826 * median([abs(x - mid) for x in logs])
        if self.half_width is not None:  # the interval seen: outliers widen it beyond the MAD's sigma
            k = median_interval_ranks(self.rounds)[0]
            sigma = max(sigma, math.log(1 + self.half_width) / NormalDist().inv_cdf(1 - k / (self.rounds + 1)))

        def fits(n):
            k = median_interval_ranks(n)[0]
            return sigma * NormalDist().inv_cdf(1 - k / (n + 1)) <= math.log(1 + width)

        if not fits(most):
            return None
        lo, hi = MIN_ROUNDS, most  # fits(hi); the width shrinks with n (nearly monotone)
        while lo < hi:
            mid_n = (lo + hi) // 2
            lo, hi = (lo, mid_n) if fits(mid_n) else (mid_n + 1, hi)
        return lo


def paired_ratio(a, b, confidence=CONFIDENCE):
    """PairedRatio of a[k] / b[k] over the rounds both have; None when there is none or a value
    is not positive."""
    n = min(len(a), len(b))
    if n == 0 or any(x <= 0 for x in a[:n]) or any(x <= 0 for x in b[:n]):
        return None
    ratios = [a[k] / b[k] for k in range(n)]
    s = sorted(ratios)
    ranks = median_interval_ranks(n, confidence)
    low, high = (s[ranks[0] - 1], s[ranks[1] - 1]) if ranks else (None, None)
    return PairedRatio(median(ratios), low, high, n, tuple(ratios))


def parse_rounds(cell):
    """The `round_mrays_per_s` cell, "9.37;4.84;10.06" -> [9.37, 4.84, 10.06]; [] when empty."""
    return [float(x) for x in (cell or "").split(";") if x.strip()]
