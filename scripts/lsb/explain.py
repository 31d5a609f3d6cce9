"""The cost model's answer to "where did the paper's gain go" (HARNESS.md, "Cost model"): the
`explain.csv` that `lsbench explain --csv` writes beside a results folder's results.csv, read
per scene and batch kind. Times are ns per traced ray, ray-weighted over a kind's batches."""
import csv
import os
import statistics
from collections import defaultdict

from lsb.results import COLD, kind_of, number
from lsb.tables import fmt, table

PARTS = ("ray", "cell", "incoherent_cell", "walk", "incoherent_walk", "leaf", "block", "sphere_block", "exact",
         "sphere_exact", "lookup", "miss_32k", "miss_512k", "miss_16m")
WALK = ("ray", "cell", "incoherent_cell", "walk", "incoherent_walk")
# The breakdown the report shows: which parts make each share of a ray's predicted time.
SHARES = (("walk", WALK), ("lookups", ("lookup",)),
          ("leaves", ("leaf", "block", "sphere_block")), ("exact tests", ("exact", "sphere_exact")),
          ("memory", ("miss_32k", "miss_512k", "miss_16m")))
KIND_ORDER = ("primary", "bounce", "shadow", "diffuse", "ao", "random")


def explain_folders(an):
    """The folders whose explain.csv the report reads: its sources' and those of --explain."""
    folders = [s.folder for s in an.sources] + list(getattr(an, "explain_folders", []))
    return [f for i, f in enumerate(folders) if f not in folders[:i] and os.path.exists(os.path.join(f, "explain.csv"))]


def read_explained(an):
    """The rows of every explain.csv the report reads, with their folder; [] without one."""
    rows = []
    for folder in explain_folders(an):
        with open(os.path.join(folder, "explain.csv"), newline="") as f:
            rows.extend(with_cache(dict(r, folder=folder)) for r in csv.DictReader(f))
    return rows


def with_cache(r):
    """A row with its cache state (warm before the column existed); a cold row's scene reads
    "S (cold)", so that every table keeps it apart from the warm row of the same structure."""
    r["cache"] = r.get("cache") or "warm"
    if r["cache"] == "cold":
        r["scene"] += COLD
    return r




class Cell:
    """Ray-weighted sums of one (scene, structure, params, kind): measured and predicted ns, the
    terms and the bound of a perfect skip."""

    def __init__(self):
        self.params = ""
        self.rays = 0.0
        self.sums = defaultdict(float)

    def add(self, r):
        n = number(r["rays"]) or 0.0
        self.rays += n
        for k in ("measured_ns", "predicted_ns", "skip_bound_ns", "rest_bound_ns") + tuple("ns_" + p for p in PARTS):
            self.sums[k] += n * (number(r.get(k)) or 0.0)

    def ns(self, key):
        return self.sums[key] / self.rays if self.rays else None

    def share(self, parts):
        return sum(self.ns("ns_" + p) for p in parts)


def cells(rows):
    """{(scene, structure, params, kind): Cell}, kinds and 'frame' (all batches)."""
    out = defaultdict(Cell)
    for r in rows:
        for kind in (kind_of(r["batch"]), "frame"):
            c = out[(r["scene"], r["structure"], r["params"], kind)]
            c.params = r["params"]
            c.add(r)
    return out


def family(structure):
    """The calibration's walk is the N-tree's: its rows and the line space's are one family, the
    grid and the octree (priced with the same unit costs) each their own."""
    return "ntree, linespace" if structure in ("ntree", "linespace") else structure


def model_errors(rows):
    """Per (scene, family): rows, median and largest |error| of the prediction, rows within ±15 %."""
    per = defaultdict(list)
    for r in rows:
        m, p = number(r["measured_ns"]), number(r["predicted_ns"])
        if m and p:
            per[(r["scene"], family(r["structure"]))].append(p / m - 1.0)
    return {s: (len(e), statistics.median(abs(x) for x in e), max(e, key=abs), sum(abs(x) <= 0.15 for x in e))
            for s, e in per.items()}


