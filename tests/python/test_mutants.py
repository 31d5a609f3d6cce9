"""scripts/mutants.csv still applies to the tree: every mutant's file exists and its `find`
occurs exactly once there (what scripts/mutate needs before it mutates anything), ids are
unique, and every mutant changes something. Code that moves must take its mutants along."""
import csv
import importlib.machinery
import importlib.util
import os
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MUTANTS = os.path.join(ROOT, "scripts", "mutants.csv")


def load_mutate():
    """scripts/mutate as a module (it has no .py suffix)."""
    loader = importlib.machinery.SourceFileLoader("mutate", os.path.join(ROOT, "scripts", "mutate"))
    spec = importlib.util.spec_from_loader("mutate", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def mutants():
    with open(MUTANTS, encoding="utf-8") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def problems(rows, root=ROOT):
    """One line per mutant that would not apply, or that is not a mutant."""
    out, seen = [], set()
    for m in rows:
        if m["id"] in seen:
            out.append("%s: the id is taken twice" % m["id"])
        seen.add(m["id"])
        if not m["find"] or m["find"] == m["replace"]:
            out.append("%s: find is empty or the same as replace" % m["id"])
        path = os.path.join(root, m["file"])
        if not os.path.isfile(path):
            out.append("%s: no file %s" % (m["id"], m["file"]))
            continue
        with open(path, encoding="utf-8") as f:
            found = f.read().count(m["find"])
        if found != 1:
            out.append("%s: find occurs %d times in %s, not once: %r" % (m["id"], found, m["file"], m["find"]))
    return out


class MutantsTable(unittest.TestCase):
    def test_every_mutant_applies_exactly_once_in_a_file_that_exists(self):
        rows = mutants()
        self.assertGreaterEqual(len(rows), 15)
        self.assertEqual(problems(rows), [])
        for m in rows:
            self.assertTrue(m["what"], m["id"] + ": says what it breaks")

    def test_scripts_mutate_reads_the_same_table(self):
        self.assertEqual([m["id"] for m in load_mutate().read_mutants(MUTANTS)], [m["id"] for m in mutants()])

    def test_no_mutant_is_killed_by_this_check(self):
        # This test fails on every mutated tree (the find is gone), so scripts/mutate leaves it out
        # of each run, and nothing else.
        cmd = load_mutate().ctest_command("build-mutate", 2, None, True)
        excluded = cmd[cmd.index("-E") + 1]
        self.assertRegex("python.test_mutants", excluded)
        for other in ("python.test_mutants_extra", "python.test_merge", "Update.WideNodesCountInTwoBytes"):
            self.assertNotRegex(other, excluded)
        self.assertIn("--stop-on-failure", cmd)
        self.assertNotIn("--stop-on-failure", load_mutate().ctest_command("b", 2, "Update", False))

    def test_a_stale_or_ambiguous_find_is_reported(self):
        rows = [{"id": "gone", "file": "no/such/file.cpp", "find": "x", "replace": "y", "what": "", "note": ""},
                {"id": "twice", "file": "scripts/mutants.csv", "find": "id", "replace": "ID", "what": "", "note": ""},
                {"id": "moved", "file": "scripts/mutate", "find": "not in scripts/mutate" + "!", "replace": "y",
                 "what": "", "note": ""},
                {"id": "noop", "file": "scripts/mutate", "find": "def main(argv):", "replace": "def main(argv):",
                 "what": "", "note": ""}]
        found = problems(rows)
        self.assertEqual(len(found), 4, found)
        self.assertIn("gone: no file no/such/file.cpp", found[0])
        self.assertRegex(found[1], r"^twice: find occurs \d+ times")
        self.assertIn("moved: find occurs 0 times in scripts/mutate", found[2])
        self.assertIn("noop: find is empty or the same as replace", found[3])


if __name__ == "__main__":
    unittest.main()
