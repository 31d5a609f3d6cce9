"""What the scripts' tests share: the results columns lsbench writes, read from their one
definition (harness/results_csv.cpp, result_columns(); HARNESS.md "Comparison CSV" describes
them), the older column sets results from before some columns have, and writing a CSV."""
import csv
import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(ROOT, "scripts")


def result_columns():
    """The columns of `lsbench sweep`'s results.csv, in the order lsbench writes them."""
    with open(os.path.join(ROOT, "harness", "results_csv.cpp")) as f:
        body = f.read().split("result_columns() {", 1)[1].split("};", 1)[0]
    return tuple(re.findall(r'"([a-z_]+)"', body))


COLUMNS = result_columns()
# Results from before the repetitions' median, min and max (and everything after them).
OLD_COLUMNS = COLUMNS[:COLUMNS.index("status") + 1]
# Results from the incoherent workloads on, before the `shape` column.
COHERENCE_COLUMNS = COLUMNS[:COLUMNS.index("coherence") + 1]


def write_csv(path, rows, columns=None, comment=None):
    """Writes rows (dicts) as a CSV at path (its folder made), with `# comment` as its first line if
    given; columns default to the first row's keys. Returns path."""
    if os.path.dirname(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        if comment:
            f.write("# %s\n" % comment)
        w = csv.DictWriter(f, fieldnames=list(columns or (rows[0] if rows else COLUMNS)), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    return path


class TempTree:
    """A temporary folder the tests write files into by relative path (folders made); removed
    by remove(). For the tests of the repository checks (layers, function lengths)."""

    def __init__(self, prefix):
        import tempfile
        self.root = tempfile.mkdtemp(prefix=prefix)

    def write(self, rel, text):
        path = os.path.join(self.root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write(text)
        return path

    def remove(self):
        import shutil
        shutil.rmtree(self.root)
