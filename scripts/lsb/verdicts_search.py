"""The verdicts on which parameters and which structure win (lsb.verdicts has the record and the
rest): the optimal N and d (c), the grid against the octree by scene size (d), the N-tree at equal
resolution (g) and whether the line space's optimum is the N-tree's (h)."""
from collections import defaultdict

from lsb.decide import (DOES_NOT_HOLD, HOLDS, HOLM_NOTE, NOT_MEASURED, UNDECIDED, as_outcome, combine,
                        family_outcomes, family_rounds_text, interval_text, judge, outcome_of, rounds_to_decide,
                        tested_count)
from lsb.groups import VARIANTS, nd_of
from lsb.paper import BIG_SCENES, NAME, OPTIMAL_D, OPTIMAL_N, SMALL_SCENES
from lsb.tables import fmt_mb, fmt_nd, fmt_s
from lsb.verdicts import Verdict, sources_of


def optimum_items(an, variant):
    """[(where, structure, best run, search entry, group)] of the best-parameter search (lean only)
    and of Table 2's rows."""
    items = []
    if variant == "lean":
        for s in an.search:
            for st in ("ntree", "linespace"):
                if st in s.structures:
                    items.append((s.scene, st, s.structures[st].best, s.structures[st], s.group))
    for st in ("ntree", "linespace"):
        e = an.t2.best.get((variant, st))
        if e:
            items.append(("bunny (Table 2)", st, e.best, e, an.t2.group))
    return items


def value_range(values):
    """"5-10", or "9" where they are one."""
    lo, hi = min(values), max(values)
    return "%d" % lo if lo == hi else "%d-%d" % (lo, hi)


def inside_optimum(nd):
    return OPTIMAL_N[0] <= nd[0] <= OPTIMAL_N[1] and OPTIMAL_D[0] <= nd[1] <= OPTIMAL_D[1]


def optimal_parameters(an):
    """(c): the best (N, d) of every search within N 6-10, d 3-4."""
    oks, rows, tried, groups, bests = {}, [], set(), [], []
    for v in VARIANTS:
        items = optimum_items(an, v)
        oks[v] = None if not items else all(inside_optimum(nd_of(run)) for _, _, run, _, _ in items)
        for place, st, run, entry, g in items:
            tried |= {nd_of(r) for r, _ in entry.ranked}
            bests.append(nd_of(run))
            groups.append(g)
            rows.append([place, NAME[st], v, fmt_nd(nd_of(run)), str(len(entry.ranked)),
                         "inside" if inside_optimum(nd_of(run)) else "outside"])
    status = combine(oks["lean"], oks["faithful"])
    outside = sum(1 for r in rows if r[-1] == "outside")
    ours = ("best N %s, d %s" % (value_range([n for n, _ in bests]), value_range([d for _, d in bests]))
            if bests else "-")
    reason = ("every search's best lies in N %d-%d, d %d-%d" % (OPTIMAL_N + OPTIMAL_D) if status == HOLDS else
              "%d of %d searches' best lie outside N %d-%d, d %d-%d" % ((outside, len(rows)) + OPTIMAL_N + OPTIMAL_D)
              if rows else "no parameter search was measured")
    note = ""
    if tried:
        note = "we tried N %s and d %s; the best is the fastest median frame (no interval)" % (
            ", ".join(map(str, sorted({n for n, _ in tried}))), ", ".join(map(str, sorted({d for _, d in tried}))))
    return Verdict("c", "The optimal N is 6-10 and the optimal d 3-4", "The optimal N is 6-10 and d 3-4", status,
                   "N 6-10, d 3-4", ours, reason, ["scene", "structure", "tree", "best", "candidates", "in N 6-10, d 3-4"],
                   rows, note, sources_of(groups))


