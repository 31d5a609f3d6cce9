"""The repository checks, run by CTest (tests/python/test_check_*.py) and by hand:

  python3 scripts/lsb check layers [ROOT]              the C++ folders include only the layers below
  python3 scripts/lsb check functions [--max N] [ROOT] no function over the house limit (60 lines)
  python3 scripts/lsb check commits [REV]              the commit messages keep CONTRIBUTING.md's rule

Each is a module here whose main(argv) takes argv[0] as its program name."""
import importlib
import sys

CHECKS = {"layers": "lsb.checks.layers", "functions": "lsb.checks.functions", "commits": "lsb.checks.commits"}


def main(argv):
    """`lsb check NAME ARGS...`: the exit status of check NAME."""
    if not argv or argv[0] not in CHECKS:
        print(__doc__, file=sys.stderr if argv and argv[0] not in ("-h", "--help") else sys.stdout)
        return 0 if argv and argv[0] in ("-h", "--help") else 2
    return importlib.import_module(CHECKS[argv[0]]).main(["lsb check " + argv[0]] + list(argv[1:]))