def trees_and_spaces(cs):
    """[(scene, kind, tree Cell, [(line-space params, Cell)])] for each N-tree with line spaces of its N, d."""
    out = []
    for (scene, structure, params, kind), tree in sorted(cs.items()):
        if structure != "ntree":
            continue
        spaces = [(p, c) for (s2, st, p, k), c in sorted(cs.items())
                  if s2 == scene and k == kind and st == "linespace" and tree_params(p) == params]
        out.append((scene, kind, tree, spaces))
    return out


def tree_params(params):
    keep = [kv for kv in params.split(",") if kv and kv.split("=")[0] not in ("share", "mode", "M", "approx", "count")]
    return ",".join(keep)


def kind_key(kind):
    return KIND_ORDER.index(kind) if kind in KIND_ORDER else len(KIND_ORDER)


def bound(c, key):
    saved = c.ns(key)
    t = c.ns("measured_ns")
    return t / (t - saved) if t and saved is not None and t > saved else None


def line_space_pairs(rows):
    """[((scene, N-tree params, batch, view), N-tree row, line-space row)]: each line-space row
    with the N-tree row of its scene, N-tree parameters, batch and view."""
    trees = {(r["scene"], r["params"], r["batch"], r["view"]): r for r in rows if r["structure"] == "ntree"}
    out = []
    for r in rows:
        k = (r["scene"], tree_params(r["params"]), r["batch"], r["view"])
        if r["structure"] == "linespace" and k in trees:
            out.append((k, trees[k], r))
    return out


def ratio_agreement(rows):
    """(within ±0.05, pairs): each line-space row against the N-tree row of its scene, N-tree
    parameters, batch and view, the modelled T_ntree / T_LS against the measured (median ns)."""
    within = pairs = 0
    for _, t, r in line_space_pairs(rows):
        model = number(t["predicted_ns"]) / number(r["predicted_ns"])
        measured = number(t["measured_ns"]) / number(r["measured_ns"])
        pairs += 1
        within += abs(model - measured) <= 0.05
    return within, pairs


def accuracy_table(rows):
    errors = model_errors(rows)
    return table(["scene", "structures", "rows", "median |error|", "largest error", "within ±15 %"],
                 [[s, f, str(n), "%.1f %%" % (100 * med), "%+.1f %%" % (100 * worst), "%d of %d" % (ok, n)]
                  for (s, f), (n, med, worst, ok) in sorted(errors.items())])


def paper_space(spaces):
    """The paper's line space among an N-tree's: the one without a mode or a share."""
    return next((c for p, c in spaces if "mode" not in p and "share" not in p), None)


def gain_rows(cs, frame_only=False):
    """One row per scene, N-tree parameters and kind: the N-tree's time and its shares, the
    perfect-skip bounds, and the paper's line space's lookups, what it saves in walking and its
    ratio, measured and modelled."""
    out = []
    for scene, kind, tree, spaces in sorted(trees_and_spaces(cs), key=lambda x: (x[0], kind_key(x[1]))):
        if frame_only != (kind == "frame"):
            continue
        paper = paper_space(spaces)
        walk = lambda c: c.share(WALK)  # noqa: E731
        row = [scene + (" " + tree.params if tree.params else ""), kind, fmt(tree.ns("measured_ns"), 0)]
        row += ["%.0f %%" % (100 * tree.share(parts) / tree.ns("predicted_ns")) for _, parts in SHARES if _ != "lookups"]
        row += [fmt(bound(tree, "skip_bound_ns"), 3), fmt(bound(tree, "rest_bound_ns"), 3)]
        if paper:
            row += [fmt(paper.ns("ns_lookup"), 1), fmt(walk(tree) - walk(paper), 1),
                    fmt(tree.ns("predicted_ns") / paper.ns("predicted_ns"), 3),
                    fmt(tree.ns("measured_ns") / paper.ns("measured_ns"), 3)]
        else:
            row += ["-"] * 4
        out.append(row)
    return out


