"""The report's cost-model section (scripts/lsb/explain.py) on a made-up explain.csv whose
numbers are known: ray-weighted kinds, the perfect-skip bound T / (T - saved), the model's
errors, and the line space found beside the N-tree of its N and d."""
import csv
import os
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from lsb import explain  # noqa: E402

COLUMNS = (["scene", "structure", "params", "batch", "view", "rays", "measured_ns", "predicted_ns"]
           + ["ns_" + p for p in explain.PARTS] + ["skip_bound_ns", "rest_bound_ns"])


def row(structure, params, batch, rays, measured, cell, walk, lookup=0.0, skip="", rest=""):
    r = dict.fromkeys(COLUMNS, "0")
    r.update(scene="bunny", structure=structure, params=params, batch=batch, view="0", rays=str(rays),
             measured_ns=str(measured), predicted_ns=str(cell + walk + lookup), ns_cell=str(cell),
             ns_walk=str(walk), ns_lookup=str(lookup), skip_bound_ns=str(skip), rest_bound_ns=str(rest))
    return r


class Source:
    def __init__(self, folder):
        self.folder, self.name = folder, os.path.basename(folder)


class ExplainSection(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        rows = [row("ntree", "N=9,d=3", "bounce1", 100, 100.0, 60.0, 40.0, skip=20.0, rest=50.0),
                row("ntree", "N=9,d=3", "bounce2", 300, 200.0, 120.0, 80.0, skip=20.0, rest=50.0),
                row("linespace", "N=9,d=3", "bounce1", 100, 110.0, 50.0, 40.0, lookup=10.0),
                row("linespace", "N=9,d=3", "bounce2", 300, 210.0, 100.0, 80.0, lookup=10.0),
                row("linespace", "N=9,d=3,mode=table", "bounce1", 100, 90.0, 40.0, 40.0, lookup=5.0)]
        with open(os.path.join(self.dir.name, "explain.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, COLUMNS)
            w.writeheader()
            w.writerows(rows)
        self.an = type("An", (), {"sources": [], "explain_folders": [self.dir.name]})()

    def tearDown(self):
        self.dir.cleanup()

    def test_kinds_are_ray_weighted_and_the_bound_is_time_over_time_left(self):
        cs = explain.cells(explain.read_explained(self.an))
        tree = cs[("bunny", "ntree", "N=9,d=3", "bounce")]
        self.assertAlmostEqual(tree.ns("measured_ns"), (100 * 100 + 300 * 200) / 400)  # 175
        self.assertAlmostEqual(explain.bound(tree, "skip_bound_ns"), 175 / (175 - 20))
        self.assertAlmostEqual(explain.bound(tree, "rest_bound_ns"), 175 / (175 - 50))

    def test_the_paper_line_space_is_the_one_without_mode_or_share(self):
        cs = explain.cells(explain.read_explained(self.an))
        self.assertEqual(len(explain.gain_rows(cs, frame_only=True)), 1)
        rows = explain.gain_rows(cs)
        bounce = next(r for r in rows if r[1] == "bounce")
        self.assertEqual(bounce[-4], "10.0")
        self.assertEqual(bounce[-3], "%.1f" % ((100 * 100 + 300 * 200) / 400 - (100 * 90 + 300 * 180) / 400))
        self.assertEqual(bounce[-1], "%.3f" % (175 / 185))

    def test_ratio_agreement_pairs_each_line_space_with_its_tree(self):
        # bounce1: model 100/100 = 1.0 against 100/110; bounce2: 200/190 against 200/210; table: 100/85 vs 100/90.
        self.assertEqual(explain.ratio_agreement(explain.read_explained(self.an)), (0, 3))

    def test_errors_per_scene(self):
        n, median, worst, within = explain.model_errors(explain.read_explained(self.an))[("bunny", "ntree, linespace")]
        self.assertEqual(n, 5)
        self.assertAlmostEqual(worst, 190 / 210 - 1)
        self.assertEqual(within, 5)

    def test_without_an_explain_csv_the_section_says_so(self):
        empty = type("An", (), {"sources": [Source(tempfile.gettempdir() + "/no-such-folder")]})()
        self.assertEqual(explain.read_explained(type("An", (), {"sources": [Source(self.dir.name)]})()),
                         explain.read_explained(self.an), "a source folder's own explain.csv is read too")
        self.assertIn("No `explain.csv`", "".join(explain.explain_section(empty, None)))
        self.assertEqual(explain.gain_summary(empty), [])
        self.assertEqual(len(explain.gain_summary(self.an)), 1)
        section = "".join(explain.explain_section(self.an, None))
        self.assertIn("largest 0.946", section)
        self.assertIn("0 of 1 (scene, parameters) reach 1.17", section)



class ColdRows(unittest.TestCase):
    """Cold rows (explain.csv's cache column) are kept apart from the warm rows of the same
    structure, paired with cold rows only, and compared with the warm ones in a table."""

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        warm = [row("ntree", "N=8,d=2", "primary", 100, 100.0, 60.0, 40.0),
                row("linespace", "N=8,d=2", "primary", 100, 100.0, 50.0, 40.0, lookup=10.0)]
        cold = [dict(row("ntree", "N=8,d=2", "primary", 100, 300.0, 60.0, 40.0), cache="cold"),
                dict(row("linespace", "N=8,d=2", "primary", 100, 250.0, 50.0, 40.0, lookup=10.0), cache="cold")]
        with open(os.path.join(self.dir.name, "explain.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, COLUMNS + ["cache"])
            w.writeheader()
            w.writerows([dict(r, cache="warm") for r in warm] + cold)
        self.an = type("An", (), {"sources": [], "explain_folders": [self.dir.name]})()

    def tearDown(self):
        self.dir.cleanup()

    def test_cold_rows_are_a_scene_of_their_own_and_pair_with_cold_rows(self):
        cs = explain.cells(explain.read_explained(self.an))
        self.assertAlmostEqual(cs[("bunny", "ntree", "N=8,d=2", "frame")].ns("measured_ns"), 100.0)
        self.assertAlmostEqual(cs[("bunny (cold)", "ntree", "N=8,d=2", "frame")].ns("measured_ns"), 300.0)
        self.assertEqual(explain.ratio_agreement(explain.read_explained(self.an)), (1, 2))  # warm 1.0 vs 1.0; cold 1.0 vs 1.2

    def test_the_cache_table_puts_warm_beside_cold(self):
        md = explain.cache_section(explain.cells(explain.read_explained(self.an)))
        self.assertEqual(len(md), 2)
        line = next(l for l in md[1].splitlines() if l.startswith("| bunny N=8,d=2"))
        cells = [c.strip() for c in line.strip("|").split("|")]
        self.assertEqual(cells[1:6], ["100", "300", "3.00", "1.000", "1.200"])


if __name__ == "__main__":
    unittest.main()
