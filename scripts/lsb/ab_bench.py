#!/usr/bin/env python3
"""Times two lsbench binaries against each other in alternating runs (A B A B ...), the way
every performance step is measured: the same `lsbench bench` arguments for both, one thread
unless the arguments say otherwise. Per row: B's best throughput over A's best (the noise of a
shared machine only ever slows a run down), and the median and range of the per-round ratios
(> 1: B is faster). Each round's CSVs are kept in OUT/. Ratios from one run only.

usage: scripts/ab-bench [--rounds N] [--out DIR] A_LSBENCH B_LSBENCH -- BENCH_ARGS...
  e.g. scripts/ab-bench /tmp/lsbench-old build/harness/lsbench -- --scene bunny \\
         --rays runs/rays/bunny --accel ntree:N=9,d=3 --batch bounce1 --repetitions 3
"""
import argparse
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lsb import results as lsbresults  # noqa: E402


def main(argv):
    if "--" not in argv:
        print(__doc__)
        return 2
    split = argv.index("--")
    p = argparse.ArgumentParser(usage=__doc__)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--out", default="runs/ab-bench")
    p.add_argument("a")
    p.add_argument("b")
    args = p.parse_args(argv[:split])
    bench = argv[split + 1:]
    if "--threads" not in bench:
        bench += ["--threads", "1"]
    os.makedirs(args.out, exist_ok=True)
    ratios = {}
    best = {}
    labels = {}
    for r in range(args.rounds):
        rates = {}
        for name, binary in (("A", args.a), ("B", args.b)):
            csv_path = os.path.join(args.out, "round%d-%s.csv" % (r, name))
            if os.path.exists(csv_path):
                os.remove(csv_path)
            cmd = [binary, "bench"] + bench + ["--csv", csv_path]
            done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if done.returncode != 0:
                sys.stderr.write(done.stderr)
                sys.exit("ab-bench: %s exited %d" % (" ".join(cmd), done.returncode))
            for row in lsbresults.read_rows(csv_path):
                rates.setdefault(lsbresults.row_key(row), {})[name] = lsbresults.number(row["mrays_per_s"])
                labels[lsbresults.row_key(row)] = "%s %s %s" % (row["scene"], lsbresults.label(row), row["batch"])
        for key, pair in rates.items():
            if pair.get("A") and pair.get("B"):
                ratios.setdefault(key, []).append(pair["B"] / pair["A"])
                top = best.setdefault(key, {"A": 0.0, "B": 0.0})
                top["A"], top["B"] = max(top["A"], pair["A"]), max(top["B"], pair["B"])
        print("ab-bench: round %d/%d done" % (r + 1, args.rounds), file=sys.stderr)
    print("%-56s %9s %9s %8s %8s %17s" % ("row", "A best", "B best", "best B/A", "median", "range"))
    for key, values in ratios.items():
        a, b = best[key]["A"], best[key]["B"]
        print("%-56s %9.3f %9.3f %8.3f %8.3f %8.3f..%-8.3f" % (labels[key], a, b, b / a, statistics.median(values),
                                                               min(values), max(values)))
    return 0
