"""Where things are: the repository, the package's data files and the lsbench binary the tools
run or read the registry from ($LSBENCH, else the build folder's)."""
import glob
import os
import sys

PACKAGE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(PACKAGE))
PAPER_TABLES = os.path.join(PACKAGE, "data", "paper_tables.csv")


def lsbench(given=None, who="lsb"):
    """The lsbench binary: `given`, else $LSBENCH, else $BUILD_DIR/harness/lsbench (BUILD_DIR=build),
    else the newest build*/harness/lsbench; exits naming `who` when there is none."""
    if given:
        return given
    if os.environ.get("LSBENCH"):
        return os.environ["LSBENCH"]
    default = os.path.join(ROOT, os.environ.get("BUILD_DIR", "build"), "harness", "lsbench")
    if os.path.exists(default):
        return default
    found = sorted(glob.glob(os.path.join(ROOT, "build*", "harness", "lsbench")), key=os.path.getmtime)
    if not found:
        sys.exit("%s: no lsbench binary: set LSBENCH=PATH, or build it (bash scripts/setup, or cmake -B build && "
                 "ninja -C build lsbench)" % who)
    return found[-1]
