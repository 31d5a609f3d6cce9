"""Paired ratios (scripts/lsb/paired.py, HARNESS.md "Paired ratios") and the three-way verdicts
built on them (scripts/lsb/decide.py, scripts/lsb/verdicts.py): the order-statistic ranks, made-up timing streams of
known ratio with drift, outliers and a neighbour's burst, whose intervals must hold the truth
about 95 % of the time, and verdicts that never call "does not hold" when the truth meets the
claim."""
import math
import os
import random
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from lsb import decide, verdicts  # noqa: E402
from lsb.paired import median_interval_ranks, paired_ratio, parse_rounds  # noqa: E402
from lsb.results import FrameTime, StructureRun, time_ratio  # noqa: E402


def stream(rng, truth, rounds, burst=True):
    """Per-round seconds of A and B, T_A / T_B = truth at the median: a drift both share, jitter
    of 4 %, 5 % outliers that slow one of them 2.5x, and in half the streams a neighbour's burst
    (1.8x, three rounds) on both."""
    at = rng.randrange(rounds) if burst and rng.random() < 0.5 else -10
    a, b = [], []
    for k in range(rounds):
        shared = (1 + 0.3 * k / rounds) * (1.8 if at <= k < at + 3 else 1.0)
        a.append(truth * shared * (2.5 if rng.random() < 0.05 else 1) * math.exp(rng.gauss(0, 0.04)))
        b.append(shared * (2.5 if rng.random() < 0.05 else 1) * math.exp(rng.gauss(0, 0.04)))
    return a, b


def frame(seconds, group="g1"):
    return FrameTime(sum(seconds) / len(seconds), None, None, ("0",), (tuple(seconds),), (group,))


class Ranks(unittest.TestCase):
    def test_the_same_ranks_as_the_cpp_twin(self):
        for n in range(1, 6):
            self.assertIsNone(median_interval_ranks(n))
        self.assertEqual(median_interval_ranks(6), (1, 6))
        self.assertEqual(median_interval_ranks(9), (2, 8))
        self.assertEqual(median_interval_ranks(20), (6, 15))
        self.assertEqual(median_interval_ranks(100), (40, 61))

    def test_median_interval_and_rounds_needed(self):
        p = paired_ratio([2, 4, 6, 8, 10, 12, 14, 16, 18], [1, 2, 3, 4, 5, 6, 7, 8, 9])
        self.assertEqual((p.value, p.low, p.high, p.rounds), (2.0, 2.0, 2.0, 9))
        self.assertEqual(p.rounds_needed(0.03), 6, "no spread: the fewest rounds with an interval")
        q = paired_ratio([1, 2, 3, 4], [1, 1, 1, 1, 1])
        self.assertEqual((q.value, q.low, q.rounds), (2.5, None, 4))
        self.assertIsNone(q.half_width)
        self.assertIsNone(q.rounds_needed(0.01), "1..4 apart: no number of rounds gives ±1 %")
        j = paired_ratio([1.0, 1.05, 0.95, 1.02, 0.98, 1.01, 0.99], [1.0] * 7)
        self.assertGreater(j.rounds_needed(0.01), j.rounds_needed(0.03))
        self.assertGreater(j.rounds_needed(0.03), j.rounds, "±5 % seen: ±3 % takes more rounds than these")
        self.assertIsNone(paired_ratio([], []))
        a = [0.83, 0.95, 0.959, 0.959, 0.98, 1.006]  # the C++ twin's case: 6 rounds, the interval is min..max
        up, down = paired_ratio(a, [1.0] * 6), paired_ratio([1.0] * 6, a)
        self.assertAlmostEqual(up.half_width, 0.959 / 0.83 - 1)
        self.assertAlmostEqual(down.half_width, up.half_width, "the same whichever side is on top")
        self.assertEqual(parse_rounds("9.37;4.84;10.06"), [9.37, 4.84, 10.06])
        self.assertEqual(parse_rounds(""), [])


class Coverage(unittest.TestCase):
    def test_intervals_hold_the_true_ratio_about_95_percent(self):
        rng = random.Random(20161)
        for rounds in (6, 9, 15, 30):
            held = 0
            for _ in range(3000):
                p = time_ratio(*(frame(s) for s in stream(rng, 1.22, rounds)))
                self.assertTrue(p.decides)
                held += p.low <= 1.22 <= p.high
            self.assertGreaterEqual(held / 3000, 0.93, "%d rounds" % rounds)

    def test_the_old_extremes_are_not_paired_and_other_groups_do_not_pair(self):
        a = FrameTime(1.0, 0.9, 1.2, ("0",))
        b = FrameTime(1.1, 1.0, 1.3, ("0",))
        r = time_ratio(a, b)
        self.assertFalse(r.decides)
        self.assertTrue(r.within_noise)
        self.assertFalse(time_ratio(frame([1] * 9, "g1"), frame([1] * 9, "g2")).decides)


