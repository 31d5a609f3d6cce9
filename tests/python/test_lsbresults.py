"""scripts/lsb/results.py: reading results CSVs, the row key, batch kinds and ray-weighted rates;
and the tools built on it (`lsb compare`, `lsb gate`, `lsb perf`, `lsb report`) on small synthetic runs."""
import os
import shutil
import stat
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(ROOT, "scripts")
sys.path.insert(0, SCRIPTS)
from lsb import results as lsbresults  # noqa: E402
from fixtures import COHERENCE_COLUMNS, OLD_COLUMNS, write_csv  # noqa: E402

# row()'s columns: results from before the repetitions' median, min and max.
COLUMNS = OLD_COLUMNS
# With the columns after status, since the incoherent workloads (HARNESS.md, "Comparison CSV").
NEW_COLUMNS = COHERENCE_COLUMNS


def row(**cells):
    """A results row of an ok, timed and counted batch; keyword arguments override cells."""
    r = {c: "" for c in COLUMNS}
    r.update(scene="bunny", prims="100", structure="ntree", params="N=4,d=3", batch="primary", rays="1000",
             threads="2", build_s="0.5", memory_bytes="2e6", mrays_per_s="1", node_visits_per_ray="10",
             prim_tests_per_ray="5", mismatches="0", ties="0", git_sha="abc", cpu="test", date="2026-01-01T00:00:00Z",
             view="0", repetitions="1", peak_rss_bytes="3e7", untraceable="0", status="ok")
    r.update({k: str(v) for k, v in cells.items()})
    return r


def new_row(**cells):
    """A row with the newer columns too: the rate's median, min and max, and the coherence."""
    r = dict({c: "" for c in NEW_COLUMNS}, **row())
    r.update({k: str(v) for k, v in cells.items()})
    return r


def run_script(*args, python=sys.executable):
    return subprocess.run([python] + list(args), capture_output=True, text=True, cwd=ROOT)


def have_matplotlib():
    """`lsb report` runs under /usr/bin/python3, the one Debian's python3-matplotlib is for."""
    return os.path.exists("/usr/bin/python3") and \
        run_script("-c", "import matplotlib", python="/usr/bin/python3").returncode == 0


