"""Turns results folders (results.csv from `lsbench sweep`) into report.md with plots, and says
which of the paper's claims hold.

  python3 scripts/lsb report RESULTS [RESULTS ...] [--out DIR] [--rate median|mean|max]
                 [--paper FILE (default lsb/data/paper_tables.csv)] [--readme README.md] [--update FILE [FILE ...]]

RESULTS is a folder holding results.csv, or a CSV file. Give several for several sweeps, e.g.
the Table 1 and the Table 2 plans: `python3 scripts/lsb report runs/paper-table1 runs/paper-table2 --out DIR`.
Their rows are read together, but each scene of each folder stays one group (rows timed in one
sweep share its interleaved rounds, so no ratio mixes two sweeps): the Table 1 comparison of a
scene, the equal-resolution comparison and the best-parameter search use the scene's group that
holds the most of Table 1's rows, the Table 2 comparison the Bunny group that holds the most of
Table 2's (N, d) rows. A scene in several folders is shown as `scene [folder]`. The report goes
to --out (default: the first results folder).

The figure of a (scene, structure) is its time per frame: for each view, the sum over its
batches of traced rays (rays - untraceable) / rate, averaged over the views present (a ratio of
two structures over the views both have complete). The rate is a row's `--rate` column
(default median: mrays_per_s_median; mean: mrays_per_s; max: mrays_per_s_max), mrays_per_s
where a row lacks it. Ratios are T_X / T_LS, the paper's, > 1 when the line space is faster.
Noise: a frame time's spread runs from every batch at its max rate to every batch at its min
rate; a ratio whose interval (A's fastest / B's slowest .. A's slowest / B's fastest) holds 1.0
is shown "within noise" and counts as neither gain nor loss (rows without min/max columns:
no noise marking).

The report holds: throughput per scene and batch kind (primary, bounce = bounce1..10, shadow,
the incoherent kinds where present, frame), time per frame with its spread, the line space
over the N-tree and Embree, which empty-space skip pays where (where the results hold a cell
expansion row, `expand=1`: lsb.skips, as `lsb skip-table`), memory, build times, counters, the paper's Table 1 beside ours
(lean = our default N-tree, faithful = leaf=10,dense=1, side by side, with Embree for scale),
the equal-resolution comparison, the best-parameter search, the paper's Table 2 beside ours
(with the inner-node counts the paper's memory implies), "Reproduction": one verdict per
claim of the paper (holds / does not hold / holds only for the paper-faithful tree / not
measured) with our number beside the paper's, and the paper's future work, measured (or not
measured) since the paper gives no figures for it:
- approximate shadows: per scene, `linespace:...,approx=A` structure and any-hit batch (shadow,
  ao), the false occlusions and false visibilities in % of the traced rays and the speed-up
  (time on the batch) over the exact line space with the same parameters and over `embree`,
  "—" without that row; approx_error_speed.png plots error against speed-up;
- the counting line space updated in place: --update FILE ... takes the CSVs of `lsbench
  update --csv` (HARNESS.md, "Update CSV"); per scene, structure (`embree:refit=1` is Embree's
  refit) and moved fraction: median update, rebuild and Embree-rebuild times over the steps
  and their ratios, mismatches and rebuild differences summed over the steps, memory updated
  and rebuilt (MiB), and the throughput updated / rebuilt after the last step.

--readme FILE replaces the text between `<!-- reproduction:begin -->` and
`<!-- reproduction:end -->` in FILE with those verdicts and the folders (and update CSVs) and
commits they come from; everything else in FILE stays byte for byte. Exit status 2 when FILE
lacks the markers.

Only rows with status ok enter the figures; the others are listed (an update CSV's rows all
count: its mismatches are summed). Needs Debian's
python3-matplotlib (hence /usr/bin/python3) for the plots; otherwise the standard library.
scripts/report is the old name of this command (results/*/README.md cite it).
"""
import argparse
import os
import sys

from lsb.analysis import Analysis
from lsb.groups import Source
from lsb.memory import COLUMNS as MEMORY_COLUMNS
from lsb.paper import PAPER_COLUMNS
from lsb.paths import PACKAGE, PAPER_TABLES
from lsb.readme import BEGIN, END, check_readme, replace_readme, reproduction_block, write_verdicts
from lsb.results import REQUIRED_UPDATE_COLUMNS, read_rows
from lsb.sections import ReportDir, write_report

RESULT_COLUMNS = ("scene", "structure", "params", "batch", "view", "rays", "mrays_per_s", "memory_bytes", "build_s",
                  "status", "mismatches")


def load_figures(argv):
    """lsb.figures, the one module that imports matplotlib. Debian's python3-matplotlib belongs to
    /usr/bin/python3; another python3 first on PATH (pyenv, a venv) does not see it, so without
    matplotlib the report (its arguments `argv`) runs itself again under /usr/bin/python3."""
    try:
        from lsb import figures
    except ImportError:
        if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
            os.execv("/usr/bin/python3", ["/usr/bin/python3", PACKAGE, "report"] + list(argv))
        sys.exit("report: needs matplotlib: apt-get install python3-matplotlib")
    return figures


