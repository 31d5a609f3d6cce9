"""Packet traversal (issue 22): per scene and batch, every N-tree-family structure's time one ray
at a time over its time with packet=8, each packet structure's speed over Embree's single-ray
and packet8 modes with the shares of rays in packets and of shared shafts, and the issue's
targets as geometric means over the scenes. Used by `lsb packet-table` and by the report's
section "Packet traversal" (present where the results hold a packet=8 row). Python 3 standard
library only."""
import math
import os

from lsb import results as lsbresults
from lsb.paired import paired_ratio
from lsb.skips import batch_order, by_structure, fmt, round_seconds

PACKET = ",packet=8"
TILE = ",packet=64"  # tiles of 64 rays walked as one frustum (issue 37)
PACKETS = (PACKET, TILE)
LOOKUP = ",lookup=packet"  # the line space looked up once per packet where its rays share a shaft
LOOKUPS = (LOOKUP, ",lookup=tile")  # lookup=tile: once per tile where its frustum's shafts are empty
# The targets: (what, batch kinds, the packet structure over which structure, at least,
# which packet structure of a scene: the best for a speed target, the worst for a cost bound).
TARGETS = (("primary rays at >= 1.0x Embree single", ("primary",), ("embree", ""), 1.0, max),
           ("primary rays at >= 0.7x Embree packet8", ("primary",), ("embree", "mode=packet8"), 0.7, max),
           ("ao rays at >= 0.7x Embree single", ("ao",), ("embree", ""), 0.7, max),
           ("shadow rays at >= 0.7x Embree single", ("shadow",), ("embree", ""), 0.7, max),
           ("random rays cost at most 10 % over the single-ray walk (the worst structure)", ("random",), "single",
            1 / 1.1, min))


def speedup(slow, fast, batch):
    """T_slow / T_fast of one batch, paired by rounds (> 1: `fast` is faster), or None."""
    if batch not in slow or batch not in fast:
        return None
    return paired_ratio(round_seconds(slow[batch]), round_seconds(fast[batch]))


def share(rows, batch, column):
    cell = (rows.get(batch) or {}).get(column) or ""
    return "%.2f" % float(cell) if cell else "-"


def without_lookup(params):
    """The params of the same structure with per-ray lookups."""
    for lookup in LOOKUPS:
        if params.endswith(lookup):
            return params[: -len(lookup)]
    return params


def packet_suffix(params):
    """The packet width key params end with (lookups aside), or None for one ray at a time."""
    bare = without_lookup(params)
    return next((p for p in PACKETS if bare.endswith(p)), None)


def pairs(structures):
    """[(single-ray key, packet key)] of the N-tree-family structures that ran both ways (a
    packet key with lookup=packet pairs with the same single-ray structure)."""
    out = []
    for key in structures:
        params, width = without_lookup(key[1]), packet_suffix(key[1])
        if key[0] in ("ntree", "linespace") and width:
            single = (key[0], params[: -len(width)])
            if single in structures:
                out.append((single, key))
    return out


def over_ntree_pairs(structures):
    """[(N-tree packet key, line-space packet key)] on the same parameters: the paper's question
    (does the line space pay over the plain tree?) asked of packets."""
    out = []
    for k in structures:
        params = without_lookup(k[1])
        if k[0] == "linespace" and packet_suffix(params) and ("ntree", params) in structures:
            out.append((("ntree", params), k))
    return out


def width_pairs(structures):
    """[(packet=8 key, packet=64 key)] of the structures that ran both ways: tiles over packets."""
    return [((k[0], k[1].replace(TILE, PACKET, 1)), k) for k in structures
            if k[0] in ("ntree", "linespace") and TILE in k[1] and (k[0], k[1].replace(TILE, PACKET, 1)) in structures]


def packet_structures(structures):
    """The N-tree-family structures traced in packets or tiles."""
    return [k for k in structures if k[0] in ("ntree", "linespace") and packet_suffix(k[1])]


def lookup_pairs(structures):
    """[(per-ray lookups key, per-packet lookups key)] of the line spaces that ran both ways."""
    return [((k[0], without_lookup(k[1])), k) for k in structures
            if k[0] == "linespace" and k[1] != without_lookup(k[1]) and (k[0], without_lookup(k[1])) in structures]


