"""`lsb report` on the paper's future work: the approximate-shadow table (error rates and
speed-ups over the exact line space and Embree), the update table of `lsbench update --csv`
files (--update), their verdicts in the Reproduction block and --readme, on small synthetic
CSVs with hand-chosen numbers."""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

from test_report_paper import REPORT, ROOT, SCRIPTS, have_matplotlib, lsbresults

from fixtures import COLUMNS, write_csv
from lsb import analysis, answer, groups, paper_sections, readme, verdicts_future

SPREAD = 0.02  # min and max rates 2 % below and above the median

# (scene, label, batch, rays, untraceable, median Mrays/s, false occlusions, false visibilities).
# ao has 1200 rays of which 200 untraceable: 1000 traced, like shadow.
APPROX_ROWS = (
    ("bunny", "embree", "shadow", 1000, 0, 4.0, None, None),
    ("bunny", "embree", "ao", 1200, 200, 4.0, None, None),
    ("bunny", "linespace:N=9,d=3", "shadow", 1000, 0, 2.0, None, None),
    ("bunny", "linespace:N=9,d=3", "ao", 1200, 200, 1.0, None, None),
    # exact partner above: over it 2.5 (shadow) and 2.0 (ao); over Embree 1.25 and 0.5
    ("bunny", "linespace:N=9,d=3,approx=2", "shadow", 1000, 0, 5.0, 50, 0),
    ("bunny", "linespace:N=9,d=3,approx=2", "ao", 1200, 200, 2.0, 30, 0),
    # no exact N=8 line space: "—"; over Embree 1.01 (within the 2 % spreads) and 0.75
    ("bunny", "linespace:N=8,d=3,approx=1", "shadow", 1000, 0, 4.04, 120, 0),
    ("bunny", "linespace:N=8,d=3,approx=1", "ao", 1200, 200, 3.0, 80, 0),
    # neither partner on the dragon; a false visibility, against the design
    ("dragon", "linespace:N=9,d=3,approx=2", "shadow", 1000, 0, 5.0, 10, 2),
)


def approx_row(scene, label, batch, rays, untraceable, rate, occlusions, visibilities, view="0"):
    structure, _, params = label.partition(":")
    exact = occlusions is None
    cells = dict(scene=scene, prims="100", structure=structure, params=params, batch=batch, rays=rays, threads="2",
                 build_s="0.1", memory_bytes="1e6", mrays_per_s=rate, mismatches="0" if exact else "",
                 ties="0" if exact else "", git_sha="apxsha", cpu="test", date="2026-01-01T00:00:00Z", view=view,
                 repetitions="5", peak_rss_bytes="1e8", untraceable=untraceable, status="ok", mrays_per_s_median=rate,
                 mrays_per_s_min=rate * (1 - SPREAD), mrays_per_s_max=rate * (1 + SPREAD), coherence="0.5",
                 false_occlusions="" if exact else occlusions, false_visibilities="" if exact else visibilities,
                 order="recorded")
    return {c: str(cells.get(c, "")) for c in COLUMNS}


def update_rows(label, fraction, moved, steps, throughput):
    """Rows of `lsbench update --csv`: steps are (update_s, rebuild_s, embree_rebuild_s,
    mismatches, rebuild differences, memory, rebuilt memory), throughput (batch, updated, rebuilt)."""
    structure, _, params = label.partition(":")
    base = dict(scene="bunny", prims="1000", structure=structure, params=params, threads="2", move_fraction=fraction,
                moved_prims=moved, status="ok", git_sha="updsha", cpu="test", date="2026-01-01T00:00:00Z")
    rows = []
    for i, (update, rebuild, embree, mismatches, differences, memory, rebuilt) in enumerate(steps):
        rows.append(dict(base, step=i + 1, rays=3000, remove_s=update / 2, insert_s=update / 2, update_s=update,
                         rebuild_s=rebuild, embree_rebuild_s=embree, mismatches=mismatches, ties=0,
                         rebuild_differences=differences, memory_bytes=memory, rebuilt_memory_bytes=rebuilt,
                         status="mismatch" if mismatches or differences else "ok"))
    for batch, updated, rebuilt in throughput:
        rows.append(dict(base, step=len(steps), batch=batch, rays=1000, mrays_per_s=updated,
                         rebuilt_mrays_per_s=rebuilt))
    return [{c: str(r.get(c, "")) for c in lsbresults.UPDATE_COLUMNS} for r in rows]