def size_items(an, variant):
    """[(name, TimeRatio, scene, what)] of (d), each > 1 where the claim's side is faster: on the small
    scenes T_octree/T_grid and T_ntree/T_grid of a tree (none where that tree was not measured), on
    the big ones (variant None: they do not depend on the tree) T_grid/T_octree."""
    by_scene = {e.scene: e for e in an.t1}
    out = []
    for scene in SMALL_SCENES if variant else BIG_SCENES:
        e = by_scene.get(scene)
        if not e or not e.group or (variant and not e.ours[variant].runs.get("ntree")):
            continue
        o = e.ours[variant or "lean"]
        pairs = [("octree", "grid"), ("ntree", "grid")] if variant else [("grid", "octree")]
        for x, y in pairs:
            what = "grid over the %s" % NAME[x] if variant else "octree over the grid"
            out.append(("%s T_%s/T_%s" % (scene, x, y), e.group.pair(o.runs[x], o.runs[y]), scene, what))
    return [it for it in out if it[1] is not None]


def grid_and_octree(an):
    """(d): the grid fastest in the small scenes, the octree faster than the grid in the big ones."""
    oks, rows, tested, first = {}, [], [], None
    big = size_items(an, None)
    for v in VARIANTS + (None,):
        items = size_items(an, v) if v else big
        family = items + big if v else (first or big)  # the big scenes are shown as the first tree judged them
        outcomes = family_outcomes([(n, r) for n, r, _, _ in family])
        if v:
            oks[v] = judge([as_outcome(o) for o in outcomes.values()]) if items else None
            first = first or (family if items else None)
        tested.append(tested_count([(n, r) for n, r, _, _ in family]))
        for name, r, scene, what in items:
            rows.append([scene, "small" if scene in SMALL_SCENES else "big", v or "either", what, interval_text(r),
                         family_rounds_text(r, outcomes[name], 1.0, tested[-1])])
    if oks["lean"] is None and big:  # the big scenes alone still judge the claim
        oks["lean"] = judge([as_outcome(o) for o in family_outcomes([(n, r) for n, r, _, _ in big]).values()])
    status = combine(oks["lean"], oks["faithful"])
    against = [r for r in rows if r[-1] == "slower"]
    reason = ("the grid wins the small scenes and the octree beats it in the big ones" if status == HOLDS else
              "the claim's side is slower on %s" % ", ".join("%s (%s, %s tree)" % (r[0], r[3], r[2]) for r in against)
              if against else "not every comparison is decided" if rows else "no Table 1 row was measured")
    ours = "%d of %d on the claim's side, %d against" % (
        sum(1 for r in rows if r[-1] == "faster"), len(rows), len(against)) if rows else "-"
    pt = {e.scene: e.paper.time for e in an.t1}
    contra = [s for s in BIG_SCENES if s in pt and pt[s]["octree"] >= pt[s]["grid"]]
    note = HOLM_NOTE % max(tested or [0]) + ", per tree; a ratio > 1 is the claim's side faster" + (
        "; the paper's own Table 1 has the grid ahead of the octree on %s" % ", ".join(contra) if contra else "")
    return Verdict("d", "The grid is best in small scenes (bunny, sponza), the octree better than the grid in big "
                   "ones (dragon, conference)", "Grid best in small scenes, octree beats it in big ones", status,
                   "grid best small, octree big", ours, reason, ["scene", "size", "tree", "comparison", "ratio [95 %]",
                                                                "outcome"],
                   rows, note, sources_of([e.group for e in an.t1]))