def explain_section(an, out):
    """## Where the paper's gain went: the model's accuracy per scene, then per scene and kind the
    N-tree's time by part, the bound of a perfect skip, and what the paper's lookup costs and saves."""
    rows = read_explained(an)
    md = ["## Where the paper's gain went (cost model)\n"]
    if not rows:
        return md + ["No `explain.csv` beside the results (`lsbench explain --csv`, HARNESS.md, \"Cost model\").\n"]
    md += ["Every 1-thread row priced by `lsbench explain`: counts per ray (the counting pass) × unit costs "
           "measured by `lsbench calibrate` on generated workloads, none of these rows among them. How far the "
           "prediction is from the measured time:\n", accuracy_table(rows),
           "The modelled T_ntree / T_LS is within ±0.05 of the measured (median ns per ray) on %d of %d line-space "
           "rows (each against the N-tree row of its scene, N, d, batch and view).\n" % ratio_agreement(rows),
           "Per scene and batch kind, the plain N-tree: its measured ns per ray, its predicted time by share (walk: "
           "rays, cells and node walks; leaves: leaf calls and SIMD blocks; exact tests; memory: lines missed by "
           "the simulated caches); the most any skip of empty space could give it, T / (T − saved), for a free "
           "and perfect skip of every node whose walk meets nothing (`node skip`) and of the rest of every node "
           "after its last non-empty cell (`rest skip`); then the paper's line space at the same N, d: the ns per "
           "ray its lookups cost, the ns of walking they save (the N-tree's walk share minus its own), and "
           "T_ntree / T_LS predicted and measured.\n",
           ]
    head = ["scene", "kind", "ntree ns", "walk", "leaves", "exact", "memory", "node skip", "rest skip",
            "lookups ns", "walk saved ns", "model T_nt/T_LS", "measured T_nt/T_LS"]
    cs = cells(rows)
    md += ["Per frame (every batch of the row, ray-weighted):\n", table(head, gain_rows(cs, frame_only=True))]
    per_kind = gain_rows(cs)
    if len(per_kind) <= 60:
        md += ["Per batch kind:\n", table(head, per_kind)]
    md += ["Every line-space variant against its N-tree, per frame: what its lookups cost, what they save in "
           "walking, and T_ntree / T_LS modelled and measured (median ns per ray):\n",
           table(["scene", "line space", "lookups ns", "walk saved ns", "model T_nt/T_LS", "measured T_nt/T_LS"],
                 variant_rows(cs))]
    md += crossover(cs)
    md += cache_section(cs)
    return md


def cache_section(cs):
    """Per scene and N-tree parameters timed both warm and cold: the N-tree's frame time in each
    state, and T_ntree / T_LS of the paper's line space in each, measured and modelled."""
    rows = []
    for scene, kind, tree, spaces in trees_and_spaces(cs):
        cold_key = (scene + COLD, "ntree", tree.params, kind)
        if kind != "frame" or scene.endswith(COLD) or cold_key not in cs:
            continue
        cold = cs[cold_key]
        cold_spaces = [(p, c) for (s2, st, p, k), c in cs.items()
                       if s2 == scene + COLD and k == kind and st == "linespace" and tree_params(p) == tree.params]
        warm_ls, cold_ls = paper_space(spaces), paper_space(cold_spaces)
        ratio = lambda t, l, key: fmt(t.ns(key) / l.ns(key), 3) if l else "-"  # noqa: E731
        rows.append([scene + " " + tree.params, fmt(tree.ns("measured_ns"), 0), fmt(cold.ns("measured_ns"), 0),
                     fmt(cold.ns("measured_ns") / tree.ns("measured_ns"), 2),
                     ratio(tree, warm_ls, "measured_ns"), ratio(cold, cold_ls, "measured_ns"),
                     ratio(tree, warm_ls, "predicted_ns"), ratio(cold, cold_ls, "predicted_ns")])
    if not rows:
        return []
    return ["Warm and cold caches (HARNESS.md, \"Cold caches\": cold rows flush the caches before every chunk of 256 "
            "rays), per frame: the N-tree's ns per ray in each state, how much slower cold is, and the paper's line "
            "space's T_ntree / T_LS in each, measured and modelled (median ns per ray, not paired):\n",
            table(["scene", "ntree ns warm", "ntree ns cold", "cold / warm", "measured T_nt/T_LS warm",
                   "measured cold", "model warm", "model cold"], rows)]


