"""One verdict per claim of the paper (a-h) and per future-work idea it names (i, j): holds /
does not hold / not decided / holds only for the paper-faithful tree / not measured (or
measured), with our number and its 95 % interval beside the paper's, from an
lsb.analysis.Analysis. A claim on time holds or fails only by paired intervals that exclude the
other side (HARNESS.md, "Paired ratios"); otherwise it is not decided, with the rows in the way
and the rounds they would need at the noise measured."""
import math
from collections import defaultdict, namedtuple

from lsb.future_work import batch_order, is_counting
from lsb.groups import VARIANTS, nd_of
from lsb.paper import BIG_SCENES, NAME, OPTIMAL_D, OPTIMAL_N, SMALL_SCENES
from lsb.tables import fmt_fraction, fmt_mb, fmt_nd, fmt_pct, fmt_s, names_list

HOLDS, DOES_NOT_HOLD, FAITHFUL_ONLY, NOT_MEASURED = ("holds", "does not hold", "holds only for the paper-faithful tree",
                                                     "not measured")
NOT_DECIDED = "not decided"
# An outcome of one tree: True (holds), False (does not), UNDECIDED, or None (not measured).
UNDECIDED = "undecided"
# Where the rounds a decision needs would pass any run's cap.
MAX_ROUNDS = 1000
# The paper's future work claims nothing numeric: its verdicts are facts we measured, or not.
MEASURED = "measured"

Verdict = namedtuple("Verdict", "key claim status ours paper why note")


def combine(lean, faithful):
    """A claim's status from its outcome for the lean and the paper-faithful tree (True, False,
    UNDECIDED; None: not measured for that tree)."""
    if lean is None and faithful is None:
        return NOT_MEASURED
    if faithful is False or (faithful is None and lean is False):
        return DOES_NOT_HOLD
    if lean is False and faithful is True:
        return FAITHFUL_ONLY
    if UNDECIDED in (lean, faithful) or lean is False:
        return NOT_DECIDED
    return HOLDS


def judge(outcomes):
    """False if a measured outcome is False, else UNDECIDED if one is, else True; None when none
    is measured."""
    measured = [o for o in outcomes if o is not None]
    if not measured:
        return None
    if False in measured:
        return False
    return UNDECIDED if UNDECIDED in measured else True


def outcome_of(r, threshold=1.0):
    """Of a ratio T_a / T_b against a threshold: "faster" (b: its whole paired interval above the
    threshold), "slower" (whole interval below), "within noise" (the interval holds it), "not
    decided" (no paired interval: too few rounds, or rows not timed in the same rounds)."""
    if r is None:
        return None
    if not r.decides:
        return "not decided"
    if r.low > threshold:
        return "faster"
    return "slower" if r.high < threshold else "within noise"


def as_outcome(outcome):
    """True for "faster", False for "slower", UNDECIDED otherwise (None stays None)."""
    return None if outcome is None else {"faster": True, "slower": False}.get(outcome, UNDECIDED)


def rounds_to_decide(r, threshold=1.0):
    """"~N rounds" that would make the paired interval of r exclude the threshold at the noise
    its rounds show (lsb.paired.PairedRatio.rounds_needed); why not where it cannot be said."""
    if r is None or r.paired is None:
        return "no rounds to pair"
    width = abs(1 - threshold / r.value)
    if len(r.paired.ratios) < 3:
        return "%d rounds: a 95 %% interval needs 6" % r.rounds
    needed = r.paired.rounds_needed(width, MAX_ROUNDS) if width > 0 else None
    if needed is None:
        return "more than %d rounds: the ratio is too close to %.2f" % (MAX_ROUNDS, threshold)
    return "~%d rounds at this noise (%d run)" % (needed, r.rounds)


def interval_text(r):
    """"0.98 [0.95, 1.01]" (paired), "0.98 (4 rounds, no interval)" or "0.98 (no interval)"."""
    if r.decides:
        return "%.2f [%.2f, %.2f]" % (r.value, r.low, r.high)
    if r.paired is not None:
        return "%.2f (%d rounds, no interval)" % (r.value, r.rounds)
    return "%.2f (no interval)" % r.value


