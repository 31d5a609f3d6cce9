"""One verdict per claim of the paper (a-h) and per future-work idea it names (i, j), from an
lsb.analysis.Analysis: its status (lsb.decide), the claim in a few words, the paper's figure and
ours with its 95 % interval (the answer table), one sentence of why, and a table of its rows
(results/VERDICTS.md). This file: the claims on the line space against its N-tree (a, b), on
memory (e, f) and the list; lsb.verdicts_search has c, d, g, h, lsb.verdicts_future i and j."""
import math
from collections import namedtuple

from lsb.decide import (DOES_NOT_HOLD, HOLDS, HOLM_NOTE, NOT_MEASURED, as_outcome, combine, family_outcomes,
                        family_rounds_text, interval_text, judge, span_text, tested_count)
from lsb.explain import bound, cells, read_explained
from lsb.groups import VARIANTS, nd_of
from lsb.tables import binary_unit, fmt, fmt_mb, fmt_nd, fmt_pct

# key: "a".."j"; claim: the paper's claim in full; short: in at most 60 characters; status: lsb.decide's;
# paper, ours: the figures side by side (ours with its 95 % interval); reason: one sentence of why;
# header, rows: the table of the rows it rests on; note: how it was judged; sources: [lsb.groups.Source].
Verdict = namedtuple("Verdict", "key claim short status paper ours reason header rows note sources")


def sources_of(groups):
    """The Sources of some groups, once each, in order."""
    out = []
    for g in groups:
        if g is not None and g.source not in out:
            out.append(g.source)
    return out


def counter_ratio(a, b):
    """T_a / T_b as the counters predict it, at a unit cost per node visit, primitive test and
    line-space lookup; None without counters."""
    def work(run):
        if run is None:
            return None
        values = [run.counter("frame", c) for c in ("node_visits_per_ray", "prim_tests_per_ray")]
        return None if None in values else sum(values) + (run.counter("frame", "ls_lookups_per_ray") or 0)
    wa, wb = work(a), work(b)
    return None if not wa or not wb else wa / wb


def skip_bounds(an):
    """{(scene, N-tree params): the frame's bound of a free and perfect node skip} from the explain
    rows the report reads (lsbench explain's skip_bound_ns); {} without them."""
    out = {}
    for (scene, structure, params, kind), c in cells(read_explained(an)).items():
        if structure == "ntree" and kind == "frame":
            out[(scene, params)] = bound(c, "skip_bound_ns")
    return out


def ls_items(an, variant):
    """[(name, params, TimeRatio, N-tree run, line-space run, paper ratio)] of every Table 1 and
    Table 2 row of a variant: T_ntree / T_LS."""
    rows = []
    for e in an.t1:
        o = e.ours[variant]
        rows.append((e.scene, e.paper.params["linespace"], o.ratio["ntree"], o.runs.get("ntree"),
                     o.runs.get("linespace"), e.paper.ratio["ntree"]))
    for e in an.t2.rows:
        o = e.ours[variant]
        rows.append(("bunny (Table 2)", fmt_nd((e.N, e.d)), o.ratio, o.ntree, o.linespace, e.paper.ratio))
    return rows


def ratio_rows(an, items, outcomes, variant, threshold):
    """The table rows of a/b: place, parameters, tree, ours, paper, counters, bound, outcome."""
    m = tested_count([(n, r) for n, _, r, _, _, _ in items])
    bounds = skip_bounds(an) if variant == "lean" else {}
    out = []
    for name, params, r, nt, ls, paper in items:
        if r is None:
            continue
        b = bounds.get((name, params))
        outcome = family_rounds_text(r, outcomes.get((name, params), "-"), threshold, m)
        out.append([name, params, variant, interval_text(r), "%.2f" % paper, fmt(counter_ratio(nt, ls), 2),
                    fmt(b, 2), outcome])
    return out


RATIO_HEADER = ["scene", "parameters", "tree", "T_ntree/T_LS [95 %]", "paper", "counters predict",
                "perfect skip at most", "outcome"]


