"""Which committed results folder decides which claim, and the one command that remakes it (each
folder's README.md has the full story). A report whose own rows cannot decide a claim names
these instead of a bare "not measured"; results/VERDICTS.md lists them under every claim."""
import os

# folder (relative to the repository) -> the command that remakes it, as its README gives it.
COMMANDS = {
    "results/paper-table1-params-512": "build/harness/lsbench sweep --plan harness/plans/paper-table1-params.csv "
                                       "--out DIR --threads 2 --repetitions 7 --min-time 0.1",
    "results/paper-table1-512": "scripts/reproduce",
    "results/paper-table2-512": "build/harness/lsbench sweep --plan harness/plans/paper-table2.csv --out DIR "
                                "--threads 1 --repetitions 6 --min-time 0.1 --until-ci 0.05 --max-repetitions 10",
    "results/future": "scripts/future-work DIR",
    "results/explain": "LSBENCH=build/harness/lsbench scripts/explain DIR",
}
# claim key -> the committed folders that decide it, in the order a reader should open them.
DECIDED_BY = {
    "a": ("results/paper-table1-params-512", "results/paper-table2-512"),
    "b": ("results/paper-table1-params-512",),
    "c": ("results/paper-table1-512", "results/paper-table2-512"),
    "d": ("results/paper-table1-params-512",),
    "e": ("results/paper-table1-params-512",),
    "f": (),
    "g": ("results/paper-table1-512",),
    "h": ("results/paper-table1-512", "results/paper-table2-512"),
    "i": ("results/future",),
    "j": ("results/future",),
}
# What decides (f) until a committed build-only sweep does (issue 36, item 2).
MEMORY_SWEEP = "the build-only sweep `scripts/memory-sweep` (no committed run yet)"


def command_of(folder):
    """The command that remakes a committed folder (a path ending in it, with or without "/")."""
    key = folder.rstrip("/").replace(os.sep, "/")
    for name, command in COMMANDS.items():
        if key == name or key.endswith("/" + name):
            return command
    return None


def deferral(key):
    """"decided in `results/X/` (`command`)" for a claim a run cannot decide, or how (f) is measured."""
    folders = DECIDED_BY.get(key, ())
    if not folders:
        return "no committed run decides it yet: %s" % MEMORY_SWEEP
    return "; ".join("decided in `%s/` (`%s`)" % (f, COMMANDS[f]) for f in folders)
