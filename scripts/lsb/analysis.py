"""The report's analysis: the paper's Table 1 and Table 2 beside ours, the equal-resolution
comparison and the best-parameter search (records in lsb.records), and Analysis, which holds
them with the future work's (lsb.future_work) for the verdicts and the sections."""
from lsb.future_work import analyse_approx, analyse_updates
from lsb.groups import VARIANTS, aggregate, best_group, find_run, nd_of, runs_of
from lsb.paper import EQUAL_RESOLUTION, STRUCTURES, paper_inner_nodes, paper_table1, paper_table2
from lsb.records import (EqualResolutionEntry, OursTable1, OursTable2, PaperTable1, PaperTable2, SearchEntry,
                         SearchScene, Table1Entry, Table2, Table2Entry)
from lsb.results import RATE_COLUMNS, ratio

OTHERS = ("ntree", "grid", "octree")  # the structures Table 1 sets against the line space


def paper_table1_entry(prow):
    """A PaperTable1 from the paper's rows of one scene ({structure: row})."""
    time = {s: float(prow[s]["time_s"]) for s in prow}
    mem = {s: float(prow[s]["memory_mb"]) for s in prow}
    return PaperTable1(params={s: prow[s]["params"] for s in prow}, time=time, mem=mem,
                       ratio={o: time[o] / time["linespace"] for o in OTHERS},
                       mem_ratio=mem["linespace"] / mem["ntree"])


def ours_table1(g, prow, variant):
    """An OursTable1: a variant's runs on a group at the paper's parameters of one scene."""
    runs = {s: find_run(g, s, prow[s]["params"], variant if s in ("ntree", "linespace") else "lean")
            for s in STRUCTURES}
    mem = {s: (r.memory_mb if r and r.memory_bytes is not None else None) for s, r in runs.items()}
    return OursTable1(runs=runs, time={s: g.frame(r) if g else None for s, r in runs.items()},
                      ratio={o: g.pair(runs[o], runs["linespace"]) if g else None for o in OTHERS},
                      mem=mem, mem_ratio=ratio(mem["linespace"], mem["ntree"]))


def analyse_table1(groups, paper):
    """[Table1Entry] per scene of the paper's Table 1, in its order."""
    out = []
    for scene, prow in paper_table1(paper).items():
        lookups = [("embree", "", "lean")] + [(s, prow[s]["params"], v) for s in STRUCTURES for v in VARIANTS
                                              if s in ("ntree", "linespace") or v == "lean"]
        g = best_group(groups, scene, lookups)
        out.append(Table1Entry(scene=scene, group=g, paper=paper_table1_entry(prow),
                               embree=g.frame(find_run(g, "embree", "")) if g else None,
                               ours={v: ours_table1(g, prow, v) for v in VARIANTS}))
    return out


def measured_scenes(groups, t1):
    """(Table1Entry, its search group, that group's first view) of the Table 1 scenes measured. The
    search group is the scene's with the most equal-resolution rows (the Table 1 plan's view 0
    has them and the parameter search), else the Table 1 comparison's group: a sweep of Table
    1's parameters alone may give the comparison without giving the search."""
    out = []
    lookups = [(s, p, v) for s, p, v, _ in EQUAL_RESOLUTION]
    for e in t1:
        g = best_group(groups, e.scene, lookups) or e.group
        if g is not None and e.group is not None:
            out.append((e, g, g.first_view()))
    return out


def analyse_equal_resolution(groups, t1):
    """[EqualResolutionEntry] of the Table 1 groups that hold at least three of its structures."""
    out = []
    for e, g, view in measured_scenes(groups, t1):
        runs = {key: find_run(g, s, p, v) for s, p, v, key in EQUAL_RESOLUTION}
        if sum(1 for r in runs.values() if r) < 3:  # Table 1's parameters alone give one or two of them
            continue
        out.append(EqualResolutionEntry(scene=e.scene, group=g, view=view, runs=runs,
                                        time={k: g.frame(r, [view]) for k, r in runs.items()},
                                        mem={k: (r.memory_mb if r else None) for k, r in runs.items()}))
    return out


def best_of(group, runs, views=None):
    """[(run, FrameTime)] of the runs with a frame time (within `views`), fastest first."""
    timed = [(r, group.frame(r, views)) for r in runs]
    return sorted([(r, t) for r, t in timed if t is not None], key=lambda rt: rt[1].seconds)


