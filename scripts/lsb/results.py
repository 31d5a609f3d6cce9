"""The results CSVs of lsbench (HARNESS.md, "Comparison CSV"), read the same way by every script:
rows, row key, batch kinds, ray-weighted rates, the time per frame with its spread (FrameTime,
TimeRatio), the `shape` column and the update CSV's columns. Python 3 standard library only."""
import csv
import math
import os
import re
import sys
from collections import defaultdict, namedtuple

from lsb.paired import paired_ratio, parse_rounds

# The columns `lsbench` writes, in order (harness/result_columns.cpp; HARNESS.md, "Comparison CSV";
# tests/python/test_lsbresults.py checks this list against `lsbench columns`).
RESULT_COLUMNS = ("scene", "prims", "structure", "params", "batch", "rays", "threads", "build_s", "memory_bytes",
                  "mrays_per_s", "node_visits_per_ray", "prim_tests_per_ray", "ls_lookups_per_ray",
                  "ls_skips_per_ray", "mismatches", "ties", "git_sha", "cpu", "date", "view", "mrays_per_s_stddev",
                  "repetitions", "peak_rss_bytes", "untraceable", "status", "mrays_per_s_median", "mrays_per_s_min",
                  "mrays_per_s_max", "coherence", "shape", "accel_settings", "order", "false_occlusions",
                  "false_visibilities", "round_mrays_per_s", "timing_group", "ci_halfwidth", "empty_cells_per_ray",
                  "leaf_visits_per_ray", "blocks_per_ray", "lanes_kept_per_ray", "exact_tests_per_ray",
                  "sphere_blocks_per_ray", "sphere_exact_tests_per_ray", "cache_lines_per_ray", "misses_32k_per_ray",
                  "misses_512k_per_ray", "misses_16m_per_ray", "node_entries_per_ray", "skippable_cells_per_ray",
                  "skippable_walks_per_ray", "tail_cells_per_ray", "cache", "jumps_per_ray", "packet_ray_share",
                  "shared_shaft_share", "tile_skip_share")
# What identifies a row; `lsbench sweep --resume` keys its finished rows the same way.
KEY = ("scene", "structure", "params", "batch", "view", "threads")
COUNTERS = ("node_visits_per_ray", "prim_tests_per_ray", "ls_lookups_per_ray", "ls_skips_per_ray")
# Batches numbered by bounce (bounce1..bounce10, diffuse1..diffuse10): one kind per name.
NUMBERED_BATCH = re.compile(r"(bounce|diffuse)\d+")
# The throughput columns over the repetitions: mrays_per_s is their mean (HARNESS.md).
RATE_COLUMNS = {"mean": "mrays_per_s", "median": "mrays_per_s_median", "min": "mrays_per_s_min",
                "max": "mrays_per_s_max"}
# The columns `lsbench update --csv` writes (HARNESS.md, "Update CSV"): step rows have `batch`
# empty, the throughput rows after the last step have a batch and no timings. Every one is
# required but `motion`, which files from before it lack (their motion was the band).
UPDATE_COLUMNS = ("scene", "prims", "structure", "params", "accel_settings", "threads", "step", "move_fraction",
                  "motion", "moved_prims", "batch", "rays", "remove_s", "insert_s", "update_s", "rebuild_s", "embree_rebuild_s",
                  "mismatches", "ties", "rebuild_differences", "memory_bytes", "rebuilt_memory_bytes", "mrays_per_s",
                  "rebuilt_mrays_per_s", "status", "git_sha", "cpu", "date")
REQUIRED_UPDATE_COLUMNS = tuple(c for c in UPDATE_COLUMNS if c != "motion")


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
    for r in rows:  # a cold row (`cache` column) is a scene of its own: never merged with warm rows
        if r.get("cache") == "cold":
            r["scene"] += COLD
        if (r.get("order") or "recorded") != "recorded":  # and so is another ray order
            r["scene"] += ORDERED % r["order"]
    return rows


COLD = " (cold)"
ORDERED = " (%s)"  # the scene suffix of a row traced in another order than recorded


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


