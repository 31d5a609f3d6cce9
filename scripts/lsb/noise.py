"""How the timing settings change the noise of a paired ratio on this machine: the Bunny's
N-tree and line space (N=9, d=3) at the paper's workload (512x512, 10 bounces, view 0) swept
once per setting, 9 interleaved rounds each: --min-time 0.05, 0.1, 0.3 s at 2 threads and at 1,
and 1 thread pinned to one core (taskset). Per setting: the wall time, the rows' unpaired
max/min over the rounds, the frame ratio T_ntree/T_LS with the old interval from the extremes
of the two rows and with the paired 95 % interval (HARNESS.md, "Paired ratios") from 9 and from
the first 6 rounds, and the per-batch paired half-widths. The rays are recorded once and shared.

  python3 scripts/lsb noise-study [DIR] [--rounds N]   (default runs/noise; writes DIR/noise.csv, DIR/noise.md)

(scripts/noise-study is its old name.)

Run it alone on the machine: it is a measurement of the machine's noise, not of the structures."""
import argparse
import csv
import os
import subprocess
import sys
import time

from lsb.paired import median, paired_ratio, parse_rounds
from lsb.paths import lsbench
from lsb.results import read_rows

PLAN = "scene,accel,batches,res,bounces,view\nbunny,\"ntree:N=9,d=3\",all,512,10,0\n" \
       "bunny,\"linespace:N=9,d=3\",all,512,10,0\n"
# (name, threads, min-time, pinned to one core)
SETTINGS = [("t2-m0.05", 2, 0.05, False), ("t2-m0.1", 2, 0.1, False), ("t2-m0.3", 2, 0.3, False),
            ("t1-m0.05", 1, 0.05, False), ("t1-m0.1", 1, 0.1, False), ("t1-m0.3", 1, 0.3, False),
            ("t1-pinned-m0.1", 1, 0.1, True)]
COLUMNS = ("setting", "threads", "min_time_s", "pinned", "rounds", "wall_s", "unpaired_maxmin_median",
           "unpaired_maxmin_max", "ratio_median", "extremes_low", "extremes_high", "paired_low", "paired_high",
           "paired_halfwidth", "paired6_halfwidth", "batch_halfwidth_median", "batch_halfwidth_max", "git_sha")


def frame_seconds(rows, structure):
    """Per round, the frame's seconds: traced rays / round rate summed over the batches."""
    mine = [r for r in rows if r["structure"] == structure]
    n = min(len(parse_rounds(r["round_mrays_per_s"])) for r in mine)
    out = [0.0] * n
    for r in mine:
        traced = float(r["rays"]) - float(r["untraceable"] or 0)
        for k, rate in enumerate(parse_rounds(r["round_mrays_per_s"])[:n]):
            out[k] += traced / (rate * 1e6)
    return out


def extremes(rows, structure, column):
    return sum((float(r["rays"]) - float(r["untraceable"] or 0)) / (float(r[column]) * 1e6)
               for r in rows if r["structure"] == structure)


def summarize(name, threads, min_time, pinned, rows, wall):
    spreads = [max(parse_rounds(r["round_mrays_per_s"])) / min(parse_rounds(r["round_mrays_per_s"])) for r in rows]
    nt, ls = frame_seconds(rows, "ntree"), frame_seconds(rows, "linespace")
    p, p6 = paired_ratio(nt, ls), paired_ratio(nt[:6], ls[:6])
    batch_widths = []
    for b in sorted({r["batch"] for r in rows}):
        a = [r for r in rows if r["batch"] == b and r["structure"] == "ntree"][0]
        c = [r for r in rows if r["batch"] == b and r["structure"] == "linespace"][0]
        pr = paired_ratio([1 / x for x in parse_rounds(a["round_mrays_per_s"])],
                          [1 / x for x in parse_rounds(c["round_mrays_per_s"])])
        if pr and pr.half_width is not None:
            batch_widths.append(pr.half_width)
    return {"setting": name, "threads": threads, "min_time_s": min_time, "pinned": int(pinned), "rounds": p.rounds,
            "wall_s": "%.1f" % wall, "unpaired_maxmin_median": "%.3f" % median(spreads),
            "unpaired_maxmin_max": "%.3f" % max(spreads), "ratio_median": "%.4f" % p.value,
            "extremes_low": "%.4f" % (extremes(rows, "ntree", "mrays_per_s_max") /
                                      extremes(rows, "linespace", "mrays_per_s_min")),
            "extremes_high": "%.4f" % (extremes(rows, "ntree", "mrays_per_s_min") /
                                       extremes(rows, "linespace", "mrays_per_s_max")),
            "paired_low": "%.4f" % p.low, "paired_high": "%.4f" % p.high, "paired_halfwidth": "%.4f" % p.half_width,
            "paired6_halfwidth": "%.4f" % p6.half_width, "batch_halfwidth_median": "%.4f" % median(batch_widths),
            "batch_halfwidth_max": "%.4f" % max(batch_widths), "git_sha": rows[0]["git_sha"]}