def read_sources(paths, columns):
    """[Source] of the paths (a folder means FOLDER/results.csv), each with its rows; a path given
    twice is read once. Exits when one has no rows."""
    sources, seen = [], set()
    for path in paths:
        src = Source(path, len(sources))
        if os.path.realpath(src.path) in seen:
            continue
        seen.add(os.path.realpath(src.path))
        src.rows = read_rows(src.path, columns, "report")
        if not src.rows:
            sys.exit("report: %s has no rows" % src.path)
        sources.append(src)
    return sources


def arguments(argv):
    p = argparse.ArgumentParser(prog="lsb report", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results", nargs="+", help="results folders (with results.csv) or results CSVs, one per sweep")
    p.add_argument("--out", help="where report.md and the plots go (default: the first results folder)")
    p.add_argument("--paper", default=PAPER_TABLES)
    p.add_argument("--rate", choices=("median", "mean", "max"), default="median",
                   help="the rate column a batch's time comes from (default median; mrays_per_s where a row lacks it)")
    p.add_argument("--readme", help="a README whose block between %s and %s gets the answer table and the forest "
                   "plot; needs --verdicts" % (BEGIN, END))
    p.add_argument("--what-if", nargs="+", action="extend", default=[], metavar="CSV", dest="what_if",
                   help="CSVs of `lsbench explain --what-if` (results/what-if/): the skeptic's question in the verdicts "
                        "and the README's block")
    p.add_argument("--what-if-check", metavar="CSV", dest="what_if_check",
                   help="check.csv of scripts/what-if-check (results/what-if-check/): the what-if against a measured "
                        "change, a line under the skeptic's question")
    p.add_argument("--tiles", metavar="RESULTS",
                   help="a sweep of harness/plans/tiles64.csv (results/tiles64/): the faster walk, a line under the "
                        "skeptic's question")
    p.add_argument("--memory", metavar="CSV", help="memory.csv of scripts/memory-sweep (results/memory/): claim (f)")
    p.add_argument("--verdicts", metavar="FILE", help="write every claim's verdict, rows and evidence to FILE "
                   "(results/VERDICTS.md) and the forest plot beside it")
    p.add_argument("--update", nargs="+", action="extend", default=[], metavar="FILE",
                   help="CSVs written by `lsbench update --csv` (the counting line space updated in place)")
    p.add_argument("--explain", nargs="+", action="extend", default=[], metavar="DIR",
                   help="folders whose explain.csv (`lsbench explain --csv`, scripts/explain) feeds the section "
                        "\"Where the paper's gain went\" and the README's lines on it, their rows kept out of "
                        "everything else (a results folder's own explain.csv is read too)")
    return p.parse_args(argv)


def main(argv):
    args = arguments(argv)
    if args.readme and not args.verdicts:
        print("report: --readme needs --verdicts FILE (the README links each claim to its section there)",
              file=sys.stderr)
        return 2
    if args.readme:
        problem = check_readme(args.readme)
        if problem:
            print("report: %s" % problem, file=sys.stderr)
            return 2
    figures = load_figures(argv)
    sources = read_sources(args.results, RESULT_COLUMNS)
    updates = []
    for path in args.update:  # every update CSV counts, even one named twice
        src = Source(path, len(updates))
        src.rows = read_rows(src.path, REQUIRED_UPDATE_COLUMNS, "report")
        if not src.rows:
            sys.exit("report: %s has no rows" % src.path)
        updates.append(src)
    out_dir = args.out or os.path.dirname(os.path.abspath(sources[0].path))
    os.makedirs(out_dir, exist_ok=True)
    an = Analysis(sources, read_rows(args.paper, PAPER_COLUMNS, "report"), args.rate, updates)
    an.explain_folders = [os.path.abspath(f) for f in args.explain]
    an.what_if_files = [os.path.abspath(f) for f in args.what_if]
    an.what_if_check = os.path.abspath(args.what_if_check) if args.what_if_check else None
    an.tiles = os.path.abspath(args.tiles) if args.tiles else None
    if args.memory:
        src = Source(args.memory, 0)
        src.rows = read_rows(src.path, MEMORY_COLUMNS, "report")
        an.memory_rows, an.memory_sources = src.rows, [src]
    path = write_report(an, ReportDir(out_dir, figures))
    print("report: wrote %s and its plots" % path)
    if args.verdicts:
        print("report: wrote %s" % write_verdicts(an, args.verdicts, figures))
    if args.readme:
        problem = replace_readme(args.readme, reproduction_block(an, os.path.dirname(os.path.abspath(args.readme)),
                                                                 os.path.abspath(args.verdicts)))
        if problem:
            print("report: %s" % problem, file=sys.stderr)
            return 2
        print("report: wrote the reproduction block of %s" % args.readme)
    return 0