def label(key):
    return "%s:%s" % key


def ratio_lines(structures, batches, columns, shared=None):
    """A table's lines: per batch, each (slow, fast, heading) column's paired speedup; `shared`:
    the structure whose shared_shaft_share closes each row, under its own column."""
    lines = ["| batch | " + " | ".join(h for _, _, h in columns) + (" | shared" if shared else "") + " |",
             "|---|" + "---|" * (len(columns) + (1 if shared else 0))]
    for b in batches:
        cells = [fmt(speedup(structures[slow], structures[fast], b)) for slow, fast, _ in columns]
        if shared:
            cells.append(share(structures[shared], b, "shared_shaft_share"))
        lines.append("| %s | %s |" % (b, " | ".join(cells)))
    return lines


def scene_table(scene, structures, heading="##"):
    """The Markdown of one scene under a heading of that level and {target index: (ratio,
    structure)} of its best packet structure per target (its worst for a cost bound), or
    (None, {})."""
    found, packed = pairs(structures), packet_structures(structures)
    if not packed:
        return None, {}
    embree, packet8 = structures.get(("embree", "")), structures.get(("embree", "mode=packet8"))
    batches = sorted({b for k in packed for b in structures[k]}, key=batch_order)
    lines = ["%s %s" % (heading, scene), ""]
    if found:
        lines += ["Speed ratios, > 1: the packet walk is faster.", ""]
        lines += ratio_lines(structures, batches, [(s, p, "%s / single" % label(p)) for s, p in found])
        lines.append("")
    widths = width_pairs(structures)
    if widths:
        lines += ["Tiles of 64 rays walked as one frustum (`packet=64`) over packets of 8, > 1: the tiles are faster.",
                  ""]
        lines += ratio_lines(structures, batches, [(e, t, "%s / %s" % (label(t), label(e))) for e, t in widths])
        lines.append("")
    looked = lookup_pairs(structures)
    if looked:
        lines += ["The line space looked up once per packet where its rays share a shaft (`lookup=packet`), or once "
                  "per tile where its frustum's shafts are all empty (`lookup=tile`), over each ray looking up its own "
                  "(the same skips), > 1: the fewer lookups are faster; `shared` as below.", ""]
        lines += ratio_lines(structures, batches, [(r, p, "%s / %s" % (label(p), label(r))) for r, p in looked],
                             shared=looked[0][1])
        lines.append("")
    over_ntree = over_ntree_pairs(structures)
    if over_ntree:
        lines += ["The line space over the N-tree of the same parameters, both in packets, > 1: the line space is "
                  "faster.", ""]
        lines += ratio_lines(structures, batches, [(t, p, "%s / %s" % (label(p), label(t))) for t, p in over_ntree])
        lines.append("")
    lines += ["Each packet structure over Embree's modes; `in packets`: share of its rays walked in packets; "
              "`shared`: of its node entries where 2+ rays of a packet asked a line space, the share that asked one "
              "shaft; `tile skips`: of its tiles' tests of a line space (`lookup=tile`), the share that skipped the "
              "node.", "",
              "| batch | structure | over Embree single | over Embree packet8 | in packets | shared | tile skips |",
              "|---|---|---|---|---|---|---|"]
    for b in batches:
        for p in packed:
            rows = structures[p]
            lines.append("| %s | %s | %s | %s | %s | %s | %s |" % (
                b, label(p), fmt(speedup(embree or {}, rows, b)), fmt(speedup(packet8 or {}, rows, b)),
                share(rows, b, "packet_ray_share"), share(rows, b, "shared_shaft_share"),
                share(rows, b, "tile_skip_share")))
    met = {}
    for i, (_, kinds, over, _, pick) in enumerate(TARGETS):
        for single, p in found:
            base = structures[single] if over == "single" else structures.get(over)
            for b in batches:
                if lsbresults.kind_of(b) not in kinds or base is None:
                    continue
                r = speedup(base, structures[p], b)
                if r is not None and (i not in met or pick(r.value, met[i][0]) == r.value):
                    met[i] = (r.value, label(p))
    return "\n".join(lines) + "\n", met


