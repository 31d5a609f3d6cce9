"""The performance targets from one perf sweep, as a Markdown table per target.

  python3 scripts/lsb perf RESULTS [--out FILE.md] [--rate mean|median|max] [--threads T] [--embree PARAMS]

RESULTS is a folder holding results.csv (from `lsbench sweep --plan harness/plans/perf.csv`,
which `scripts/perf` runs) or the CSV itself. Every ratio pairs rows of that one run (same rays,
same machine), at 1 thread (`--threads`) unless said:

1. every N-tree and line-space structure over Embree per scene and batch kind, with the
   geometric mean over the scenes (targets >= 0.7 on primary, >= 0.5 on bounce and shadow);
2. every line-space variant over the N-tree of the same N, d and leaf, with the lowest
   single-batch ratio and the best variant per scene (target >= 1.25 on bounce and shadow,
   >= 1.0 on every batch);
3. the memory each variant adds to that N-tree (target <= +30 %), and the best variant within
   +10 %;
4. the build time of every N-tree and line-space structure over Embree's (target <= 3x);
5. the incoherent workloads: every structure over Embree on primary, diffuse, ao and random,
   each structure's fall from primary to random, and the batches' coherence;
6. scaling: throughput at more threads over 1 thread, where a structure has both;
7. beside Embree's query modes: every N-tree and line-space structure over Embree single-ray,
   packet8 and stream (where the run has them) on the paper's frame (or the last kind), with the
   parameters it was built with beyond its name (accel_settings: the shaft table's M, auto=1's
   chosen N);
8. the strongest N-tree-family structure: per scene and kind the fastest over Embree single-ray,
   with the geometric mean of those bests (targets >= 0.6 on every kind, >= 1.0 on one scene and
   kind, the sphereflake >= 0.4 on every kind).

Kinds: primary, bounce (bounce1..10 together), shadow, diffuse (diffuse1..10), ao, random, and
paper-frame (primary + bounce + shadow, the paper's frame); kinds without batches in the run are
left out. A kind's throughput is its traceable rays over the summed time of its batches (a
ray-weighted harmonic mean of the batch rates), from the column `--rate` names: max (default;
the least disturbed repetition on a shared machine), median or mean (mrays_per_s). Results
without that column (from before it) use mrays_per_s, and the heading says so. A ratio is
taken over the batches both structures have; where both were timed in the same rounds
(`timing_group`, `round_mrays_per_s`) it is the median of the per-round ratios with its 95 %
interval in brackets (HARNESS.md, "Paired ratios"), and the targets are judged on that median.
Rows whose status is not ok are listed and left out. Which keys a structure's name leaves out at
their defaults comes from lsbench's registry (`lsbench structures --json`: $LSBENCH, else
build/harness/lsbench). scripts/perf-table is the old name of this command. Standard library only.
"""
import argparse
import sys
from collections import defaultdict

from lsb.perf_sweep import NOT_REACHED, PARTIAL, REACHED, PerfSweep
from lsb.perf_targets import (beside_embree_modes, build, incoherent, memory, over_embree, scaling, strongest,
                              variants_over_ntree)
from lsb.results import RATE_COLUMNS, label_of, read_rows, results_path
from lsb.tables import table

REQUIRED = ("scene", "structure", "params", "batch", "rays", "threads", "mrays_per_s", "memory_bytes", "build_s",
            "status")