def search_entry(group, candidates, paper_run, views):
    """The best of a structure's candidates and how the paper's choice compares (SearchEntry)."""
    ranked = best_of(group, candidates, views)
    if not ranked:
        return None
    best, best_t = ranked[0]
    entry = SearchEntry(ranked=ranked, best=best, best_time=best_t, paper_run=paper_run,
                        paper_time=group.frame(paper_run, views) if paper_run else None,
                        runner_up_noise=len(ranked) > 1 and bool(group.pair(ranked[1][0], best, views))
                        and group.pair(ranked[1][0], best, views).within_noise)
    if paper_run is not None and entry.paper_time is not None:
        if paper_run is best:
            entry.match = "yes"
        else:
            r = group.pair(paper_run, best, views)
            entry.paper_ratio = r
            entry.match = "within noise" if r and r.within_noise else "no"
    return entry


def analyse_search(groups, t1):
    """[SearchScene]: per scene and structure (lean), the lowest frame time on the first view
    (view 0) among the parameters the Table 1 group has, and the paper's choice."""
    out = []
    for e, g, view in measured_scenes(groups, t1):
        per = {}
        for s in STRUCTURES:
            candidates = runs_of(g, s)
            if len(candidates) < 2:
                continue
            entry = search_entry(g, candidates, find_run(g, s, e.paper.params[s]), [view])
            if entry:
                per[s] = entry
        if per:
            out.append(SearchScene(scene=e.scene, group=g, view=view, structures=per))
    return out


def table2_entry(g, n, d, nt_p, ls_p):
    """A Table2Entry: the paper's N-tree and line-space rows of one (N, d) and ours on group g."""
    nt_mb, ls_mb = float(nt_p["memory_mb"]), float(ls_p["memory_mb"])
    paper = PaperTable2(ratio=float(nt_p["time_s"]) / float(ls_p["time_s"]), ntree_mb=nt_mb, ls_mb=ls_mb,
                        inner=paper_inner_nodes(n, nt_mb, ls_mb), ntree_s=float(nt_p["time_s"]),
                        ls_s=float(ls_p["time_s"]))
    entry = Table2Entry(N=n, d=d, paper=paper)
    for v in VARIANTS:
        nt = find_run(g, "ntree", "N=%d,d=%d" % (n, d), v)
        ls = find_run(g, "linespace", "N=%d,d=%d" % (n, d), v)
        inner = (nt.shape if nt and nt.shape else (ls.shape if ls else {})).get("inner nodes")
        entry.ours[v] = OursTable2(ntree=nt, linespace=ls, ratio=g.pair(nt, ls) if g else None, inner=inner,
                                   ntree_mb=nt.memory_mb if nt else None, ls_mb=ls.memory_mb if ls else None)
    return entry


def analyse_table2(groups, paper):
    """Table2: the bunny group with the most of the paper's (N, d) rows, each row beside ours, and
    the best (N, d) of those rows per variant and structure."""
    rows = paper_table2(paper)
    lookups = [(s, "N=%d,d=%d" % (n, d), v) for n, d, _, _ in rows for s in ("ntree", "linespace") for v in VARIANTS]
    g = best_group(groups, "bunny", lookups)
    out = Table2(group=g, rows=[table2_entry(g, n, d, nt_p, ls_p) for n, d, nt_p, ls_p in rows])
    if g is not None:  # the best (N, d) of Table 2's rows per variant and structure, over the group's views
        for v in VARIANTS:
            for s in ("ntree", "linespace"):
                cands = [getattr(e.ours[v], s) for e in out.rows if getattr(e.ours[v], s) is not None]
                if len(cands) >= 2:
                    out.best[(v, s)] = search_entry(g, cands, None, None)
    return out


def gain_cells(group, variant):
    """(N, d) -> TimeRatio T_ntree / T_LS of one variant on one group."""
    cells = {}
    if group is None:
        return cells
    for s in runs_of(group, "linespace", variant):
        nd = nd_of(s)
        nt = next((r for r in runs_of(group, "ntree", variant) if nd_of(r) == nd), None)
        r = group.pair(nt, s)
        if r is not None:
            cells[nd] = r
    return cells


class Analysis:
    """Everything the report says, computed once from the results (Source), the paper's rows and
    the update CSVs (Source): groups, t1 [Table1Entry], eqres [EqualResolutionEntry], search
    [SearchScene], t2 (Table2), approx [ApproxEntry], updates [UpdateEntry]."""

    def __init__(self, sources, paper, rate="median", updates=()):
        self.sources, self.paper, self.rate = sources, paper, rate
        self.update_sources = list(updates)
        self.rate_column = RATE_COLUMNS[rate]
        self.groups = aggregate(sources, self.rate_column)
        self.t1 = analyse_table1(self.groups, paper)
        self.eqres = analyse_equal_resolution(self.groups, self.t1)
        self.search = analyse_search(self.groups, self.t1)
        self.t2 = analyse_table2(self.groups, paper)
        self.has_spread = any(s.batch_max for g in self.groups for s in g.runs.values())
        self.approx = analyse_approx(self.groups)
        self.updates = analyse_updates(self.update_sources)
