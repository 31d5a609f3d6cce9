"""`lsb skip-table` and `lsb packet-table`: a sweep's results as the Markdown tables of lsb.skips
and lsb.packets (the same as the report's sections), under a title naming the source and its
commit, to stdout or to --out. Python 3 standard library only."""
import argparse
import sys

from lsb import results as lsbresults
from lsb.packets import order_tables, packet_tables
from lsb.skips import skip_tables

SKIP_TABLE = """Which empty-space skip pays where (issue 21): from a sweep of harness/plans/expansion.csv, per
scene and for the frame and every batch, the time of the plain N-tree over the time of each
skip on the same tree (> 1: the skip is faster): cell expansion (`expand=1`), the paper's line
space, the shaft table (`mode=table`), and each line space with expansion; then every
structure's share of Embree single-ray's speed (T_embree / T_structure), and its memory over
the plain tree's. Ratios are medians of paired per-round ratios with their 95 % intervals
(HARNESS.md, "Paired ratios"); a frame is the sum of the batches' per-round seconds. The tables
are lsb.skips', the same as the report's section. scripts/skip-table is its old name.

usage: python3 scripts/lsb skip-table RESULTS [--out FILE.md]   (RESULTS: a folder or its results.csv)
"""

PACKET_TABLE = """Packet traversal (issue 22): from a sweep of harness/plans/packet.csv, per scene and batch,
every N-tree-family structure's time one ray at a time over its time with packet=8 (> 1:
packets are faster), each packet structure's speed over Embree's single-ray and packet8 modes,
the share of rays walked in packets and, for the line space, of node entries whose asking rays
shared one shaft; then the issue's targets as geometric means over the scenes of the best
packet structure of each scene. Ratios are medians of paired per-round ratios with their 95 %
intervals (HARNESS.md, "Paired ratios"); geometric means are of the medians, of each scene's
best packet structure (its worst for the cost on random rays). A scene traced in both the
recorded order and 8x8 tiles (harness/plans/tiles.csv) is two scenes, "S" and "S (tile8)", and
a last table per scene gives each structure's time in the recorded order over its time in tiles.
The tables are lsb.packets', the same as the report's section. scripts/packet-table is its old
name.

usage: python3 scripts/lsb packet-table RESULTS [--out FILE.md]   (RESULTS: a folder or its results.csv)
"""


def table_command(argv, name, doc, required):
    """Parses RESULTS [--out FILE.md]; (the rows, the title paragraph's lines, where the text goes)."""
    p = argparse.ArgumentParser(prog="lsb " + name, description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results")
    p.add_argument("--out")
    args = p.parse_args(argv)
    rows = lsbresults.read_rows(args.results, required, name)
    sha = sorted({r["git_sha"] for r in rows if r.get("git_sha")})
    threads = sorted({r.get("threads") or "1" for r in rows}, key=int)
    source = "From `%s` (commit %s); %s; paired per-round ratios, median [95 %% interval]." % (
        args.results, ", ".join(sha) or "unknown", " and ".join(threads) + (" thread" if threads == ["1"] else " threads"))
    return rows, source, args.out


def write(text, out):
    """The text to the file `out`, or to stdout without one."""
    if out:
        with open(out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


def skip_table(argv):
    rows, source, out = table_command(argv, "skip-table", SKIP_TABLE, ("round_mrays_per_s", "rays", "memory_bytes"))
    write("\n".join(["# Which empty-space skip pays where", "", source, ""] + skip_tables(rows)), out)
    return 0


def packet_table(argv):
    rows, source, out = table_command(argv, "packet-table", PACKET_TABLE,
                                      ("round_mrays_per_s", "rays", "packet_ray_share", "shared_shaft_share"))
    threads = sorted({r.get("threads") or "1" for r in rows}, key=int)
    write("\n".join(["# Packet traversal against the single-ray walk and Embree", "", source, ""]
                    + packet_tables(rows) + [part for t in threads for part in order_tables(rows, threads=t)]), out)
    return 0
