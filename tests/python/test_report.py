"""lsb/report.py, the report's command line (`python3 scripts/lsb report`): --readme replaces only
the README's reproduction block and needs --verdicts, a README without the markers exits 2 and
writes nothing, and the committed 256 results from before the newer columns still report. The
synthetic results are test_report_paper's."""
import os
import shutil
import subprocess
import tempfile
import unittest

from test_report_paper import REPORT, ROOT, Synthetic, have_matplotlib, table1_spec, table2_spec, write_results

from lsb import readme  # noqa: E402  (test_report_paper puts scripts/ on the path)


class Readme(Synthetic):
    README = ("# project\n\nSome text.\r\n\n## Reproduction\n\n" + readme.BEGIN + "\n(not yet measured)\n" + readme.END
              + "\n\n## After\n\ntrailing text without a final newline")

    def run_report(self, *args):
        return subprocess.run(["/usr/bin/python3", REPORT, "report"] + list(args), capture_output=True, text=True, cwd=self.dir)

    def test_replace_readme_changes_only_the_block(self):
        path = self.path("README.md")
        with open(path, "w", newline="") as f:
            f.write(self.README)
        self.assertIsNone(readme.replace_readme(path, "- one\n- two"))
        with open(path, newline="") as f:
            text = f.read()
        head, tail = self.README.split(readme.BEGIN)[0], self.README.split(readme.END)[1]
        self.assertTrue(text.startswith(head + readme.BEGIN + "\n- one\n- two\n" + readme.END))
        self.assertTrue(text.endswith(readme.END + tail))
        self.assertEqual(text, head + readme.BEGIN + "\n- one\n- two\n" + readme.END + tail)

    def test_replace_readme_refuses_without_markers(self):
        path = self.path("README.md")
        with open(path, "w") as f:
            f.write("# no markers\n")
        self.assertIn("lacks the markers", readme.replace_readme(path, "x"))
        with open(path) as f:
            self.assertEqual(f.read(), "# no markers\n")

    @unittest.skipUnless(have_matplotlib(), "scripts/report needs matplotlib for /usr/bin/python3")
    def test_readme_from_the_command_line(self):
        write_results(self.path("results", "t1"), table1_spec(False), "t1sha", spread=0.05)
        write_results(self.path("results", "t2"), table2_spec(False), "t2sha", spread=0.05)
        path = self.path("README.md")
        with open(path, "w", newline="") as f:
            f.write(self.README)
        args = ("results/t1", "results/t2", "--out", self.path("out"), "--readme", path, "--verdicts",
                self.path("results", "VERDICTS.md"))
        p = self.run_report(*args)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(path, newline="") as f:
            text = f.read()
        before, rest = text.split(readme.BEGIN)
        block, after = rest.split(readme.END)
        self.assertEqual(before, self.README.split(readme.BEGIN)[0])
        self.assertEqual(after, self.README.split(readme.END)[1])
        self.assertIn("From `results/t1/` (commit t1sha),\n`results/t2/` (commit t2sha);", block)
        # the answer's first sentence, from claims (a) and (b): no range typed by hand
        self.assertRegex(" ".join(block.split()), r"^The paper claims its line space makes the N-tree 1\.17-1\.39× faster\. "
                                                  r"On our runs of its workload it does not: the line space runs at "
                                                  r"0\.90-1\.87× of its own N-tree\.")
        lines = [line for line in block.splitlines() if line.startswith("| [(")]
        self.assertEqual([line[4] for line in lines], list("abcdefghij"))  # (i), (j): the paper's future work
        self.assertIn("| [(a)](results/VERDICTS.md#claim-a) |", block)
        self.assertIn("![T_ntree/T_LS per scene and batch kind, with the paper's values](results/forest.png)", block)
        with open(self.path("results", "VERDICTS.md")) as f:
            verdicts_md = f.read()
        self.assertIn('### <a id="claim-a"></a>(a) The line space is beneficial in all cases', verdicts_md)
        self.assertIn("- `t1/` (commit t1sha)", verdicts_md)  # the evidence, relative to VERDICTS.md
        with open(self.path("out", "report.md")) as f:
            md = f.read()
        head = md.splitlines()[:30]  # the report opens with the answer and the forest plot
        self.assertEqual(sum(1 for line in head if line.startswith("| [(")), 10)
        self.assertIn("![T_ntree/T_LS per scene and batch kind](forest.png)", head)
        self.assertIn("## The paper's claims, one by one", md)
        self.assertRegex(md, r"1\.03 \[0\.\d\d, 1\.\d\d\] \(within noise\)")
        for png in ("paper_table1.png", "paper_table2.png", "frame_time.png", "table2_gain.png", "forest.png"):
            self.assertTrue(os.path.getsize(self.path("out", png)) > 0, png)
        self.assertTrue(os.path.getsize(self.path("results", "forest.png")) > 0)

        # again: the block is replaced, not added to
        p = self.run_report(*args)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(path, newline="") as f:
            self.assertEqual(f.read(), text)

    @unittest.skipUnless(have_matplotlib(), "scripts/report needs matplotlib for /usr/bin/python3")
    def test_readme_without_markers_exits_2_and_writes_nothing(self):
        write_results(self.path("results", "t1"), table1_spec(), "t1sha")
        path = self.path("README.md")
        with open(path, "w") as f:
            f.write("# no markers\n")
        p = self.run_report("results/t1", "--out", self.path("out"), "--readme", path, "--verdicts",
                            self.path("VERDICTS.md"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("lacks the markers", p.stderr)
        p = self.run_report("results/t1", "--out", self.path("out"), "--readme", path)
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("--readme needs --verdicts", p.stderr)
        with open(path) as f:
            self.assertEqual(f.read(), "# no markers\n")
        self.assertFalse(os.path.exists(self.path("out", "report.md")))


class OldResults(unittest.TestCase):
    @unittest.skipUnless(have_matplotlib(), "scripts/report needs matplotlib for /usr/bin/python3")
    def test_the_committed_256_results_still_report(self):
        """results/paper-table1-256: view 0 only, no min/max or shape columns, no faithful tree."""
        out = tempfile.mkdtemp(prefix="lsb_report_old_")
        try:
            p = subprocess.run(["/usr/bin/python3", REPORT, "report", os.path.join(ROOT, "results", "paper-table1-256"), "--out",
                                out], capture_output=True, text=True, cwd=ROOT)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            with open(os.path.join(out, "report.md")) as f:
                md = f.read()
            self.assertIn("## The paper's Table 1 and ours", md)
            self.assertIn("no noise marking", md)
            self.assertNotIn("(within noise)", md)
            self.assertIn("| [(c)](#claim-c) | The optimal N is 6-10 and d 3-4 | N 6-10, d 3-4 | - | not measured here |",
                          md)
            self.assertIn("- (c): decided in `results/paper-table1/` (`SCENES=S scripts/reproduce", md)
        finally:
            shutil.rmtree(out)


if __name__ == "__main__":
    unittest.main()