def every_row_faster(an):
    """(a): every Table 1 and Table 2 row's line space faster than its N-tree, each tree a family."""
    oks, rows, counts, ratios, tested = {}, [], {}, [], []
    for v in VARIANTS:
        items = [it for it in ls_items(an, v) if it[2] is not None]
        outcomes = family_outcomes([((n, p), r) for n, p, r, _, _, _ in items])
        oks[v] = judge([as_outcome(o) for o in outcomes.values()])
        counts[v] = (sum(o == "faster" for o in outcomes.values()), sum(o == "slower" for o in outcomes.values()),
                     len(items))
        tested.append(tested_count([(n, r) for n, _, r, _, _, _ in items]))
        ratios += [r for _, _, r, _, _, _ in items]
        rows += ratio_rows(an, items, outcomes, v, 1.0)
    status = combine(oks["lean"], oks["faithful"])
    paper = [e.paper.ratio["ntree"] for e in an.t1] + [e.paper.ratio for e in an.t2.rows] or [math.nan]
    faster, slower, total = (sum(c[i] for c in counts.values()) for i in range(3))
    reason = {HOLDS: "every row's line space is faster than its N-tree beyond the family-wise interval",
              DOES_NOT_HOLD: "%d of %d rows are slower than their N-tree beyond the family-wise interval, none "
                             "faster by more than it" % (slower, total) if not faster else
                             "%d of %d rows are slower beyond the family-wise interval" % (slower, total),
              NOT_MEASURED: "no Table 1 or Table 2 row was measured"}.get(
        status, "no row is slower beyond the family-wise interval, but %d of %d are not faster beyond it"
        % (total - faster, total))
    return Verdict("a", "The line space is beneficial in all cases: every Table 1 and Table 2 row faster than its "
                   "N-tree", "Faster than its N-tree on every row of Tables 1 and 2", status,
                   "%d of %d rows faster, %.2f-%.2f" % (len(paper), len(paper), min(paper), max(paper)),
                   "%d faster, %d slower of %d: %s" % (faster, slower, total, span_text(ratios)) if total else "-",
                   reason, RATIO_HEADER, rows, HOLM_NOTE % max(tested or [0]) + ", per tree",
                   sources_of([e.group for e in an.t1] + [an.t2.group]))


def table1_gain(an):
    """(b): T_ntree/T_LS at Table 1's parameters above the paper's smallest gain on every scene."""
    paper = {e.scene: e.paper.ratio["ntree"] for e in an.t1}
    lo, hi = round(min(paper.values(), default=1.17), 2), round(max(paper.values(), default=1.39), 2)
    oks, rows, ratios, tested = {}, [], [], []
    for v in VARIANTS:
        items = [it for it in ls_items(an, v)[:len(an.t1)] if it[2] is not None]
        outcomes = family_outcomes([((n, p), r) for n, p, r, _, _, _ in items], lo)
        oks[v] = judge([as_outcome(o) for o in outcomes.values()])
        tested.append(tested_count([(n, r) for n, _, r, _, _, _ in items]))
        ratios += [r for _, _, r, _, _, _ in items]
        rows += ratio_rows(an, items, outcomes, v, lo)
    status = combine(oks["lean"], oks["faithful"])
    below = sum(1 for r in rows if r[-1] == "slower")
    reason = {HOLDS: "every scene's gain lies above %.2f beyond the family-wise interval" % lo,
              DOES_NOT_HOLD: "%d of %d scene and tree rows lie below %.2f beyond the family-wise interval"
                             % (below, len(rows), lo),
              NOT_MEASURED: "no Table 1 row was measured"}.get(status, "no row lies below %.2f beyond the "
                                                                       "family-wise interval" % lo)
    return Verdict("b", "The line space is %.2f-%.2fx faster than the N-tree at Table 1's parameters" % (lo, hi),
                   "%.2f-%.2fx over the N-tree at Table 1's parameters" % (lo, hi), status,
                   "%.2f-%.2f" % (lo, hi), span_text(ratios), reason, RATIO_HEADER[:-1] + ["outcome against %.2f" % lo],
                   rows, HOLM_NOTE % max(tested or [0]) + ", per tree; \"counters predict\": node visits + primitive "
                   "tests + lookups per ray at unit costs; \"perfect skip at most\": lsbench explain's bound of a free "
                   "and perfect node skip for that N-tree (results/explain/, 256x256)",
                   sources_of([e.group for e in an.t1]))