def ls_rows(an, variant):
    """[(name, TimeRatio or None)] of every Table 1 and Table 2 row: T_ntree / T_LS."""
    rows = [(e.scene, e.ours[variant].ratio["ntree"]) for e in an.t1]
    rows += [("Table 2 %s" % fmt_nd((e.N, e.d)), e.ours[variant].ratio) for e in an.t2.rows]
    return rows


def row_values(items, threshold=None):
    """"bunny 1.03 [1.01, 1.05], dragon 0.90 [...], Table 2 N=5,d=3 ..., N=6,d=3 ..." from [(name,
    TimeRatio)]; with a threshold, each with the rounds that would decide it."""
    out, said_table2 = [], False
    for name, r in items:
        if name.startswith("Table 2 "):
            name = name if not said_table2 else name[len("Table 2 "):]
            said_table2 = True
        if r.paired is None:  # nothing to pair: the value alone (the verdict's note says why)
            out.append("%s %.2f" % (name, r.value))
            continue
        out.append("%s %s%s" % (name, interval_text(r), "" if threshold is None else
                                " (%s)" % rounds_to_decide(r, threshold)))
    return ", ".join(out)


def counter_ratio(a, b):
    """T_a / T_b as the counters predict it, at a unit cost per node visit, primitive test and
    line-space lookup (the explain work will measure the costs); None without counters."""
    def work(run):
        if run is None:
            return None
        values = [run.counter("frame", c) for c in ("node_visits_per_ray", "prim_tests_per_ray")]
        return None if None in values else sum(values) + (run.counter("frame", "ls_lookups_per_ray") or 0)
    wa, wb = work(a), work(b)
    return None if not wa or not wb else wa / wb


def verdict_a(an):
    parts, why, oks = [], [], {}
    for v in VARIANTS:
        rows = [(n, r) for n, r in ls_rows(an, v) if r is not None]
        total = len(ls_rows(an, v))
        if not rows:
            oks[v] = None
            continue
        by = defaultdict(list)
        for n, r in rows:
            by[outcome_of(r)].append((n, r))
        oks[v] = judge([as_outcome(outcome_of(r)) for _, r in rows])
        values = [r.value for _, r in rows]
        parts.append("%s faster beyond its interval on %d, slower beyond it on %d, undecided on %d of %d%s rows "
                     "(T_ntree/T_LS %.2f-%.2f)"
                     % (v, len(by["faster"]), len(by["slower"]), len(by["within noise"]) + len(by["not decided"]),
                        len(rows), "" if len(rows) == total else " measured (of %d)" % total, min(values), max(values)))
        bits = []
        if by["slower"]:
            bits.append("slower on %d of %d (%s)" % (len(by["slower"]), len(rows), row_values(by["slower"])))
        if by["within noise"]:
            bits.append("interval holds 1.00 on %d of %d (%s)" % (len(by["within noise"]), len(rows),
                                                                 row_values(by["within noise"], 1.0)))
        if by["not decided"]:
            bits.append("no paired interval on %d of %d (%s)" % (len(by["not decided"]), len(rows),
                                                          row_values(by["not decided"], 1.0)))
        if bits:
            why.append("%s: %s" % (v, "; ".join(bits)))
    paper = [e.paper.ratio["ntree"] for e in an.t1] + [e.paper.ratio for e in an.t2.rows] or [math.nan]
    return Verdict("a", "The line space is beneficial in all cases: every Table 1 and Table 2 row faster than its N-tree",
                   combine(oks["lean"], oks["faithful"]), "; ".join(parts) or "no Table 1 or 2 row measured",
                   "faster on all %d rows (T_ntree/T_LS %.2f-%.2f)" % (len(an.t1) + len(an.t2.rows), min(paper),
                                                                      max(paper)),
                   "; ".join(why), "refuted only by a row slower beyond its 95 % interval; holds only if every row "
                   "is faster beyond it; no rounds to pair: rows from before round_mrays_per_s, or not timed in the "
                   "same rounds")


