"""The entry point of the report-side tools: `python3 scripts/lsb CMD ...` from the repository
root, or `python3 -m lsb CMD ...` from scripts/ (Python runs a package folder by this file).
`python3 scripts/lsb --help` lists the commands (lsb/cli.py)."""
import os
import sys

PACKAGE = os.path.dirname(os.path.abspath(__file__))
# Run as a folder, Python puts the package itself first on the path: put scripts/ there instead,
# so that `import lsb...` works and no module of the package shadows a library's.
if sys.path and os.path.abspath(sys.path[0] or os.curdir) == PACKAGE:
    sys.path[0] = os.path.dirname(PACKAGE)

from lsb.cli import main  # noqa: E402

sys.exit(main(sys.argv[1:]))
