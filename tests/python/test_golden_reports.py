"""No behaviour change by accident: `lsb report` and `lsb perf` over the committed
results/ give Markdown byte for byte as tests/python/golden/ holds, and the same figures (by
sha256 where the matplotlib is the one golden/figures.txt names, else by name only). About 25 s
on the 2-core machine, nearly all of it the report's plots. A change meant: golden/regenerate."""
import os
import shutil
import tempfile
import unittest

import golden_outputs


@unittest.skipIf(golden_outputs.matplotlib_version() is None, "scripts/report needs matplotlib to plot")
class GoldenReports(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix="lsb_golden_test_")
        cls.texts, cls.shas = golden_outputs.produce(cls.work)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work)

    def test_markdown_is_byte_identical(self):
        for name, text in self.texts.items():
            with open(os.path.join(golden_outputs.GOLDEN, name), encoding="utf-8") as f:
                golden = f.read()
            self.assertEqual(text, golden, "%s differs from tests/python/golden/%s (a change meant? run "
                             "tests/python/golden/regenerate)" % (name, name))

    def test_same_figures(self):
        version, golden = golden_outputs.read_manifest()
        self.assertEqual(sorted(self.shas), sorted(golden))
        if golden_outputs.matplotlib_version() != version:
            print("test_golden_reports: matplotlib %s, the goldens' is %s: figures compared by name only"
                  % (golden_outputs.matplotlib_version(), version))
            return
        for name, sha in golden.items():
            self.assertEqual(self.shas[name], sha, "%s differs from the golden's sha256" % name)


if __name__ == "__main__":
    unittest.main()