def verdict_b(an):
    paper = {e.scene: e.paper.ratio["ntree"] for e in an.t1}
    lo, hi = round(min(paper.values(), default=1.17), 2), round(max(paper.values(), default=1.39), 2)
    parts, why, oks = [], [], {}
    for v in VARIANTS:
        rows = [(e.scene, e.ours[v].ratio["ntree"], e.ours[v].runs) for e in an.t1 if e.ours[v].ratio["ntree"]]
        if not rows:
            oks[v] = None
            continue
        outcomes = {n: outcome_of(r, lo) for n, r, _ in rows}
        oks[v] = judge([as_outcome(o) for o in outcomes.values()])
        cells = []
        for n, r, runs in rows:
            predicted = counter_ratio(runs.get("ntree"), runs.get("linespace"))
            cells.append("%s %s%s" % (n, interval_text(r), "" if predicted is None else ", counters %.2f" % predicted))
        parts.append("%s %s" % (v, "; ".join(cells)))
        short = [(n, r) for n, r, _ in rows if outcomes[n] == "slower"]
        open_ = [(n, r) for n, r, _ in rows if outcomes[n] in ("within noise", "not decided")]
        if short:
            why.append("%s below %.2f beyond its interval on %s" % (v, lo, row_values(short)))
        if open_:
            why.append("%s not decided against %.2f on %s" % (v, lo, row_values(open_, lo)))
    return Verdict("b", "The line space is %.2f-%.2fx faster than the N-tree at Table 1's parameters" % (lo, hi),
                   combine(oks["lean"], oks["faithful"]), "; ".join(parts) or "no Table 1 row measured",
                   ", ".join("%s %.2f" % kv for kv in paper.items()), "; ".join(why),
                   "T_ntree/T_LS [95 %% interval]; holds where the interval lies above the paper's smallest, %.2f, on "
                   "every scene, does not hold where one lies below it; \"counters\": the ratio node visits + "
                   "primitive tests + lookups per ray predict at unit costs, a second opinion free of noise" % lo)


def optimum_items(an, variant):
    """[(where, structure, best run, search entry)] of the best-parameter search (lean only) and of
    Table 2's rows."""
    items = []
    if variant == "lean":
        for s in an.search:
            for st in ("ntree", "linespace"):
                if st in s.structures:
                    items.append((s.scene, st, s.structures[st].best, s.structures[st]))
    for st in ("ntree", "linespace"):
        e = an.t2.best.get((variant, st))
        if e:
            items.append(("Table 2 bunny", st, e.best, e))
    return items


def verdict_c(an):
    parts, why, oks, tried = [], [], {}, set()
    for v in VARIANTS:
        items = optimum_items(an, v)
        if not items:
            oks[v] = None
            continue
        bad = []
        where = {}
        for place, st, run, entry in items:
            nd = nd_of(run)
            where.setdefault(place, []).append("%s %s" % (NAME[st], fmt_nd(nd)))
            tried |= {nd_of(r) for r, _ in entry.ranked}
            if not (OPTIMAL_N[0] <= nd[0] <= OPTIMAL_N[1] and OPTIMAL_D[0] <= nd[1] <= OPTIMAL_D[1]):
                bad.append("%s %s on %s" % (NAME[st], fmt_nd(nd), place))
        oks[v] = not bad
        parts.append("%s best %s" % (v, "; ".join("%s: %s" % (p, ", ".join(w)) for p, w in where.items())))
        if bad:
            why.append("%s: %s outside N %d-%d, d %d-%d" % (v, names_list(bad), OPTIMAL_N[0], OPTIMAL_N[1],
                                                            OPTIMAL_D[0], OPTIMAL_D[1]))
    note = ""
    if tried:
        ns, ds = sorted({n for n, _ in tried}), sorted({d for _, d in tried})
        note = "we tried N %s and d %s" % (", ".join(map(str, ns)), ", ".join(map(str, ds)))
    return Verdict("c", "The optimal N is 6-10 and the optimal d 3-4", combine(oks["lean"], oks["faithful"]),
                   "; ".join(parts) or "no parameter search measured",
                   "N between 6 and 10, d mostly 3 or 4 (Table 1: N 7-10, d 3-4)", "; ".join(why), note)


