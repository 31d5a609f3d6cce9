"""The rows of one perf sweep for `lsb perf` (lsb/perf.py): one lsb.groups.Group per scene and
thread count, the kinds of batches, a kind's ratio of two structures (paired where they were timed
in the same rounds) and the cells of the tables. Which keys a structure's name leaves out at their
defaults comes from lsbench's registry (lsb/registry.py), not from a copy here."""
from collections import defaultdict

from lsb.groups import Group
from lsb.registry import default_of, named_keys
from lsb.results import frame_of, kind_of, label_of, number, params_dict, rate_of, ratio, time_ratio, view_order

# Kinds in table order; paper-frame is the paper's frame.
PAPER_KINDS = ("primary", "bounce", "shadow")
KINDS = ("primary", "bounce", "shadow", "diffuse", "ao", "random", "paper-frame")
NTREE_FAMILY = ("ntree", "linespace")
REACHED, NOT_REACHED = "✓", "✗"
PARTIAL = "†"  # a ratio over fewer batches than one of the two structures has


def kind_batches(run, kind):
    """The timed (batch, view) pairs of a run that count for a kind."""
    kinds = PAPER_KINDS if kind == "paper-frame" else (kind,)
    return {b for b in run.batch_rate if kind_of(b[0]) in kinds}


class Ratio(float):
    """A ratio of rates with its paired 95 % interval (`low`, `high`: None where it has none)."""

    def __new__(cls, value, low=None, high=None):
        r = super().__new__(cls, value)
        r.low, r.high = low, high
        return r


def paired_rate_ratio(a, b, batches):
    """a's rate over b's on (batch, view) pairs as a paired Ratio (T_b / T_a round by round);
    None where the rows were not timed in the same rounds."""
    views = sorted({v for _, v in batches}, key=view_order)
    names = [{n for n, w in batches if w == v} for v in views]
    times = [frame_of(views, [r.view_seconds(v, x) for v, x in zip(views, names)],
                      [r.view_rounds(v, x) for v, x in zip(views, names)], average=False) for r in (b, a)]
    t = time_ratio(*times) if None not in times else None
    return Ratio(t.value, t.low, t.high) if t is not None and t.decides else None


def kind_ratio(a, b, kind):
    """(a's rate over b's rate on a kind's batches that both have, partial): paired where they
    were timed in the same rounds (a Ratio with its interval), else the ratio of the rates;
    partial when one of them has a batch of the kind the other lacks; (None, False) without
    common batches."""
    if a is None or b is None:
        return None, False
    mine, theirs = kind_batches(a, kind), kind_batches(b, kind)
    common = mine & theirs
    if not common:
        return None, False
    paired = paired_rate_ratio(a, b, common)
    return (paired if paired is not None else ratio(a.mrays_over(common), b.mrays_over(common))), mine != theirs


def lowest_batch(a, b):
    """(lowest single-batch ratio a / b, its batch name) over the batches both timed."""
    pairs = [(ratio(a.batch_rate[x], b.batch_rate[x]), x) for x in a.batch_rate if x in b.batch_rate]
    if not pairs:
        return None, None
    low, (batch, view) = min(pairs)
    return low, batch if not view or view == "0" else f"{batch} v{view}"



def nd_leaf(structure, params):
    """The tree under a structure's params: (N, d, leaf), leaf at the registry's default when the
    canonical name leaves it out."""
    p = params_dict(params)
    return p.get("N"), p.get("d"), p.get("leaf", default_of(structure, "leaf", "perf"))


def variant_label(structure, params):
    """A structure's name across scenes: its keys other than N and d (and those at a default the
    canonical name leaves out), e.g. "linespace:share=10", "linespace:mode=table", "ntree:leaf=16"."""
    if structure not in NTREE_FAMILY:
        return label_of(structure, params)
    return label_of(structure, ",".join(named_keys(structure, params, ("N", "d"), "perf")))


def line_space_variant(params):
    """A line-space variant's name next to its N-tree: its keys besides N and d ("share=10",
    "mode=table", "leaf=16,share=10"); "paper (every node)" for the paper's structure."""
    keys = named_keys("linespace", params, ("N", "d"), "perf")
    if all(x.startswith("leaf=") for x in keys):
        return ", ".join(["paper (every node)"] + keys)
    return ",".join(keys)


def decimal(v, digits=2, suffix=""):
    """A number with `digits` decimals, "-" for None."""
    return "-" if v is None else f"{v:.{digits}f}{suffix}"


