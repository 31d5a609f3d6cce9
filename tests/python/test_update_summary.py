"""`scripts/lsb update-summary` (lsb/update_summary.py), the table of scripts/update-bench: medians
over the steps after the first, the largest memory over the rebuild's, sums of mismatches and
rebuild differences, and the throughput rows after the last step left out."""
import os
import subprocess
import sys
import unittest

from fixtures import LSB, TempTree, write_csv

COLUMNS = ("scene", "structure", "params", "step", "move_fraction", "batch", "update_s", "rebuild_s", "memory_bytes",
           "rebuilt_memory_bytes", "mismatches", "rebuild_differences")


def step(k, update_s, rebuild_s, memory=100, mismatches="0", differences="0", batch=""):
    return dict(scene="bunny", structure="linespace", params="N=9,d=3,count=1", step=str(k), move_fraction="0.1",
                batch=batch, update_s=str(update_s), rebuild_s=str(rebuild_s), memory_bytes=str(memory),
                rebuilt_memory_bytes="100", mismatches=mismatches, rebuild_differences=differences)


class UpdateSummary(unittest.TestCase):
    def test_medians_after_the_first_step_and_sums_over_all(self):
        tree = TempTree("lsb_update_summary_")
        try:
            # Step 1 (slow, the first) is left out of the medians; the batch row is no step.
            rows = [step(1, 9.0, 9.0, memory=150, mismatches="2"), step(2, 0.001, 0.010), step(3, 0.003, 0.020),
                    step(4, 0.002, 0.030, differences="5"), step(5, 7.0, 7.0, memory=900, batch="primary")]
            write_csv(os.path.join(tree.root, "bunny-0.1.csv"), rows, COLUMNS)
            p = subprocess.run([sys.executable, LSB, "update-summary", tree.root], capture_output=True, text=True)
        finally:
            tree.remove()
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stdout.splitlines()
        self.assertEqual(len(lines), 3, p.stdout)
        self.assertEqual(lines[2], "| bunny | 10% | `linespace:N=9,d=3,count=1` | 2.0 | 20.0 | 10.00 | 1.50 | 2 | 5 |")


if __name__ == "__main__":
    unittest.main()