TILED = lsbresults.ORDERED % "tile8"  # the scene of rows traced in 8x8 pixel tiles
# Embree's packet and stream modes, with and without its coherent flag: its best coherent mode is
# the fastest of those a scene ran.
EMBREE_BEST = tuple("mode=%s%s" % (m, c) for m in ("packet4", "packet8", "packet16", "stream")
                    for c in ("", ",coherent=1"))
# Issue 37's targets in tiles: (what, batch, over which Embree, at least).
TILE_TARGETS = (("primary rays at >= 1.0x Embree single", "primary", "single", 1.0),
                ("primary rays at >= 0.8x Embree's best packet or stream mode", "primary", "best", 0.8),
                ("shadow rays at >= 0.7x Embree single", "shadow", "single", 0.7))


def target_line(what, values, least):
    """A target's line: the geometric mean of its (scene, value, structure) values, met or not
    against `least`, and each scene's value."""
    g = math.exp(sum(math.log(v) for _, v, _ in values) / len(values))
    return "- %s: %.3f over %d scenes (%s; %s)" % (what, g, len(values), "met" if g >= least else "not met",
                                                  ", ".join("%s %.3f (%s)" % sv for sv in values))


def over_embree(structures, key, batch, which):
    """T_embree / T_key of one batch (> 1: key is faster): over Embree single, or over the
    fastest of Embree's packet and stream modes ("best"); None without them."""
    if which == "single":
        return speedup(structures.get(("embree", "")) or {}, structures[key], batch)
    found = [r for r in (speedup(structures[("embree", m)], structures[key], batch)
                         for m in EMBREE_BEST if ("embree", m) in structures) if r is not None]
    return min(found, key=lambda r: r.value) if found else None


def tiled_over_embree(scene, tiled, heading, per_target, at=""):
    """The lines of each N-tree-family structure in tiles over Embree in tiles (a heading ending
    in `at`); each target's best member of the scene goes to per_target[i]."""
    family = [k for k in tiled if k[0] in ("ntree", "linespace")]
    batches = sorted({b for k in family for b in tiled[k]}, key=batch_order)
    lines = ["%s %s%s: in 8x8 tiles, over Embree in tiles" % (heading, scene, at), "",
             "| batch | structure | over Embree single | over Embree's best packet or stream mode |", "|---|---|---|---|"]
    for b in batches:
        for k in family:
            lines.append("| %s | %s | %s | %s |" % (b, label(k), fmt(over_embree(tiled, k, b, "single")),
                                                  fmt(over_embree(tiled, k, b, "best"))))
    for i, (_, batch, which, _) in enumerate(TILE_TARGETS):
        found = [(r.value, label(k)) for k in family for r in [over_embree(tiled, k, batch, which)] if r]
        if found:
            per_target.setdefault(i, []).append((scene,) + max(found))
    return lines


def order_tables(rows, heading="##", threads="1"):
    """Per scene traced in both orders (harness/plans/tiles.csv): each structure's time in the
    recorded order over its time in 8x8 tiles (> 1: tiles are faster), paired by rounds (the two
    orders of a scene are one timing group); each N-tree-family structure in tiles over Embree in
    tiles; then issue 37's targets, geometric means over the scenes of each scene's best member.
    Of the rows at `threads` threads; the headings say so unless it is one."""
    structures = by_structure(rows, threads)
    at = "" if threads == "1" else " at %s threads" % threads
    parts, per_target = [], {}
    for scene, tiled in structures.items():
        if not scene.endswith(TILED):
            continue
        recorded = structures.get(scene[: -len(TILED)])
        keys = [k for k in (recorded or {}) if k in tiled]
        name = scene[: -len(TILED)]
        lines = []
        if keys:  # a plan that traced the scene both ways (tiles-threads.csv at 2 threads only in tiles)
            batches = sorted({b for k in keys for b in tiled[k]}, key=batch_order)
            lines = ["%s %s%s: the recorded order over 8x8 tiles" % (heading, name, at), "",
                     "| structure | " + " | ".join(batches) + " |", "|---|" + "---|" * len(batches)]
            for k in keys:
                lines.append("| %s | %s |" % (label(k), " | ".join(fmt(speedup(recorded[k], tiled[k], b))
                                                                   for b in batches)))
            lines.append("")
        lines += tiled_over_embree(name, tiled, heading, per_target, at)
        parts.append("\n".join(lines) + "\n")
    if per_target:
        parts += ["%s Targets in tiles%s (geometric mean over the scenes of each one's best N-tree-family member)"
                  % (heading, at), ""]
        for i, (what, _, _, least) in enumerate(TILE_TARGETS):
            if per_target.get(i):
                parts.append(target_line(what, per_target[i], least))
        parts.append("")
    return parts


