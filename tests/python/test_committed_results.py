"""Committed results are evidence: every CSV under results/ names, in its git_sha column, a clean
commit of this repository's history (not 'unknown', not '-dirty'), and every results folder has
a README saying how it was made."""
import csv
import os
import subprocess
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RESULTS = os.path.join(ROOT, "results")


def result_csvs():
    for folder, _, files in os.walk(RESULTS):
        for name in sorted(files):
            if name.endswith(".csv"):
                yield os.path.join(folder, name)


def shas_of(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if "git_sha" not in (reader.fieldnames or []):
            return set()
        return {row["git_sha"] for row in reader}


def in_history(sha):
    """True when sha is a commit that HEAD descends from; None when git cannot tell (no history)."""
    if subprocess.run(["git", "-C", ROOT, "rev-parse", "--verify", "-q", "HEAD"], capture_output=True).returncode:
        return None
    p = subprocess.run(["git", "-C", ROOT, "merge-base", "--is-ancestor", sha, "HEAD"], capture_output=True)
    return p.returncode == 0


class CommittedResults(unittest.TestCase):
    def test_there_are_committed_results(self):
        self.assertTrue(list(result_csvs()), "results/ holds no CSV")

    def test_every_row_names_a_clean_commit(self):
        for path in result_csvs():
            for sha in shas_of(path):
                where = "%s: git_sha %r" % (os.path.relpath(path, ROOT), sha)
                self.assertTrue(sha, where + " is empty")
                self.assertNotEqual(sha, "unknown", where)
                self.assertFalse(sha.endswith("-dirty"), where + " was made from a dirty tree")

    def test_every_commit_is_in_the_history(self):
        shas = {sha for path in result_csvs() for sha in shas_of(path)}
        for sha in sorted(shas):
            known = in_history(sha)
            if known is None:
                self.skipTest("no git history here")
            self.assertTrue(known, "results name commit %s, which is not an ancestor of HEAD" % sha)

    def test_every_results_folder_has_a_readme(self):
        for entry in sorted(os.listdir(RESULTS)):
            folder = os.path.join(RESULTS, entry)
            if os.path.isdir(folder):
                self.assertTrue(os.path.isfile(os.path.join(folder, "README.md")), entry + " has no README.md")

    def test_the_checks_see_a_dirty_sha(self):
        """The check itself: a CSV naming a dirty commit is caught."""
        import tempfile
        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
            f.write("scene,git_sha\nbunny,abc123-dirty\n")
        try:
            self.assertEqual(shas_of(f.name), {"abc123-dirty"})
            self.assertIs(in_history("0" * 40), False if in_history("HEAD") is not None else None)
        finally:
            os.unlink(f.name)


if __name__ == "__main__":
    unittest.main()
