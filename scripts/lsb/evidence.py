"""Which committed results folder decides which claim, and the one command that remakes it (each
folder's README.md has the full story). A report whose own rows cannot decide a claim names
these instead of a bare "not measured"; results/VERDICTS.md lists them under every claim."""
import os

# folder (relative to the repository) -> the command that remakes it, as its README gives it.
COMMANDS = {
    "results/paper-table1": "SCENES=S scripts/reproduce per scene, then python3 scripts/lsb merge --plan "
                            "harness/plans/paper-table1.csv DIR runs/paper-table1-S...",
    "results/paper-table2-512": "build/harness/lsbench sweep --plan harness/plans/paper-table2.csv --out DIR "
                                "--threads 1 --repetitions 6 --min-time 0.1 --until-ci 0.05 --max-repetitions 10",
    "results/future": "scripts/future-work DIR",
    "results/explain": "LSBENCH=build/harness/lsbench scripts/explain DIR",
    "results/memory": "scripts/memory-sweep --out DIR",
}
# claim key -> the committed folders that decide it, in the order a reader should open them.
DECIDED_BY = {
    "a": ("results/paper-table1", "results/paper-table2-512"),
    "b": ("results/paper-table1",),
    "c": ("results/paper-table1", "results/paper-table2-512"),
    "d": ("results/paper-table1",),
    "e": ("results/paper-table1",),
    "f": ("results/memory",),
    "g": ("results/paper-table1",),
    "h": ("results/paper-table1", "results/paper-table2-512"),
    "i": ("results/future",),
    "j": ("results/future",),
}


def command_of(folder):
    """The command that remakes a committed folder (a path ending in it, with or without "/")."""
    key = folder.rstrip("/").replace(os.sep, "/")
    for candidate in (key, os.path.dirname(key)):  # a folder, or a CSV in it
        for name, command in COMMANDS.items():
            if candidate == name or candidate.endswith("/" + name):
                return command
    return None


def deferral(key):
    """"decided in `results/X/` (`command`)" for a claim a run cannot decide."""
    folders = DECIDED_BY.get(key, ())
    return "; ".join("decided in `%s/` (`%s`)" % (f, COMMANDS[f]) for f in folders)