def geomean(values):
    return math.exp(sum(math.log(v) for v in values) / len(values))


def tiles_line(path, relative_to):
    """The README's line on the faster walk (results/tiles64/), or None without a file: in 8x8
    tiles at one thread, the geometric mean over the scenes of the best N-tree in tiles of 64 over
    Embree single on primary rays (and in packets of 8), then the paper's line space over its
    N-tree, both in tiles, on every batch: per-ray lookups and lookup=tile, with the share of the
    tile's tests that skipped a node."""
    if not path:
        return None
    structures = by_structure(lsbresults.read_rows(path, ("round_mrays_per_s",), "report"))
    best = {TILE: [], PACKET: []}
    over = {"": [], ",lookup=tile": []}
    skipped = []
    for scene, s in structures.items():
        if not scene.endswith(TILED):
            continue
        for width, values in best.items():
            found = [r.value for k in s if k[0] == "ntree" and k[1].endswith(width)
                     for r in [over_embree(s, k, "primary", "single")] if r]
            if found:
                values.append(max(found))
        for tree, ls in over_ntree_pairs(s):
            lookup = ls[1][len(without_lookup(ls[1])):]
            if not tree[1].endswith(TILE) or lookup not in over:
                continue
            for b in s[ls]:
                r = speedup(s[tree], s[ls], b)
                if r is not None:
                    over[lookup].append(r.value)
                if s[ls][b].get("tile_skip_share"):
                    skipped.append(float(s[ls][b]["tile_skip_share"]))
    if not best[TILE] or not over[""] or not over[",lookup=tile"] or not skipped:
        return None
    folder = os.path.relpath(os.path.dirname(lsbresults.results_path(path)), relative_to).replace(os.sep, "/") + "/"
    spread = lambda v: "%.2f-%.2f" % (min(v), max(v))
    return ("A faster walk, measured ([%s](%s)): 8×8 tiles of 64 rays walked as one frustum take the N-tree's primary "
            "rays to %.2f× Embree single (geometric mean of %d scenes; %.2f× in packets of 8); there the paper's line "
            "space runs at %s× of its N-tree on primary, shadow and bounce rays, and at %s× testing a tile's frustum "
            "once, which skipped a node on %.0f-%.0f %% of its tests."
            % (folder, folder, geomean(best[TILE]), len(best[TILE]), geomean(best[PACKET]) if best[PACKET] else 0,
               spread(over[""]), spread(over[",lookup=tile"]), 100 * min(skipped), 100 * max(skipped)))


def has_packets(rows):
    """Whether the rows hold a structure traced in packets."""
    return any(packet_suffix(r.get("params") or "") for r in rows)


def packet_tables(rows, heading="##"):
    """The Markdown of every scene with a structure run both ways, then the targets' lines."""
    parts, per_target = [], {}
    for scene, structures in by_structure(rows).items():
        table, met = scene_table(scene, structures, heading)
        if table:
            parts.append(table)
        if scene.endswith(TILED):  # the targets are of one order: the tiles have their own (order_tables)
            continue
        for i, (v, which) in met.items():
            per_target.setdefault(i, []).append((scene, v, which))
    if per_target:
        parts += ["%s Targets (geometric mean over the scenes of the median ratios)" % heading, ""]
        for i, (what, _, _, least, _) in enumerate(TARGETS):
            if per_target.get(i):
                parts.append(target_line(what, per_target[i], least))
        parts.append("")
    return parts