def memory_overhead(an):
    """(e): the line space's memory over its N-tree's within the paper's range on every scene."""
    paper = {e.scene: e.paper.mem_ratio for e in an.t1}
    lo, hi = round(100 * (min(paper.values(), default=1.06) - 1)), round(100 * (max(paper.values(), default=1.34) - 1))
    oks, rows, values = {}, [], []
    for v in VARIANTS:
        measured = [e for e in an.t1 if e.ours[v].mem_ratio is not None]
        oks[v] = None if not measured else all(lo <= round(100 * (e.ours[v].mem_ratio - 1)) <= hi for e in measured)
        for e in measured:
            o, p = e.ours[v], e.paper
            values.append(o.mem_ratio)
            rows.append([e.scene, e.paper.params["linespace"], v, fmt_pct(o.mem_ratio), fmt_pct(p.mem_ratio),
                         fmt_mb(o.mem["ntree"]), fmt_mb(p.mem["ntree"]), fmt_mb(o.mem["linespace"] - o.mem["ntree"]),
                         fmt_mb(p.mem["linespace"] - p.mem["ntree"]),
                         "inside" if lo <= round(100 * (o.mem_ratio - 1)) <= hi else "outside"])
    status = combine(oks["lean"], oks["faithful"])
    outside = sum(1 for r in rows if r[-1] == "outside")
    reason = ("every scene's line space adds %d-%d %% to its N-tree, as the paper's" % (lo, hi) if status == HOLDS else
              "%d of %d scene and tree rows lie outside +%d-%d %%: our trees are built otherwise (lean: only "
              "non-empty children)" % (outside, len(rows), lo, hi) if rows else "no Table 1 row was measured")
    lo_v, hi_v = (fmt_pct(min(values))[:-2], fmt_pct(max(values))[1:-2]) if values else ("", "")
    ours = ("%s %%" % lo_v if lo_v[1:] == hi_v else "%s-%s %%" % (lo_v, hi_v)) if values else "-"
    return Verdict("e", "The line space costs +%d-%d %% memory over the N-tree (Table 1)" % (lo, hi),
                   "The line space adds %d-%d %% memory to the N-tree" % (lo, hi), status, "+%d-%d %%" % (lo, hi), ours,
                   reason, ["scene", "parameters", "tree", "line space over N-tree", "paper", "N-tree MB", "paper",
                            "line spaces add MB", "paper", "in the paper's range"],
                   rows, "memory is deterministic: no interval", sources_of([e.group for e in an.t1]))


def memory_limit(an):
    """(f): N > 10 or d > 5 too memory consuming, by the build-only sweep (scripts/memory-sweep, read
    with --memory): per structure and tree, does every build in that range exceed the machine's
    budget? Without the sweep, not measured: the largest trees of these results are listed."""
    sweep = list(getattr(an, "memory_rows", []))
    if sweep:
        return memory_limit_measured(an, sweep)
    runs = [(g, s) for g in an.groups for s in g.runs.values() if s.structure in ("ntree", "linespace") and nd_of(s)]
    big = sorted(runs, key=lambda gs: -(gs[1].memory_bytes or 0))[:5]
    rows = [[g.name, s.label, "%d, %d" % nd_of(s), fmt_mb(s.memory_mb)] for g, s in big]
    ours = ("largest measured %s, %s MB" % (big[0][1].label, fmt_mb(big[0][1].memory_mb))) if big else "-"
    return Verdict("f", MEMORY_CLAIM, MEMORY_CLAIM, NOT_MEASURED, "too memory consuming", ours,
                   "these results hold no build-only sweep over N and d up to the memory budget",
                   ["scene", "structure", "N, d", "MB"], rows, "the largest N-trees and line spaces of these results",
                   sources_of([g for g, _ in big]))


MEMORY_CLAIM = "N > 10 or d > 5 is too memory consuming"