# How the structure in a ratio's denominator compares, by outcome_of, in the verdicts' words.
RELATION = {"slower": "slower than", "within noise": "within its interval of"}


def verdict_d(an):
    by_scene = {e.scene: e for e in an.t1}
    oks, parts, why = {}, [], []
    big_ok, big_parts, big_why = [], [], []
    for scene in BIG_SCENES:
        e = by_scene.get(scene)
        if not e or not e.group:
            big_ok.append(None)
            continue
        o = e.ours["lean"]
        r = e.group.pair(o.runs["grid"], o.runs["octree"])  # T_grid / T_octree
        if r is None:
            big_ok.append(None)
            continue
        big_ok.append(as_outcome(outcome_of(r)))
        big_parts.append("%s octree %s s, grid %s s" % (scene, fmt_s(o.time["octree"] and o.time["octree"].seconds),
                                                        fmt_s(o.time["grid"] and o.time["grid"].seconds)))
        if outcome_of(r) != "faster":
            big_why.append("the octree is %s the grid on %s (T_grid/T_octree %s)" % (RELATION.get(
                outcome_of(r), "not decided against"), scene, interval_text(r)))
    for v in VARIANTS:
        small_ok, small_parts = [], []
        for scene in SMALL_SCENES:
            e = by_scene.get(scene)
            if not e or not e.group:
                small_ok.append(None)
                continue
            o = e.ours[v]
            rs = {x: e.group.pair(o.runs[x], o.runs["grid"]) for x in ("octree", "ntree")}  # T_x / T_grid
            if any(r is None for r in rs.values()):
                small_ok.append(None)
                continue
            fine = judge([as_outcome(outcome_of(r)) for r in rs.values()])
            small_ok.append(fine)
            small_parts.append("%s grid %s s, octree %s s, N-tree %s s" % (
                scene, fmt_s(o.time["grid"].seconds), fmt_s(o.time["octree"].seconds),
                fmt_s(o.time["ntree"].seconds)))
            if fine is not True:
                beaten = ["the %s (T_%s/T_grid %s)" % (NAME[x], x, interval_text(r)) for x, r in rs.items()
                          if outcome_of(r) != "faster"]
                why.append("%s on %s: the grid is %s %s" % (v, scene, "not faster than" if fine is False else
                                                             "not decided against", names_list(beaten)))
        if v == "lean":
            parts.extend(small_parts + big_parts)
        elif small_parts:
            parts.append("faithful N-tree %s" % ", ".join(
                "%s %s s" % (s, fmt_s(by_scene[s].ours[v].time["ntree"].seconds)) for s in SMALL_SCENES
                if s in by_scene and by_scene[s].ours[v].time["ntree"] is not None))
        # The big scenes do not depend on the tree: a tree not measured on the small ones is not measured.
        oks[v] = None if judge(small_ok) is None and v != "lean" else judge(small_ok + big_ok)
    why = why + big_why
    pt = {s: by_scene[s].paper.time for s in SMALL_SCENES + BIG_SCENES if s in by_scene}
    paper = "; ".join("%s grid %.3f s, octree %.3f s, N-tree %.3f s" % (s, t["grid"], t["octree"], t["ntree"])
                      for s, t in pt.items())
    contra = [s for s in BIG_SCENES if s in pt and pt[s]["octree"] >= pt[s]["grid"]]
    note = ("the paper's own Table 1 has the grid ahead of the octree on %s" % names_list(
        ["%s (%.3f against %.3f s)" % (s, pt[s]["grid"], pt[s]["octree"]) for s in contra])) if contra else ""
    return Verdict("d", "The grid is best in small scenes (bunny, sponza: faster than the octree and the N-tree), the "
                   "octree better than the grid in big ones (dragon, conference)", combine(oks["lean"], oks["faithful"]),
                   "; ".join(parts) or "no Table 1 row measured", paper, "; ".join(why), note)


