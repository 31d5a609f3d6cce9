"""`scripts/lsb skip-table` (lsb/table_commands.py, lsb/skips.py): the paired ratios of each empty-
space skip over the plain N-tree of the same parameters, on a synthetic sweep whose per-round
rates are chosen so the ratios are known."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "scripts"))
from lsb import skips  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = [os.path.join(ROOT, "scripts", "lsb"), "skip-table"]
COLUMNS = ("scene", "structure", "params", "batch", "view", "threads", "rays", "round_mrays_per_s", "memory_bytes",
           "node_visits_per_ray", "jumps_per_ray", "status", "git_sha", "cache")


def rows():
    """bunny, 6 rounds: Embree 4 Mrays/s, the N-tree 1, expansion 2 on primary and 1 on shadow,
    the line space 0.5 everywhere; 1000 rays per batch."""
    rates = {("embree", ""): (4, 4), ("ntree", "N=8,d=3"): (1, 1), ("ntree", "N=8,d=3,expand=1"): (2, 1),
             ("linespace", "N=8,d=3"): (0.5, 0.5)}
    out = []
    for (structure, params), (primary, shadow) in rates.items():
        for batch, rate in (("primary", primary), ("shadow", shadow)):
            # Rounds that wobble together (a shared machine): the paired ratio stays exact.
            rounds = ";".join(str(rate * f) for f in (1.0, 0.9, 1.1, 0.8, 1.0, 0.95))
            out.append(dict(scene="bunny", structure=structure, params=params, batch=batch, view="0", threads="1",
                            rays="1000", round_mrays_per_s=rounds, memory_bytes="2000000" if "expand" in params else "1000000",
                            node_visits_per_ray="10", jumps_per_ray="2.5" if "expand" in params else "", status="ok",
                            git_sha="abc", cache="warm"))
    return out


class SkipTable(unittest.TestCase):
    def test_ratios_are_the_paired_ones(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "results.csv"), "w", newline="") as f:
                w = csv.DictWriter(f, COLUMNS)
                w.writeheader()
                w.writerows(rows())
            out = subprocess.run([sys.executable, *SCRIPT, d], capture_output=True, text=True, check=True).stdout
        # Expansion: twice as fast on primary, the same on shadow; the frame (1 ms + 1 ms against
        # 0.5 ms + 1 ms at the first round's rates) 1.333x.
        self.assertIn("| expansion | 1.333 [1.333, 1.333] | 2.000 [2.000, 2.000] | 1.000 [1.000, 1.000] |", out)
        self.assertIn("| line space | 0.500 [0.500, 0.500] |", out)
        self.assertNotIn("shaft table", out, "a skip the sweep did not run has no row")
        # Embree's share of speed: its 0.5 ms frame over the N-tree's 2 ms and the expanded tree's 1.5 ms.
        self.assertIn("| N-tree | 0.250 [0.250, 0.250] | 1.000 |", out)
        self.assertIn("| expansion | 0.333 [0.333, 0.333] | 2.000 | 10 | 2.5 |", out)

    def test_the_report_section_is_there_only_with_an_expanded_row(self):
        # The same tables as the script's, one heading level down; none without expansion.
        tables = skips.skip_tables(rows(), heading="###")
        self.assertEqual(len(tables), 1)
        self.assertTrue(tables[0].startswith("### bunny (N-tree N=8,d=3)"), tables[0][:40])
        self.assertTrue(skips.has_expansion(rows()))
        self.assertFalse(skips.has_expansion([r for r in rows() if "expand" not in r["params"]]))


if __name__ == "__main__":
    unittest.main()