def equal_resolution(an):
    """(g): at 512 cells per axis the N-tree faster and smaller than the grid and the octree."""
    ok, rows, groups = [], [], []
    nt = "N-tree N 8, d 3"
    for e in an.eqres:
        t, m, g = e.time, e.mem, e.group
        if t[nt] is None or t["grid 512³"] is None or t["octree d 9"] is None:
            continue
        groups.append(g)
        rs = {k: g.pair(e.runs[k], e.runs[nt], [e.view]) for k in ("grid 512³", "octree d 9")}
        outcomes = family_outcomes(list(rs.items()))
        smaller = {k: m[k] is not None and m[nt] is not None and m[nt] < m[k] for k in rs}
        ok.append(False if not all(smaller.values()) else judge([as_outcome(o) for o in outcomes.values()]))
        for k, r in rs.items():
            rows.append([e.scene, k, fmt_s(t[k].seconds), fmt_s(t[nt].seconds), interval_text(r),
                         family_rounds_text(r, outcomes[k], 1.0, 2),
                         fmt_mb(m[k]), fmt_mb(m[nt]), "yes" if smaller[k] else "no"])
    status = combine(judge(ok), None)
    slower = sorted({"the %s on %s" % (r[1], r[0]) for r in rows if r[5] == "slower"})
    reason = ("the N-tree is faster and smaller than both on every scene" if status == HOLDS else
              "the N-tree is slower than %s" % ", ".join(slower) if slower else
              "the N-tree is larger than the %s on some scene" % ", ".join(sorted({r[1] for r in rows if r[-1] == "no"}))
              if any(r[-1] == "no" for r in rows) else "not every time is decided by paired rounds" if rows
              else "no equal-resolution rows were measured")
    ratios = [float(r[4].split()[0]) for r in rows]
    ours = ("T_x/T_ntree %.2f-%.2f; smaller on %d of %d" % (min(ratios), max(ratios),
                                                            sum(r[-1] == "yes" for r in rows), len(rows))) if rows else "-"
    return Verdict("g", "At equal resolution (grid 512³, octree d 9, N-tree N 8 d 3) the N-tree is far better than the "
                   "grid and the octree in memory and time", "At equal resolution the N-tree beats grid and octree",
                   status, "\"way better\" (no figures)", ours, reason,
                   ["scene", "against", "its s", "N-tree s", "T_x/T_ntree [95 %]", "outcome", "its MB", "N-tree MB",
                    "N-tree smaller"], rows, "view %s, lean tree only; time per frame" % an.eqres[0].view
                   if an.eqres else "", sources_of(groups))


def optimum_row(place, v, per):
    """(ok, table row) of (h) at one place: the N-tree's best against the line space's."""
    nt_best, ls_entry = nd_of(per["ntree"][0]), per["linespace"][1]
    ls_best, g = nd_of(ls_entry.best), per["linespace"][2]
    if nt_best == ls_best:
        return True, [place, v, fmt_nd(nt_best), fmt_nd(ls_best), "-", "the same"]
    same = next((r for r, _ in ls_entry.ranked if nd_of(r) == nt_best), None)
    views = None if place.endswith("(Table 2)") else [g.first_view()]
    r = g.pair(same, ls_entry.best, views) if same else None
    o = outcome_of(r)
    ok = True if o == "within noise" else (UNDECIDED if o in ("not decided", None) else False)
    text = {True: "within noise", False: "different"}.get(ok, "not decided (%s)" % rounds_to_decide(r))
    return ok, [place, v, fmt_nd(nt_best), fmt_nd(ls_best), interval_text(r), text]


def same_optimum(an):
    """(h): the line space's best (N, d) the N-tree's, or within the noise of it."""
    oks, rows, groups = {}, [], []
    for v in VARIANTS:
        places = defaultdict(dict)
        for place, st, run, entry, g in optimum_items(an, v):
            places[place][st] = (run, entry, g)
        results = []
        for place, per in places.items():
            if "ntree" in per and "linespace" in per:
                ok, row = optimum_row(place, v, per)
                results.append(ok)
                rows.append(row)
                groups.append(per["ntree"][2])
        oks[v] = judge(results)
    status = combine(oks["lean"], oks["faithful"])
    same = sum(1 for r in rows if r[-1] in ("the same", "within noise"))
    reason = {HOLDS: "every search's line-space best is the N-tree's or within its noise",
              DOES_NOT_HOLD: "the line space's best differs from the N-tree's beyond the noise on %d of %d"
                             % (sum(r[-1] == "different" for r in rows), len(rows)),
              NOT_MEASURED: "no parameter search was measured"}.get(
        status, "%d of %d searches cannot be decided: their rows have no paired rounds"
        % (sum(r[-1].startswith("not decided") for r in rows), len(rows)))
    return Verdict("h", "The line space's optimal parameters are the N-tree's", "The line space's best (N, d) is the "
                   "N-tree's", status, "the same in all test scenes", "the same on %d of %d" % (same, len(rows))
                   if rows else "-", reason, ["scene", "tree", "N-tree best", "line space best",
                                               "T_LS(N-tree's best)/T_LS(best) [95 %]", "outcome"],
                   rows, "the best is the fastest median frame; the two bests are the same claim within the "
                   "paired interval of the line space at both", sources_of(groups))

