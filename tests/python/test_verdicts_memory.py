"""Claim (f) from a build-only memory sweep (lsb.verdicts.memory_limit, scripts/memory-sweep's
memory.csv): holds for a tree only where every build with N > 10 or d > 5 exceeds the budget."""
import os
import sys
import unittest
from types import SimpleNamespace

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from lsb import decide, verdicts  # noqa: E402

GIB = 1 << 30


def row(structure, variant, n, d, status, memory=0, estimate=""):
    return {"scene": "bunny", "structure": structure, "variant": variant, "N": str(n), "d": str(d), "status": status,
            "memory_bytes": str(memory) if status == "ok" else "", "estimate_bytes": str(estimate),
            "budget_bytes": str(12 * GIB), "machine_ram_bytes": str(24 * GIB), "git_sha": "memsha"}


def analysis(rows):
    return SimpleNamespace(memory_rows=rows, memory_sources=[], groups=[])


def sweep(faithful_big):
    rows = []
    for st in ("ntree", "linespace"):
        rows += [row(st, "lean", 8, 3, "ok", GIB // 10), row(st, "lean", 12, 3, "ok", GIB // 4)]
        rows += [row(st, "faithful", 8, 3, "ok", GIB), faithful_big(st)]
    return rows


class MemoryLimit(unittest.TestCase):
    def test_builds_that_fit_refute_it(self):
        v = verdicts.memory_limit(analysis(sweep(lambda st: row(st, "faithful", 12, 3, "ok", 11 * GIB))))
        self.assertEqual(v.status, decide.DOES_NOT_HOLD)
        self.assertIn("4 of 4 builds in that range fit, the largest 11 GiB (46 % of RAM)", v.ours)
        self.assertIn(["linespace", "faithful", "1 of 1", "11 GiB (N=12, d=3, bunny; 45.8 % of RAM)",
                       "1 GiB (N=8, d=3, bunny; 4.2 % of RAM)", "none"], v.rows)

    def test_a_tree_whose_big_builds_are_all_refused_holds_it(self):
        v = verdicts.memory_limit(analysis(sweep(lambda st: row(st, "faithful", 12, 3, "refused", 0, 13 * GIB))))
        self.assertEqual(v.status, decide.FAITHFUL_ONLY)  # the lean trees fit: it holds for the faithful one only
        self.assertIn("N=12, d=3 on bunny (13 GiB)", v.rows[-1][-1])
        faithful_only = [r for r in sweep(lambda st: row(st, "faithful", 12, 3, "refused", 0, 13 * GIB))
                         if r["variant"] == "faithful"]
        self.assertEqual(verdicts.memory_limit(analysis(faithful_only)).status, decide.HOLDS)

    def test_without_a_sweep_it_is_not_measured(self):
        v = verdicts.memory_limit(SimpleNamespace(groups=[]))
        self.assertEqual(v.status, decide.NOT_MEASURED)


if __name__ == "__main__":
    unittest.main()