class ThreeWayVerdicts(unittest.TestCase):
    def test_never_does_not_hold_when_the_truth_meets_the_claim(self):
        # The claim (b): T_ntree / T_LS >= 1.17. Above it by the noise, never refuted; exactly at
        # it, a 95 % interval lies wholly below it at most 2.5 % of the time (one side).
        rng = random.Random(7)
        for truth, most in ((1.17, 0.035), (1.22, 0.0), (1.39, 0.0)):
            refuted = sum(decide.outcome_of(time_ratio(*(frame(s) for s in stream(rng, truth, 9))), 1.17) == "slower"
                          for _ in range(2000))
            self.assertLessEqual(refuted / 2000, most, "refuted at a true %.2f" % truth)

    def test_a_true_loss_is_refuted_and_a_tie_is_not_decided(self):
        rng = random.Random(11)
        loss = [decide.outcome_of(time_ratio(*(frame(s) for s in stream(rng, 0.8, 15, False))), 1.17)
                for _ in range(200)]
        self.assertGreater(loss.count("slower") / len(loss), 0.95, "0.8 against 1.17 at 4 % noise decides")
        tie = time_ratio(*(frame(s) for s in stream(rng, 1.0, 9, False)))
        self.assertEqual(decide.outcome_of(tie), "within noise")
        self.assertIn("rounds", decide.rounds_to_decide(tie))
        few = time_ratio(frame([1.0] * 3), frame([1.1] * 3))
        self.assertEqual(decide.outcome_of(few), "not decided")
        self.assertIn("~6 rounds", decide.rounds_to_decide(few))
        two = time_ratio(frame([1.0] * 2), frame([1.1] * 2))
        self.assertIn("needs 6", decide.rounds_to_decide(two))

    def test_combine_is_three_way(self):
        U = decide.UNDECIDED
        self.assertEqual(decide.combine(True, True), decide.HOLDS)
        self.assertEqual(decide.combine(True, U), decide.NOT_DECIDED)
        self.assertEqual(decide.combine(U, None), decide.NOT_DECIDED)
        self.assertEqual(decide.combine(False, U), decide.NOT_DECIDED)
        self.assertEqual(decide.combine(U, False), decide.DOES_NOT_HOLD)
        self.assertEqual(decide.combine(False, True), decide.FAITHFUL_ONLY)
        self.assertEqual(decide.combine(None, None), decide.NOT_MEASURED)
        self.assertEqual(decide.judge([True, U, None]), U)
        self.assertIs(decide.judge([True, U, False]), False)


class CounterOpinion(unittest.TestCase):
    def test_counters_predict_a_ratio_at_unit_costs(self):
        def run(structure, visits, tests, lookups=""):
            s = StructureRun(structure, "N=9,d=3")
            s.add({"scene": "bunny", "structure": structure, "params": "N=9,d=3", "batch": "primary", "view": "0",
                   "rays": "100", "untraceable": "0", "mrays_per_s": "1", "node_visits_per_ray": str(visits),
                   "prim_tests_per_ray": str(tests), "ls_lookups_per_ray": str(lookups), "memory_bytes": "1",
                   "build_s": "1"})
            return s
        self.assertAlmostEqual(verdicts.counter_ratio(run("ntree", 30, 50), run("linespace", 20, 50, 10)), 1.0)
        self.assertAlmostEqual(verdicts.counter_ratio(run("ntree", 40, 50), run("linespace", 20, 50, 5)), 90 / 75)
        self.assertIsNone(verdicts.counter_ratio(run("embree", "", ""), run("linespace", 20, 50, 5)))
        self.assertIsNone(verdicts.counter_ratio(None, run("linespace", 20, 50, 5)))


class RowsPairRoundByRound(unittest.TestCase):
    def test_a_structure_run_pairs_its_rounds_within_a_timing_group(self):
        def run(structure, rates, group="2026-12-17T00:00:00Z#1"):
            s = StructureRun(structure, "N=9,d=3")
            for batch, rs in rates.items():
                s.add({"scene": "bunny", "structure": structure, "params": "N=9,d=3", "batch": batch, "view": "0",
                       "rays": "1000000", "untraceable": "0", "mrays_per_s": str(sum(rs) / len(rs)),
                       "round_mrays_per_s": ";".join(map(str, rs)), "timing_group": group, "memory_bytes": "1",
                       "build_s": "1"})
            return s
        nt = run("ntree", {"primary": [1, 2, 1, 2, 1, 2], "shadow": [2, 4, 2, 4, 2, 4]})
        ls = run("linespace", {"primary": [2, 4, 2, 4, 2, 4], "shadow": [4, 8, 4, 8, 4, 8]})
        r = time_ratio(nt.frame_time(), ls.frame_time())
        self.assertTrue(r.decides)
        self.assertAlmostEqual(r.value, 2.0)  # every round: the line space twice as fast
        self.assertAlmostEqual(r.paired.half_width, 0.0)
        other = run("linespace", {"primary": [2] * 6, "shadow": [4] * 6}, group="another#2")
        self.assertFalse(time_ratio(nt.frame_time(), other.frame_time()).decides)


if __name__ == "__main__":
    unittest.main()