MIB = 2 ** 20
UPDATES = (
    # medians: update (1.5 + 2) / 2 = 1.75 ms, rebuild (20 + 21) / 2 = 20.5 ms (11.71x), Embree 7 ms (4.00x);
    # throughput: sqrt(10/8 x 9/10) = 1.06
    update_rows("linespace:N=6,d=3,count=1", "0.01", 10,
                [(0.004, 0.020, 0.007, 0, 0, 3 * MIB, 2 * MIB), (0.001, 0.021, 0.007, 0, 0, 3 * MIB, 2 * MIB),
                 (0.002, 0.019, 0.007, 1, 2, 3 * MIB, 2.5 * MIB), (0.0015, 0.022, 0.007, 0, 0, 3 * MIB, 2.5 * MIB)],
                [("primary", 10, 8), ("shadow", 9, 10)])
    # rebuild 2.00x, Embree 0.70x, throughput 0.50 after 2 steps
    + update_rows("linespace:N=6,d=3,count=1", "0.1", 100,
                  [(0.01, 0.02, 0.007, 0, 0, 4 * MIB, 4 * MIB), (0.01, 0.02, 0.007, 0, 0, 4 * MIB, 4 * MIB)],
                  [("primary", 5, 10)])
    # Embree's refit: 0.5 ms against Embree's rebuild of 7 ms, 14.00x
    + update_rows("embree:refit=1", "0.01", 10,
                  [(0.0005, 0.006, 0.007, 0, 0, MIB, MIB), (0.0005, 0.006, 0.007, 0, 0, MIB, MIB)],
                  [("primary", 4, 4)]))


