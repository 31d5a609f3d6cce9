"""scripts/memory-sweep (scripts/lsb/memory.py), claim (f)'s build-only sweep: its rows against
lsbench stats, refusals by the budget recorded as rows (deeper d not built), resume without
duplicates or rebuilds, the same-tree shortcut against real builds, and bad input exiting 2."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from lsb import memory  # noqa: E402

SCRIPT = os.path.join(ROOT, "scripts", "memory-sweep")
LSBENCH = os.environ.get("LSBENCH") or os.path.join(ROOT, "build", "harness", "lsbench")
BUDGET = 5 << 20  # 5 MiB: the bunny's N=4, d=2 fits (4.1 MiB), N=5's line space and faithful trees do not
TINY = ["--scenes", "bunny", "--N", "4-5", "--d", "2-3", "--budget", str(BUDGET)]


def sweep(out, *args):
    return subprocess.run([sys.executable, SCRIPT, "--out", out, "--lsbench", LSBENCH] + list(args),
                          capture_output=True, text=True)


def rows_of(out):
    with open(os.path.join(out, "memory.csv"), newline="") as f:
        return list(csv.DictReader(f))


@unittest.skipUnless(os.path.exists(LSBENCH), "needs lsbench ($LSBENCH)")
class TinySweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "run")
        cls.first = sweep(cls.out, *TINY)
        cls.rows = rows_of(cls.out) if cls.first.returncode == 0 else []

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_one_row_per_configuration(self):
        self.assertEqual(self.first.returncode, 0, self.first.stderr)
        keys = [memory.row_key(r) for r in self.rows]
        self.assertEqual(len(keys), 2 * 2 * 2 * 2)
        self.assertEqual(len(set(keys)), len(keys))
        self.assertEqual(tuple(self.rows[0]), memory.COLUMNS)
        for r in self.rows:
            suffix = "" if r["variant"] == "lean" else ",leaf=10,dense=1"
            self.assertEqual(r["params"], "N=%s,d=%s%s" % (r["N"], r["d"], suffix))
            self.assertEqual(r["budget_bytes"], str(BUDGET))
            self.assertEqual(int(r["machine_ram_bytes"]), memory.machine_ram())
            self.assertIn(r["status"], ("ok", "refused"))

    def test_built_rows_are_what_lsbench_stats_reports(self):
        r = next(r for r in self.rows if (r["structure"], r["variant"], r["N"], r["d"]) == ("linespace", "lean", "4", "2"))
        out = subprocess.run([LSBENCH, "stats", "--scene", "bunny", "--accel", "linespace:N=4,d=2"],
                             capture_output=True, text=True, check=True).stdout
        self.assertIn("linespace:N=4,d=2: built in", out)
        self.assertIn("(%s bytes)" % r["memory_bytes"], out)
        self.assertIn("  inner nodes: %s\n" % r["inner_nodes"], out)
        for r in self.rows:
            if r["status"] == "ok":
                self.assertLessEqual(int(r["memory_bytes"]), BUDGET)
                self.assertGreater(float(r["build_s"]), 0.0)

    def test_refusals_are_rows_and_rule_out_deeper_d(self):
        refused = [r for r in self.rows if r["status"] == "refused"]
        estimated = [r for r in refused if r["estimate_bytes"]]
        self.assertTrue(estimated, "a 5 MiB budget refuses some builds")
        for r in estimated:  # lsbench's lower bound, rounded to three digits: at the budget or above
            self.assertGreaterEqual(int(r["estimate_bytes"]), BUDGET * 0.995)
        skipped = [r for r in refused if not r["estimate_bytes"]]
        self.assertTrue(skipped, "N=5 refused at d=2 leaves d=3 unbuilt")
        for r in skipped:
            self.assertTrue(r["note"].startswith("refused at a smaller d (d=2)"), r["note"])
            below = [x for x in estimated if memory.row_key(x)[:4] == memory.row_key(r)[:4] and x["d"] == "2"]
            self.assertEqual(len(below), 1)
        self.assertNotIn("failed", self.first.stderr)

    def test_report_files(self):
        with open(os.path.join(self.out, "memory.md")) as f:
            md = f.read()
        for name in ("N-tree lean", "N-tree faithful", "line space lean", "line space faithful"):
            self.assertIn("- **%s**: over the budget of 5.00 MiB from N=" % name, md)
        self.assertIn("| 4 | 4.1 |", md)
        with open(os.path.join(self.out, "sweeps.txt")) as f:
            sweeps = f.read().splitlines()
        self.assertEqual(len(sweeps), 1)
        self.assertIn(", 13 builds: scripts/memory-sweep --out ", sweeps[0])
        self.assertIn("- `%s`" % sweeps[0], md)
        self.assertGreater(os.path.getsize(os.path.join(self.out, "memory.png")), 10000)

    def test_resume_keeps_rows_and_builds_nothing(self):
        again = sweep(self.out, *TINY)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertIn("0 lsbench builds this run", again.stderr)
        self.assertEqual(rows_of(self.out), self.rows)
        drawn = sweep(self.out, "--report-only", *TINY)
        self.assertEqual(drawn.returncode, 0, drawn.stderr)
        self.assertEqual(rows_of(self.out), self.rows)
        with open(os.path.join(self.out, "sweeps.txt")) as f:  # the resume is a sweep, --report-only is not
            builds = [line.split(", ")[1].split(":")[0] for line in f]
        self.assertEqual(builds, ["13 builds", "0 builds"])

    def test_interrupted_run_finishes_the_rest(self):
        out = os.path.join(self.tmp.name, "cut")
        os.makedirs(out)
        with open(os.path.join(self.out, "memory.csv")) as f:
            lines = f.readlines()
        with open(os.path.join(out, "memory.csv"), "w") as f:
            f.writelines(lines[:6])  # header and 5 rows, as if stopped there
        rest = sweep(out, *TINY)
        self.assertEqual(rest.returncode, 0, rest.stderr)
        self.assertIn("memory-sweep: 16 builds planned, 5 already in", rest.stderr)
        strip = lambda rows: sorted((memory.row_key(r), r["status"], r["memory_bytes"], r["note"]) for r in rows)
        self.assertEqual(strip(rows_of(out)), strip(self.rows))


@unittest.skipUnless(os.path.exists(LSBENCH), "needs lsbench ($LSBENCH)")
class SameTree(unittest.TestCase):
    def test_a_tree_short_of_its_cap_is_the_deeper_caps_tree(self):
        """The bunny's lean N=16 tree stops at 2 levels under d=3: d=4 builds the same bytes; the
        faithful one fills d=2 (2 levels) and grows under d=3: built, not deduced."""
        with tempfile.TemporaryDirectory() as tmp:
            args = ["--scenes", "bunny", "--N", "16", "--d", "2-4", "--budget", "200MiB"]
            self.assertEqual(sweep(os.path.join(tmp, "short"), *args).returncode, 0)
            self.assertEqual(sweep(os.path.join(tmp, "all"), "--build-all", *args).returncode, 0)
            short = {memory.row_key(r): r for r in rows_of(os.path.join(tmp, "short"))}
            built = {memory.row_key(r): r for r in rows_of(os.path.join(tmp, "all"))}
        deduced = short[("bunny", "ntree", "lean", "16", "4")]
        self.assertTrue(deduced["note"].startswith("same tree as d=3"), deduced["note"])
        self.assertEqual(deduced["build_s"], "")
        self.assertEqual(built[("bunny", "ntree", "lean", "16", "4")]["note"], "")
        for key, r in built.items():
            self.assertEqual((short[key]["status"], short[key]["memory_bytes"]), (r["status"], r["memory_bytes"]), key)


class BadInput(unittest.TestCase):
    def test_bad_arguments_exit_2_with_a_message(self):
        with tempfile.TemporaryDirectory() as tmp:
            for args, says in ((["--N", "3-20"], "--N: '3-20' is outside 2..16"), (["--d", "x"], "--d: 'x' is not"),
                               (["--scenes", "bunny,teapot"], "unknown scene 'teapot'"),
                               (["--budget", "lots"], "not a number of bytes"),
                               (["--lsbench", os.path.join(tmp, "none")], "is not an executable")):
                r = subprocess.run([sys.executable, SCRIPT, "--out", tmp] + args, capture_output=True, text=True)
                self.assertEqual(r.returncode, 2, args)
                self.assertIn(says, r.stderr)
                self.assertFalse(os.path.exists(os.path.join(tmp, "memory.csv")))


class Parsing(unittest.TestCase):
    def test_ranges(self):
        self.assertEqual(memory.parse_range("4-6,9", 2, 16, "--N"), [4, 5, 6, 9])
        for bad in ("6-4", "1-3", "", "4-"):
            self.assertRaises(ValueError, memory.parse_range, bad, 2, 16, "--N")

    def test_lsbench_refusals(self):
        before = ("lsbench: error: structure 'linespace:N=8,d=5' needs at least 6.67 MiB (mask atlas 3.75 MiB) "
                  "but the memory budget is 1000 bytes")
        after = "lsbench: error: ntree:N=4,d=2 holds 4.11 MiB, above the memory budget of 1.00 MiB"
        self.assertEqual(memory.refusal(before), ("linespace:N=8,d=5", round(6.67 * 2 ** 20)))
        self.assertEqual(memory.refusal(after), ("ntree:N=4,d=2", round(4.11 * 2 ** 20)))
        self.assertIsNone(memory.refusal("lsbench: error: cannot open scene 'x'"))

    def test_summary_names_the_smallest_refusal_and_the_largest_big_build(self):
        base = dict.fromkeys(memory.COLUMNS, "")
        rows = [dict(base, scene=s, structure="ntree", variant="lean", N=n, d=d, status=st, memory_bytes=m,
                     estimate_bytes=e, budget_bytes=str(1 << 30))
                for s, n, d, st, m, e in (("a", "12", "3", "ok", str(3 << 20), ""), ("a", "8", "6", "ok", str(5 << 20), ""),
                                          ("b", "9", "7", "refused", "", str(2 << 30)),
                                          ("a", "14", "4", "refused", "", str(3 << 29)), ("b", "9", "8", "refused", "", ""))]
        line = memory.summary_line(rows, "ntree", "lean", 4 << 30)
        self.assertIn("over the budget of 1.00 GiB from N=14, d=4 on a (needs at least 1.50 GiB, %d bytes, 38 %%" % (3 << 29),
                      line)
        self.assertIn("2 builds refused", line)
        self.assertIn("the largest built with N > 10 or d > 5: 5.00 MiB (%d bytes; N=8, d=6 on a" % (5 << 20), line)
        self.assertNotIn("N <= 10", line)
        rows.append(dict(rows[0], N="10", d="5", memory_bytes=str(1 << 20)))
        self.assertIn("; with N <= 10 and d <= 5: 1.00 MiB (1048576 bytes; N=10, d=5 on a",
                      memory.summary_line(rows, "ntree", "lean", 4 << 30))


if __name__ == "__main__":
    unittest.main()
