"""lsb.evidence: every committed folder a claim is deferred to exists with a README that gives the
command the table says remakes it, so that a report's "decided in ..." never points nowhere."""
import os
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from lsb import evidence  # noqa: E402


class Evidence(unittest.TestCase):
    def test_every_deciding_folder_is_committed_with_its_command(self):
        self.assertEqual(sorted(evidence.DECIDED_BY), list("abcdefghij"))
        for key, folders in evidence.DECIDED_BY.items():
            self.assertTrue(folders, "claim (%s) names no folder that decides it" % key)
            for folder in folders:
                self.assertIn(folder, evidence.COMMANDS, folder)
                self.assertTrue(os.path.isfile(os.path.join(ROOT, folder, "README.md")), folder + "/README.md")

    def test_a_command_is_found_from_a_file_in_its_folder(self):
        self.assertEqual(evidence.command_of("results/memory/memory.csv"), evidence.COMMANDS["results/memory"])
        self.assertEqual(evidence.command_of("../results/future/"), evidence.COMMANDS["results/future"])
        self.assertIsNone(evidence.command_of("runs/main"))


if __name__ == "__main__":
    unittest.main()
