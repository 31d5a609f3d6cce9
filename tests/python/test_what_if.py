"""lsb.what_if: the skeptic's question from `lsbench explain --what-if` CSVs: ray-weighted per
scene, the plain and the what-if bound of a perfect skip, and the README's sentence."""
import csv
import os
import shutil
import sys
import tempfile
import unittest
from types import SimpleNamespace

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from lsb import what_if  # noqa: E402

HEADER = ["scene", "structure", "params", "batch", "rays", "measured_ns", "predicted_ns", "skip_bound_ns", "cache",
          "what_if", "what_if_predicted_ns", "what_if_time_ns", "what_if_skip_bound_ns"]


def analysis():
    """The least of an Analysis the module reads: the Table 1 scenes and the paper's parameters."""
    entry = SimpleNamespace(scene="bunny", paper=SimpleNamespace(params={"ntree": "N=9,d=3"}))
    return SimpleNamespace(t1=[entry])


class WhatIf(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="lsb_what_if_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def write(self, rows):
        path = os.path.join(self.dir, "w.csv")
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(HEADER)
            w.writerows(rows)
        return path

    def test_ray_weighted_bounds_and_ratios(self):
        arg = "leaf=0.5,exact=0.5"
        path = self.write([
            ["bunny", "ntree", "N=9,d=3", "primary", 300, 100, 100, 20, "warm", arg, 80, 80, 20],
            ["bunny", "ntree", "N=9,d=3", "shadow", 100, 200, 200, 20, "warm", arg, 150, 150, 20],
            ["bunny", "ntree", "N=9,d=3", "shadow", 100, 999, 999, 0, "cold", arg, 999, 999, 0],  # cold: left out
            ["bunny", "linespace", "N=9,d=3", "primary", 300, 110, 110, "", "warm", arg, 90, 90, ""],
            ["bunny", "linespace", "N=9,d=3", "shadow", 100, 210, 210, "", "warm", arg, 160, 160, ""]])
        (row,) = what_if.summary_rows(analysis(), [path])
        scene, params, got_arg, bound, bound_w, ratio, ratio_w = row
        self.assertEqual((scene, params, got_arg), ("bunny", "N=9,d=3", arg))
        self.assertAlmostEqual(bound, 125 / (125 - 20))           # (300*100 + 100*200) / 400 = 125 ns
        self.assertAlmostEqual(bound_w, 97.5 / (97.5 - 20))       # (300*80 + 100*150) / 400
        self.assertAlmostEqual(ratio, 125 / 135)
        self.assertAlmostEqual(ratio_w, 97.5 / 107.5)
        (line,) = what_if.what_if_lines(analysis(), [path])
        self.assertTrue(line.startswith("Leaves 2× cheaper: a perfect node skip would give at most 1.26× (now 1.19×)"),
                        line)

    def test_describe(self):
        self.assertEqual(what_if.describe("cell=0.5,walk=0.5"), "The walk 2× cheaper")
        self.assertEqual(what_if.describe("leaf=0.25"), "Leaves 4× cheaper")
        self.assertEqual(what_if.describe("leaf=0.5,cell=0.5"), "`leaf=0.5,cell=0.5`")
        self.assertEqual(what_if.describe("leaf=2"), "`leaf=2`")

    def test_a_plain_explain_csv_is_refused(self):
        path = os.path.join(self.dir, "plain.csv")
        with open(path, "w") as f:
            f.write("scene,structure,params,batch,rays\nbunny,ntree,N=9,d=3,primary,1\n")
        with self.assertRaises(ValueError):
            what_if.read_what_if(path)

    def test_the_measured_line_of_a_what_if_check(self):
        folder = os.path.join(self.dir, "what-if-check")
        os.makedirs(folder)
        path = os.path.join(folder, "check.csv")
        with open(path, "w") as f:
            f.write("# what_if=block=0.08,exact=1.7\n"
                    "scene,params,batch,view,old_measured,new_measured,new_low,new_high,model_old,what_if,model_new\n"
                    "bunny,\"N=9,d=3\",primary,0,1.0030,1.0440,1.0150,1.0560,1.0160,0.9400,0.9470\n"
                    "bunny,\"N=9,d=3\",random,0,0.8610,0.8590,0.8320,0.8900,0.9460,0.9090,0.9100\n"
                    "sponza,\"N=10,d=3\",ao,0,0.9880,0.9870,0.9550,0.9990,0.9990,1.0010,1.0040\n")
        line = what_if.check_line(path, self.dir)
        # block 0.08: 12.5x, written 12x; the line space 0.86-1.04 measured, 0.86-1.00 before;
        # within 0.05: random (+0.05 exactly) and ao, not primary (-0.104).
        self.assertEqual(line, "Measured, not modelled ([what-if-check/](what-if-check/): the same rows and counts, two "
                               "builds): with the leaf blocks pre-tested 12× cheaper the paper's line space ran "
                               "at 0.86-1.04× (0.86-1.00× with the dear leaves); the what-if predicted it within "
                               "±0.05 on 2 of 3 rows.")
        self.assertIsNone(what_if.check_line(None, self.dir))


if __name__ == "__main__":
    unittest.main()