def in_claim_range(r):
    return int(r["N"]) > 10 or int(r["d"]) > 5


def memory_limit_measured(an, sweep):
    """(f) from the sweep's rows: holds for a tree where every build with N > 10 or d > 5, on every
    scene, is refused by the budget; the table gives, per structure and tree, the largest built in
    and out of that range and the first (N, d) over the budget."""
    ram = max(int(r["machine_ram_bytes"]) for r in sweep)
    oks, rows, built_big = {}, [], []
    for v in VARIANTS:
        mine = [r for r in sweep if r["variant"] == v]
        claim = [r for r in mine if in_claim_range(r) and r["status"] in ("ok", "refused")]
        oks[v] = None if not claim else all(r["status"] == "refused" for r in claim)
        for st in ("ntree", "linespace"):
            rs = [r for r in mine if r["structure"] == st]
            ok_in = [r for r in rs if r["status"] == "ok" and in_claim_range(r)]
            ok_out = [r for r in rs if r["status"] == "ok" and not in_claim_range(r)]
            over = [r for r in rs if r["status"] == "refused" and r["estimate_bytes"]]
            built_big += ok_in
            first = min(over, key=lambda r: (int(r["estimate_bytes"]), int(r["N"]), int(r["d"]))) if over else None
            rows.append([st, v, "%d of %d" % (len(ok_in), len([r for r in rs if in_claim_range(r)])),
                         largest_text(ok_in, ram), largest_text(ok_out, ram),
                         "N=%s, d=%s on %s (%s)" % (first["N"], first["d"], first["scene"],
                                                    gib_text(int(first["estimate_bytes"]))) if first else "none"])
    status = combine(oks["lean"], oks["faithful"])
    biggest = max(built_big, key=lambda r: int(r["memory_bytes"])) if built_big else None
    ours = ("%d of %d builds in that range fit, the largest %s (%.0f %% of RAM)"
            % (len(built_big), sum(1 for r in sweep if in_claim_range(r)), gib_text(int(biggest["memory_bytes"])),
               100.0 * int(biggest["memory_bytes"]) / ram)) if biggest else "-"
    budget = gib_text(max(int(r["budget_bytes"]) for r in sweep))
    reason = ("every build with N > 10 or d > 5 exceeds the budget of %s" % budget if status == HOLDS else
              "builds with N > 10 or d > 5 fit within the budget of %s (half the machine's %s)" % (budget, gib_text(ram)))
    return Verdict("f", MEMORY_CLAIM, MEMORY_CLAIM, status, "too memory consuming", ours, reason,
                   ["structure", "tree", "built within the budget, N > 10 or d > 5", "largest of those",
                    "largest with N <= 10, d <= 5", "first over the budget"], rows,
                   "`scripts/memory-sweep`: every (N, d) of N 4-16, d 2-8 on the five scenes built without timing, "
                   "lsbench's budget (half the RAM) refusing what exceeds it; too memory consuming = over that budget",
                   list(getattr(an, "memory_sources", [])))


def gib_text(b):
    """Bytes in binary units, three significant digits (as lsbench prints them)."""
    v, unit = binary_unit(b)
    return "%d bytes" % b if unit is None else "%.3g %s" % (v, unit)


def largest_text(rows, ram):
    if not rows:
        return "-"
    r = max(rows, key=lambda r: int(r["memory_bytes"]))
    return "%s (N=%s, d=%s, %s; %.1f %% of RAM)" % (gib_text(int(r["memory_bytes"])), r["N"], r["d"], r["scene"],
                                                  100.0 * int(r["memory_bytes"]) / ram)


def verdicts(an):
    """The paper's claims a-h, in order."""
    from lsb.verdicts_search import equal_resolution, grid_and_octree, optimal_parameters, same_optimum
    return [every_row_faster(an), table1_gain(an), optimal_parameters(an), grid_and_octree(an), memory_overhead(an),
            memory_limit(an), equal_resolution(an), same_optimum(an)]


def all_verdicts(an):
    """Every claim a-j: the paper's and its future work's."""
    from lsb.verdicts_future import future_verdicts
    return verdicts(an) + future_verdicts(an)
