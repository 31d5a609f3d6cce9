"""The report's view of results folders: one Source per folder or CSV, one Group per scene of
it (its ok rows at the folder's main thread count), and how a structure's run is found in a
group (our lean and the paper-faithful N-tree and line space told apart)."""
import os
from collections import Counter, defaultdict

from lsb.results import StructureRun, label_of, params_dict, results_path, time_ratio, view_order

# The report's two N-trees (and line spaces): our default and the paper's (leaf=10,dense=1).
VARIANTS = ("lean", "faithful")
FAITHFUL_PARAMS = {"leaf": "10", "dense": "1"}


class Group:
    """The ok rows of one scene in one results folder, at the folder's main thread count: the one
    most of its rows have, the largest on a tie (a perf run is mostly 1-thread rows with a few at
    2 threads for scaling, which `lsb perf` compares)."""

    def __init__(self, source, scene):
        self.source, self.scene, self.name = source, scene, scene
        self.runs = {}                 # label -> StructureRun, in file order
        self.expected = {}             # view -> the batches a complete frame of that view has

    def add(self, row, rate_column):
        label = label_of(row["structure"], row["params"])
        if label not in self.runs:
            self.runs[label] = StructureRun(row["structure"], row["params"], rate_column)
        self.runs[label].add(row)
        self.expected.setdefault(row.get("view", ""), set()).add(row["batch"])

    def views(self):
        return sorted(self.expected, key=view_order)

    def complete_views(self, run):
        return run.complete_views(self.expected)

    def frame(self, run, views=None):
        """A run's time per frame over its complete views (within `views` if given); None if none."""
        if run is None:
            return None
        have = [v for v in self.complete_views(run) if views is None or v in views]
        return run.frame_time(have, self.expected) if have else None

    def pair(self, a, b, views=None):
        """T_a / T_b (TimeRatio) over the views both have complete (within `views` if given)."""
        if a is None or b is None:
            return None
        common = [v for v in self.complete_views(a) if v in set(self.complete_views(b)) and (views is None or v in views)]
        if not common:
            return None
        return time_ratio(a.frame_time(common, self.expected), b.frame_time(common, self.expected))

    def paired(self):
        """Whether its rows carry rounds to pair (round_mrays_per_s and timing_group)."""
        return any(run.batch_rounds for run in self.runs.values())

    def first_view(self):
        views = self.views()
        return "0" if "0" in views else (views[0] if views else None)


class Source:
    """One results folder (FOLDER/results.csv) or CSV given to the report, `index` its place among
    them; `rows` are filled in by the caller."""

    def __init__(self, path, index):
        self.path = results_path(path)
        self.arg = path
        self.index = index
        base = os.path.basename(os.path.dirname(os.path.abspath(self.path))) if os.path.basename(self.path) == \
            "results.csv" else os.path.splitext(os.path.basename(self.path))[0]
        self.name = base or "results%d" % (index + 1)
        self.rows = []

    @property
    def folder(self):
        return os.path.dirname(os.path.abspath(self.path)) if os.path.basename(self.path) == "results.csv" \
            else os.path.abspath(self.path)

    def commits(self):
        return sorted({r["git_sha"] for r in self.rows if r.get("git_sha")})


def aggregate(sources, rate_column):
    """[Group] over the sources, in file order; each folder's rows at its main thread count."""
    groups = []
    for src in sources:
        counts = Counter(int(r["threads"]) for r in src.rows if r.get("threads"))
        top = max(counts, key=lambda t: (counts[t], t), default=0)
        mine = {}
        for r in src.rows:
            if r["status"] != "ok" or (r.get("threads") and int(r["threads"]) != top):
                continue
            if r["scene"] not in mine:
                mine[r["scene"]] = Group(src, r["scene"])
                groups.append(mine[r["scene"]])
            mine[r["scene"]].add(r, rate_column)
    count = defaultdict(int)
    for g in groups:
        count[g.scene] += 1
    for g in groups:
        if count[g.scene] > 1:
            g.name = "%s [%s]" % (g.scene, g.source.name)
    for g in groups:  # a kind's frame (every batch) only for a structure complete on each of its views
        for s in g.runs.values():
            for v in s.views():
                if {b for b, w in s.batches if w == v} != g.expected.get(v, set()):
                    s.untimed.add("frame")
    return groups


def variant_of(structure, extra):
    """lean (our default tree), faithful (leaf=10,dense=1) or None (another variant) from the
    parameters beyond N and d."""
    if structure not in ("ntree", "linespace"):
        return "lean"
    if not extra:
        return "lean"
    return "faithful" if extra == FAITHFUL_PARAMS else None


def find_run(group, structure, params, variant="lean"):
    """A group's run of a structure at parameters (our octree adds leaf=8; the N-tree and line
    space are matched to the variant: lean without further keys, faithful leaf=10,dense=1)."""
    if group is None:
        return None
    want = params_dict(params)
    for s in group.runs.values():
        if s.structure != structure:
            continue
        have = params_dict(s.params)
        if any(have.get(k) != v for k, v in want.items()):
            continue
        extra = {k: v for k, v in have.items() if k not in want}
        if structure in ("ntree", "linespace"):
            if variant_of(structure, extra) != variant:
                continue
        elif structure == "octree":
            if extra not in ({}, {"leaf": "8"}):
                continue
        elif extra:
            continue
        return s
    return None


def nd_of(run):
    p = params_dict(run.params)
    return (int(p["N"]), int(p["d"])) if "N" in p and "d" in p else None


def runs_of(group, structure, variant="lean"):
    """A group's runs of one structure (the N-tree and line space: of one variant)."""
    out = []
    for s in group.runs.values():
        if s.structure != structure:
            continue
        have = params_dict(s.params)
        if structure in ("ntree", "linespace"):
            if nd_of(s) is None or variant_of(structure, {k: v for k, v in have.items() if k not in ("N", "d")}) != variant:
                continue
        elif structure == "octree" and have.get("leaf", "8") != "8":
            continue
        out.append(s)
    return out


def best_group(groups, scene, lookups):
    """The group of a scene with the most of `lookups` ((structure, params, variant)) present; of
    equals, the first timed in paired rounds (its ratios have intervals), else the first."""
    best, key = None, (0, False)
    for g in groups:
        if g.scene != scene:
            continue
        k = (sum(1 for s, p, v in lookups if find_run(g, s, p, v)), g.paired())
        if k[0] > 0 and k > key:
            best, key = g, k
    return best

