"""The commands of `python3 scripts/lsb CMD ...`: one per report-side tool, each the `main(argv)`
of its module; the entry points a person types (scripts/run, perf, reproduce, explain, ...) call
them. Python 3 standard library only (the report's figures need matplotlib)."""
import importlib
import sys

# name: (module, its function, what it does), in the order --help lists them.
COMMANDS = {
    "report": ("lsb.report", "main", "results folders into report.md with plots and the paper's verdicts"),
    "perf": ("lsb.perf", "main", "the performance targets of one perf sweep, a Markdown table per target"),
    "compare": ("lsb.compare", "main", "two runs row by row; with --tolerance, B gated against A"),
    "merge": ("lsb.merge", "main", "the shards of a sharded sweep into one results folder"),
    "gate": ("lsb.gate", "main", "the CI gate: the CI plan's rows exact and no worse than the baseline"),
    "refresh-ci-baseline": ("lsb.gate", "refresh_main", "rewrite results/ci-baseline.csv from a fresh CI run"),
    "skip-table": ("lsb.table_commands", "skip_table", "which empty-space skip pays where (expansion plan)"),
    "packet-table": ("lsb.table_commands", "packet_table", "packet walks over single-ray walks and Embree"),
    "auto-table": ("lsb.auto", "main", "auto=1 against fixed parameters (auto plan)"),
    "paper-tree": ("lsb.paper_tree", "main", "our N-tree's inner nodes against those the paper's Table 2 implies"),
    "noise-study": ("lsb.noise", "main", "how the timing settings change a paired ratio's noise"),
    "update-summary": ("lsb.update_summary", "main", "the table of scripts/update-bench's update CSVs"),
    "ab-bench": ("lsb.ab_bench", "main", "two lsbench binaries timed in alternating rounds (scripts/ab-bench)"),
    "what-if-check": ("lsb.what_if_check", "main", "the what-if against a measured change of unit costs"),
    "check": ("lsb.checks", "main", "the repository checks: check layers|functions|commits"),
}


def usage():
    width = max(len(n) for n in COMMANDS)
    return "usage: python3 scripts/lsb CMD [ARGS...]   (CMD --help for its own)\n\n" + "\n".join(
        "  %-*s  %s" % (width, name, what) for name, (_, _, what) in COMMANDS.items())


def main(argv):
    """Runs command argv[0] on argv[1:]; its exit status."""
    if not argv or argv[0] in ("-h", "--help"):
        print(usage())
        return 0 if argv else 2
    if argv[0] not in COMMANDS:
        print("lsb: unknown command '%s'\n%s" % (argv[0], usage()), file=sys.stderr)
        return 2
    module, function, _ = COMMANDS[argv[0]]
    return getattr(importlib.import_module(module), function)(argv[1:]) or 0
