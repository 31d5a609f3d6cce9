"""Checks the layering of lsbench's C++ folders by reading their #include lines.

  core/       includes nothing of the project outside core/
  io/         core/, io/
  rays/       core/, io/, rays/
  baselines/  core/, io/, baselines/           (never linespace/)
  linespace/  core/, io/, linespace/           (never baselines/)
  harness/    everything; only harness/registry.cpp includes the structures
              (baselines/ and linespace/), and only harness/commands/ itself and
              harness/cli.cpp (which dispatches) include the subcommands in harness/commands/

  examples/   only what `cmake --install` installs: core/, io/, rays/, harness/registry.h
              and harness/cli.h (cmake/install.cmake); they build against the package

Every project include is written from the repository root ("core/ray.h") and names a file
that exists. tests/ may include any folder. Prints one line per violation and exits 1 when
there is any. Python 3 standard library only.

usage: python3 scripts/lsb check layers [ROOT]      (default: the repository this script is in)
"""
import os
import re

from lsb.paths import ROOT

ALLOWED = {
    "core": {"core"},
    "io": {"core", "io"},
    "rays": {"core", "io", "rays"},
    "baselines": {"core", "io", "baselines"},
    "linespace": {"core", "io", "linespace"},
    "harness": {"core", "io", "rays", "baselines", "linespace", "harness"},
    "tests": {"core", "io", "rays", "baselines", "linespace", "harness", "tests"},
    "examples": {"core", "io", "rays", "harness"},
}
INSTALLED_HARNESS = {"harness/registry.h", "harness/cli.h"}
STRUCTURES = {"baselines", "linespace"}
REGISTRY = "harness/registry.cpp"
COMMANDS = "harness/commands/"
DISPATCHER = "harness/cli.cpp"
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SOURCES = (".h", ".hpp", ".cpp", ".cc")


def violations(root):
    out = []
    for folder in sorted(ALLOWED):
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, folder)):
            dirnames.sort()
            for name in sorted(filenames):
                if not name.endswith(SOURCES):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                with open(path, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if m:
                            problem = check(root, rel, folder, m.group(1))
                            if problem:
                                out.append("%s:%d: #include \"%s\": %s" % (rel, number, m.group(1), problem))
    return out


def check(root, rel, folder, target):
    top = target.split("/", 1)[0]
    if "/" not in target or top not in ALLOWED:
        return "write project includes from the repository root (e.g. \"core/ray.h\")"
    if not os.path.isfile(os.path.join(root, target)):
        return "no such file from the repository root"
    if top not in ALLOWED[folder]:
        return "%s/ may include only %s" % (folder, ", ".join(x + "/" for x in sorted(ALLOWED[folder])))
    if folder == "examples" and top == "harness" and target not in INSTALLED_HARNESS:
        return "examples/ may include only the installed %s" % ", ".join(sorted(INSTALLED_HARNESS))
    if folder == "harness" and top in STRUCTURES and rel != REGISTRY:
        return "only %s includes the structures" % REGISTRY
    if folder == "harness" and target.startswith(COMMANDS) and not rel.startswith(COMMANDS) and rel != DISPATCHER:
        return "only %s and %s itself include %s" % (DISPATCHER, COMMANDS, COMMANDS)
    return None


def main(argv):
    if len(argv) > 2 or (len(argv) == 2 and argv[1] in ("-h", "--help")):
        print(__doc__)
        return 2
    root = argv[1] if len(argv) == 2 else ROOT
    found = violations(root)
    for v in found:
        print(v)
    if found:
        print("check layers: %d include(s) break the layering (see python3 scripts/lsb check layers --help)" % len(found))
        return 1
    print("check layers: every include of core/ io/ rays/ baselines/ linespace/ harness/ tests/ examples/ keeps to its layer")
    return 0
