"""auto=1 against fixed parameters (issue 21, item 1): from a sweep of harness/plans/auto.csv,
per scene, the time of every N-tree and line space at fixed parameters over the time of the
same structure with auto=1 (> 1: auto=1 is faster), for the frame and each batch, with the N it
chose and its build time over Embree's; then, per scene, auto=1's time over the best fixed
N-tree of the run (the target: <= 1.05). Ratios are medians of paired per-round ratios with
their 95 % intervals (HARNESS.md, "Paired ratios"); a frame is the sum of the batches'
per-round seconds. scripts/auto-table is its old name. Python 3 standard library only.

usage: python3 scripts/lsb auto-table RESULTS [--out FILE.md]   (RESULTS: a folder or its results.csv)
"""
import re

from lsb import results as lsbresults
from lsb.paired import paired_ratio
from lsb.skips import batch_order, by_structure, fmt, frame_rounds, round_seconds
from lsb.table_commands import table_command, write

TARGET = 1.05


def chosen(row):
    m = re.search(r"auto_N=(\d+)", row.get("accel_settings") or "")
    return "N=%s" % m.group(1) if m else "-"


def frame(rows, batches):
    return frame_rounds([rows[b] for b in batches]) if all(b in rows for b in batches) else None


def scene_table(scene, structures):
    """The Markdown of one scene and its verdict line, or None without an auto=1 row."""
    autos = {s: k for k in structures for s in ("ntree", "linespace")
             if k[0] == s and "auto=1" in k[1] and "expand=1" not in k[1]}
    if not autos:
        return None, None
    first = structures[next(iter(autos.values()))]
    batches = sorted(first, key=batch_order)
    lines = ["## %s" % scene, "", "T_fixed / T_auto, > 1: auto=1 is faster.", "",
             "| structure | vs | frame | " + " | ".join(batches) + " |", "|---|---|" + "---|" * (len(batches) + 1)]
    for key, rows in structures.items():
        auto = autos.get(key[0])
        if auto is None or key == auto or "auto=1" in key[1] or "expand=1" in key[1]:
            continue
        a = structures[auto]
        cells = [fmt(paired_ratio(frame(rows, batches), frame(a, batches)))]
        cells += [fmt(paired_ratio(round_seconds(rows[b]), round_seconds(a[b]))) if b in rows and b in a else "n/a"
                  for b in batches]
        lines.append("| %s:%s | %s:%s | %s |" % (key[0], key[1], auto[0], auto[1], " | ".join(cells)))
    embree = structures.get(("embree", ""))
    lines += ["", "| structure | chose | build over Embree's | memory | of Embree (frame) |", "|---|---|---|---|---|"]
    for key, rows in structures.items():
        if key[0] not in ("ntree", "linespace"):
            continue
        row = rows[batches[0]]
        build = lsbresults.ratio(lsbresults.number(row["build_s"]),
                                 lsbresults.number(embree[batches[0]]["build_s"])) if embree else None
        share = paired_ratio(frame(embree, batches), frame(rows, batches)) if embree else None
        lines.append("| %s:%s | %s | %s | %.1f MiB | %s |" % (key[0], key[1], chosen(row),
                                                              "%.2f" % build if build else "n/a",
                                                              float(row["memory_bytes"]) / 2 ** 20, fmt(share)))
    # The verdict: auto's time over the best fixed N-tree's (the fastest fixed N-tree frame).
    auto = autos.get("ntree")
    fixed = [k for k in structures if k[0] == "ntree" and "auto=1" not in k[1] and "expand=1" not in k[1]]
    verdict = None
    if auto and fixed:
        a = frame(structures[auto], batches)
        best = min(fixed, key=lambda k: sum(frame(structures[k], batches) or [float("inf")]))
        p = paired_ratio(a, frame(structures[best], batches))
        if p is not None:
            verdict = "%s: T_auto / T_best = %s against ntree:%s (%s)" % (
                scene, fmt(p), best[1], "within 5 %" if p.value <= TARGET else "not within 5 %")
    return "\n".join(lines) + "\n", verdict


def main(argv):
    rows, source, out = table_command(argv, "auto-table", __doc__, ("round_mrays_per_s", "rays", "memory_bytes",
                                                                    "build_s", "accel_settings"))
    parts = ["# auto=1 against fixed parameters", "", source, ""]
    verdicts = []
    for scene, structures in by_structure(rows).items():
        table, verdict = scene_table(scene, structures)
        if table:
            parts.append(table)
        if verdict:
            verdicts.append("- " + verdict)
    if verdicts:
        parts += ["## Target: auto=1 within 5 % of the best fixed N-tree", ""] + verdicts + [""]
    write("\n".join(parts), out)
    return 0
