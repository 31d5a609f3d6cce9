"""lsb.what_if_check: the what-if held to a measured change: factors from two calibrations, counts
that must agree, T_ntree / T_LS measured in paired rounds and predicted, and the report's counts."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from lsb import what_if_check as wic  # noqa: E402
from lsb.paired import paired_ratio  # noqa: E402


def row(structure, params, batch="primary", rounds="2;2;2", **counts):
    r = {"scene": "bunny", "structure": structure, "params": params, "batch": batch, "view": "0",
         "round_mrays_per_s": rounds}
    r.update({c: "1.5" for c in wic.COUNTS})
    r.update({k: str(v) for k, v in counts.items()})
    return r


class Factors(unittest.TestCase):
    def test_new_over_old_and_the_parts_old_put_at_zero(self):
        fs, unpriced = wic.factors({"block": 40.0, "exact": 10.0, "walk": 0.0}, {"block": 5.0, "exact": 14.0, "walk": 9.0})
        self.assertAlmostEqual(fs["block"], 0.125)
        self.assertAlmostEqual(fs["exact"], 1.4)
        self.assertNotIn("walk", fs)
        self.assertIn("walk", unpriced)
        self.assertIn("lookup", unpriced)  # absent from both: no factor

    def test_the_argument_explain_reads(self):
        self.assertEqual(wic.what_if_arg({"block": 0.125, "exact": 1.4}), "block=0.125,exact=1.4")


class Counts(unittest.TestCase):
    def test_equal_counts_give_no_difference(self):
        old = [row("ntree", "N=9,d=3"), row("linespace", "N=9,d=3")]
        new = [row("ntree", "N=9,d=3", rounds="3;3;3"), row("linespace", "N=9,d=3", rounds="1;1;1")]
        self.assertEqual(wic.count_differences(old, new), [])

    def test_counts_per_level_and_rounding_in_the_last_digit(self):
        self.assertTrue(wic.same_count("0.954193;0.976852", "0.954193;0.976852"))
        self.assertTrue(wic.same_count("1.5", "1.5000000000001"))
        self.assertFalse(wic.same_count("0.95;0.97", "0.95;0.98"))
        self.assertFalse(wic.same_count("0.95;0.97", "0.95"))
        self.assertFalse(wic.same_count("", "1.5"))

    def test_a_changed_count_and_a_missing_row_are_named(self):
        old = [row("ntree", "N=9,d=3"), row("linespace", "N=9,d=3")]
        new = [row("ntree", "N=9,d=3", blocks_per_ray=1.6)]
        found = wic.count_differences(old, new)
        self.assertEqual(len(found), 2)
        self.assertIn("blocks_per_ray 1.5 -> 1.6", found[0])
        self.assertIn("linespace N=9,d=3 primary 0: not in NEW", found[1])


class Ratios(unittest.TestCase):
    def test_measured_is_the_line_spaces_rate_over_the_trees_round_by_round(self):
        rows = [row("ntree", "N=9,d=3", rounds="2;4;2"), row("linespace", "N=9,d=3,share=10", rounds="1;1;1"),
                row("embree", "")]
        got = wic.measured_ratio(rows)
        self.assertEqual(list(got), [("bunny", "N=9,d=3", "primary", "0")])
        self.assertEqual(got[("bunny", "N=9,d=3", "primary", "0")].value, paired_ratio([1, 1, 1], [2, 4, 2]).value)

    def test_check_rows_keep_the_keys_every_source_has(self):
        k, other = ("bunny", "N=9,d=3", "primary", "0"), ("bunny", "N=9,d=3", "shadow", "0")
        m = paired_ratio([1.0] * 5, [1.1] * 5)
        rows = wic.check_rows({k: m, other: m}, {k: m}, {k: 0.9, other: 0.9}, {k: 0.95}, {k: 0.92})
        self.assertEqual(rows, [(k, m, m, 0.9, 0.95, 0.92)])

    def test_the_report_counts_rows_within_the_tolerance(self):
        k1, k2 = ("bunny", "N=9,d=3", "primary", "0"), ("bunny", "N=9,d=3", "shadow", "0")
        old, new = paired_ratio([1.0] * 5, [1.0] * 5), paired_ratio([1.0] * 5, [1.1] * 5)  # 1.0 -> 0.909
        rows = [(k1, old, new, 1.0, 0.93, 0.90), (k2, old, new, 1.0, 0.80, 1.00)]
        text, within, total = wic.report(rows, {"block": 0.125}, ["walk"], [], "old", "new")
        self.assertEqual((within, total), (1, 2))
        self.assertIn("**1 of 2**", text)
        self.assertIn("with NEW's own calibration: 1 of 2", text)  # 0.90 is within, 1.00 is not
        self.assertIn("on 2 of 2 rows", text)  # both predicted falls, as measured
        self.assertIn("left at 1): walk", text)


if __name__ == "__main__":
    unittest.main()
