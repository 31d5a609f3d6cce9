"""`scripts/lsb perf` (lsb/perf.py) on a small synthetic perf run with hand-computed ratios: the targets over
Embree and over the N-tree, memory, build, the incoherent kinds, scaling, the --rate column, and
results from before the new columns (mrays_per_s_median/_min/_max, coherence)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from fixtures import COHERENCE_COLUMNS, OLD_COLUMNS, write_csv

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PERF_TABLE = [os.path.join(ROOT, "scripts", "lsb"), "perf"]

# Results from before the repetitions' median, min and max, and those since the incoherent
# workloads (HARNESS.md, "Comparison CSV").
COLUMNS = COHERENCE_COLUMNS

BATCHES = ("primary", "bounce1", "bounce2", "shadow", "diffuse1", "ao", "random")
COHERENCE = {"primary": 0.95, "bounce1": 0.4, "bounce2": 0.3, "shadow": 0.5, "diffuse1": 0.2, "ao": 0.25,
             "random": 0.01}
# Max Mrays/s per batch at 1 thread (every batch 1000 rays). Embree's mean (mrays_per_s) is half
# its max; every other structure's mean, median and max are the same.
EMBREE = dict(primary=20, bounce1=10, bounce2=10, shadow=8, diffuse1=8, ao=16, random=4)
NTREE = dict(primary=15, bounce1=6, bounce2=6, shadow=4.4, diffuse1=4, ao=8, random=1)


def scaled(rates, factor, primary=None):
    out = {b: r * factor for b, r in rates.items()}
    if primary is not None:
        out["primary"] = rates["primary"] * primary
    return out


# Line-space variants over the N-tree, per scene: (params, rates, memory bytes, build s).
# bunny: share=10 is 1.5x everywhere (reaches the target, best); the paper's structure is 1.3x
# but 0.9x on primary (lowest batch below 1.0); mode=table 1.1x on bounce, 1.2x elsewhere.
# dragon: share=10 only 1.1x (below target); mode=table 1.2x (best, not reached), its bounce2
# row a mismatch (so its bounce ratio is over bounce1 alone, marked partial).
VARIANTS = {
    "bunny": [("N=4,d=3", scaled(NTREE, 1.3, primary=0.9), 2e6, 0.5),
              ("N=4,d=3,share=10", scaled(NTREE, 1.5), 1.08e6, 0.2),
              ("N=4,d=3,mode=table", dict(scaled(NTREE, 1.2), bounce1=6 * 1.1, bounce2=6 * 1.1), 1.2e6, 0.25)],
    "dragon": [("N=4,d=3", scaled(NTREE, 1.3, primary=0.9), 2e6, 0.5),
               ("N=4,d=3,share=10", scaled(NTREE, 1.1), 1.08e6, 0.2),
               ("N=4,d=3,mode=table", scaled(NTREE, 1.2), 1.2e6, 0.25)],
}


def row(columns, **cells):
    r = {c: "" for c in columns}
    r.update(scene="bunny", prims="100", rays="1000", threads="1", mismatches="0", ties="0", git_sha="abc",
             cpu="test", date="2026-01-01T00:00:00Z", view="0", repetitions="3", peak_rss_bytes="3e7",
             untraceable="0", status="ok")
    r.update({k: str(v) for k, v in cells.items() if k in columns})
    return r


def structure_rows(columns, scene, structure, params, rates, memory, build, threads=1, mean_factor=1.0, **extra):
    rows = []
    for batch in BATCHES:
        rate = rates[batch]
        cells = dict(scene=scene, structure=structure, params=params, batch=batch, threads=threads, build_s=build,
                     memory_bytes=memory, mrays_per_s=rate * mean_factor, mrays_per_s_median=rate * mean_factor,
                     mrays_per_s_min=rate * mean_factor * 0.9, mrays_per_s_max=rate, coherence=COHERENCE[batch])
        cells.update(extra.get(batch, {}))
        rows.append(row(columns, **cells))
    return rows


def perf_rows(columns=COLUMNS):
    rows = []
    for scene in ("bunny", "dragon"):
        rows += structure_rows(columns, scene, "embree", "", EMBREE, 5e6, 0.1, mean_factor=0.5)
        rows += structure_rows(columns, scene, "embree", "", scaled(EMBREE, 1.9), 5e6, 0.1, threads=2,
                               mean_factor=0.5)
        rows += structure_rows(columns, scene, "grid", "res=8", scaled(EMBREE, 0.5), 3e6, 0.05)
        rows += structure_rows(columns, scene, "ntree", "N=4,d=3", NTREE, 1e6, 0.05)
        rows += structure_rows(columns, scene, "ntree", "N=4,d=3", scaled(NTREE, 1.5), 1e6, 0.05, threads=2)
        for params, rates, memory, build in VARIANTS[scene]:
            extra = {}
            if scene == "dragon" and "mode=table" in params:
                extra = {"bounce2": dict(status="mismatch", mismatches=3, mrays_per_s="", mrays_per_s_median="",
                                         mrays_per_s_min="", mrays_per_s_max="")}
            rows += structure_rows(columns, scene, "linespace", params, rates, memory, build, **extra)
        rows += [row(columns, scene=scene, structure="octree", params="depth=5,leaf=8", batch=b, status="failed",
                     build_s="", memory_bytes="", mrays_per_s="") for b in ("primary", "shadow")]
    return rows


class PerfTable(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="lsb_perf_table_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def table(self, rows, columns=COLUMNS, *args):
        write_csv(os.path.join(self.dir, "results.csv"), rows, columns)
        out = os.path.join(self.dir, "perf.md")
        p = subprocess.run([sys.executable, *PERF_TABLE, self.dir, "--out", out] + list(args), capture_output=True,
                           text=True, cwd=ROOT)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(out) as fh:
            return fh.read()

    def section(self, text, heading):
        start = text.index(heading)
        end = text.find("\n## ", start + 1)
        return text[start:end if end >= 0 else len(text)]

    def test_over_embree_with_the_max_rate(self):
        text = self.table(perf_rows())
        self.assertIn("`mrays_per_s_max`, the max over repetitions", text)
        self.assertIn("Ratios at 1 thread", text)
        # ntree over Embree (max): primary 15/20, bounce 6/10, shadow 4.4/8, diffuse 4/8, ao 8/16,
        # random 1/4; paper-frame = Embree's time (1000/20 + 1000/10 + 1000/10 + 1000/8 = 375)
        # over the N-tree's (1000/15 + 1000/6 + 1000/6 + 1000/4.4 = 627.27) = 0.598.
        section = self.section(text, "## 1.")
        self.assertIn("| bunny | ntree:N=4,d=3 | 0.75 ✓ | 0.60 ✓ | 0.55 ✓ | 0.50 | 0.50 | 0.25 | 0.60 |", section)
        # The line space's 0.9x primary over the N-tree is 0.675 over Embree: below 0.7.
        self.assertIn("| bunny | linespace:N=4,d=3 | 0.68 ✗ | 0.78 ✓ |", section)
        self.assertIn("| geomean (2 of 2 scenes) | ntree | **0.75** ✓ | **0.60** ✓ | **0.55** ✓ |", section)
        self.assertIn("- ntree: reached", section)
        self.assertIn("- linespace: not reached", section)

    def test_beside_embrees_query_modes_with_what_was_chosen(self):
        rows = perf_rows()
        for scene in ("bunny", "dragon"):  # Embree's packet8 at 2x single's max, an auto=1 N-tree at 1.5x the N-tree
            rows += structure_rows(COLUMNS, scene, "embree", "mode=packet8", scaled(EMBREE, 2.0), 5e6, 0.1)
            rows += structure_rows(COLUMNS, scene, "ntree", "N=12,d=6,auto=1", scaled(NTREE, 1.5), 1e6, 0.3)
        settings = {"N=4,d=3,mode=table": "M=3", "N=12,d=6,auto=1": "auto_N=7,auto_tried=4..12,auto_sample=1/4"}
        for r in rows:
            r["accel_settings"] = settings.get(r["params"], "")
        section = self.section(self.table(rows, COLUMNS + ("accel_settings",)), "## 7.")
        self.assertIn("(single, packet8)", section)
        self.assertNotIn("over stream", section, "a mode the run lacks has no column")
        # paper-frame: the N-tree 0.598 of Embree single, half that of packet8.
        self.assertIn("| bunny | ntree:N=4,d=3 | - | 0.60 | 0.30 |", section)
        self.assertIn("| bunny | ntree:N=12,d=6,auto=1 | N=7 | 0.90 | 0.45 |", section)
        self.assertIn("| bunny | linespace:N=4,d=3,mode=table | M=3 |", section)

    def test_the_strongest_family_member_per_scene_and_kind(self):
        text = self.table(perf_rows())
        section = self.section(text, "## 8.")
        # bunny: share=10 (1.5x the N-tree) is the best everywhere: ao 12 / 16; dragon: mode=table
        # (1.2x) on primary, 18 / 20, the paper's structure (1.3x) on random, 1.3 / 4.
        self.assertIn("| bunny |", section)
        self.assertIn("0.75 linespace:N=4,d=3,share=10 |", section)
        self.assertIn("| dragon | 0.90 linespace:N=4,d=3,mode=table |", section)
        self.assertIn("0.33 linespace:N=4,d=3 |", section)
        # random: the geometric mean of 1.5 / 4 and 1.3 / 4 is 0.349; primary's is above 1.
        self.assertIn("**0.35** ✗ |", section)
        self.assertIn("- geomean >= 0.6 on every kind: not reached (lowest: 0.35)", section)
        self.assertIn("- >= 1.0 on a scene and kind: reached (highest: 1.1", section)
        self.assertIn("bunny primary)", section)
        self.assertNotIn("sphereflake >=", section.split("\n\n", 2)[2], "no sphereflake rows, no sphereflake line")
        self.assertIn("| 8. strongest N-tree family over Embree", text)

    def test_variants_over_the_ntree(self):
        section = self.section(self.table(perf_rows()), "## 2.")
        # (its lowest batch is 1.5 too, on any of its batches)
        self.assertRegex(section, r"\| bunny \| share=10 \| N=4,d=3 \| 1.50 \| 1.50 ✓ \| 1.50 ✓ \| 1.50 \| 1.50 \| "
                                  r"1.50 \| 1.50 \| 1.50 \(\w+\) ✓ \| \*\*best\*\*, reached \|")
        # The paper's structure: 1.3x, but 0.9x on primary: the lowest batch is below 1.0.
        self.assertIn("| bunny | paper (every node) | N=4,d=3 | 0.90 | 1.30 ✓ | 1.30 ✓ |", section)
        self.assertIn("0.90 (primary) ✗ | not reached |", section)
        # dragon: share=10 only 1.1x, below the 1.25 target.
        self.assertIn("| dragon | share=10 | N=4,d=3 | 1.10 | 1.10 ✗ | 1.10 ✗ |", section)
        # dragon's mode=table lacks bounce2 (a mismatch): its bounce ratio is over bounce1 alone.
        self.assertIn("| dragon | mode=table | N=4,d=3 | 1.20 | 1.20† ✗ | 1.20 ✗ |", section)
        self.assertIn("- bunny: best share=10, reached", section)
        self.assertIn("- dragon: best mode=table, not reached", section)
        self.assertIn("reaches it on 1 of 2 scenes: not reached; one variant on every scene: none", section)

    def test_memory_build_and_the_summary(self):
        text = self.table(perf_rows())
        memory = self.section(text, "## 3.")
        self.assertIn("| bunny | paper (every node) | 1.00 | 2.00 | +100.0 % ✗ |", memory)
        self.assertIn("| bunny | share=10 | 1.00 | 1.08 | +8.0 % ✓ |", memory)
        self.assertIn("| bunny | mode=table | 1.00 | 1.20 | +20.0 % ✓ |", memory)
        self.assertIn("- bunny: share=10 (+8.0 %): primary 1.50, bounce 1.50", memory)
        build = self.section(text, "## 4.")
        self.assertIn("| bunny | linespace:N=4,d=3 | 0.500 | 0.100 | 5.00 ✗ |", build)
        self.assertIn("| bunny | linespace:N=4,d=3,share=10 | 0.200 | 0.100 | 2.00 ✓ |", build)
        summary = self.section(text, "## Summary")
        self.assertIn("| 3. memory a variant adds to the N-tree: <= +30 %, every scene | reached by share=10, "
                      "mode=table; not by paper (every node) |", summary)

    def test_incoherent_workloads_and_coherence(self):
        section = self.section(self.table(perf_rows()), "## 5.")
        self.assertIn("| bunny | *coherence* | 0.95 | 0.20 | 0.25 | 0.01 | - |", section)
        self.assertIn("| bunny | embree (Mrays/s) | 20.000 | 8.000 | 16.000 | 4.000 | 0.200 |", section)
        self.assertIn("| bunny | grid:res=8 | 0.50 | 0.50 | 0.50 | 0.50 | 0.200 |", section)
        self.assertIn("| bunny | ntree:N=4,d=3 | 0.75 | 0.50 | 0.50 | 0.25 | 0.067 |", section)

    def test_scaling_and_rows_not_counted(self):
        text = self.table(perf_rows())
        scaling = self.section(text, "## 6.")
        self.assertIn("| bunny | embree | 1.90 | 1.90 | 1.90 | 1.90 | 1.90 | 1.90 | 1.90 ✓ |", scaling)
        self.assertIn("| bunny | ntree:N=4,d=3 | 1.50 | 1.50 | 1.50 | 1.50 | 1.50 | 1.50 | 1.50 ✗ |", scaling)
        self.assertNotIn("grid", scaling)  # only at 1 thread
        self.assertIn("- bunny octree:depth=5,leaf=8, 1 thread: failed (primary, shadow)", text)
        self.assertIn("- dragon linespace:N=4,d=3,mode=table, 1 thread: mismatch (bounce2)", text)
        self.assertNotIn("octree", self.section(text, "## 5."))

    def test_the_mean_rate(self):
        text = self.table(perf_rows(), COLUMNS, "--rate", "mean")
        self.assertIn("`mrays_per_s`, the mean over repetitions (`--rate mean`)", text)
        # Embree's mean is half its max: the N-tree's primary is 15 / 10.
        self.assertIn("| bunny | ntree:N=4,d=3 | 1.50 ✓ | 1.20 ✓ | 1.10 ✓ |", text)

    def test_results_without_the_new_columns_fall_back_to_the_mean(self):
        rows = [r for r in perf_rows(OLD_COLUMNS) if r["batch"] in ("primary", "bounce1", "bounce2", "shadow")]
        text = self.table(rows, OLD_COLUMNS)
        self.assertIn("`mrays_per_s`, the mean over repetitions: `--rate max` asks for `mrays_per_s_max`, which "
                      "these results lack", text)
        self.assertIn("| scene | structure | primary | bounce | shadow | paper-frame |", text)
        self.assertIn("| bunny | ntree:N=4,d=3 | 1.50 ✓ | 1.20 ✓ | 1.10 ✓ | 1.20 |", text)
        self.assertIn("These results have no diffuse, ao or random batches.", text)
        self.assertNotIn("coherence*", text)

    def test_the_committed_perf_run_still_reads(self):
        out = os.path.join(self.dir, "old.md")
        p = subprocess.run([sys.executable, *PERF_TABLE, os.path.join(ROOT, "results", "perf-256"), "--out", out],
                           capture_output=True, text=True, cwd=ROOT)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(out) as fh:
            text = fh.read()
        for heading in ("## Summary", "## 1.", "## 2.", "## 3.", "## 4.", "## 5.", "## 6."):
            self.assertIn(heading, text)


if __name__ == "__main__":
    unittest.main()
