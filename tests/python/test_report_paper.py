"""`lsb report` against the paper: time per frame, noise, Table 1 and Table 2 beside ours, the
verdicts of the Reproduction section and --readme, on small synthetic results with hand-chosen
rates (a tiny Table 1: bunny and dragon, views 0 and 1, lean and faithful trees; a tiny Table 2:
three (N, d) rows on the bunny)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(ROOT, "scripts")
REPORT = os.path.join(SCRIPTS, "lsb")  # with "report": python3 scripts/lsb report
sys.path.insert(0, SCRIPTS)
from lsb import analysis, answer, decide, groups, paper_sections, tables, verdicts  # noqa: E402
from lsb import results as lsbresults  # noqa: E402
from fixtures import COLUMNS, OLD_COLUMNS, write_csv  # noqa: E402

# Rows without the rounds (results from before round_mrays_per_s): ratios carry the old interval
# from the rows' extremes and verdicts on time are not decided.
UNPAIRED = tuple(c for c in COLUMNS if c not in ("round_mrays_per_s", "timing_group", "ci_halfwidth"))

# Every structure traces the same three batches per view; its rate on a batch is
# base x speed x view factor (Mrays/s). Traced rays: primary 1000, bounce1 600 - 100 untraceable
# = 500, shadow 500. At speed 1: view 0 = 1000/2 + 500/1 + 500/4 us = 1.125 ms, view 1 = 2.25 ms;
# the time per frame is their mean, 1.6875 ms / speed.
BATCHES = (("primary", 1000, 0, 2.0), ("bounce1", 600, 100, 1.0), ("shadow", 500, 0, 4.0))
VIEW_FACTOR = {"0": 1.0, "1": 0.5}
FRAME_AT_SPEED_1 = (1.125e-3 + 2.25e-3) / 2
SPREAD = 0.02  # min and max rates are 2 % below and above the median; the mean is 0.9 x the median
V0 = ("0",)
LEAN9, FAITHFUL9 = "N=9,d=3", "N=9,d=3,leaf=10,dense=1"


# Each round's rate: the median's times 1 + spread x these, shifted by a structure's own offset,
# so that paired per-round ratios spread about as much as the old extremes interval.
ROUND_PATTERN = (0, 1, -1, 0.5, -0.5, 0)


def round_rates(rate, label, spread):
    shift = sum(map(ord, label)) % len(ROUND_PATTERN)
    n = len(ROUND_PATTERN)
    return ";".join("%.6g" % (rate * (1 + spread * ROUND_PATTERN[(k + shift) % n])) for k in range(n))


def structure_rows(scene, label, speed, memory, views=("0", "1"), shape="", sha="abc123", spread=SPREAD,
                   columns=COLUMNS):
    structure, _, params = label.partition(":")
    rows = []
    for view in views:
        for batch, rays, untraceable, base in BATCHES:
            rate = base * speed * VIEW_FACTOR[view]
            cells = dict(scene=scene, prims="100", structure=structure, params=params, batch=batch, rays=rays,
                         threads="2", build_s="0.1", memory_bytes=memory, mrays_per_s=0.9 * rate, mismatches="0",
                         ties="0", git_sha=sha, cpu="test", date="2026-01-01T00:00:00Z", view=view, repetitions="5",
                         peak_rss_bytes="1e8", untraceable=untraceable, status="ok", mrays_per_s_median=rate,
                         mrays_per_s_min=rate * (1 - spread), mrays_per_s_max=rate * (1 + spread), coherence="0.5",
                         shape=shape, order="recorded", round_mrays_per_s=round_rates(rate, label, spread),
                         timing_group="%s-%s-%s" % (sha, scene, view))
            rows.append({c: str(cells.get(c, "")) for c in columns})
    return rows


def write_results(folder, spec, sha="abc123", columns=COLUMNS, spread=SPREAD):
    """spec: {scene: {label: (speed, memory bytes[, views[, shape]])}} -> folder/results.csv."""
    os.makedirs(folder, exist_ok=True)
    rows = []
    for scene, per in spec.items():
        for label, args in per.items():
            speed, memory = args[0], args[1]
            views = args[2] if len(args) > 2 else ("0", "1")
            shape = args[3] if len(args) > 3 else ""
            rows += structure_rows(scene, label, speed, memory, views, shape, sha, spread, columns)
    write_csv(os.path.join(folder, "results.csv"), rows, columns)
    return folder


def table1_spec(holds=True):
    """A tiny Table 1 where every claim holds, or one where they do not."""
    bunny = {
        "embree": (4.0, 4e6),
        "grid:res=128": (1.0, 10e6),
        "octree:depth=7,leaf=8": (0.8 if holds else 1.1, 5e6),
        "ntree:" + LEAN9: (0.9, 80e6 if holds else 2e6),
        "linespace:" + LEAN9: (1.2 if holds else 0.927, 100e6 if holds else 18.8e6),  # 1.33 / 1.03 over the N-tree
        "ntree:" + FAITHFUL9: (0.85, 82.5e6),
        "linespace:" + FAITHFUL9: (1.1, 106.7e6 if holds else 130e6),
        # view 0 only: the equal-resolution comparison and the search
        "grid:res=512": (0.5 if holds else 1.0, 600e6, V0),
        "octree:depth=9,leaf=8": (0.7, 20e6, V0),
        "ntree:N=8,d=3": (0.85, 10e6, V0),
        "linespace:N=8,d=3": (1.1 if holds else 1.3, 12e6, V0),
        "grid:res=64": (0.6, 2e6, V0),
    }
    dragon = {
        "embree": (4.0, 70e6),
        "grid:res=256": (0.8, 400e6),
        "octree:depth=9,leaf=8": (1.0, 400e6),
        "ntree:N=7,d=4": (1.0, 800e6),
        "linespace:N=7,d=4": (1.25 if holds else 0.9, 900e6),
        "ntree:N=7,d=4,leaf=10,dense=1": (0.9, 820e6),
        "linespace:N=7,d=4,leaf=10,dense=1": (1.1 if holds else 0.99, 925e6),
    }
    return {"bunny": bunny, "dragon": dragon}


# Our inner nodes per (N, d), lean and faithful (the `shape` column).
INNER = {("lean", 5, 4): 40, ("lean", 8, 3): 30, ("lean", 9, 3): 25,
         ("faithful", 5, 4): 2500, ("faithful", 8, 3): 1700, ("faithful", 9, 3): 2000}


def table2_spec(holds=True):
    """A tiny Table 2: N=5,d=4; N=8,d=3; N=9,d=3, lean and faithful, on the bunny."""
    if holds:  # N=9,d=3 best for both trees; the line space clearly faster everywhere
        ntree = {"lean": (0.7, 0.8, 0.9), "faithful": (0.7, 0.8, 0.85)}
        ls = {"lean": (0.8, 1.0, 1.2), "faithful": (0.8, 0.95, 1.1)}
    else:  # N=5,d=4 best (outside the paper's N 6-10); the faithful line space best at N=8,d=3
        ntree = {"lean": (1.0, 0.8, 0.9), "faithful": (1.0, 0.8, 0.9)}
        ls = {"lean": (1.2, 1.0, 1.1), "faithful": (1.2, 1.5, 1.1)}
    per = {"embree": (5.0, 4e6)}
    for v, extra in (("lean", ""), ("faithful", ",leaf=10,dense=1")):
        for i, (n, d) in enumerate(((5, 4), (8, 3), (9, 3))):
            shape = "inner nodes=%d;leaves=100;primitive references=200;child records=300;levels of inner nodes=2" \
                % INNER[(v, n, d)]
            per["ntree:N=%d,d=%d%s" % (n, d, extra)] = (ntree[v][i], 10e6 * (i + 1), ("0", "1"), shape)
            per["linespace:N=%d,d=%d%s" % (n, d, extra)] = (ls[v][i], 12e6 * (i + 1), ("0", "1"),
                                                            shape + ";line spaces=%d" % INNER[(v, n, d)])
    return {"bunny": per}


def have_matplotlib():
    return os.path.exists("/usr/bin/python3") and subprocess.run(
        ["/usr/bin/python3", "-c", "import matplotlib"], capture_output=True).returncode == 0


class Synthetic(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="lsb_report_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def path(self, *names):
        return os.path.join(self.dir, *names)

    def analysis(self, holds=True, rate="median", table2=True, **kw):
        folders = [write_results(self.path("t1"), table1_spec(holds), "t1sha", **kw)]
        if table2:
            folders.append(write_results(self.path("t2"), table2_spec(holds), "t2sha", **kw))
        sources = []
        for f in folders:
            src = groups.Source(f, len(sources))
            src.rows = lsbresults.read_rows(f)
            sources.append(src)
        paper = lsbresults.read_rows(os.path.join(SCRIPTS, "lsb", "data", "paper_tables.csv"))
        return analysis.Analysis(sources, paper, rate)

    @staticmethod
    def entry(an, scene):
        return next(e for e in an.t1 if e.scene == scene)

    def verdict(self, an, key):
        return next(v for v in verdicts.verdicts(an) if v.key == key)


class FrameTime(Synthetic):
    def test_a_frame_time_by_hand(self):
        an = self.analysis()
        t = self.entry(an, "bunny").ours["lean"].time["linespace"]
        # speed 1.2: view 0 1.125 ms / 1.2, view 1 2.25 ms / 1.2, averaged
        self.assertAlmostEqual(t.seconds, (1.125e-3 / 1.2 + 2.25e-3 / 1.2) / 2)
        self.assertAlmostEqual(t.seconds, 1.40625e-3)
        self.assertEqual(t.views, ("0", "1"))
        self.assertAlmostEqual(t.fastest, 1.40625e-3 / 1.02)  # every batch at its max rate
        self.assertAlmostEqual(t.slowest, 1.40625e-3 / 0.98)

    def test_untraceable_rays_are_not_timed(self):
        run = lsbresults.StructureRun("ntree", "N=4,d=3", "mrays_per_s_median")
        for r in structure_rows("bunny", "ntree:N=4,d=3", 1.0, 1e6, views=V0):
            run.add(r)
        # bounce1 has 600 rays of which 100 untraceable: 500 at 1 Mrays/s
        self.assertAlmostEqual(run.frame_time().seconds, 1000 / 2e6 + 500 / 1e6 + 500 / 4e6)

    def test_a_ratio_by_hand(self):
        an = self.analysis(columns=UNPAIRED)
        r = self.entry(an, "bunny").ours["lean"].ratio["ntree"]  # T_ntree / T_LS
        self.assertAlmostEqual(r.value, 1.2 / 0.9)
        # the N-tree's fastest over the line space's slowest .. its slowest over their fastest
        self.assertAlmostEqual(r.low, (1.2 / 0.9) * 0.98 / 1.02)
        self.assertAlmostEqual(r.high, (1.2 / 0.9) * 1.02 / 0.98)
        self.assertFalse(r.within_noise)
        self.assertEqual(tables.fmt_ratio(r), "1.33")
        grid = self.entry(an, "bunny").ours["lean"].ratio["grid"]
        self.assertAlmostEqual(grid.value, 1.2 / 1.0)

    def test_the_rate_column(self):
        median = self.entry(self.analysis(), "bunny").ours["lean"].time["linespace"].seconds
        mean = self.entry(self.analysis(rate="mean"), "bunny").ours["lean"].time["linespace"].seconds
        self.assertAlmostEqual(mean, median / 0.9)  # the synthetic mean is 0.9 x the median

    def test_a_ratio_over_the_views_both_have(self):
        an = self.analysis()
        g = self.entry(an, "bunny").group
        # the N=8 line space has view 0 only: its ratio to the N=9 N-tree is over view 0
        r = g.pair(g.runs["ntree:N=9,d=3"], g.runs["linespace:N=8,d=3"])
        self.assertAlmostEqual(r.value, 1.1 / 0.9, places=3)  # the median of 6 paired rounds
        self.assertTrue(r.decides)

    def test_a_paired_ratio_by_hand(self):
        r = self.entry(self.analysis(), "bunny").ours["lean"].ratio["ntree"]  # T_ntree / T_LS
        self.assertTrue(r.decides)
        self.assertEqual(r.rounds, 6)
        self.assertAlmostEqual(r.value, 1.2 / 0.9, places=3)
        # 6 rounds: the interval runs from the smallest to the largest per-round ratio
        self.assertAlmostEqual(r.low, min(r.paired.ratios))
        self.assertAlmostEqual(r.high, max(r.paired.ratios))
        self.assertEqual(tables.fmt_ratio(r), "1.33 [%.2f, %.2f]" % (r.low, r.high))


class Noise(Synthetic):
    def test_an_overlapping_spread_is_within_noise_and_a_clear_one_is_not(self):
        an = self.analysis(holds=False, columns=UNPAIRED)
        close = self.entry(an, "bunny").ours["lean"].ratio["ntree"]  # 0.927 / 0.9 = 1.03
        self.assertAlmostEqual(close.value, 0.927 / 0.9)
        self.assertTrue(close.within_noise)
        self.assertEqual(tables.fmt_ratio(close), "1.03 (within noise)")
        clear = self.entry(an, "bunny").ours["faithful"].ratio["ntree"]  # 1.1 / 0.85
        self.assertFalse(clear.within_noise)
        self.assertEqual(tables.fmt_ratio(clear), "1.29")

    def test_without_min_and_max_columns_there_is_no_noise_marking(self):
        an = self.analysis(holds=False, columns=OLD_COLUMNS)
        close = self.entry(an, "bunny").ours["lean"].ratio["ntree"]
        self.assertIsNone(close.low)
        self.assertFalse(close.within_noise)
        self.assertEqual(tables.fmt_ratio(close), "1.03")
        self.assertFalse(an.has_spread)
        # the mean (the only rate column) then gives the time: 0.9 x the synthetic median
        t = self.entry(an, "bunny").ours["lean"].time["linespace"]
        self.assertAlmostEqual(t.seconds, FRAME_AT_SPEED_1 / (0.9 * 0.927))
        self.assertFalse(t.has_spread)


class Tables(Synthetic):
    def test_the_table1_group_and_the_table2_group_come_from_their_own_sweeps(self):
        an = self.analysis()
        self.assertEqual(self.entry(an, "bunny").group.source.name, "t1")
        self.assertEqual(an.t2.group.source.name, "t2")
        self.assertEqual(sorted(g.name for g in an.groups), ["bunny [t1]", "bunny [t2]", "dragon"])

    def test_a_paired_sweep_of_table1_parameters_wins_the_comparison_not_the_search(self):
        # An old full Table 1 sweep without rounds, and a new one of Table 1's parameters (every
        # view) with them: the comparison comes from the new one, the search from the old one.
        write_results(self.path("t1"), table1_spec(), "oldsha", columns=UNPAIRED)
        params = {scene: {label: args for label, args in per.items() if len(args) < 3}
                  for scene, per in table1_spec().items()}
        write_results(self.path("t1p"), params, "newsha")
        sources = []
        for f in (self.path("t1"), self.path("t1p")):
            src = groups.Source(f, len(sources))
            src.rows = lsbresults.read_rows(f)
            sources.append(src)
        an = analysis.Analysis(sources, lsbresults.read_rows(os.path.join(SCRIPTS, "lsb", "data", "paper_tables.csv")), "median")
        bunny = self.entry(an, "bunny")
        self.assertEqual(bunny.group.source.name, "t1p")
        self.assertTrue(bunny.ours["lean"].ratio["ntree"].decides)
        self.assertEqual(next(e for e in an.eqres if e.scene == "bunny").group.source.name, "t1")
        self.assertEqual(next(s for s in an.search if s.scene == "bunny").group.source.name, "t1")

    def test_table2_inner_nodes(self):
        an = self.analysis(columns=UNPAIRED)
        rows = {(e.N, e.d): e for e in an.t2.rows}
        self.assertEqual(len(an.t2.rows), 11)  # every row of the paper's Table 2
        # the paper's implied: (LS MB - N-tree MB) x 1e6 x 8 / (15 N^4)
        self.assertAlmostEqual(rows[(5, 4)].paper.inner, (60.3 - 57.1) * 1e6 * 8 / (15 * 5 ** 4))
        self.assertAlmostEqual(rows[(9, 3)].paper.inner, (106.7 - 82.5) * 1e6 * 8 / (15 * 9 ** 4))
        for (n, d) in ((5, 4), (8, 3), (9, 3)):
            self.assertEqual(rows[(n, d)].ours["lean"].inner, INNER[("lean", n, d)])
            self.assertEqual(rows[(n, d)].ours["faithful"].inner, INNER[("faithful", n, d)])
        self.assertIsNone(rows[(5, 3)].ours["lean"].inner)  # not measured
        self.assertAlmostEqual(rows[(8, 3)].ours["lean"].ratio.value, 1.0 / 0.8)
        md = "\n".join(paper_sections.table2_markdown(an))
        self.assertIn("| 5, 4 | 2731 | 40 | 2500 | 1.11 | 1.14 | 1.14 | 57.1 | 10.0 | 10.0 | 60.3 | 12.0 | 12.0 |", md)
        self.assertIn("| 9, 3 | 1967 | 25 | 2000 | 1.22 | 1.33 | 1.29 | 82.5 | 30.0 | 30.0 | 106.7 | 36.0 | 36.0 |", md)
        self.assertIn("| 5, 3 | 427 | - | - | 1.03 | - | - |", md)

    def test_table1_rows_lean_and_faithful(self):
        an = self.analysis(holds=False, columns=UNPAIRED)
        md = "\n".join(paper_sections.table1_markdown(an))
        self.assertIn("| bunny | paper (grid 128³, octree d 7, N 9, d 3) | 1.22 | 1.10 | 1.36 | 1.29 | 0.101 | 0.123 |"
                      " 0.111 | 0.137 | - | 106.7 | 82.5 |", md)
        # lean: T_ntree/T_LS 0.927/0.9 within noise; T_grid/T_LS 0.927/1.0; memory 18.8 / 2 MB; Embree 1.6875 / 5 ms
        # lean: T_ntree/T_LS = 0.927/0.9 within noise, T_grid/T_LS 0.927/1.0, T_octree/T_LS 0.927/1.1; memory
        # 18.8 / 2 MB; frame times 1.6875 ms / speed (Embree at 4)
        self.assertIn("|  | ours, lean [t1] | 1.03 (within noise) | 0.93 | 0.84 | 9.40 | 0.00182 | 0.00187 | 0.00169 |"
                      " 0.00153 | 0.000422 | 18.8 | 2.0 |", md)
        # faithful: the octree (1.1) as fast as the line space (1.1): 1.00 within noise
        self.assertIn("|  | ours, faithful [t1] | 1.29 | 1.10 | 1.00 (within noise) | 1.58 |", md)
        self.assertIn("|  | ours, lean | 0.90 | 1.13 | 0.90 | 1.12 |", md)  # dragon, only in the Table 1 sweep
        self.assertIn("| sponza | paper (grid 128³, octree d 10, N 10, d 3) |", md)
        self.assertNotIn("ours, faithful |", md.split("| sphereflake |")[1])  # no faithful rows: no faithful line

    def test_the_search_names_the_best_parameters(self):
        an = self.analysis()
        (bunny,) = [s for s in an.search if s.scene == "bunny"]
        per = bunny.structures
        self.assertEqual(paper_sections.search_params(per["grid"].best), "res=128")
        self.assertEqual(per["grid"].match, "yes")
        self.assertEqual(paper_sections.search_params(per["octree"].best), "depth=7")
        self.assertEqual(paper_sections.search_params(per["ntree"].best), "N=9,d=3")
        an = self.analysis(holds=False)
        per = [s for s in an.search if s.scene == "bunny"][0].structures
        self.assertEqual(paper_sections.search_params(per["linespace"].best), "N=8,d=3")
        self.assertEqual(per["linespace"].match, "no")
        self.assertEqual(paper_sections.search_params(per["octree"].best), "depth=7")

    def test_equal_resolution(self):
        an = self.analysis()
        (e,) = an.eqres
        self.assertEqual(e.scene, "bunny")
        self.assertAlmostEqual(e.time["grid 512³"].seconds, 1.125e-3 / 0.5)  # view 0 only
        self.assertAlmostEqual(e.mem["N-tree N 8, d 3"], 10.0)


class Verdicts(Synthetic):
    def assertVerdict(self, an, key, status, *phrases):
        v = self.verdict(an, key)
        line = answer.verdict_line(v)
        self.assertEqual(v.status, status, line)
        self.assertIn("**%s**" % status, line)
        for p in phrases:
            self.assertIn(p, line)
        self.assertLessEqual(len(v.short), 60, v.short)  # the answer table's claim
        return line

    def test_combine(self):
        c = decide.combine
        self.assertEqual(c(True, True), decide.HOLDS)
        self.assertEqual(c(True, None), decide.HOLDS)
        self.assertEqual(c(None, True), decide.HOLDS)
        self.assertEqual(c(False, True), "holds only for the paper-faithful tree")
        self.assertEqual(c(True, False), "does not hold")
        self.assertEqual(c(False, None), "does not hold")
        self.assertEqual(c(None, None), "not measured")

    def test_a_beneficial_in_all_cases(self):
        self.assertVerdict(self.analysis(), "a", "holds", "10 faster, 0 slower of 10", "bunny N=9,d=3 lean 1.33 [1.31, "
                           "1.36] 1.22", "Paper: 16 of 16 rows faster, 1.03-1.48", "Holm-Bonferroni")
        # 6 rounds all below 1 cannot refute at a family-wise 5 % over 5 rows: 1/64 > 0.05/5
        line = self.assertVerdict(self.analysis(holds=False), "a", "not decided", "9 faster, 0 slower of 10")
        self.assertIn("dragon N=7,d=4 lean 0.90 [0.88, 0.92] 1.17 - - within noise (slower alone; at the family's "
                      "level needs 7 rounds all below)", line)
        # Rounds 5 % apart: the bunny's 1.03 is inside its interval, with the rounds that would decide it
        line = self.assertVerdict(self.analysis(holds=False, spread=0.05), "a", "not decided")
        self.assertRegex(line, r"bunny N=9,d=3 lean 1\.03 \[0\.\d\d, 1\.\d\d\] 1\.22 - - within noise \(~\d+ rounds")
        # Without rounds to pair, nothing on time is decided, and the verdict says why
        line = self.assertVerdict(self.analysis(columns=UNPAIRED), "a", "not decided", "0 faster, 0 slower of 10")
        self.assertIn("bunny N=9,d=3 lean 1.33 (no interval) 1.22 - - not decided (no rounds to pair)", line)

    def test_b_speed_up_over_the_ntree(self):
        self.assertVerdict(self.analysis(), "b", "holds", "The line space is 1.17-1.39x faster",
                           "bunny N=9,d=3 lean 1.33 [1.31, 1.36] 1.22 - - faster", "Ours: 1.22-1.33 [1.20, 1.36]")
        line = self.assertVerdict(self.analysis(holds=False), "b", "does not hold", "3 of 4 scene and tree rows lie "
                                  "below 1.17")
        self.assertIn("bunny N=9,d=3 lean 1.03 [1.01, 1.05] 1.22 - - slower", line)
        self.assertIn("dragon N=7,d=4 faithful 1.10 [1.08, 1.12] 1.17 - - slower", line)
        self.assertVerdict(self.analysis(columns=UNPAIRED), "b", "not decided", "bunny N=9,d=3 lean 1.33 (no interval)")

    def test_c_optimal_n_and_d(self):
        line = self.assertVerdict(self.analysis(), "c", "holds", "bunny N-tree lean N=9,d=3 2 inside", "best N 9, d 3")
        self.assertIn("we tried N 5, 8, 9 and d 3, 4", line)
        line = self.assertVerdict(self.analysis(holds=False), "c", "does not hold", "best N 5-9, d 3-4")
        self.assertIn("bunny (Table 2) N-tree lean N=5,d=4 3 outside", line)
        self.assertIn("outside N 6-10, d 3-4", line)

    def test_d_grid_and_octree(self):
        line = self.assertVerdict(self.analysis(), "d", "holds", "dragon big either octree over the grid 1.25 [1.23, 1.28] "
                                  "faster", "5 of 5 on the claim's side")
        self.assertIn("the paper's own Table 1 has the grid ahead of the octree on dragon", line)
        line = self.assertVerdict(self.analysis(holds=False), "d", "does not hold")
        self.assertIn("bunny small lean grid over the octree 0.91 [0.89, 0.93] slower", line)
        self.assertIn("slower on bunny (grid over the octree, lean tree)", line)

    def test_e_memory_over_the_ntree(self):
        self.assertVerdict(self.analysis(), "e", "holds", "+6-34 % memory", "bunny N=9,d=3 lean +25 % +29 %",
                           "bunny N=9,d=3 faithful +29 %", "Ours: +12-29 %")
        line = self.assertVerdict(self.analysis(holds=False), "e", "does not hold", "bunny N=9,d=3 lean +840 %")
        self.assertIn("2 of 4 scene and tree rows lie outside +6-34 %", line)
        self.assertIn("+840 % +29 % 2.0 82.5 16.8 24.2 outside", line)

    def test_f_is_not_measured(self):
        self.assertVerdict(self.analysis(), "f", "not measured", "no build-only sweep",
                           "largest measured linespace:N=7,d=4,leaf=10,dense=1, 925.0 MB")

    def test_g_equal_resolution(self):
        self.assertVerdict(self.analysis(), "g", "holds", "bunny grid 512³ 0.00225 0.00132 1.70 [1.67, 1.73] faster "
                           "600.0 10.0 yes")
        line = self.assertVerdict(self.analysis(holds=False), "g", "does not hold")
        self.assertIn("bunny grid 512³ 0.00113 0.00132 0.85 [0.83, 0.87] slower", line)
        self.assertIn("the N-tree is slower than the grid 512³ on bunny", line)

    def test_h_same_optimum(self):
        self.assertVerdict(self.analysis(), "h", "holds", "the same on 3 of 3")
        line = self.assertVerdict(self.analysis(holds=False), "h", "does not hold")
        self.assertIn("bunny lean N=9,d=3 N=8,d=3 1.40 [1.36, 1.46] different", line)
        self.assertIn("bunny (Table 2) faithful N=5,d=4 N=8,d=3 1.25 [1.23, 1.28] different", line)

    def test_without_table2_rows_the_table2_parts_are_not_measured(self):
        an = self.analysis(table2=False)
        # Table 2 then comes from the Table 1 sweep's bunny, which has N=9,d=3 and N=8,d=3 (lean)
        rows = {(e.N, e.d): e for e in an.t2.rows}
        self.assertIsNotNone(rows[(9, 3)].ours["lean"].ratio)
        self.assertIsNone(rows[(5, 4)].ours["lean"].ratio)
        self.assertVerdict(an, "a", "holds", "7 faster, 0 slower of 7")

    def test_the_answer_table_has_a_row_per_claim_linked_to_its_section(self):
        an = self.analysis()
        md = answer.answer_table(an, "VERDICTS.md")
        rows = [line for line in md.splitlines() if line.startswith("| [(")]
        self.assertEqual([line[4] for line in rows], list("abcdefghij"))
        self.assertIn("| [(a)](VERDICTS.md#claim-a) | Faster than its N-tree on every row of Tables 1 and 2 |", md)
        self.assertIn("- (f): decided in `results/memory/` (`scripts/memory-sweep --out DIR`).", md)  # not bare
        sections = "\n".join(answer.claim_sections(an, self.dir))
        for key in "abcdefghij":
            self.assertIn('<a id="claim-%s"></a>(%s)' % (key, key), sections)


if __name__ == "__main__":
    unittest.main()
