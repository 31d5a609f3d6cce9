"""The README is the front door: at most 150 lines, no line over 200 characters outside code
blocks, the answer table within its first 40 lines and the forest plot within its first 60, every
link to a file of the repository resolving (issue 35)."""
import os
import re
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def readme_lines():
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
        return f.read().splitlines()


def outside_code(lines):
    """(number, line) of the lines outside fenced code blocks, numbered from 1."""
    fenced = False
    for n, line in enumerate(lines, 1):
        if line.startswith("```"):
            fenced = not fenced
            continue
        if not fenced:
            yield n, line


class FrontDoor(unittest.TestCase):
    def test_short_and_narrow(self):
        lines = readme_lines()
        self.assertLessEqual(len(lines), 150)
        wide = [(n, len(line)) for n, line in outside_code(lines) if len(line) > 200]
        self.assertEqual(wide, [], "README lines over 200 characters: (line, length)")

    def test_the_answer_comes_first(self):
        lines = readme_lines()
        table = [n for n, line in enumerate(lines, 1) if line.startswith("| [(a)](results/VERDICTS.md#claim-a)")]
        self.assertTrue(table and table[0] <= 40, "the answer table's first row must be within line 40: %s" % table)
        keys = [line[4] for line in lines if line.startswith("| [(")]
        self.assertEqual(keys, list("abcdefghij"))
        plot = [n for n, line in enumerate(lines, 1) if line.startswith("![") and "results/forest.png" in line]
        self.assertTrue(plot and plot[0] <= 60, "the forest plot must be within line 60: %s" % plot)
        self.assertTrue(os.path.isfile(os.path.join(ROOT, "results", "forest.png")))

    def test_links_resolve(self):
        for n, line in outside_code(readme_lines()):
            for target in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", line):
                if "://" in target:
                    continue
                self.assertTrue(os.path.exists(os.path.join(ROOT, target)), "README line %d links %s" % (n, target))


if __name__ == "__main__":
    unittest.main()
