"""`scripts/lsb auto-table` (lsb/auto.py): each fixed-parameter N-tree and line space over the same
structure with auto=1, the N it chose, and the verdict against the best fixed N-tree, on a
synthetic sweep whose per-round rates make the ratios known."""
import os
import subprocess
import sys
import tempfile
import unittest

from fixtures import SCRIPTS, write_csv

SCRIPT = [os.path.join(SCRIPTS, "lsb"), "auto-table"]
COLUMNS = ("scene", "structure", "params", "batch", "view", "threads", "rays", "round_mrays_per_s", "memory_bytes",
           "build_s", "accel_settings", "status", "git_sha", "cache")


def rows():
    """bunny, 6 rounds, 1000 rays per batch: Embree 4 Mrays/s (built in 0.1 s), the N-tree at
    N=9 1, at N=8 2, with auto=1 1.9 (N=7 chosen, built in 0.25 s), the line space 1 and with
    auto=1 2."""
    rates = {("embree", ""): (4, ""), ("ntree", "N=9,d=3"): (1, ""), ("ntree", "N=8,d=3"): (2, ""),
             ("ntree", "N=12,d=6,auto=1"): (1.9, "auto_N=7,auto_tried=4..12"), ("linespace", "N=9,d=3"): (1, ""),
             ("linespace", "N=12,d=6,auto=1"): (2, "auto_N=7,auto_tried=4..12")}
    out = []
    for (structure, params), (rate, settings) in rates.items():
        for batch in ("primary", "shadow"):
            # Rounds that wobble together (a shared machine): the paired ratio stays exact.
            rounds = ";".join(str(rate * f) for f in (1.0, 0.9, 1.1, 0.8, 1.0, 0.95))
            out.append(dict(scene="bunny", structure=structure, params=params, batch=batch, view="0", threads="1",
                            rays="1000", round_mrays_per_s=rounds, memory_bytes=str(2 ** 20),
                            build_s="0.25" if "auto" in params else "0.1", accel_settings=settings, status="ok",
                            git_sha="abc", cache="warm"))
    return out


class AutoTable(unittest.TestCase):
    def test_ratios_choice_and_verdict(self):
        with tempfile.TemporaryDirectory() as d:
            write_csv(os.path.join(d, "results.csv"), rows(), COLUMNS)
            out = subprocess.run([sys.executable, *SCRIPT, d], capture_output=True, text=True, check=True).stdout
        # T_fixed / T_auto: N=9 at rate 1 against auto's 1.9.
        self.assertIn("| ntree:N=9,d=3 | ntree:N=12,d=6,auto=1 | 1.900 [1.900, 1.900] | 1.900", out)
        self.assertIn("| linespace:N=9,d=3 | linespace:N=12,d=6,auto=1 | 2.000 [2.000, 2.000] |", out)
        self.assertIn("| ntree:N=12,d=6,auto=1 | N=7 | 2.50 | 1.0 MiB | 0.475 [0.475, 0.475] |", out)
        # The best fixed N-tree is N=8 (rate 2): auto=1 takes 2 / 1.9 of its time, over 5 %.
        self.assertIn("bunny: T_auto / T_best = 1.053 [1.053, 1.053] against ntree:N=8,d=3 (not within 5 %)", out)


if __name__ == "__main__":
    unittest.main()
