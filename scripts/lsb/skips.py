"""Which empty-space skip pays where (issue 21): per scene, the paired per-round ratio of the plain
N-tree's time over each skip's on the same tree (cell expansion, the paper's line space, the shaft
table, and each line space with expansion), for the frame and every batch; then each
structure's share of Embree single-ray's speed, its memory over the N-tree's, cells stepped and
jumps. Used by `lsb skip-table` and by the report's section "Which empty-space skip pays
where" (present where the results hold an `expand=1` row). Python 3 standard library only."""
from lsb import results as lsbresults
from lsb.paired import paired_ratio, parse_rounds

# The skips, as (label, structure, what the params add to the plain tree's).
SKIPS = (("expansion", "ntree", ",expand=1"), ("line space", "linespace", ""),
         ("line space + expansion", "linespace", ",expand=1"), ("shaft table", "linespace", ",mode=table"),
         ("shaft table + expansion", "linespace", ",mode=table,expand=1"))


KIND_ORDER = ("primary", "bounce", "shadow", "diffuse", "ao", "random")


def batch_order(batch):
    """primary, bounce1.., shadow, diffuse1.., ao, random; other batches after them by name."""
    kind = lsbresults.kind_of(batch.split(" ")[0])
    return (KIND_ORDER.index(kind) if kind in KIND_ORDER else len(KIND_ORDER), batch)


def round_seconds(row):
    """Seconds per round of a row: its rays over each round's rate."""
    return [float(row["rays"]) / (r * 1e6) for r in parse_rounds(row["round_mrays_per_s"])]


def frame_rounds(rows):
    """Per-round seconds summed over a structure's batches (the rounds every batch has)."""
    per = [round_seconds(r) for r in rows]
    n = min((len(p) for p in per), default=0)
    return [sum(p[k] for p in per) for k in range(n)]


def fmt(p):
    if p is None:
        return "n/a"
    if p.low is None:
        return "%.3f" % p.value
    return "%.3f [%.3f, %.3f]" % (p.value, p.low, p.high)


def by_structure(rows, threads="1"):
    """{scene: {(structure, params): {batch: row}}} of the ok rows of one thread count, one thread
    unless told (a batch of another view than 0 is named "batch vV"; cold rows are scenes of their
    own, lsb.results)."""
    out = {}
    for r in rows:
        if r.get("status") != "ok" or (r.get("threads") or "1") != threads:
            continue
        view = r.get("view") or "0"
        batch = r["batch"] if view == "0" else "%s v%s" % (r["batch"], view)
        out.setdefault(r["scene"], {}).setdefault((r["structure"], r["params"]), {})[batch] = r
    return out


def scene_tables(scene, structures, heading="##"):
    """The Markdown of one scene under a heading of that level, or None without a plain N-tree."""
    plain = next((k for k in structures if k[0] == "ntree" and "expand=1" not in k[1]), None)
    if plain is None:
        return None
    base = structures[plain]
    batches = sorted(base, key=batch_order)
    lines = ["%s %s (N-tree %s)" % (heading, scene, plain[1]), "",
             "T_ntree / T_skip, > 1: the skip is faster.", "",
             "| skip | frame | " + " | ".join(batches) + " |", "|---|" + "---|" * (len(batches) + 1)]
    present = [("N-tree", plain)]
    for label, structure, extra in SKIPS:
        key = (structure, plain[1] + extra)
        if key not in structures:
            continue
        present.append((label, key))
        rows = structures[key]
        cells = [fmt(paired_ratio(frame_rounds([base[b] for b in batches]), frame_rounds([rows[b] for b in batches])))
                 if all(b in rows for b in batches) else "n/a"]
        cells += [fmt(paired_ratio(round_seconds(base[b]), round_seconds(rows[b]))) if b in rows else "n/a"
                  for b in batches]
        lines.append("| %s | %s |" % (label, " | ".join(cells)))
    embree = structures.get(("embree", ""))
    if embree is not None and all(b in embree for b in batches):
        lines += ["", "Share of Embree single-ray's speed, T_embree / T_structure (frame), and memory over the "
                  "N-tree's; cells stepped and jumps per ray on primary rays.", "",
                  "| structure | of Embree | memory | cells stepped | jumps |", "|---|---|---|---|---|"]
        e_frame = frame_rounds([embree[b] for b in batches])
        for label, key in present:
            rows = structures[key]
            share = paired_ratio(e_frame, frame_rounds([rows[b] for b in batches]))
            memory = float(rows[batches[0]]["memory_bytes"]) / float(base[batches[0]]["memory_bytes"])
            primary = rows.get("primary", rows[batches[0]])
            jumps = primary.get("jumps_per_ray") or ""
            lines.append("| %s | %s | %.3f | %s | %s |" % (label, fmt(share), memory, primary["node_visits_per_ray"][:6],
                                                          jumps[:5] or "-"))
    return "\n".join(lines) + "\n"


def has_expansion(rows):
    """Whether the rows hold a structure with cell expansion."""
    return any("expand=1" in (r.get("params") or "") for r in rows)


def skip_tables(rows, heading="##"):
    """The Markdown tables of every scene with a plain N-tree, in the rows' order."""
    return [t for scene, structures in by_structure(rows).items()
            for t in [scene_tables(scene, structures, heading)] if t]