class FutureWork(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="lsb_future_")
        self.results = write_csv(self.path("approx", "results.csv"), [approx_row(*r) for r in APPROX_ROWS], COLUMNS)
        self.update = write_csv(self.path("update.csv"), UPDATES, lsbresults.UPDATE_COLUMNS)

    def tearDown(self):
        shutil.rmtree(self.dir)

    def path(self, *names):
        return os.path.join(self.dir, *names)

    def analysis(self, rows=APPROX_ROWS, updates=True):
        write_csv(self.path("approx", "results.csv"), [approx_row(*r) for r in rows], COLUMNS)
        src = groups.Source(self.path("approx"), 0)
        src.rows = lsbresults.read_rows(src.path)
        ups = []
        if updates:
            up = groups.Source(self.update, 0)
            up.rows = lsbresults.read_rows(up.path, lsbresults.UPDATE_COLUMNS)
            ups.append(up)
        paper = lsbresults.read_rows(os.path.join(SCRIPTS, "lsb", "data", "paper_tables.csv"))
        return analysis.Analysis([src], paper, "median", ups)

    @staticmethod
    def approx(an, scene, label, batch):
        return next(e for e in an.approx if e.group.name == scene and e.run.label == label and e.batch == batch)

    @staticmethod
    def update_entry(an, label, fraction):
        return next(e for e in an.updates if e.run.label == label and e.run.fraction == fraction)

    def verdict_line(self, an, key):
        return answer.verdict_line(next(v for v in verdicts_future.future_verdicts(an) if v.key == key))

    # ---- approximate shadows ----

    def test_error_rates_are_of_the_traced_rays(self):
        an = self.analysis()
        e = self.approx(an, "bunny", "linespace:N=9,d=3,approx=2", "shadow")
        self.assertEqual(e.A, "2")
        self.assertAlmostEqual(e.occlusions, 5.0)  # 50 of 1000
        self.assertAlmostEqual(e.visibilities, 0.0)
        ao = self.approx(an, "bunny", "linespace:N=9,d=3,approx=2", "ao")
        self.assertEqual(ao.traced, 1000)  # 1200 rays - 200 untraceable
        self.assertAlmostEqual(ao.occlusions, 3.0)
        self.assertAlmostEqual(self.approx(an, "dragon", "linespace:N=9,d=3,approx=2", "shadow").visibilities, 0.2)

    def test_speed_ups_over_the_exact_line_space_and_embree(self):
        an = self.analysis()
        e = self.approx(an, "bunny", "linespace:N=9,d=3,approx=2", "shadow")
        self.assertAlmostEqual(e.exact.value, 2.5)  # (1000 / 2) / (1000 / 5)
        self.assertAlmostEqual(e.embree.value, 1.25)
        self.assertAlmostEqual(e.exact.low, 2.5 * 0.98 / 1.02)
        ao = self.approx(an, "bunny", "linespace:N=9,d=3,approx=2", "ao")
        self.assertAlmostEqual(ao.exact.value, 2.0)
        self.assertAlmostEqual(ao.embree.value, 0.5)
        close = self.approx(an, "bunny", "linespace:N=8,d=3,approx=1", "shadow").embree
        self.assertAlmostEqual(close.value, 1.01)
        self.assertTrue(close.within_noise)

    def test_the_approx_table_and_a_missing_partner(self):
        an = self.analysis()
        md = "\n".join(paper_sections.approx_markdown(an))
        self.assertIn("| bunny | linespace:N=9,d=3,approx=2 | shadow | 1000 | 5.00 % | 0.00 % | 2.50 | 1.25 |", md)
        self.assertIn("| bunny | linespace:N=9,d=3,approx=2 | ao | 1000 | 3.00 % | 0.00 % | 2.00 | 0.50 |", md)
        self.assertIn("| bunny | linespace:N=8,d=3,approx=1 | shadow | 1000 | 12.00 % | 0.00 % | — | "
                      "1.01 (within noise) |", md)
        self.assertIn("| dragon | linespace:N=9,d=3,approx=2 | shadow | 1000 | 1.00 % | 0.20 % | — | — |", md)
        # the shadow batch first, then ao, for each structure
        self.assertEqual([e.batch for e in an.approx], ["shadow", "ao", "shadow", "ao", "shadow"])

    def test_the_approx_verdict(self):
        line = self.verdict_line(self.analysis(), "i")
        self.assertIn("**measured**", line)
        self.assertIn("Ours: false occlusions 1-12 %, 2.00-2.50x over exact.", line)
        self.assertIn("bunny linespace:N=9,d=3,approx=2 shadow 5.00 % 0.00 % 2.50 1.25", line)
        self.assertIn("bunny linespace:N=8,d=3,approx=1 ao 8.00 % 0.00 % — 0.75", line)
        self.assertIn("Why: false visibilities on dragon linespace:N=9,d=3,approx=2 shadow.", line)

    # ---- the counting line space updated in place ----

    def test_update_medians_and_ratios(self):
        an = self.analysis()
        e = self.update_entry(an, "linespace:N=6,d=3,count=1", "0.01")
        self.assertEqual(e.steps, 4)
        self.assertAlmostEqual(e.update, 0.00175)  # median of 4, 1, 2, 1.5 ms
        self.assertAlmostEqual(e.first, 0.004)
        self.assertAlmostEqual(e.rebuild, 0.0205)
        self.assertAlmostEqual(e.rebuild_ratio, 0.0205 / 0.00175)
        self.assertAlmostEqual(e.embree_ratio, 4.0)
        self.assertEqual((e.mismatches, e.differences), (1, 2))
        self.assertEqual((e.memory_mib, e.rebuilt_mib), (3.0, 2.5))  # the last step, MiB
        self.assertAlmostEqual(e.throughput, (10 / 8 * 9 / 10) ** 0.5)
        self.assertEqual(e.after, 4)

    def test_the_update_table(self):
        md = "\n".join(paper_sections.update_markdown(self.analysis()))
        self.assertIn("| bunny | linespace:N=6,d=3,count=1 | 1 % | 10 | 4 | 1.75 | 4.00 | 20.5 | 11.71 | 7.00 | 4.00 "
                      "| 1 | 2 | 3.00 | 2.50 | 1.06 | 4 |", md)
        self.assertIn("| bunny | linespace:N=6,d=3,count=1 | 10 % | 100 | 2 | 10.0 | 10.0 | 20.0 | 2.00 | 7.00 | 0.70 "
                      "| 0 | 0 | 4.00 | 4.00 | 0.50 | 2 |", md)
        self.assertIn("| bunny | embree:refit=1 | 1 % | 10 | 2 | 0.500 | 0.500 | 6.00 | 12.00 | 7.00 | 14.00 ", md)
        self.assertIn("(commit updsha)", md)

    def test_the_update_verdict(self):
        line = self.verdict_line(self.analysis(), "j")
        self.assertIn("**measured**", line)
        self.assertIn("Ours: 2.0-11.7x faster than a rebuild, 1 mismatches.", line)
        self.assertIn("bunny linespace:N=6,d=3,count=1 1 % 4 1.75 20.5 11.71 1 2 1.06", line)
        self.assertNotIn("embree:refit=1 1 %", line)  # the counting line space only
        self.assertIn("Embree's refit is 14.00x faster than Embree's rebuild.", line)

    # ---- without data ----

    def test_not_measured_without_approx_rows_or_updates(self):
        exact_only = [r for r in APPROX_ROWS if "approx" not in r[1]]
        an = self.analysis(exact_only, updates=False)
        self.assertEqual(an.approx, [])
        self.assertIn("**not measured**. Ours: -. Paper: future work, no figures. Why: these results have no approximate "
                      "line-space rows", self.verdict_line(an, "i"))
        self.assertIn("**not measured**. Ours: -. Paper: future work, no figures. Why: these results have no update CSVs "
                      "(`--update`)", self.verdict_line(an, "j"))
        table = answer.answer_table(an)
        self.assertIn("- (i): decided in `results/future/` (`scripts/future-work DIR`).", table)
        self.assertIn("(not in these results", "\n".join(paper_sections.approx_markdown(an)))

    def test_the_sections_have_the_future_work_after_the_claims(self):
        md = "\n".join(answer.claim_sections(self.analysis(), self.dir))
        claims, future = md.split("### The paper's future work")
        self.assertNotIn("(i) Approximate", claims)
        self.assertIn('<a id="claim-i"></a>(i) Approximate shadows', future)
        self.assertIn('<a id="claim-j"></a>(j) A counting line space', future)
        self.assertIn("- `approx/` (commit apxsha)", future)
        self.assertIn("- `update.csv` (commit updsha)", future)

    def test_update_columns_are_the_harness_contract(self):
        with open(os.path.join(ROOT, "HARNESS.md")) as f:
            harness = f.read().split("## Update CSV")[1]
        listed = re.search(r"`(scene,prims,structure,[^`]*)`", harness).group(1)
        self.assertEqual(tuple(listed.replace("\n", "").split(",")), lsbresults.UPDATE_COLUMNS)
        with open(os.path.join(ROOT, "harness", "results_csv.cpp")) as f:
            cpp = f.read().split("kUpdateColumns[] = {")[1].split("};")[0]
        self.assertEqual(tuple(re.findall(r'"([a-z_]+)"', cpp)), lsbresults.UPDATE_COLUMNS)

    # ---- the command line ----

    def run_report(self, *args):
        return subprocess.run(["/usr/bin/python3", REPORT, "report"] + list(args), capture_output=True, text=True, cwd=self.dir)

    @unittest.skipUnless(have_matplotlib(), "scripts/report needs matplotlib for /usr/bin/python3")
    def test_readme_and_report_with_updates(self):
        original = ("# project\n\n## Reproduction\n\n" + readme.BEGIN + "\n(not yet measured)\n" + readme.END
                  + "\n\n## After\n\ntrailing text")
        path = self.path("README.md")
        with open(path, "w", newline="") as f:
            f.write(original)
        args = ("approx", "--out", self.path("out"), "--readme", path, "--update", "update.csv", "--verdicts",
                self.path("VERDICTS.md"))
        p = self.run_report(*args)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(path, newline="") as f:
            text = f.read()
        before, rest = text.split(readme.BEGIN)
        block, after = rest.split(readme.END)
        self.assertEqual(before, original.split(readme.BEGIN)[0])
        self.assertEqual(after, original.split(readme.END)[1])
        self.assertIn("| [(j)](VERDICTS.md#claim-j) | A counting line space updated in place, not rebuilt |", block)
        self.assertIn("| **measured** |", block)
        with open(self.path("out", "report.md")) as f:
            md = f.read()
        self.assertIn("## The paper's future work", md)
        self.assertIn("![approximate shadows: error against speed-up](approx_error_speed.png)", md)
        self.assertTrue(os.path.getsize(self.path("out", "approx_error_speed.png")) > 0)
        # again: the block is replaced, not added to
        p = self.run_report(*args)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(path, newline="") as f:
            self.assertEqual(f.read(), text)

    @unittest.skipUnless(have_matplotlib(), "scripts/report needs matplotlib for /usr/bin/python3")
    def test_an_update_csv_without_its_columns_is_refused(self):
        p = self.run_report("approx", "--out", self.path("out"), "--update", "approx/results.csv")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("lacks the columns", p.stderr)


if __name__ == "__main__":
    unittest.main()
