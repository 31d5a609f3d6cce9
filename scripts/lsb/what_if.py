"""The skeptic's question, from `lsbench explain --what-if` CSVs (HARNESS.md, "Cost model"): per
scene, the frame's bound of a perfect node skip for the N-tree at the paper's parameters and the
paper's line space's modelled T_ntree/T_LS, plainly and with some unit costs scaled (a leaf stage
or a walk k times cheaper). Ray-weighted over the batches, as lsb.explain."""
import csv
import os
from collections import defaultdict

from lsb.results import number
from lsb.tables import fmt, table

KEYS = ("measured_ns", "predicted_ns", "skip_bound_ns", "what_if_predicted_ns", "what_if_time_ns",
        "what_if_skip_bound_ns")


def read_what_if(path):
    """(the what-if argument, {(scene, structure, params): {key: ray-weighted ns}}) of one CSV, warm rows."""
    sums, rays, arg = defaultdict(lambda: defaultdict(float)), defaultdict(float), None
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if "what_if" not in r:
                raise ValueError("%s has no what_if column: not written by `lsbench explain --what-if`" % path)
            if (r.get("cache") or "warm") != "warm":
                continue
            arg = r["what_if"]
            key, n = (r["scene"], r["structure"], r["params"]), number(r["rays"]) or 0.0
            rays[key] += n
            for k in KEYS:
                sums[key][k] += n * (number(r.get(k)) or 0.0)
    return arg, {key: {k: v / rays[key] for k, v in s.items()} for key, s in sums.items() if rays[key]}


def bound_of(time, saved):
    return time / (time - saved) if time and saved and time > saved else None


def summary_rows(an, paths):
    """[(scene, N-tree params, what-if, bound, bound under it, T_ntree/T_LS modelled, under it)] for the
    Table 1 scenes' N-trees at the paper's parameters (lean)."""
    out = []
    for path in paths:
        arg, cells = read_what_if(path)
        for e in an.t1:
            params = e.paper.params["ntree"]
            tree, space = cells.get((e.scene, "ntree", params)), cells.get((e.scene, "linespace", params))
            if not tree:
                continue
            ratio = ratio_w = None
            if space:
                ratio = tree["predicted_ns"] / space["predicted_ns"]
                ratio_w = tree["what_if_predicted_ns"] / space["what_if_predicted_ns"]
            out.append((e.scene, params, arg, bound_of(tree["measured_ns"], tree["skip_bound_ns"]),
                        bound_of(tree["what_if_time_ns"], tree["what_if_skip_bound_ns"]), ratio, ratio_w))
    return out


ANCHOR = "skeptic"
LEAF_PARTS = {"leaf", "block", "sphere_block", "exact", "sphere_exact"}
WALK_PARTS = {"cell", "incoherent_cell", "walk", "incoherent_walk"}


def describe(arg):
    """"Leaves 2× cheaper" for a what-if that scales every named part by one factor, all of them
    leaf parts (or walk parts); the argument itself otherwise."""
    pairs = [kv.split("=", 1) for kv in arg.split(",") if "=" in kv]
    factors = {float(f) for _, f in pairs}
    parts = {p for p, _ in pairs}
    if len(factors) == 1 and 0 < min(factors) < 1:
        k = "%g" % (1 / min(factors))
        for group, name in ((LEAF_PARTS, "Leaves"), (WALK_PARTS, "The walk")):
            if parts <= group:
                return "%s %s× cheaper" % (name, k)
    return "`%s`" % arg


def span(values):
    values = [v for v in values if v is not None]
    return "-" if not values else ("%.2f" % min(values) if "%.2f" % min(values) == "%.2f" % max(values)
                                   else "%.2f-%.2f" % (min(values), max(values)))


def what_if_lines(an, paths):
    """One sentence per what-if file for the README: what a perfect skip and the paper's line space
    would give under it, over the Table 1 scenes; [] without files."""
    rows = summary_rows(an, paths)
    lines = []
    for arg in dict.fromkeys(r[2] for r in rows):
        mine = [r for r in rows if r[2] == arg]
        lines.append("%s: a perfect node skip would give at most %s× (now %s×), the paper's line space %s× (now "
                     "%s×)." % (describe(arg), span(r[4] for r in mine), span(r[3] for r in mine),
                                span(r[6] for r in mine), span(r[5] for r in mine)))
    return lines


def what_if_section(an, paths, relative_to):
    """VERDICTS.md's section on the skeptic's question; [] without what-if files."""
    rows = summary_rows(an, paths)
    if not rows:
        return []
    sources = ", ".join("`%s`" % os.path.relpath(p, relative_to).replace(os.sep, "/") for p in paths)
    return ['## <a id="%s"></a>The skeptic\'s question: a faster leaf stage, a faster walk\n' % ANCHOR,
            "Our N-tree runs at 0.4-0.5x Embree: would a skip pay with cheaper leaves? `lsbench explain --what-if` "
            "prices the same counts with some unit costs scaled (from %s; ray-weighted over each scene's batches, "
            "the N-tree at the paper's parameters, the cost model's estimate, not a measurement).\n" % sources,
            table(["scene", "N-tree", "what if", "perfect skip at most", "under it", "line space T_ntree/T_LS (model)",
                   "under it"],
                  [[s, p, "`%s`" % a, fmt(b, 3), fmt(bw, 3), fmt(r, 3), fmt(rw, 3)] for s, p, a, b, bw, r, rw in rows])]


def read_check(path):
    """(the what-if's {part: factor}, rows as dicts) of `lsb what-if-check`'s check.csv."""
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    arg = next((l.split("=", 1)[1] for l in lines if l.startswith("# what_if=")), "")
    factors = {p: float(v) for p, v in (kv.split("=", 1) for kv in arg.split(",") if "=" in kv)}
    return factors, list(csv.DictReader(l for l in lines if not l.startswith("#")))


def check_line(path, relative_to):
    """The README's line on the what-if held to a measurement (results/what-if-check/), or None
    without a file: the block pre-test's factor, the measured T_ntree/T_LS with dear and cheap
    leaves, and the rows the what-if predicted within ±0.05."""
    if not path:
        return None
    factors, rows = read_check(path)
    pairs = [(number(r["old_measured"]), number(r["new_measured"]), number(r["what_if"])) for r in rows]
    pairs = [p for p in pairs if None not in p]
    if not pairs or not factors.get("block"):
        return None
    within = sum(abs(w - new) <= 0.05 + 1e-9 for _, new, w in pairs)
    folder = os.path.relpath(os.path.dirname(path), relative_to).replace(os.sep, "/") + "/"
    return ("Measured, not modelled ([%s](%s): the same rows and counts, two builds): with the leaf blocks "
            "pre-tested %.0f× cheaper the paper's line space ran at %s× (%s× with the dear leaves); the what-if "
            "predicted it within ±0.05 on %d of %d rows." % (folder, folder, 1 / factors["block"],
                                                            span(p[1] for p in pairs), span(p[0] for p in pairs),
                                                            within, len(pairs)))
