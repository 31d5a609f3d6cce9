"""The forest plot's data: per Table 1 scene, tree (lean, faithful) and batch kind, T_ntree/T_LS with
its paired 95 % interval, the paper's value (frame) and the bound of a free and perfect node skip
where explain rows give one (lsb.figures.plot_forest draws it)."""
from collections import namedtuple

from lsb.explain import bound, cells, read_explained
from lsb.groups import VARIANTS
from lsb.results import frame_of, kind_of, time_ratio

ForestRow = namedtuple("ForestRow", "scene kind variant ratio paper bound")
KINDS = ("frame", "primary", "bounce", "shadow")
# The paper's claimed range of T_ntree/T_LS (Table 1), shaded.
PAPER_BAND = (1.17, 1.39)


def kind_time(group, run, views, kind):
    """A run's FrameTime over the batches of one kind on each view (all of them for "frame")."""
    per, rounds = [], []
    for v in views:
        names = {n for n in group.expected.get(v, ()) if kind == "frame" or kind_of(n) == kind}
        if not names:
            return None
        per.append(run.view_seconds(v, names))
        rounds.append(run.view_rounds(v, names))
    return frame_of(views, per, rounds)


def kind_ratio(group, a, b, kind):
    """T_a / T_b (TimeRatio) over one kind's batches of the views both have complete; None if none."""
    if group is None or a is None or b is None:
        return None
    views = [v for v in group.complete_views(a) if v in set(group.complete_views(b))]
    if not views:
        return None
    return time_ratio(kind_time(group, a, views, kind), kind_time(group, b, views, kind))


def forest_rows(an):
    """[ForestRow] of the Table 1 scenes measured, in the paper's order, kinds in KINDS order."""
    explained = cells(read_explained(an))
    out = []
    for e in an.t1:
        for v in VARIANTS:
            o = e.ours[v]
            nt, ls = o.runs.get("ntree"), o.runs.get("linespace")
            for kind in KINDS:
                r = kind_ratio(e.group, nt, ls, kind)
                if r is None:
                    continue
                c = explained.get((e.scene, "ntree", nt.params, kind))
                out.append(ForestRow(e.scene, kind, v, r, e.paper.ratio["ntree"] if kind == "frame" else None,
                                     bound(c, "skip_bound_ns") if c else None))
    return out
