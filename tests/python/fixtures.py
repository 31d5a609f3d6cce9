"""What the scripts' tests share: the results columns lsbench writes (lsb.results.RESULT_COLUMNS,
which test_lsbresults.py checks against `lsbench columns`, the column table of
harness/result_columns.cpp), the older column sets results from before some columns have, and
writing a CSV."""
import csv
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(ROOT, "scripts")
LSB = os.path.join(SCRIPTS, "lsb")  # the report-side tools: python3 LSB CMD ARGS...
sys.path.insert(0, SCRIPTS)
from lsb.results import RESULT_COLUMNS as COLUMNS  # noqa: E402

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