class TempDir(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="lsb_results_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def path(self, name):
        return os.path.join(self.dir, name)


class ReadRows(TempDir):
    def test_a_folder_means_its_results_csv(self):
        write_csv(self.path("results.csv"), [row(), row(batch="shadow")])
        rows = lsbresults.read_rows(self.dir)
        self.assertEqual([r["batch"] for r in rows], ["primary", "shadow"])

    def test_comment_lines_are_skipped(self):
        path = write_csv(self.path("run.csv"), [row()], comment="made by a test, with a , comma")
        with open(path, "a") as f:
            f.write("# a trailing comment\n")
        rows = lsbresults.read_rows(path)
        self.assertEqual(len(rows), 1)
        self.assertEqual(rows[0]["scene"], "bunny")

    def test_a_cold_row_is_a_scene_of_its_own_and_keys_apart(self):
        write_csv(self.path("results.csv"), [row(cache="warm"), row(cache="cold"), row(cache="")])
        rows = lsbresults.read_rows(self.dir)
        self.assertEqual([r["scene"] for r in rows], ["bunny", "bunny (cold)", "bunny"])
        self.assertNotEqual(lsbresults.row_key(rows[0]), lsbresults.row_key(rows[1]))

    def test_a_missing_file_is_a_clear_exit(self):
        with self.assertRaises(SystemExit) as e:
            lsbresults.read_rows(self.path("nothing.csv"), who="test")
        self.assertIn("does not exist", str(e.exception.code))

    def test_a_missing_required_column_is_named(self):
        with open(self.path("old.csv"), "w") as f:
            f.write("scene,structure,params,batch,view\nbunny,embree,,primary,0\n")
        with self.assertRaises(SystemExit) as e:
            lsbresults.read_rows(self.path("old.csv"), ("scene", "threads"), who="test")
        self.assertIn("lacks the columns ['threads']", str(e.exception.code))


LSBENCH = os.environ.get("LSBENCH", os.path.join(ROOT, "build", "harness", "lsbench"))


@unittest.skipUnless(os.path.exists(LSBENCH), "no lsbench binary at " + LSBENCH)
class ColumnList(unittest.TestCase):
    def test_the_reader_lists_the_columns_lsbench_writes_in_order(self):
        # `lsbench columns` prints the C++ column table (harness/result_columns.cpp) as Markdown.
        out = subprocess.run([LSBENCH, "columns"], capture_output=True, text=True, check=True).stdout
        names = tuple(line.split("`")[1] for line in out.splitlines() if line.startswith("| `"))
        self.assertEqual(len(names), len(set(names)))
        self.assertEqual(lsbresults.RESULT_COLUMNS, names)


class KeysAndKinds(unittest.TestCase):
    def test_row_key_tells_thread_counts_apart(self):
        self.assertNotEqual(lsbresults.row_key(row(threads=1)), lsbresults.row_key(row(threads=2)))
        self.assertEqual(lsbresults.row_key(row(threads=2)), ("bunny", "ntree", "N=4,d=3", "primary", "0", "2"))

    def test_a_row_from_before_the_threads_column_keys_with_empty_threads(self):
        old = row()
        del old["threads"]
        self.assertEqual(lsbresults.row_key(old)[-1], "")

    def test_labels(self):
        self.assertEqual(lsbresults.label(row(structure="linespace", params="N=9,d=3")), "linespace:N=9,d=3")
        self.assertEqual(lsbresults.label_of("embree", ""), "embree")
        self.assertEqual(lsbresults.params_dict("N=9,d=3"), {"N": "9", "d": "3"})

    def test_number_of_an_empty_cell_is_none(self):
        self.assertIsNone(lsbresults.number(""))
        self.assertEqual(lsbresults.number("2.5"), 2.5)

    def test_kind_of(self):
        for batch, kind in (("primary", "primary"), ("bounce1", "bounce"), ("bounce10", "bounce"),
                            ("shadow", "shadow"), ("diffuse1", "diffuse"), ("diffuse10", "diffuse"), ("ao", "ao"),
                            ("random", "random")):
            self.assertEqual(lsbresults.kind_of(batch), kind, batch)

    def test_ratio_and_geomean(self):
        self.assertEqual(lsbresults.ratio(3.0, 2.0), 1.5)
        self.assertIsNone(lsbresults.ratio(None, 2.0))
        self.assertIsNone(lsbresults.ratio(1.0, 0))
        self.assertAlmostEqual(lsbresults.geomean([1.0, 4.0]), 2.0)
        self.assertIsNone(lsbresults.geomean([]))


class RayWeightedRates(unittest.TestCase):
    """primary: 1000 rays at 2 Mrays/s = 0.5 ms; bounce1: 600 rays of which 100 untraceable, 500
    at 1 Mrays/s = 0.5 ms; bounce2: 250 at 0.5 Mrays/s = 0.5 ms; shadow: 500 at 4 Mrays/s = 0.125 ms.
    bounce = 750 rays / 1 ms = 0.75 Mrays/s; frame = 2250 rays / 1.625 ms = 1.384615... Mrays/s
    (the plain mean of the four rates would be 1.875)."""

    def run_of(self, *extra):
        run = lsbresults.StructureRun("ntree", "N=4,d=3")
        for r in (row(batch="primary", rays=1000, mrays_per_s=2, node_visits_per_ray=10),
                  row(batch="bounce1", rays=600, untraceable=100, mrays_per_s=1, node_visits_per_ray=20),
                  row(batch="bounce2", rays=250, mrays_per_s=0.5, node_visits_per_ray=40),
                  row(batch="shadow", rays=500, mrays_per_s=4, node_visits_per_ray=4)) + extra:
            run.add(r)
        return run

    def test_frame_rate_is_traced_rays_over_summed_time(self):
        run = self.run_of()
        self.assertAlmostEqual(run.mrays("primary"), 2.0)
        self.assertAlmostEqual(run.mrays("bounce"), 0.75)
        self.assertAlmostEqual(run.mrays("frame"), 2250 / 1625e-6 / 1e6)
        self.assertAlmostEqual(run.mrays("frame"), 1.3846153846)

    def test_counters_are_per_traced_ray_weighted_the_same_way(self):
        run = self.run_of()
        self.assertAlmostEqual(run.counter("bounce", "node_visits_per_ray"), (20 * 500 + 40 * 250) / 750)
        self.assertAlmostEqual(run.counter("frame", "node_visits_per_ray"), 32000 / 2250)
        self.assertIsNone(run.counter("frame", "ls_lookups_per_ray"))  # the N-tree has none

    def test_a_batch_without_traced_rays_weighs_nothing(self):
        empty = row(batch="bounce3", rays=100, untraceable=100, mrays_per_s="", node_visits_per_ray="",
                    prim_tests_per_ray="")
        run, plain = self.run_of(empty), self.run_of()
        for kind in ("bounce", "frame"):
            self.assertAlmostEqual(run.mrays(kind), plain.mrays(kind))
            self.assertAlmostEqual(run.counter(kind, "node_visits_per_ray"), plain.counter(kind, "node_visits_per_ray"))

    def test_an_untimed_batch_leaves_its_kind_without_a_rate(self):
        run = self.run_of(row(batch="bounce3", rays=100, mrays_per_s=""))
        self.assertIsNone(run.mrays("bounce"))
        self.assertIsNone(run.mrays("frame"))
        self.assertAlmostEqual(run.mrays("primary"), 2.0)

    def test_a_kind_without_batches_has_no_rate(self):
        self.assertIsNone(self.run_of().mrays("diffuse"))

    def test_rate_over_some_batches(self):
        run = self.run_of()
        self.assertAlmostEqual(run.mrays_over({("bounce1", "0"), ("bounce2", "0")}), 0.75)
        self.assertAlmostEqual(run.mrays_over({("primary", "0"), ("shadow", "0")}), 1500 / 625e-6 / 1e6)
        self.assertIsNone(run.mrays_over(set()))


class ReportThreads(unittest.TestCase):
    """The report's groups take each folder's main thread count: the one most rows have."""

    def groups(self, threads):
        from lsb import groups as lsbgroups
        src = lsbgroups.Source(os.path.join("x", "results.csv"), 0)
        src.rows = [row(structure=s, params="", threads=t) for s, t in threads]
        return lsbgroups.aggregate([src], "mrays_per_s")

    def test_a_perf_run_reports_its_one_thread_rows_not_its_scaling_pair(self):
        (g,) = self.groups([("embree", 1), ("grid", 1), ("octree", 1), ("embree", 2)])
        self.assertEqual(list(g.runs), ["embree", "grid", "octree"])

    def test_a_tie_takes_the_largest_thread_count(self):
        (g,) = self.groups([("embree", 1), ("grid", 2)])
        self.assertEqual(list(g.runs), ["grid"])


class RateColumns(unittest.TestCase):
    def test_rate_of_a_column_falls_back_to_the_mean(self):
        r = new_row(mrays_per_s=2, mrays_per_s_max=3, mrays_per_s_median="")
        self.assertEqual(lsbresults.rate_of(r, "mrays_per_s_max"), 3.0)
        self.assertEqual(lsbresults.rate_of(r, "mrays_per_s_median"), 2.0)  # empty cell
        self.assertEqual(lsbresults.rate_of(row(mrays_per_s=2), "mrays_per_s_max"), 2.0)  # no such column
        self.assertIsNone(lsbresults.rate_of(row(mrays_per_s=""), "mrays_per_s_max"))
        self.assertEqual(lsbresults.RATE_COLUMNS["max"], "mrays_per_s_max")

    def test_a_run_takes_its_rates_from_its_column(self):
        rows = (new_row(batch="primary", mrays_per_s=1, mrays_per_s_max=2, coherence=0.9),
                new_row(batch="random", mrays_per_s=0.5, mrays_per_s_max=1, coherence=0.01))
        mean, best = lsbresults.StructureRun("ntree", "N=4,d=3"), lsbresults.StructureRun("ntree", "N=4,d=3",
                                                                                          "mrays_per_s_max")
        for r in rows:
            mean.add(r)
            best.add(r)
        self.assertAlmostEqual(mean.mrays("random"), 0.5)
        self.assertAlmostEqual(best.mrays("random"), 1.0)
        self.assertAlmostEqual(best.mrays("frame"), 2000 / 1500e-6 / 1e6)
        self.assertEqual(best.batch_coherence, {("primary", "0"): 0.9, ("random", "0"): 0.01})


def perf_run_rows():
    """A small perf run: Embree, the N-tree and the line space at 2 threads and at 1 thread."""
    rows = []
    for threads, speed in ((2, 2.0), (1, 1.0)):
        for structure, params, rate in (("embree", "", 10), ("ntree", "N=4,d=3", 2), ("linespace", "N=4,d=3", 3)):
            for batch in ("primary", "bounce1", "shadow"):
                uncounted = {"node_visits_per_ray": "", "prim_tests_per_ray": ""} if structure == "embree" else {}
                rows.append(row(structure=structure, params=params, batch=batch, threads=threads,
                                mrays_per_s=rate * speed, **uncounted))
    return rows


class Compare(TempDir):
    def test_rows_at_two_thread_counts_are_matched_with_their_own(self):
        a = write_csv(self.path("a.csv"), [row(threads=2, mrays_per_s=2.0), row(threads=1, mrays_per_s=1.0)])
        b = write_csv(self.path("b.csv"), [row(threads=2, mrays_per_s=3.0), row(threads=1, mrays_per_s=1.25)])
        p = run_script(os.path.join(SCRIPTS, "lsb"), "compare", a, b)
        self.assertEqual(p.returncode, 0, p.stderr)
        # scene structure batch view threads A B B/A ...
        lines = {tuple(line.split()[4:8]) for line in p.stdout.splitlines() if line.startswith("bunny ")}
        self.assertEqual(lines, {("2", "2.0", "3.0", "1.500"), ("1", "1.0", "1.25", "1.250")})
        self.assertNotIn("only in", p.stdout)
        self.assertIn("2 matching rows", p.stdout)


class CompareGate(TempDir):
    """scripts/lsb compare --tolerance: B gated against A, counters always, throughput on one cpu."""

    def compare(self, b_rows, *flags, a_rows=None):
        a = write_csv(self.path("a.csv"), a_rows or [new_row(mrays_per_s_median=2.0), new_row(batch="shadow")])
        b = write_csv(self.path("b.csv"), b_rows)
        return run_script(os.path.join(SCRIPTS, "lsb"), "compare", a, b, *flags)

    def assert_fails(self, p, words):
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("FAIL: ", p.stdout)
        self.assertIn(words, p.stdout)

    def test_the_same_run_passes(self):
        p = self.compare([new_row(mrays_per_s_median=2.0), new_row(batch="shadow")], "--tolerance", "0.05")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("compare: PASS", p.stdout)
        self.assertIn("throughput gated at a tolerance of 5.0 %", p.stdout)

    def test_more_work_per_ray_fails_on_any_machine(self):
        b = [new_row(mrays_per_s_median=2.0, cpu="other", prim_tests_per_ray=5.01), new_row(batch="shadow")]
        self.assert_fails(self.compare(b, "--tolerance", "0.05"), "prim_tests_per_ray 5.01, was 5")
        b = [new_row(mrays_per_s_median=2.0, ls_lookups_per_ray=1), new_row(batch="shadow")]
        p = self.compare(b, "--tolerance", "0.05", a_rows=[new_row(mrays_per_s_median=2.0, ls_lookups_per_ray=0.5)])
        self.assert_fails(p, "ls_lookups_per_ray 1, was 0.5")
        fewer = [new_row(mrays_per_s_median=2.0, node_visits_per_ray=9), new_row(batch="shadow")]
        self.assertEqual(self.compare(fewer, "--tolerance", "0.05").returncode, 0)

    def test_a_slower_row_fails_beyond_the_tolerance_on_one_cpu_only(self):
        slower = [new_row(mrays_per_s_median=1.8), new_row(batch="shadow")]  # 10 % slower
        self.assert_fails(self.compare(slower, "--tolerance", "0.05"), "10.0 % slower (tolerance 5.0 %)")
        self.assertEqual(self.compare(slower, "--tolerance", "0.15").returncode, 0)
        self.assertEqual(self.compare(slower, "--tolerance", "0.05", "--throughput", "never").returncode, 0)
        elsewhere = [new_row(mrays_per_s_median=1.8, cpu="other"), new_row(batch="shadow", cpu="other")]
        p = self.compare(elsewhere, "--tolerance", "0.05")
        self.assertEqual(p.returncode, 0, p.stdout)
        self.assertIn("not gated (the runs were measured on different cpus)", p.stdout)
        self.assertEqual(self.compare(elsewhere, "--tolerance", "0.05", "--throughput", "always").returncode, 1)

    def test_a_mismatch_or_a_failed_row_fails(self):
        self.assert_fails(self.compare([new_row(mrays_per_s_median=2.0, mismatches=3)], "--tolerance", "0.5"),
                          "3 mismatches against Embree")
        self.assert_fails(self.compare([new_row(mrays_per_s_median=2.0, status="error")], "--tolerance", "0.5"),
                          "status error (was ok)")

    def test_without_a_tolerance_it_only_prints(self):
        p = self.compare([new_row(mrays_per_s_median=0.1, prim_tests_per_ray=50)])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertNotIn("FAIL", p.stdout)

    def test_runs_with_no_row_in_common_fail(self):
        self.assert_fails(self.compare([new_row(scene="dragon")], "--tolerance", "0.05"), "no row in both runs")


class CiGate(TempDir):
    """scripts/lsb gate against a stand-in for `lsbench sweep` that writes a given results CSV."""

    def setUp(self):
        super().setUp()
        self.fake = self.path("fake-lsbench")
        with open(self.fake, "w") as f:
            f.write("#!/bin/sh\n# copies $FAKE_RESULTS to --out DIR/results.csv\n"
                    'while [ $# -gt 0 ]; do [ "$1" = --out ] && out=$2; shift; done\n'
                    'mkdir -p "$out" && cp "$FAKE_RESULTS" "$out/results.csv"\n')
        os.chmod(self.fake, os.stat(self.fake).st_mode | stat.S_IEXEC)
        self.baseline = write_csv(self.path("baseline.csv"), [row(threads=2), row(threads=1, node_visits_per_ray=12)])

    def gate(self, rows):
        env = dict(os.environ, FAKE_RESULTS=write_csv(self.path("run.csv"), rows))
        return subprocess.run([sys.executable, os.path.join(SCRIPTS, "lsb"), "gate", "--lsbench", self.fake,
                               "--baseline", self.baseline, "--out", self.path("out")],
                              capture_output=True, text=True, env=env)

    def test_the_same_counters_pass(self):
        p = self.gate([row(threads=2), row(threads=1, node_visits_per_ray=12)])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)

    def test_a_worse_counter_at_one_thread_count_fails(self):
        p = self.gate([row(threads=2), row(threads=1, node_visits_per_ray=13)])
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("node_visits_per_ray 13, baseline 12", p.stdout)


