"""The CI gate: runs harness/plans/ci.csv through `lsbench sweep` and fails (exit 1) when

  * any row has mismatches > 0 against Embree, or a status other than "ok";
  * node_visits_per_ray or prim_tests_per_ray of any row is worse (larger) than in
    results/ci-baseline.csv by more than MARGIN = 2 % (--margin), or a counter appears or
    disappears, or a baseline row is missing from the run.

The counters are machine-independent, so they are gated; throughput is printed, never gated
(CI machines differ). Rows that are not in the baseline are reported and not gated. Rows match
on scene, structure, params, batch, view and threads; the sweep runs at --threads (default 2,
the baseline's) whatever the machine's cores, so that the rows match the baseline anywhere.
`lsb refresh-ci-baseline` (this command with --refresh-baseline) rewrites the baseline on
purpose, from the ok rows of a fresh run. --results DIR gates a sweep folder made elsewhere
instead of running one: the merged shards of a sharded CI job (`lsb merge`,
.github/workflows/benchmark.yml). Python 3 standard library only.

usage: python3 scripts/lsb gate [--lsbench PATH] [--out DIR] [--margin 0.02] [--baseline FILE]
                                [--plan FILE] [--threads T] [--repetitions N] [--min-time S]
                                [--refresh-baseline] [--results DIR]
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile

from lsb.paths import ROOT, lsbench
from lsb.results import KEY, label, number, read_rows, row_key

MARGIN = 0.02
THREADS = 2
GATED = ("node_visits_per_ray", "prim_tests_per_ray")
# Both sides need the threads column: the row key has it (a refresh writes every sweep column).
BASELINE_COLUMNS = KEY + GATED + ("mrays_per_s",)
RUN_COLUMNS = BASELINE_COLUMNS + ("rays", "status", "mismatches")


def run_sweep(args, out):
    cmd = [lsbench(args.lsbench, "ci-gate"), "sweep", "--plan", args.plan, "--out", out, "--threads", str(args.threads),
           "--repetitions", str(args.repetitions), "--min-time", str(args.min_time)]
    print("ci-gate: " + " ".join(cmd), flush=True)
    status = subprocess.call(cmd, stdout=subprocess.DEVNULL)
    results = os.path.join(out, "results.csv")
    if status not in (0, 1) or not os.path.exists(results):
        sys.exit("ci-gate: FAIL: lsbench sweep exited with status %d" % status)
    return read_rows(results, RUN_COLUMNS, "ci-gate")


def print_throughput(rows, baseline):
    base = {row_key(r): r for r in baseline}
    print("\nThroughput (informational, not gated):")
    print("%-14s %-26s %-8s %8s %18s %14s" % ("scene", "structure", "batch", "rays", "Mrays/s", "baseline Mrays/s"))
    for r in rows:
        rate = r["mrays_per_s"] or "-"
        if r["mrays_per_s"] and r.get("mrays_per_s_stddev"):
            rate = "%.3f ± %.3f" % (float(r["mrays_per_s"]), float(r["mrays_per_s_stddev"]))
        b = base.get(row_key(r), {}).get("mrays_per_s")
        b = "%.3f" % float(b) if b else "-"
        print("%-14s %-26s %-8s %8s %18s %14s" % (r["scene"], label(r), r["batch"], r["rays"], rate, b))


def gate(rows, baseline, margin):
    failures, notes = [], []
    for r in rows:
        where = "%s %s %s view %s" % (r["scene"], label(r), r["batch"], r["view"])
        if r["status"] != "ok":
            failures.append("%s: status %s" % (where, r["status"]))
        if r["mismatches"] not in ("", "0"):
            failures.append("%s: %s mismatches against Embree" % (where, r["mismatches"]))
    ran = {row_key(r): r for r in rows}
    for b in baseline:
        r = ran.get(row_key(b))
        where = "%s %s %s view %s" % (b["scene"], label(b), b["batch"], b["view"])
        if r is None:
            failures.append("%s: in the baseline, missing from this run" % where)
            continue
        for column in GATED:
            old, new = number(b[column]), number(r[column])
            if old is None and new is None:
                continue
            if (old is None) != (new is None):
                failures.append("%s: %s was %s, is now %s (refresh the baseline if intended)"
                                % (where, column, b[column] or "empty", r[column] or "empty"))
            elif new > old * (1 + margin) + 1e-12:
                failures.append("%s: %s %.4g, baseline %.4g: worse by %.1f %% (margin %.1f %%)"
                                % (where, column, new, old, 100 * (new / old - 1) if old else float("inf"),
                                   100 * margin))
            elif new < old * (1 - margin):
                notes.append("%s: %s %.4g, baseline %.4g: better by %.1f %% (refresh the baseline to keep it)"
                             % (where, column, new, old, 100 * (1 - new / old)))
    in_baseline = {row_key(b) for b in baseline}
    for r in rows:
        if row_key(r) not in in_baseline and r["status"] == "ok":
            notes.append("%s %s %s view %s: not in the baseline, not gated"
                         % (r["scene"], label(r), r["batch"], r["view"]))
    return failures, notes


def refresh(rows, path):
    fields = list(rows[0].keys()) if rows else []
    kept = [r for r in rows if r["status"] == "ok" and r["mismatches"] in ("", "0")]
    for r in rows:
        if r not in kept:
            print("refresh-ci-baseline: left out %s %s %s (status %s, mismatches %s)"
                  % (r["scene"], label(r), r["batch"], r["status"], r["mismatches"] or "-"))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(kept)
    print("refresh-ci-baseline: wrote %d rows (%d structures) to %s"
          % (len(kept), len({(r["scene"], label(r)) for r in kept}), path))


def refresh_main(argv):
    """`lsb refresh-ci-baseline ARGS`: the gate with --refresh-baseline."""
    return main(["--refresh-baseline"] + list(argv))


def main(argv):
    p = argparse.ArgumentParser(prog="lsb gate", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--lsbench", help="the lsbench binary (default: $LSBENCH, $BUILD_DIR/harness/lsbench with "
                   "BUILD_DIR=build, else the newest build*/harness/lsbench)")
    p.add_argument("--plan", default=os.path.join(ROOT, "harness", "plans", "ci.csv"))
    p.add_argument("--baseline", default=os.path.join(ROOT, "results", "ci-baseline.csv"))
    p.add_argument("--out", help="sweep output folder (default: a temporary folder, kept when the gate fails)")
    p.add_argument("--margin", type=float, default=MARGIN, help="allowed relative worsening of a counter")
    p.add_argument("--threads", type=int, default=THREADS,
                   help="threads of the sweep's rows (a plan's threads column wins); rows match the baseline with it")
    p.add_argument("--repetitions", type=int, default=2)
    p.add_argument("--min-time", type=float, default=0.1)
    p.add_argument("--refresh-baseline", action="store_true", help="rewrite the baseline instead of gating")
    p.add_argument("--results", help="gate this sweep folder's results.csv (e.g. merged shards) instead of running "
                   "the plan")
    args = p.parse_args(argv)

    if args.results:
        path = os.path.join(args.results, "results.csv")
        if not os.path.exists(path):
            sys.exit("ci-gate: %s has no results.csv: not a sweep's folder" % args.results)
        out, rows = args.results, read_rows(path, RUN_COLUMNS, "ci-gate")
        args.out = out  # given, so never removed
    else:
        out = args.out or tempfile.mkdtemp(prefix="lsb-ci-")
        rows = run_sweep(args, out)
    if args.refresh_baseline:
        refresh(rows, args.baseline)
        if not args.out:
            shutil.rmtree(out, ignore_errors=True)
        return 0
    baseline = read_rows(args.baseline, BASELINE_COLUMNS, "ci-gate") if os.path.exists(args.baseline) else []
    if not baseline:
        print("ci-gate: no baseline at %s: counters are not gated (run python3 scripts/lsb refresh-ci-baseline)" % args.baseline)
    print_throughput(rows, baseline)
    failures, notes = gate(rows, baseline, args.margin)
    print("\nci-gate: %d rows; counters (%s) gated against %s with a margin of %.1f %%"
          % (len(rows), ", ".join(GATED), os.path.relpath(args.baseline, ROOT), 100 * args.margin))
    for n in notes:
        print("  note: " + n)
    for f in failures:
        print("  FAIL: " + f)
    if failures:
        print("ci-gate: FAIL (%d problems); sweep output kept in %s" % (len(failures), out))
        return 1
    if not args.out:
        shutil.rmtree(out, ignore_errors=True)
    print("ci-gate: PASS")
    return 0
