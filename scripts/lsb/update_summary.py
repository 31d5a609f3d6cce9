"""`lsb update-summary DIR`: the table scripts/update-bench writes to DIR/summary.md from the update
CSVs of `lsbench update --csv` in DIR (<scene>-<fraction>.csv): per scene, moved fraction and
structure the median update and rebuild times over the steps after the first, the largest memory
over a rebuild's, and the mismatches and rays different from the rebuild summed over the steps.
Python 3 standard library only."""
import csv
import glob
import os
import statistics

HEADER = ("| scene | moved | structure | update ms | rebuild ms | rebuild / update | memory / rebuilt (max) | "
          "mismatches | differ from rebuild |\n|---|---|---|---|---|---|---|---|---|")


def runs_of(path):
    """{(scene, moved fraction, structure:params): [step rows]} of one update CSV (rows with a batch
    are the throughput after the last step, not steps)."""
    runs = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if not r["batch"]:
                runs.setdefault((r["scene"], r["move_fraction"], r["structure"] + ":" + r["params"]), []).append(r)
    return runs


def summary_line(scene, move, name, rows):
    later = [r for r in rows if int(r["step"]) > 1] or rows
    up = statistics.median(float(r["update_s"]) for r in later) * 1e3
    re = statistics.median(float(r["rebuild_s"]) for r in later) * 1e3
    mem = max(float(r["memory_bytes"]) / float(r["rebuilt_memory_bytes"]) for r in rows)
    mis = sum(int(r["mismatches"] or 0) for r in rows)
    diff = sum(int(r["rebuild_differences"] or 0) for r in rows)
    return (f"| {scene} | {float(move):.0%} | `{name.rstrip(':')}` | {up:.1f} | {re:.1f} | {re / up:.2f} | {mem:.2f} | "
            f"{mis} | {diff} |")


def main(argv):
    if len(argv) != 1 or argv[0] in ("-h", "--help"):
        print(__doc__ + "\n\nusage: python3 scripts/lsb update-summary DIR")
        return 2
    print(HEADER)
    for path in sorted(glob.glob(os.path.join(argv[0], "*-*.csv"))):
        for (scene, move, name), rows in runs_of(path).items():
            print(summary_line(scene, move, name, rows))
    return 0