def verdict_e(an):
    paper = {e.scene: e.paper.mem_ratio for e in an.t1}
    lo, hi = round(100 * (min(paper.values(), default=1.06) - 1)), round(100 * (max(paper.values(), default=1.34) - 1))
    oks, parts, why = {}, [], []
    for v in VARIANTS:
        rows = [e for e in an.t1 if e.ours[v].mem_ratio is not None]
        if not rows:
            oks[v] = None
            continue
        out = [e for e in rows if not (lo <= round(100 * (e.ours[v].mem_ratio - 1)) <= hi)]
        oks[v] = not out
        parts.append("%s %s" % (v, ", ".join("%s %s" % (e.scene, fmt_pct(e.ours[v].mem_ratio)) for e in rows)))
        if out:
            worst = max(out, key=lambda e: abs(math.log(e.ours[v].mem_ratio / e.paper.mem_ratio)))
            o, p = worst.ours[v].mem, worst.paper.mem
            lean_small = v == "lean" and o["ntree"] < p["ntree"]
            why.append("%s: %son %s our N-tree is %s MB against the paper's %s MB and its line spaces add %s MB against "
                       "the paper's %s MB (%s of %d scenes outside)"
                       % (v, "our lean tree stores only non-empty children: " if lean_small else "", worst.scene,
                          fmt_mb(o["ntree"]), fmt_mb(p["ntree"]), fmt_mb(o["linespace"] - o["ntree"]),
                          fmt_mb(p["linespace"] - p["ntree"]), len(out), len(rows)))
    return Verdict("e", "The line space costs +%d-%d %% memory over the N-tree (Table 1)" % (lo, hi),
                   combine(oks["lean"], oks["faithful"]), "; ".join(parts) or "no Table 1 row measured",
                   ", ".join("%s %s" % (s, fmt_pct(r)) for s, r in paper.items()), "; ".join(why), "")


def verdict_f(an):
    runs = [(g, s) for g in an.groups for s in g.runs.values()]
    nds = [nd_of(s) for _, s in runs if s.structure in ("ntree", "linespace") and nd_of(s)]
    sized = [(g, s) for g, s in runs if s.memory_bytes is not None]
    big = [(g, s) for g, s in runs if s.structure in ("ntree", "linespace") and nd_of(s)
           and (nd_of(s)[0] > 10 or nd_of(s)[1] > 5)]
    if sized:
        g, s = max(sized, key=lambda gs: gs[1].memory_bytes)
        ours = "not measured by these plans: the largest N and d we ran are N %s and d %s; the largest structure we " \
               "measured is %s on %s, %s MB" % (max(n for n, _ in nds) if nds else "-", max(d for _, d in nds) if nds else "-",
                                                s.label, g.name, fmt_mb(s.memory_mb))
    else:
        ours = "not measured by these plans"
    if big:
        ours += "; beyond: " + ", ".join("%s on %s %s MB" % (s.label, g.name, fmt_mb(s.memory_mb)) for g, s in big)
    t2 = an.t2.rows
    largest = max(t2, key=lambda e: e.paper.ls_mb) if t2 else None
    paper = "too memory consuming and therefore not usable" + (
        " (Table 2's largest: %s, %.1f MB)" % (fmt_nd((largest.N, largest.d)), largest.paper.ls_mb)
        if largest else "")
    return Verdict("f", "N > 10 or d > 5 is too memory consuming", NOT_MEASURED, ours, paper, "", "")


