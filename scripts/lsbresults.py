"""The results CSVs of lsbench (HARNESS.md, "Comparison CSV"), read the same way by every script:
the rows, the row key, batch kinds and ray-weighted rates. Python 3 standard library only."""
import csv
import math
import os
import re
import sys
from collections import defaultdict

# What identifies a row; `lsbench sweep --resume` keys its finished rows the same way.
KEY = ("scene", "structure", "params", "batch", "view", "threads")
COUNTERS = ("node_visits_per_ray", "prim_tests_per_ray", "ls_lookups_per_ray", "ls_skips_per_ray")
# Batches numbered by bounce (bounce1..bounce10, diffuse1..diffuse10): one kind per name.
NUMBERED_BATCH = re.compile(r"(bounce|diffuse)\d+")
# The throughput columns over the repetitions: mrays_per_s is their mean (HARNESS.md).
RATE_COLUMNS = {"mean": "mrays_per_s", "median": "mrays_per_s_median", "min": "mrays_per_s_min",
                "max": "mrays_per_s_max"}


def results_path(path):
    """The CSV a path names: a folder means FOLDER/results.csv."""
    return os.path.join(path, "results.csv") if os.path.isdir(path) else path


def read_rows(path, required=(), who=None):
    """The rows of a results CSV (or FOLDER/results.csv) as dicts, lines starting with `#` skipped.
    Exits with a message naming the script (`who`) when the file is missing or lacks a column of
    `required`."""
    who = who or os.path.basename(sys.argv[0])
    path = results_path(path)
    if not os.path.exists(path):
        sys.exit(f"{who}: {path} does not exist")
    with open(path, newline="") as f:
        reader = csv.DictReader(line for line in f if not line.startswith("#"))
        rows = list(reader)
        missing = sorted(set(required) - set(reader.fieldnames or ()))
    if missing:
        sys.exit(f"{who}: {path} lacks the columns {missing}")
    return rows


def row_key(row):
    """The row's KEY values; a file from before the threads column gets "" for it."""
    return tuple((row.get(k) or "") if k == "threads" else row[k] for k in KEY)


def label_of(structure, params):
    """"linespace:N=9,d=3", or "embree" for a structure without parameters."""
    return structure + (":" + params if params else "")


def label(row):
    """The row's structure with its parameters, as label_of."""
    return label_of(row["structure"], row["params"])


def params_dict(params):
    """"N=9,d=3" -> {"N": "9", "d": "3"}."""
    return dict(p.split("=", 1) for p in params.split(",") if "=" in p)


def number(text):
    """A CSV cell as a float; None for an empty cell (a counter that does not apply)."""
    return float(text) if text not in ("", None) else None


def rate_of(row, column="mrays_per_s"):
    """A row's Mrays/s from a throughput column (RATE_COLUMNS); mrays_per_s, the mean, when the
    row lacks that column or its cell is empty (results from before the column); None when
    untimed."""
    value = number(row.get(column))
    return value if value is not None else number(row.get("mrays_per_s"))


def kind_of(batch):
    """The kind a batch counts for: bounce1..bounce10 -> "bounce", diffuse1.. -> "diffuse";
    any other batch (primary, shadow, ao, ...) is its own kind."""
    numbered = NUMBERED_BATCH.fullmatch(batch)
    return numbered.group(1) if numbered else batch


def ratio(a, b):
    """a / b, or None when either is missing or b is 0."""
    return None if a is None or b is None or b == 0 else a / b


def geomean(values):
    """The geometric mean of positive values; None for none."""
    values = list(values)
    if not values:
        return None
    return math.exp(sum(math.log(v) for v in values) / len(values))


class StructureRun:
    """One structure on one scene at one thread count, over the batches (and views) added to it.

    The rate of a kind is its traceable rays over the summed time of its batches, so each batch
    weighs by its rays (a ray-weighted harmonic mean of the batch rates); "frame" is every batch.
    Counters are per traced ray, weighted the same way. A kind with a traced but untimed batch
    has no rate; a batch without traceable rays weighs nothing. The rate of a batch is its
    `rate_column` (default mrays_per_s, the mean over repetitions; see rate_of)."""

    def __init__(self, structure, params, rate_column="mrays_per_s"):
        self.structure, self.params = structure, params
        self.rate_column = rate_column
        self.label = label_of(structure, params)
        self.traced = defaultdict(float)      # traceable rays per kind
        self.seconds = defaultdict(float)     # summed batch time per kind: traced / rate
        self.untimed = set()                  # kinds with a traced but untimed batch
        self.counter_sums = defaultdict(lambda: defaultdict(float))  # kind -> counter -> value x traced
        self.uncounted = defaultdict(set)     # kind -> counters missing from one of its batches
        self.batch_rate = {}                  # (batch, view) -> Mrays/s of each timed batch
        self.batch_traced = {}                # (batch, view) -> its traceable rays
        self.batch_coherence = {}             # (batch, view) -> the batch's coherence, where the row has it
        self.batches = set()                  # (batch, view) of every row added
        self.memory_bytes = self.build_s = self.peak_rss_bytes = None

    def add(self, row):
        """Counts one row (one batch of one view) in its kind and in the frame."""
        traced = float(row["rays"]) - float(row.get("untraceable") or 0)
        rate = rate_of(row, self.rate_column)
        batch = (row["batch"], row.get("view", ""))
        self.batches.add(batch)
        self.batch_traced[batch] = traced
        if rate:
            self.batch_rate[batch] = rate
        coherence = number(row.get("coherence"))
        if coherence is not None:
            self.batch_coherence[batch] = coherence
        for kind in (kind_of(row["batch"]), "frame"):
            self.traced[kind] += traced
            if rate:
                self.seconds[kind] += traced / (rate * 1e6)
            elif traced > 0:
                self.untimed.add(kind)
            if traced > 0:  # an empty batch has no per-ray counters
                self._add_counters(kind, row, traced)
        self.memory_bytes = number(row["memory_bytes"])
        self.build_s = number(row["build_s"])
        peak = number(row.get("peak_rss_bytes"))
        if peak:
            self.peak_rss_bytes = max(self.peak_rss_bytes or 0, peak)

    def _add_counters(self, kind, row, traced):
        for name in COUNTERS:
            value = number(row.get(name))
            if value is None:
                self.uncounted[kind].add(name)
            else:
                self.counter_sums[kind][name] += value * traced

    def mrays(self, kind="frame"):
        """Mrays/s of a kind; None when it has no timed rays or an untimed batch."""
        if kind in self.untimed or self.seconds[kind] == 0:
            return None
        return self.traced[kind] / self.seconds[kind] / 1e6

    def mrays_over(self, batches):
        """Mrays/s over some of the batches ((batch, view) pairs), ray-weighted like a kind; None
        when none of them has traced rays or one with traced rays is untimed."""
        traced = seconds = 0.0
        for b in batches:
            rays = self.batch_traced.get(b, 0.0)
            if rays <= 0:
                continue
            if b not in self.batch_rate:
                return None
            traced += rays
            seconds += rays / (self.batch_rate[b] * 1e6)
        return traced / seconds / 1e6 if seconds > 0 else None

    def counter(self, kind, name):
        """A counter per traced ray of a kind; None when a batch of the kind lacks it."""
        if name in self.uncounted[kind] or self.traced[kind] == 0:
            return None
        return self.counter_sums[kind][name] / self.traced[kind]

    @property
    def memory_mb(self):
        return (self.memory_bytes or 0) / 1e6

    @property
    def peak_mb(self):
        return None if self.peak_rss_bytes is None else self.peak_rss_bytes / 1e6