class ScriptsRun(TempDir):
    def test_perf_table_runs(self):
        write_csv(self.path("results.csv"), perf_run_rows())
        out = self.path("perf.md")
        p = run_script(os.path.join(SCRIPTS, "lsb"), "perf", self.dir, "--out", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(out) as f:
            text = f.read()
        # line space 3 over N-tree 2 Mrays/s at 1 thread
        self.assertIn("| bunny | paper (every node) | N=4,d=3 | 1.50 | 1.50 ✓ | 1.50 ✓ | 1.50 |", text)
        self.assertIn("## 6. Scaling: 2 threads over 1", text)

    @unittest.skipUnless(have_matplotlib(), "scripts/report needs matplotlib for /usr/bin/python3 "
                         "(apt-get install python3-matplotlib)")
    def test_report_runs(self):
        write_csv(self.path("results.csv"), perf_run_rows())
        out = self.path("report")
        p = run_script(os.path.join(SCRIPTS, "lsb"), "report", self.dir, "--out", out, python="/usr/bin/python3")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(os.path.join(out, "report.md")) as f:
            text = f.read()
        self.assertIn("## Throughput (Mrays/s)", text)
        self.assertIn("| linespace:N=4,d=3 | 6.000 | 6.000 | 6.000 | 6.000 |", text)  # the 2-thread rows
        self.assertTrue(os.path.exists(os.path.join(out, "throughput.png")))
        self.assertNotIn("coherence", text)  # results without the column get no coherence plot
        self.assertFalse(os.path.exists(os.path.join(out, "coherence.png")))

    @unittest.skipUnless(have_matplotlib(), "scripts/report needs matplotlib for /usr/bin/python3 "
                         "(apt-get install python3-matplotlib)")
    def test_report_plots_throughput_against_coherence_and_has_the_incoherent_kinds(self):
        coherence = {"primary": 0.95, "bounce1": 0.3, "shadow": 0.5, "diffuse1": 0.2, "diffuse2": 0.1, "ao": 0.4,
                     "random": 0.0}
        rates = {"embree": 10, "ntree": 2, "linespace": 3}
        rows = [new_row(structure=s, params="" if s == "embree" else "N=4,d=3", batch=b, mrays_per_s=rate,
                        mrays_per_s_max=rate, coherence=c) for s, rate in rates.items() for b, c in coherence.items()]
        write_csv(self.path("results.csv"), rows, columns=NEW_COLUMNS)
        out = self.path("report")
        p = run_script(os.path.join(SCRIPTS, "lsb"), "report", self.dir, "--out", out, python="/usr/bin/python3")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(os.path.join(out, "report.md")) as f:
            text = f.read()
        self.assertTrue(os.path.getsize(os.path.join(out, "coherence.png")) > 0)
        self.assertIn("## Throughput against coherence", text)
        self.assertIn("![coherence](coherence.png)", text)
        self.assertIn("| bunny | 0.95 | 0.30 | 0.50 | 0.15 | 0.40 | 0.00 |", text)  # diffuse: (0.2 + 0.1) / 2
        self.assertIn("| structure | primary | bounce | shadow | diffuse | ao | random | frame |", text)
        self.assertIn("| linespace:N=4,d=3 | 3.000 | 3.000 | 3.000 | 3.000 | 3.000 | 3.000 | 3.000 |", text)


if __name__ == "__main__":
    unittest.main()
