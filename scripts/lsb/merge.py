"""Joins the results of a sharded sweep (`lsbench sweep --shard K/N`) into one results folder.

  python3 scripts/lsb merge OUT SHARD_DIR [SHARD_DIR ...]

Each SHARD_DIR holds the results.csv and sweep.txt one shard's sweep wrote. The shards must come
from the same plan (same plan hash) and the same commit, be shards K/N of one N, each K once,
and together cover 1..N; otherwise merge refuses (exit 2) and says why. OUT gets results.csv
(the shards' rows, shard by shard) and a sweep.txt for the
whole plan; `lsb report` reads it like any sweep's folder. Python 3 standard library only.
"""
import csv
import os
import sys

from lsb import results as lsbresults


def read_note(folder):
    path = os.path.join(folder, "sweep.txt")
    if not os.path.exists(path):
        sys.exit("merge: %s has no sweep.txt: not a folder lsbench sweep wrote" % folder)
    note = {}
    for line in open(path):
        if "=" in line:
            key, value = line.rstrip("\n").split("=", 1)
            note[key] = value
    return note


def main(argv):
    if len(argv) < 2 or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 2
    out, shards = argv[0], argv[1:]
    notes = [read_note(s) for s in shards]
    for key in ("plan_hash", "git_sha"):
        values = {n.get(key) for n in notes}
        if len(values) != 1:
            print("merge: the shards differ in %s (%s): they are not one sweep" % (key, ", ".join(sorted(map(str, values)))),
                  file=sys.stderr)
            return 2
    parts = [tuple(int(x) for x in n["shard"].split("/")) for n in notes]
    total = {n for _, n in parts}
    if len(total) != 1 or sorted(k for k, _ in parts) != list(range(1, next(iter(total)) + 1)):
        print("merge: shards %s are not 1/N..N/N of one N" % ", ".join(n["shard"] for n in notes), file=sys.stderr)
        return 2
    if any("-dirty" in n["git_sha"] or n["git_sha"] == "unknown" for n in notes):
        print("merge: warning: the shards were measured at %s, not a clean commit" % notes[0]["git_sha"], file=sys.stderr)
    # Plan order: shard K holds plan rows K, K+N, ...; its results keep the order of its rows.
    rows_by_shard = {k: lsbresults.read_rows(s, ("scene", "structure"), "merge") for (k, _), s in zip(parts, shards)}
    header = None
    for s in shards:
        with open(lsbresults.results_path(s), newline="") as f:
            first = f.readline()
        if header is None:
            header = first
        elif first != header:
            print("merge: %s has other columns than %s" % (s, shards[0]), file=sys.stderr)
            return 2
    os.makedirs(out, exist_ok=True)
    fields = next(csv.reader([header]))
    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        writer.writeheader()
        for k in sorted(rows_by_shard):
            writer.writerows(rows_by_shard[k])
    with open(os.path.join(out, "sweep.txt"), "w") as f:
        f.write("plan=%s\nplan_hash=%s\nshard=1/1\ngit_sha=%s\nmerged_from=%s\n"
                % (notes[0]["plan"], notes[0]["plan_hash"], notes[0]["git_sha"], " ".join(shards)))
    count = sum(len(r) for r in rows_by_shard.values())
    print("merge: %d rows of %d shards into %s" % (count, len(shards), os.path.join(out, "results.csv")))
    return 0
