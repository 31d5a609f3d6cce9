"""The paper's future work, measured: approximate shadows (approx=A line spaces against the exact
one and Embree, per any-hit batch) and the counting line space updated in place (the update CSVs
of `lsbench update --csv`), as ApproxEntry and UpdateEntry records (lsb.records)."""
from collections import defaultdict

from lsb.records import ApproxEntry, UpdateEntry
from lsb.results import frame_of, geomean, label_of, number, params_dict, ratio, time_ratio


def is_approx(run):
    """An approximate line space (approx=A, A > 0; approx=0 is the exact one, left out of its name)."""
    return run.structure == "linespace" and params_dict(run.params).get("approx", "0") != "0"


def exact_partner(group, run):
    """The exact line space of an approximate one: the same parameters without approx."""
    want = {k: v for k, v in params_dict(run.params).items() if k != "approx"}
    return next((s for s in group.runs.values() if s.structure == "linespace" and params_dict(s.params) == want), None)


def batch_time(run, batch, views):
    """One batch's time (FrameTime) summed over `views`, with its spread and rounds; None when a
    view lacks it timed."""
    return frame_of(list(views), [run.view_seconds(v, {batch}) for v in views],
                    [run.view_rounds(v, {batch}) for v in views], average=False)


def batch_speed_up(partner, run, batch):
    """T_partner / T_run (TimeRatio) on one batch over the views both have timed; > 1 when `run` is faster."""
    if partner is None:
        return None
    views = [v for v in run.views() if (batch, v) in run.batch_rate and (batch, v) in partner.batch_rate]
    return time_ratio(batch_time(partner, batch, views), batch_time(run, batch, views)) if views else None


def batch_order(batch):
    return (("shadow", "ao").index(batch) if batch in ("shadow", "ao") else 2, batch)


def approx_entry(group, run, batch):
    """One approximate structure on one batch: its error rates (% of the traced rays, over its
    views) and its speed-ups over the exact line space and Embree."""
    views = [v for b, v in run.batches if b == batch and (b, v) in run.batch_errors]
    traced = sum(run.batch_traced[(batch, v)] for v in views)
    errors = [run.batch_errors[(batch, v)] for v in views]
    return ApproxEntry(group=group, run=run, A=params_dict(run.params)["approx"], batch=batch, traced=traced,
                       occlusions=100 * sum(e[0] for e in errors) / traced if traced > 0 else None,
                       visibilities=100 * sum(e[1] for e in errors) / traced if traced > 0 else None,
                       exact=batch_speed_up(exact_partner(group, run), run, batch),
                       embree=batch_speed_up(group.runs.get("embree"), run, batch))


def analyse_approx(groups):
    """[ApproxEntry] of every group, approximate structure and batch, in file order."""
    out = []
    for g in groups:
        for run in g.runs.values():
            if is_approx(run):
                out += [approx_entry(g, run, b) for b in sorted({b for b, _ in run.batches}, key=batch_order)]
    return out


class UpdateRun:
    """One structure on one scene at one moved fraction in one update CSV: its step rows and
    the throughput rows after the last step."""

    def __init__(self, source, row):
        self.source, self.scene, self.name = source, row["scene"], row["scene"]
        self.label = label_of(row["structure"], row["params"])
        self.fraction, self.moved = row["move_fraction"], row["moved_prims"]
        self.motion = row.get("motion") or "band"
        self.steps, self.throughput = [], []

    def add(self, row):
        (self.throughput if row["batch"] else self.steps).append(row)


def median(values):
    """The median of the numbers among `values` (empty cells skipped); None for none."""
    values = sorted(v for v in values if v is not None)
    if not values:
        return None
    mid = len(values) // 2
    return values[mid] if len(values) % 2 else (values[mid - 1] + values[mid]) / 2


def total(rows, column):
    """The sum of a column over rows; None when every cell is empty (Embree's rebuild differences)."""
    values = [number(r[column]) for r in rows if number(r[column]) is not None]
    return sum(values) if values else None


def update_entry(run):
    """A run's medians over its steps (the first step apart: it grows the capacity), totals,
    memory at the last step (MiB) and throughput after it (updated / rebuilt, geometric mean
    over the batches)."""
    steps = sorted(run.steps, key=lambda r: int(r["step"]))
    med = {c: median(number(r[c]) for r in steps) for c in ("update_s", "rebuild_s", "embree_rebuild_s")}
    last = steps[-1] if steps else {}
    mib = [number(last.get(c)) for c in ("memory_bytes", "rebuilt_memory_bytes")]
    speeds = [ratio(number(r["mrays_per_s"]), number(r["rebuilt_mrays_per_s"])) for r in run.throughput]
    return UpdateEntry(run=run, steps=len(steps), update=med["update_s"], rebuild=med["rebuild_s"],
                       embree=med["embree_rebuild_s"], first=number(steps[0]["update_s"]) if steps else None,
                       rebuild_ratio=ratio(med["rebuild_s"], med["update_s"]),
                       embree_ratio=ratio(med["embree_rebuild_s"], med["update_s"]),
                       mismatches=total(steps, "mismatches"), differences=total(steps, "rebuild_differences"),
                       memory_mib=None if mib[0] is None else mib[0] / 2 ** 20,
                       rebuilt_mib=None if mib[1] is None else mib[1] / 2 ** 20,
                       after=max((int(r["step"]) for r in run.throughput), default=None),
                       throughput=geomean(v for v in speeds if v))


def analyse_updates(sources):
    """[UpdateEntry] per (update CSV, scene, structure, moved fraction), in file order; a scene
    in several CSVs is shown as `scene [file]`."""
    runs = {}
    for src in sources:
        for r in src.rows:
            key = (src.index, r["scene"], label_of(r["structure"], r["params"]), r["move_fraction"],
                   r.get("motion") or "band")
            if key not in runs:
                runs[key] = UpdateRun(src, r)
            runs[key].add(r)
    files = defaultdict(set)
    for run in runs.values():
        files[run.scene].add(run.source.index)
    for run in runs.values():
        if len(files[run.scene]) > 1:
            run.name = "%s [%s]" % (run.scene, run.source.name)
    return [update_entry(run) for run in runs.values()]


def is_counting(label):
    return label.startswith("linespace:") and params_dict(label.partition(":")[2]).get("count") == "1"

