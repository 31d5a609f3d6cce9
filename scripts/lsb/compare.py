"""Compares two comparison CSVs (or results folders) row by row, and with --tolerance gates B
(the new run) against A (the old one), as Embree's benchmark database does.

Rows match on scene, structure, params, batch, view and threads (a perf run holds every
structure at 2 threads and at 1 thread). For every matching row: B's throughput over A's
(> 1: B is faster) and B's counters over A's (< 1: B does less work). Rows in only one file
are listed.

With --tolerance T the comparison fails (exit 1) on the rows both runs have when B
  * has a row that is not ok, or mismatches against Embree, where A's was ok;
  * does more work: node visits, primitive tests or line-space lookups per ray above A's
    (machine-independent, so gated on any machine; 1e-9 of slack for the CSV's rounding);
  * is slower: its median rate below (1 - T) x A's. Throughput is gated only when both runs
    were measured on one cpu (the cpu column), unless --throughput always or never says
    otherwise. Rounds of one run differ by 1.2-1.6x on a shared 2-core VM (results/noise/):
    set T from such a measurement, not below it.
Without --tolerance it only prints (exit 0). Python 3 standard library only.

usage: python3 scripts/lsb compare A B [--tolerance T] [--throughput auto|always|never]
       (A, B: results CSVs, or folders holding results.csv)
"""
import argparse
import math

from lsb import results as lsbresults

COUNTERS = (("node_visits_per_ray", "nodes"), ("prim_tests_per_ray", "prims"),
            ("ls_lookups_per_ray", "ls look"), ("ls_skips_per_ray", "ls skip"))
REQUIRED = ("scene", "structure", "params", "batch", "view", "mrays_per_s", "status", "cpu", "mismatches") + tuple(
    c for c, _ in COUNTERS)
GATED_COUNTERS = ("node_visits_per_ray", "prim_tests_per_ray", "ls_lookups_per_ray")
COUNTER_SLACK = 1e-9


def read(path):
    """{row key: row} of a results CSV, in its order."""
    return {lsbresults.row_key(r): r for r in lsbresults.read_rows(path, REQUIRED, "compare")}


def b_over_a(a_text, b_text):
    """B / A of two cells; inf when only A is 0 (a counter that starts counting)."""
    a, b = lsbresults.number(a_text), lsbresults.number(b_text)
    if a == 0 and b:
        return math.inf
    return lsbresults.ratio(b, a)


def cell(r):
    return "-" if r is None else "%.3f" % r


def print_table(a, b):
    """The row-by-row table and the rows in only one run."""
    head = "%-14s %-26s %-8s %4s %7s %10s %10s %8s" % ("scene", "structure", "batch", "view", "threads",
                                                       "A Mrays/s", "B Mrays/s", "B/A")
    print(head + "".join(" %8s" % name for _, name in COUNTERS) + "   (counters: B/A)")
    speedups = []
    for key in [k for k in a if k in b]:  # A's order
        ra, rb = a[key], b[key]
        t = b_over_a(ra["mrays_per_s"], rb["mrays_per_s"])
        if t is not None and math.isfinite(t) and t > 0:
            speedups.append(t)
        scene, _, _, batch, view, threads = key
        line = "%-14s %-26s %-8s %4s %7s %10s %10s %8s" % (scene, lsbresults.label(ra), batch, view, threads or "-",
                                                           ra["mrays_per_s"] or "-", rb["mrays_per_s"] or "-",
                                                           cell(t))
        line += "".join(" %8s" % cell(b_over_a(ra[c], rb[c])) for c, _ in COUNTERS)
        if ra["status"] != "ok" or rb["status"] != "ok":
            line += "   status A %s, B %s" % (ra["status"], rb["status"])
        print(line)
    for name, only in (("A", set(a) - set(b)), ("B", set(b) - set(a))):
        for key in [k for k in (a if name == "A" else b) if k in only]:
            print("only in %s: %s" % (name, " ".join(key)))
    if speedups:
        print("\n%d matching rows timed in both; geometric mean of B/A throughput: %.3f"
              % (len(speedups), lsbresults.geomean(speedups)))


def one_cpu(a, b):
    cpus = {r["cpu"] for r in list(a.values()) + list(b.values())}
    return len(cpus) == 1 and "" not in cpus


def regressions(a, b, tolerance, gate_throughput):
    """What B does worse than A on the rows both have, one line each."""
    out = []
    for key in [k for k in a if k in b]:
        ra, rb = a[key], b[key]
        where = "%s %s %s view %s threads %s" % (key[0], lsbresults.label(ra), key[3], key[4], key[5] or "-")
        if ra["status"] == "ok" and rb["status"] != "ok":
            out.append("%s: status %s (was ok)" % (where, rb["status"]))
        if (lsbresults.number(rb["mismatches"]) or 0) > (lsbresults.number(ra["mismatches"]) or 0):
            out.append("%s: %s mismatches against Embree (was %s)" % (where, rb["mismatches"], ra["mismatches"] or 0))
        for column in GATED_COUNTERS:
            old, new = lsbresults.number(ra[column]), lsbresults.number(rb[column])
            if old is not None and new is not None and new > old * (1 + COUNTER_SLACK) + 1e-12:
                out.append("%s: %s %.6g, was %.6g" % (where, column, new, old))
        old, new = lsbresults.rate_of(ra, "mrays_per_s_median"), lsbresults.rate_of(rb, "mrays_per_s_median")
        if gate_throughput and old and new and new < (1 - tolerance) * old:
            out.append("%s: %.4g Mrays/s, was %.4g: %.1f %% slower (tolerance %.1f %%)"
                       % (where, new, old, 100 * (1 - new / old), 100 * tolerance))
    return out


def main(argv):
    p = argparse.ArgumentParser(prog="lsb compare", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("a", metavar="A", help="the old run")
    p.add_argument("b", metavar="B", help="the new run")
    p.add_argument("--tolerance", type=float, help="gate B against A: slowest allowed B/A throughput is 1 - T")
    p.add_argument("--throughput", choices=("auto", "always", "never"), default="auto",
                   help="gate throughput: auto = only when both runs share one cpu")
    args = p.parse_args(argv)
    if args.tolerance is not None and not 0 <= args.tolerance < 1:
        p.error("--tolerance must be in [0, 1)")
    a, b = read(args.a), read(args.b)
    print("A = %s\nB = %s\n" % (lsbresults.results_path(args.a), lsbresults.results_path(args.b)))
    print_table(a, b)
    if args.tolerance is None:
        return 0
    gate_throughput = args.throughput == "always" or (args.throughput == "auto" and one_cpu(a, b))
    found = regressions(a, b, args.tolerance, gate_throughput)
    shared = len([k for k in a if k in b])
    print("\ncompare: %d rows in both; counters (%s) gated, throughput %s"
          % (shared, ", ".join(GATED_COUNTERS), "gated at a tolerance of %.1f %%" % (100 * args.tolerance)
             if gate_throughput else "not gated (%s)" % ("--throughput never" if args.throughput == "never"
                                                         else "the runs were measured on different cpus")))
    for f in found:
        print("  FAIL: " + f)
    if not shared:
        print("compare: FAIL: no row in both runs")
        return 1
    print("compare: FAIL (%d regressions)" % len(found) if found else "compare: PASS")
    return 1 if found else 0