def parse_shape(text):
    """The `shape` column, "inner nodes=214;leaves=25816;..." -> {"inner nodes": 214, "leaves": 25816, ...};
    {} for an empty cell or a row from before the column. Counts that are not integers stay floats."""
    out = {}
    for part in (text or "").split(";"):
        if "=" not in part:
            continue
        name, value = part.rsplit("=", 1)
        try:
            out[name.strip()] = int(value)
        except ValueError:
            try:
                out[name.strip()] = float(value)
            except ValueError:
                pass
    return out


def view_order(view):
    """Sort key of a view cell: numerically where it is a number ("2" < "10")."""
    return (0, int(view), "") if str(view).isdigit() else (1, 0, str(view))


class FrameTime(namedtuple("FrameTime", "seconds fastest slowest views rounds groups", defaults=(None, None))):
    """Seconds per frame: for each view, the sum over its batches of traced rays / rate, averaged
    over `views`. `fastest` and `slowest` are the same with every batch at its maximum and at its
    minimum rate over the repetitions (None when a batch lacks them: results from before those
    columns). `rounds`: per view, the frame's seconds in each round (round_mrays_per_s), and
    `groups`: per view, the timing_group its batches share; None where a batch lacks them."""

    @property
    def has_spread(self):
        return self.fastest is not None and self.slowest is not None


class TimeRatio(namedtuple("TimeRatio", "value low high paired", defaults=(None,))):
    """T_a / T_b with its interval. Paired (`paired` a lsb.paired.PairedRatio): the median of the
    per-round ratios and its 95 % interval (None below 6 rounds). Otherwise the old noise
    interval of rows without rounds: a's fastest over b's slowest .. a's slowest over b's fastest
    (low and high None without spreads)."""

    @property
    def within_noise(self):
        """The interval contains 1.0: no gain or loss beyond the noise."""
        return self.low is not None and self.high is not None and self.low <= 1.0 <= self.high

    @property
    def above_one(self):
        """a takes longer than b beyond noise (b is faster): the whole interval above 1.0, or,
        without an interval, the value."""
        return self.low > 1.0 if self.low is not None else self.value > 1.0

    @property
    def decides(self):
        """A paired 95 % interval: what a verdict may rest on."""
        return self.paired is not None and self.low is not None

    @property
    def rounds(self):
        return self.paired.rounds if self.paired is not None else None


def paired_rounds(a, b):
    """The per-round seconds of FrameTimes a and b summed over their views, paired round by
    round over the rounds every view has; None unless each view of both was timed in one
    timing group, the same for a and b."""
    if a.rounds is None or b.rounds is None or a.views != b.views or a.groups != b.groups:
        return None
    if any(g is None for g in a.groups) or any(not r for r in a.rounds + b.rounds):
        return None
    n = min(len(r) for r in a.rounds + b.rounds)
    return ([sum(r[k] for r in a.rounds) for k in range(n)], [sum(r[k] for r in b.rounds) for k in range(n)])


def time_ratio(a, b):
    """T_a / T_b of two FrameTimes: paired where both were timed in the same rounds (HARNESS.md,
    "Paired ratios"), else with the old noise interval where both have spreads; None when
    either is missing."""
    if a is None or b is None or not b.seconds:
        return None
    rounds = paired_rounds(a, b)
    if rounds is not None:
        p = paired_ratio(*rounds)
        if p is not None:
            return TimeRatio(p.value, p.low, p.high, p)
    if a.has_spread and b.has_spread and b.slowest > 0 and b.fastest > 0:
        return TimeRatio(a.seconds / b.seconds, a.fastest / b.slowest, a.slowest / b.fastest)
    return TimeRatio(a.seconds / b.seconds, None, None)