def run_setting(out, name, threads, min_time, pinned, rounds, rays):
    folder = os.path.join(out, name)
    os.makedirs(folder, exist_ok=True)
    if rays and not os.path.exists(os.path.join(folder, "rays")):
        os.symlink(os.path.abspath(rays), os.path.join(folder, "rays"))
    cmd = ([] if not pinned else ["taskset", "-c", "1"]) + [
        lsbench(who="noise-study"), "sweep", "--plan", os.path.join(out, "plan.csv"), "--out", folder, "--repetitions", str(rounds),
        "--min-time", str(min_time), "--threads", str(threads)]
    if os.path.exists(os.path.join(folder, "results.csv")):
        os.remove(os.path.join(folder, "results.csv"))
    print("noise-study: %s" % " ".join(cmd), file=sys.stderr, flush=True)
    start = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return folder, time.monotonic() - start


def write_markdown(path, rows, command):
    with open(path, "w") as f:
        f.write("# The noise of a paired ratio, by timing setting\n\nMade by `%s` at commit %s. The Bunny's "
                "N-tree and line space (N=9, d=3), 512x512, 10 bounces, view 0, %s interleaved rounds per setting; "
                "T_ntree/T_LS per frame. *extremes*: the old interval, a's fastest over b's slowest .. a's slowest "
                "over b's fastest; *paired*: the 95 %% order-statistic interval of the median of per-round ratios; "
                "*batch*: the paired half-widths of the 12 batches' own ratios.\n\n"
                % (command, rows[0]["git_sha"], rows[0]["rounds"]))
        f.write("| setting | wall s | unpaired max/min (median, max) | T_ntree/T_LS | extremes | paired 95 % | "
                "±, 9 rounds | ±, 6 rounds | batch ± (median, max) |\n|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write("| %s | %s | %s, %s | %s | [%s, %s] | [%s, %s] | %.1f %% | %.1f %% | %.1f %%, %.1f %% |\n" % (
                r["setting"], r["wall_s"], r["unpaired_maxmin_median"], r["unpaired_maxmin_max"], r["ratio_median"],
                r["extremes_low"], r["extremes_high"], r["paired_low"], r["paired_high"],
                100 * float(r["paired_halfwidth"]), 100 * float(r["paired6_halfwidth"]),
                100 * float(r["batch_halfwidth_median"]), 100 * float(r["batch_halfwidth_max"])))


def main(argv):
    p = argparse.ArgumentParser(prog="lsb noise-study", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("out", nargs="?", default="runs/noise")
    p.add_argument("--rounds", type=int, default=9)
    args = p.parse_args(argv)
    if args.rounds < 6:
        sys.exit("noise-study: --rounds %d: a 95 %% interval needs at least 6" % args.rounds)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "plan.csv"), "w") as f:
        f.write(PLAN)
    summary, rays = [], None
    for name, threads, min_time, pinned in SETTINGS:
        folder, wall = run_setting(args.out, name, threads, min_time, pinned, args.rounds, rays)
        rays = rays or os.path.join(folder, "rays")
        summary.append(summarize(name, threads, min_time, pinned, read_rows(folder, (), "noise-study"), wall))
        print("noise-study: %s: paired ±%.1f %%" % (name, 100 * float(summary[-1]["paired_halfwidth"])),
              file=sys.stderr, flush=True)
    with open(os.path.join(args.out, "noise.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, COLUMNS)
        w.writeheader()
        w.writerows(summary)
    write_markdown(os.path.join(args.out, "noise.md"), summary, "python3 scripts/lsb noise-study %s --rounds %d"
                   % (args.out, args.rounds))
    print("noise-study: wrote %s and %s" % (os.path.join(args.out, "noise.csv"), os.path.join(args.out, "noise.md")))