def variant_rows(cs):
    walk = lambda c: c.share(WALK)  # noqa: E731
    return [[scene, params, fmt(c.ns("ns_lookup"), 1), fmt(walk(tree) - walk(c), 1),
             fmt(tree.ns("predicted_ns") / c.ns("predicted_ns"), 3), fmt(tree.ns("measured_ns") / c.ns("measured_ns"), 3)]
            for scene, kind, tree, spaces in trees_and_spaces(cs) if kind == "frame" for params, c in spaces]


def crossover(cs):
    """Where a line space reaches the paper's lower bound, 1.17, or 1.25: the largest measured
    frame ratio, and how many (scene, parameters) reach each."""
    pairs = []
    for scene, kind, tree, spaces in trees_and_spaces(cs):
        paper = paper_space(spaces)
        if kind == "frame" and paper and paper.ns("measured_ns"):
            pairs.append((tree.ns("measured_ns") / paper.ns("measured_ns"), scene, tree.params,
                          bound(tree, "skip_bound_ns")))
    if not pairs:
        return []
    best = max(pairs)
    return ["The paper's line space over its N-tree, per frame (median ns per ray, not paired): largest %.3f (%s %s, "
            "where a perfect node skip bounds it at %s); %d of %d (scene, parameters) reach 1.17, %d reach 1.25.\n"
            % (best[0], best[1], best[2], fmt(best[3], 3), sum(p[0] >= 1.17 for p in pairs), len(pairs),
               sum(p[0] >= 1.25 for p in pairs))]


def explain_sources(an, relative_to):
    """`folder/` (results commit X, calibrated at Y) for each explain.csv read."""
    parts = []
    for folder in explain_folders(an):
        with open(os.path.join(folder, "explain.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        shas = sorted({r["git_sha"][:12] for r in rows}), sorted({r["calibration_git_sha"][:12] for r in rows})
        parts.append("`%s/` (commit %s, calibrated at %s)" % (os.path.relpath(folder, relative_to).replace(os.sep, "/"),
                                                               ", ".join(shas[0]), ", ".join(shas[1])))
    return ", ".join(parts)


def gain_summary(an):
    """One line per scene for the README: the frame's perfect-skip bound and what the lookups cost
    and save; [] without explain rows."""
    cs = cells(read_explained(an))
    lines = []
    for scene, kind, tree, spaces in trees_and_spaces(cs):
        paper = paper_space(spaces)
        if kind != "frame" or not paper:
            continue
        walk_saved = tree.share(WALK) - paper.share(WALK)
        lines.append("- %s (N-tree %s): a free and perfect node skip would make the N-tree at most %s× faster (%s× skipping "
                     "the rest of every node too); the paper's lookups cost %s ns per ray and save %s ns of "
                     "walking; measured T_ntree/T_LS %s, modelled %s."
                     % (scene, tree.params, fmt(bound(tree, "skip_bound_ns"), 3), fmt(bound(tree, "rest_bound_ns"), 3),
                        fmt(paper.ns("ns_lookup"), 1), fmt(walk_saved, 1),
                        fmt(tree.ns("measured_ns") / paper.ns("measured_ns"), 3),
                        fmt(tree.ns("predicted_ns") / paper.ns("predicted_ns"), 3)))
    return lines
