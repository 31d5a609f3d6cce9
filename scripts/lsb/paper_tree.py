"""How close our N-tree comes to the paper's: inner-node counts per Table 2 row.

The paper gives, for every (N, d) of Table 2 (the Bunny), the memory of its N-tree with and
without the line space. A line space is 15 N^4 bits per inner node (every inner node carries
one), so the difference gives the paper's number of inner nodes:

    inner = (MB with line space - MB without) * 10^6 * 8 / (15 N^4)

(MB read as 10^6 bytes; with 2^20 the counts are 4.9 % higher, which does not change the fit).
For each leaf threshold L given, this script builds `ntree:N=n,d=d,leaf=L` on the scene with
`lsbench stats` and prints our inner-node count beside the paper's, then names the L whose
counts come closest (smallest mean |log(ours / paper)| over the rows). Writes a markdown table
with --out. No timing: builds only. scripts/paper-tree is its old name (the report cites it).

usage: python3 scripts/lsb paper-tree [--lsbench PATH] [--scene bunny] [--leaves 1,2,4,8,16,32,128]
                                      [--dense] [--out FILE.md]
"""
import argparse
import math
import re
import subprocess
import sys

from lsb.paper import PAPER_COLUMNS, paper_inner_nodes, paper_table2
from lsb.paths import PAPER_TABLES, lsbench
from lsb.results import read_rows
from lsb.tables import table


def paper_rows():
    """Table 2's rows: N, d, the inner nodes the paper's memory implies and its N-tree's MB."""
    out = []
    for n, d, ntree, linespace in paper_table2(read_rows(PAPER_TABLES, PAPER_COLUMNS, "paper-tree")):
        out.append({"N": n, "d": d, "paper_ntree_mb": float(ntree["memory_mb"]),
                    "paper_inner": paper_inner_nodes(n, float(ntree["memory_mb"]), float(linespace["memory_mb"]))})
    return out


def our_shape(lsbench, scene, spec):
    done = subprocess.run([lsbench, "stats", "--scene", scene, "--accel", spec], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("paper-tree: %s failed: %s" % (spec, done.stderr.strip()))
    inner = int(re.search(r"inner nodes: (\d+)", done.stdout).group(1))
    total = int(re.search(r"\((\d+) bytes\)", done.stdout).group(1))
    return inner, total


def main(argv):
    p = argparse.ArgumentParser(prog="lsb paper-tree", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--lsbench", help="the lsbench binary (default: $LSBENCH, else build/harness/lsbench)")
    p.add_argument("--scene", default="bunny")
    p.add_argument("--leaves", default="1,2,4,8,16,32,128")
    p.add_argument("--dense", action="store_true", help="build dense trees (every child record), as the paper's")
    p.add_argument("--out")
    args = p.parse_args(argv)
    args.lsbench = lsbench(args.lsbench, "paper-tree")
    leaves = [int(x) for x in args.leaves.split(",")]
    rows = paper_rows()
    ours = {}
    for r in rows:
        for leaf in leaves:
            spec = "ntree:N=%d,d=%d,leaf=%d%s" % (r["N"], r["d"], leaf, ",dense=1" if args.dense else "")
            ours[(r["N"], r["d"], leaf)] = our_shape(args.lsbench, args.scene, spec)
            print("paper-tree: %s: %d inner nodes" % (spec, ours[(r["N"], r["d"], leaf)][0]), file=sys.stderr)

    def error(leaf):
        return sum(abs(math.log(max(ours[(r["N"], r["d"], leaf)][0], 1) / r["paper_inner"])) for r in rows) / len(rows)

    best = min(leaves, key=error)
    md = ["# Our N-tree's inner nodes against the paper's (Table 2, %s%s)\n" % (args.scene, ", dense" if args.dense else ""),
          "The paper's count is its line-space memory over its N-tree's, at 15 N^4 bits per inner node. "
          "Best fit: leaf=%d (mean |log ratio| %.2f; per L: %s).\n"
          % (best, error(best), ", ".join("%d: %.2f" % (leaf, error(leaf)) for leaf in leaves)),
          table(["N, d", "paper inner nodes"] + ["ours leaf=%d" % leaf for leaf in leaves]
                + ["paper N-tree MB", "ours leaf=%d MB" % best],
                [["%d, %d" % (r["N"], r["d"]), "%.0f" % r["paper_inner"]]
                 + [ours[(r["N"], r["d"], leaf)][0] for leaf in leaves]
                 + ["%.1f" % r["paper_ntree_mb"], "%.1f" % (ours[(r["N"], r["d"], best)][1] / 1e6)] for r in rows])]
    text = "\n".join(md)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    print(text)
    return 0
