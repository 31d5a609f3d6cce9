"""`scripts/lsb check commits` (lsb/checks/commits.py): the history since the rule began keeps it, and each breach is caught."""
import os
import subprocess
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from lsb.checks import commits  # noqa: E402

CHECK = [os.path.join(ROOT, "scripts", "lsb"), "check", "commits"]


def load():
    return commits


class CheckCommits(unittest.TestCase):
    def test_the_history_since_the_rule_began_keeps_it(self):
        p = subprocess.run([sys.executable, *CHECK], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)

    def test_a_good_message_passes(self):
        self.assertEqual(load().breaches("Skip empty nodes with one lookup\n\nBody: 1.10x, 3 rounds.\n"), [])

    def test_each_breach_is_named(self):
        breaches = load().breaches
        self.assertIn("subject is 73 characters (at most 72)", breaches("x" * 73 + "\n\nbody\n"))
        self.assertIn("subject ends with a full stop", breaches("Fix the grid.\n\nbody\n"))
        self.assertEqual(breaches("Fix the grid\n"), ["no body (the evidence: what was measured, how, the counts)"])
        self.assertEqual(breaches("Fix the grid\nbody right away\n"), ["no blank line after the subject"])
        self.assertEqual(breaches("Fix the grid\n\n\n"), ["no body (the evidence: what was measured, how, the counts)"])


if __name__ == "__main__":
    unittest.main()