def verdict_g(an):
    ok, parts, why = [], [], []
    for e in an.eqres:
        t, m = e.time, e.mem
        nt = "N-tree N 8, d 3"
        if t[nt] is None or t["grid 512³"] is None or t["octree d 9"] is None:
            ok.append(None)
            continue
        g = e.group
        rs = {k: g.pair(e.runs[k], e.runs[nt], [e.view]) for k in ("grid 512³", "octree d 9")}
        slower = [k for k, r in rs.items() if outcome_of(r) != "faster"]
        bigger = [k for k in rs if m[k] is not None and m[nt] is not None and m[nt] >= m[k]]
        ok.append(False if bigger else judge([as_outcome(outcome_of(r)) for r in rs.values()]))
        parts.append("%s N-tree %s s / %s MB, grid %s s / %s MB, octree %s s / %s MB" % (
            e.scene, fmt_s(t[nt].seconds), fmt_mb(m[nt]), fmt_s(t["grid 512³"].seconds), fmt_mb(m["grid 512³"]),
            fmt_s(t["octree d 9"].seconds), fmt_mb(m["octree d 9"])))
        for k in slower:
            why.append("%s: the %s is %s (T_%s/T_ntree %s)" % (
                e.scene, k, {"slower": "faster", "within noise": "as fast within the interval"}.get(
                    outcome_of(rs[k]), "not decided against it"), k.split()[0], interval_text(rs[k])))
        for k in bigger:
            why.append("%s: the %s is smaller (%s against %s MB)" % (e.scene, k, fmt_mb(m[k]), fmt_mb(m[nt])))
    lean = judge(ok)
    return Verdict("g", "At equal resolution (grid 512³, octree d 9, N-tree N 8 d 3) the N-tree is far better than the "
                   "grid and the octree in memory and time", combine(lean, None),
                   "; ".join(parts) or "no equal-resolution rows measured",
                   "\"way better\" in size and traversal (no figures given)", "; ".join(why),
                   "view %s, lean tree only" % an.eqres[0].view if an.eqres else "")


def verdict_h(an):
    oks, parts, why = {}, [], []
    for v in VARIANTS:
        places = defaultdict(dict)
        for place, st, run, entry in optimum_items(an, v):
            places[place][st] = (run, entry)
        rows = []
        for place, per in places.items():
            if "ntree" not in per or "linespace" not in per:
                continue
            nt_best, ls_entry = nd_of(per["ntree"][0]), per["linespace"][1]
            ls_best = nd_of(ls_entry.best)
            if nt_best == ls_best:
                rows.append((place, True, fmt_nd(nt_best)))
                continue
            g = an.t2.group if place.startswith("Table 2") else next(s.group for s in an.search if s.scene == place)
            same = next((r for r, _ in ls_entry.ranked if nd_of(r) == nt_best), None)
            views = None if place.startswith("Table 2") else [g.first_view()]
            r = g.pair(same, ls_entry.best, views) if same else None
            o = outcome_of(r)
            noise = o == "within noise"
            same_ok = True if noise else (UNDECIDED if o == "not decided" else False)
            rows.append((place, same_ok, "N-tree %s, line space %s%s" % (
                fmt_nd(nt_best), fmt_nd(ls_best), (" (%s)" % interval_text(r)) if r else "")))
            if same_ok is UNDECIDED:
                why.append("%s on %s: N-tree best %s, line space best %s, not decided (%s)"
                           % (v, place, fmt_nd(nt_best), fmt_nd(ls_best), rounds_to_decide(r)))
            elif not noise:
                why.append("%s on %s: N-tree best %s, line space best %s" % (v, place, fmt_nd(nt_best), fmt_nd(ls_best)))
        oks[v] = judge([ok for _, ok, _ in rows])
        if rows:
            parts.append("%s: the same on %d of %d (%s)" % (v, sum(1 for _, ok, _ in rows if ok is True), len(rows),
                                                            "; ".join("%s %s" % (p, t) for p, _, t in rows)))
    return Verdict("h", "The line space's optimal parameters are the N-tree's", combine(oks["lean"], oks["faithful"]),
                   "; ".join(parts) or "no parameter search measured", "the same in all test scenes", "; ".join(why), "")