def mark(ok):
    return "" if ok is None else " " + (REACHED if ok else NOT_REACHED)


def verdict(ok):
    return "reached" if ok else "not reached"



class PerfSweep:
    """The rows of one perf sweep: per (scene, thread count) a Group of its ok rows, and what the
    tables need beside them (the rows left out, the coherence per scene and kind, accel_settings)."""

    def __init__(self, rows, rate_column, threads, embree_params):
        self.rate_column = rate_column
        self.embree_label = label_of("embree", embree_params)
        self.groups = {}                       # (scene, threads) -> Group
        self.scenes, self.structures = [], defaultdict(list)  # file order; scene -> [(structure, params)]
        self.problems = []                     # rows not counted
        self.fell_back = 0                     # ok, timed rows without the rate column's value
        self.settings = {}                     # (scene, structure, params) -> accel_settings
        coherence = {}                         # (scene, batch, view) -> (rays, coherence)
        for r in rows:
            c = number(r.get("coherence"))
            if c is not None:
                coherence.setdefault((r["scene"], r["batch"], r.get("view", "")), (float(r["rays"]), c))
            if r["status"] != "ok":
                self.problems.append(r)
                continue
            self.add(r)
        counts = sorted({t for _, t in self.groups})
        self.thread_counts = counts
        self.threads = threads if threads in counts else (counts[0] if counts else threads)
        # Kinds with batches at the chosen thread count, in table order.
        present = {kind_of(b[0]) for (_, t), g in self.groups.items() if t == self.threads
                   for run in g.runs.values() for b in run.batch_rate}
        self.kinds = [k for k in KINDS if k in present or (k == "paper-frame" and present & set(PAPER_KINDS))]
        self.coherence = coherence_by_kind(coherence)

    def add(self, r):
        """One ok row into its scene's Group at its thread count."""
        if number(r.get(self.rate_column)) is None and rate_of(r) is not None:
            self.fell_back += 1
        if r.get("accel_settings"):
            self.settings.setdefault((r["scene"], r["structure"], r["params"]), r["accel_settings"])
        key = (r["scene"], int(r["threads"]))
        if key not in self.groups:
            self.groups[key] = Group(None, r["scene"])
        self.groups[key].add(r, self.rate_column)
        if r["scene"] not in self.scenes:
            self.scenes.append(r["scene"])
        if (r["structure"], r["params"]) not in self.structures[r["scene"]]:
            self.structures[r["scene"]].append((r["structure"], r["params"]))

    def get(self, scene, structure, params, threads=None):
        group = self.groups.get((scene, self.threads if threads is None else threads))
        return group.runs.get(label_of(structure, params)) if group else None

    def embree(self, scene):
        structure, _, params = self.embree_label.partition(":")
        return self.get(scene, structure, params)

    def of(self, scene, structures):
        """(structure, params, run) of a scene at the chosen thread count, in file order."""
        out = []
        for structure, params in self.structures[scene]:
            run = self.get(scene, structure, params)
            if run and (structures is None or structure in structures):
                out.append((structure, params, run))
        return out

    def ntree_of(self, scene, params):
        """The plain N-tree (no cell expansion) of the same N, d and leaf as a line space's params
        on a scene."""
        want = nd_leaf("linespace", params)
        plain = default_of("ntree", "expand", "perf")
        for structure, p, run in self.of(scene, ("ntree",)):
            if nd_leaf("ntree", p) == want and params_dict(p).get("expand", plain) == plain:
                return run
        return None


def coherence_by_kind(coherence):
    """{(scene, kind): coherence} from {(scene, batch, view): (rays, coherence)}: ray-weighted
    over the kind's batches (paper-frame: over the paper's kinds)."""
    sums = defaultdict(lambda: [0.0, 0.0])
    for (scene, batch, _), (rays, c) in coherence.items():
        for kind in {kind_of(batch)} | ({"paper-frame"} if kind_of(batch) in PAPER_KINDS else set()):
            sums[(scene, kind)][0] += rays * c
            sums[(scene, kind)][1] += rays
    return {k: s / n for k, (s, n) in sums.items() if n > 0}


def ratio_cell(v, partial, target=None):
    cell = decimal(v) + (f" [{v.low:.2f}, {v.high:.2f}]" if isinstance(v, Ratio) else "") + (PARTIAL if partial else "")
    if target is not None and v is not None:
        cell += mark(v >= target)
    return cell