def frame_of(views, per, rounds, average=True):
    """A FrameTime from each view's view_seconds() and view_rounds() (averaged over the views, or
    summed); None when a view has no seconds or no view is given."""
    if not per or any(p is None for p in per):
        return None
    n = len(per) if average else 1
    spread = all(p[1] is not None for p in per)
    paired = all(r is not None for r in rounds)
    return FrameTime(sum(p[0] for p in per) / n, sum(p[1] for p in per) / n if spread else None,
                     sum(p[2] for p in per) / n if spread else None, tuple(views),
                     tuple(tuple(r[0]) for r in rounds) if paired else None,
                     tuple(r[1] for r in rounds) if paired else None)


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
        self.batch_min = {}                   # (batch, view) -> the slowest repetition's Mrays/s, where the row has it
        self.batch_max = {}                   # (batch, view) -> the fastest repetition's Mrays/s, where the row has it
        self.batch_errors = {}                # (batch, view) -> (false occlusions, false visibilities): approx=A rows
        self.batch_rounds = {}                # (batch, view) -> Mrays/s of each round, where the row has them
        self.batch_group = {}                 # (batch, view) -> its timing_group, where the row has one
        self.memory_bytes = self.build_s = self.peak_rss_bytes = None
        self.shape = {}                       # the `shape` column (parse_shape), where the rows have it
        self.settings = ""                    # the `accel_settings` column
        self.git_shas = set()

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
        low, high = number(row.get("mrays_per_s_min")), number(row.get("mrays_per_s_max"))
        if low and high:
            self.batch_min[batch], self.batch_max[batch] = low, high
        if parse_rounds(row.get("round_mrays_per_s")) and row.get("timing_group"):
            self.batch_rounds[batch] = parse_rounds(row["round_mrays_per_s"])
            self.batch_group[batch] = row["timing_group"]
        occlusions, visibilities = number(row.get("false_occlusions")), number(row.get("false_visibilities"))
        if occlusions is not None and visibilities is not None:
            self.batch_errors[batch] = (occlusions, visibilities)
        self.shape = parse_shape(row.get("shape")) or self.shape
        self.settings = row.get("accel_settings") or self.settings
        if row.get("git_sha"):
            self.git_shas.add(row["git_sha"])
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

    def views(self):
        """The views of the rows added, in order."""
        return sorted({v for _, v in self.batches}, key=view_order)

    def view_seconds(self, view, names=None):
        """One view's time per frame: (seconds, fastest, slowest) summed over its batches (`names`,
        default the batches added on that view) as traced rays / rate; fastest and slowest from the
        batches' max and min rates, None when a batch lacks them. None when a batch of `names` was
        not added or has traced rays but no rate."""
        names = {b for b, v in self.batches if v == view} if names is None else names
        if not names:
            return None
        seconds = fastest = slowest = 0.0
        spread = True
        for name in sorted(names):  # a fixed order: float sums must not depend on the hash seed
            key = (name, view)
            if key not in self.batches:
                return None
            rays = self.batch_traced[key]
            if rays <= 0:
                continue
            rate = self.batch_rate.get(key)
            if not rate:
                return None
            seconds += rays / (rate * 1e6)
            if key in self.batch_max:
                fastest += rays / (self.batch_max[key] * 1e6)
                slowest += rays / (self.batch_min[key] * 1e6)
            else:
                spread = False
        return seconds, (fastest if spread else None), (slowest if spread else None)

    def view_rounds(self, view, names=None):
        """One view's time per frame in each round (a list of seconds) and the timing_group its
        batches share, over `names` as view_seconds; None when a batch lacks rounds, the batches
        were timed in different groups, or view_seconds is None."""
        names = {b for b, v in self.batches if v == view} if names is None else names
        if not names or self.view_seconds(view, names) is None:
            return None
        keys = [(n, view) for n in sorted(names) if self.batch_traced[(n, view)] > 0]
        if not keys or any(k not in self.batch_rounds for k in keys) or len({self.batch_group[k] for k in keys}) != 1:
            return None
        n = min(len(self.batch_rounds[k]) for k in keys)
        seconds = [sum(self.batch_traced[k] / (self.batch_rounds[k][i] * 1e6) for k in keys) for i in range(n)]
        return seconds, self.batch_group[keys[0]]

    def complete_views(self, expected=None):
        """The views whose frame is timed: every batch of `expected[view]` (default: the batches
        added on that view) added and timed."""
        return [v for v in self.views()
                if self.view_seconds(v, None if expected is None else expected.get(v)) is not None]

    def frame_time(self, views=None, expected=None):
        """The time per frame (FrameTime), averaged over `views` (default: every view added);
        `expected` maps a view to the batches a frame of it has (default: the batches added on it).
        None when a view is not complete or no view is given."""
        views = self.views() if views is None else sorted(views, key=view_order)
        names = [None if expected is None else expected.get(v) for v in views]
        return frame_of(views, [self.view_seconds(v, x) for v, x in zip(views, names)],
                        [self.view_rounds(v, x) for v, x in zip(views, names)])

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