def verdicts(an):
    return [f(an) for f in (verdict_a, verdict_b, verdict_c, verdict_d, verdict_e, verdict_f, verdict_g, verdict_h)]


def span(values, form, unit=""):
    """"1.20-3.40x" (or "1.20x" when the ends agree at that precision) over the numbers given; None for none."""
    values = [v for v in values if v is not None]
    if not values:
        return None
    lo, hi = form % min(values), form % max(values)
    return (lo if lo == hi else "%s-%s" % (lo, hi)) + unit


def verdict_i(an):
    claim = "Approximate shadows (`linespace:...,approx=A`): any-hit rays answered from the line-space bits from depth A on"
    paper = "future work, no figures"
    es = an.approx
    if not es:
        return Verdict("i", claim, NOT_MEASURED, "no approximate line-space rows in these results", paper, "", "")
    batches = names_list(sorted({e.batch for e in es}, key=batch_order))
    parts = ["false occlusions %s of the %s rays traced" % (span([e.occlusions for e in es], "%.2f", " %"), batches),
             "false visibilities %s (0 is the design: the bits are conservative)"
             % span([e.visibilities for e in es], "%.2f", " %")]
    for key, what in (("exact", "the exact line space"), ("embree", "Embree")):
        speed_ups = [getattr(e, key).value if getattr(e, key) else None for e in es]
        parts.append("speed-up over %s %s" % (what, span(speed_ups, "%.2f", "x") or "not measured"))
    where = sorted({(e.group.name, e.A) for e in es})
    seen = [e for e in es if e.visibilities]
    note = ("false visibilities above 0 on %s" % names_list(["%s %s %s" % (e.group.name, e.run.label, e.batch)
                                                              for e in seen])) if seen else ""
    return Verdict("i", claim, MEASURED, "%s (%s)" % (", ".join(parts), ", ".join("%s A=%s" % w for w in where)),
                   paper, "", note)


def verdict_j(an):
    claim = "A counting line space (`linespace:...,count=1`) updated in place after primitives move instead of rebuilt"
    paper = "future work, no figures"
    es = [e for e in an.updates if is_counting(e.run.label)]
    if not es:
        return Verdict("j", claim, NOT_MEASURED, "no counting line space in the update CSVs (`--update`)"
                       if an.update_sources else "no update CSVs (`--update`)", paper, "", "")
    after = span([e.after for e in es], "%d")
    ours = ("update %s faster than a rebuild of the same structure and %s than Embree's rebuild (median over the "
            "steps), %d mismatches, %d rebuild differences, throughput after %s steps %s the rebuilt one"
            % (span([e.rebuild_ratio for e in es], "%.2f", "x") or "-",
               span([e.embree_ratio for e in es], "%.2f", "x") or "-", sum(e.mismatches or 0 for e in es),
               sum(e.differences or 0 for e in es), after or "-",
               span([e.throughput for e in es], "%.2f", "x") or "not measured"))
    where = sorted({(e.run.name, float(e.run.fraction)) for e in es})
    refit = span([e.embree_ratio for e in an.updates if e.run.label == "embree:refit=1"], "%.2f", "x")
    note = "Embree's refit is %s faster than Embree's rebuild" % refit if refit else ""
    moving = ", ".join("%s moving %s" % (n, fmt_fraction(f)) for n, f in where)
    return Verdict("j", claim, MEASURED, "%s (%s)" % (ours, moving), paper, "", note)


def future_verdicts(an):
    return [verdict_i(an), verdict_j(an)]


def verdict_line(v):
    line = "- (%s) %s: **%s**. Ours: %s. Paper: %s." % (v.key, v.claim, v.status, v.ours, v.paper)
    if v.why:
        line += " Why: %s." % v.why
    if v.note:
        line += " Note: %s." % v.note
    return line

