"""lsb.decide: a claim's rows decided together with Holm-Bonferroni over one-sided sign tests, on
made-up per-round ratios whose noise and size we choose."""
import os
import random
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from lsb import decide  # noqa: E402
from lsb.paired import paired_ratio  # noqa: E402
from lsb.results import TimeRatio  # noqa: E402


def ratio_of(ratios):
    """A TimeRatio of made-up per-round ratios (b = 1 every round, a = the ratio)."""
    p = paired_ratio(list(ratios), [1.0] * len(ratios))
    return TimeRatio(p.value, p.low, p.high, p)


def noisy(median, spread, n, seed):
    rng = random.Random(seed)
    return [median * (1 + rng.uniform(-spread, spread)) for _ in range(n)]


class SignTest(unittest.TestCase):
    def test_all_rounds_below_give_one_over_two_to_the_n(self):
        self.assertAlmostEqual(decide.below_p([0.9] * 7), 1 / 128)
        self.assertAlmostEqual(decide.below_p([1.1] * 7), 1.0)
        self.assertAlmostEqual(decide.below_p([0.9] * 6 + [1.1]), 8 / 128)
        self.assertEqual(decide.below_p([]), 1.0)
        self.assertEqual(decide.below_p([1.0, 1.0]), 1.0)  # ties carry no sign

    def test_family_rounds(self):
        self.assertEqual(decide.family_rounds(1), 5)    # 1/32 <= 0.05
        self.assertEqual(decide.family_rounds(16), 9)   # 1/512 <= 0.05/16
        self.assertEqual(decide.family_rounds(32), 10)


class Holm(unittest.TestCase):
    def test_one_row_slower_in_every_round_refutes_alone(self):
        out = decide.family_outcomes([("r", ratio_of(noisy(0.9, 0.02, 7, 1)))])
        self.assertEqual(out, {"r": "slower"})

    def test_seven_rounds_cannot_refute_at_a_family_of_sixteen(self):
        """The same clearly slower rows: each alone is slower beyond its 95 % interval, but with 7
        rounds the smallest p-value, 1/128, is above 0.05 / 16: the family decides nothing."""
        items = [("r%d" % k, ratio_of(noisy(0.9, 0.02, 7, k))) for k in range(16)]
        self.assertTrue(all(r.high < 1 for _, r in items))
        self.assertEqual(set(decide.family_outcomes(items).values()), {"within noise"})
        # With 10 rounds (1/1024 <= 0.05/16) every one of them is slower
        items = [("r%d" % k, ratio_of(noisy(0.9, 0.02, 10, k))) for k in range(16)]
        self.assertEqual(set(decide.family_outcomes(items).values()), {"slower"})

    def test_step_down_stops_at_the_first_row_it_cannot_reject(self):
        items = [("clear", ratio_of([0.9] * 10)), ("mixed", ratio_of([0.9] * 7 + [1.1] * 3)),
                 ("fast", ratio_of(noisy(1.2, 0.02, 10, 3)))]
        out = decide.family_outcomes(items)
        self.assertEqual(out["clear"], "slower")        # 1/1024 <= 0.05/3
        self.assertEqual(out["mixed"], "within noise")  # 176/1024 > 0.05/2
        self.assertEqual(out["fast"], "faster")         # every row faster needs no correction

    def test_a_threshold_other_than_one(self):
        out = decide.family_outcomes([("a", ratio_of([1.1] * 8)), ("b", ratio_of([1.3] * 8))], threshold=1.17)
        self.assertEqual(out, {"a": "slower", "b": "faster"})

    def test_rows_without_rounds_are_not_decided_and_not_counted(self):
        items = [("old", TimeRatio(0.5, None, None)), ("new", ratio_of([0.9] * 6))]
        self.assertEqual(decide.family_outcomes(items), {"old": "not decided", "new": "slower"})

    def test_noise_alone_is_never_slower(self):
        """Rows whose true ratio is 1: over many made-up families, none is called slower more often
        than the family-wise rate allows."""
        wrong = 0
        for family in range(200):
            items = [("r%d" % k, ratio_of(noisy(1.0, 0.05, 9, 1000 * family + k))) for k in range(8)]
            wrong += any(o == "slower" for o in decide.family_outcomes(items).values())
        self.assertLessEqual(wrong, 200 * decide.ALPHA * 1.5)


if __name__ == "__main__":
    unittest.main()