def arguments(argv):
    p = argparse.ArgumentParser(prog="lsb perf", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results", help="a results folder (with results.csv) or a results CSV")
    p.add_argument("--out", help="write the Markdown here as well as to stdout")
    p.add_argument("--rate", choices=("mean", "median", "max"), default="max",
                   help="the throughput over repetitions the ratios use (default max)")
    p.add_argument("--threads", type=int, default=1, help="the thread count of the ratios (default 1; the "
                   "lowest in the results when they have none at it)")
    p.add_argument("--embree", default="", metavar="PARAMS",
                   help="the Embree the ratios divide by, by its parameters (default: plain embree)")
    return p.parse_args(argv)


def heading(a, source, rows, run, emit):
    """The title and the paragraphs on the source, the rate column, the thread count and what is
    left out. Returns the thread count in words ("1 thread")."""
    column = RATE_COLUMNS[a.rate]
    meta = lambda c: ", ".join(sorted({r.get(c, "") for r in rows if r.get(c)})) or "-"  # noqa: E731
    statuses = defaultdict(int)
    for r in rows:
        statuses[r["status"]] += 1
    emit("# Performance targets\n")
    emit(f"Source `{source}`: {len(rows)} rows (" + ", ".join(f"{n} {s}" for s, n in sorted(statuses.items())) +
         f"). Commit {meta('git_sha')}; CPU {meta('cpu')}; threads in the run "
         f"{', '.join(map(str, run.thread_counts))}.\n")
    if column in (set(rows[0]) if rows else set()):
        rate_text = f"`{column}`, the {a.rate} over repetitions (`--rate {a.rate}`)"
        if run.fell_back:
            rate_text += f"; {run.fell_back} rows without it use `mrays_per_s`, the mean"
    else:
        rate_text = (f"`mrays_per_s`, the mean over repetitions: `--rate {a.rate}` asks for `{column}`, which these "
                     "results lack")
    thread_text = f"{run.threads} thread{'s' if run.threads != 1 else ''}"
    if run.threads != a.threads:
        thread_text += f" (the run has no rows at {a.threads})"
    emit(f"Throughput: {rate_text}. Ratios at {thread_text} unless said. Kinds: "
         + ", ".join(run.kinds) + " (paper-frame = primary + bounce + shadow); a kind's rate is its rays over the "
         f"summed time of its batches. {REACHED} reached, {NOT_REACHED} not reached; {PARTIAL}: over the batches "
         "both structures have (one lacks a batch of the kind the other has).\n")
    if len({r.get("git_sha") for r in rows}) > 1:
        emit("Note: the rows come from more than one commit.\n")
    if run.problems:
        emit(f"{len(run.problems)} rows are not ok: left out, listed at the end.\n")
    return thread_text


def not_counted(run, emit):
    """The rows whose status is not ok, by scene, structure, threads and status."""
    emit("## Rows not counted (status not ok)\n")
    groups = defaultdict(list)
    for r in run.problems:
        groups[(r["scene"], label_of(r["structure"], r["params"]), r["threads"], r["status"])].append(r["batch"])
    for (scene, label, threads, status), batches in groups.items():
        emit(f"- {scene} {label}, {threads} thread{'s' if threads != '1' else ''}: {status} "
             f"({', '.join(batches)})")
    emit("")


def main(argv):
    a = arguments(argv)
    source = results_path(a.results)
    rows = read_rows(source, REQUIRED, "perf-table")
    run = PerfSweep(rows, RATE_COLUMNS[a.rate], a.threads, a.embree)
    if not run.groups:
        sys.exit("perf-table: no ok rows")

    out = []
    emit = out.append
    thread_text = heading(a, source, rows, run, emit)
    no_embree = [s for s in run.scenes if run.embree(s) is None]
    if no_embree:
        emit(f"No {run.embree_label} rows at {thread_text} on {', '.join(no_embree)}: no ratios over Embree there.\n")

    body, summary = [], []
    for section in (over_embree, variants_over_ntree, memory, build):
        section(run, body.append, summary)
    incoherent(run, body.append)
    scaling(run, body.append, summary)
    beside_embree_modes(run, body.append)
    strongest(run, body.append, summary)

    if summary:
        emit("## Summary\n")
        emit(table(["target", "result"], summary))
    out += body
    if run.problems:
        not_counted(run, emit)
    text = "\n".join(out)
    print(text)
    if a.out:
        with open(a.out, "w") as fh:
            fh.write(text + "\n")
    return 0
