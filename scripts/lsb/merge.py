"""Joins the results of a split sweep into one results folder: the shards of one plan
(`lsbench sweep --shard K/N`), or, with --plan, folders that each swept some scenes' rows of it.

  python3 scripts/lsb merge OUT SHARD_DIR [SHARD_DIR ...]
  python3 scripts/lsb merge --plan PLAN OUT SCENE_DIR [SCENE_DIR ...]

Each DIR holds the results.csv and sweep.txt one sweep wrote. Shards must come from the same plan
(same plan hash) and the same commit, be shards K/N of one N, each K once, and together cover
1..N. Scene folders (what `SCENES=... scripts/reproduce` writes) must come from the same commit,
each hold the plan.csv it swept (its hash in sweep.txt), and their plans together hold every row
of PLAN exactly once; splitting by scene loses no pairing, since each scene is its own timing
group. Otherwise merge refuses (exit 2) and says why. OUT gets results.csv (the rows, folder by
folder, shards in plan order) and a sweep.txt for the whole plan; `lsb report` reads it like any
sweep's folder. Python 3 standard library only.
"""
import collections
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


def fnv1a64(data):
    """The plan hash `lsbench sweep` writes (core/scene.h's fnv1a64)."""
    h = 0xcbf29ce484222325
    for byte in data:
        h = ((h ^ byte) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


def plan_rows(text):
    """A plan's data rows: its lines without comments, blank lines and the header."""
    lines = [l for l in text.splitlines() if l.strip() and not l.startswith("#")]
    return lines[1:]


def shard_order(notes, folders):
    """The folders in plan order when they are shards 1/N..N/N of one plan, else an error."""
    for key in ("plan_hash", "git_sha"):
        values = {n.get(key) for n in notes}
        if len(values) != 1:
            hint = "; folders split by scene join with --plan PLAN" if key == "plan_hash" else ""
            return None, "the shards differ in %s (%s): they are not one sweep%s" % (
                key, ", ".join(sorted(map(str, values))), hint)
    parts = [tuple(int(x) for x in n["shard"].split("/")) for n in notes]
    total = {n for _, n in parts}
    if len(total) != 1 or sorted(k for k, _ in parts) != list(range(1, next(iter(total)) + 1)):
        return None, "shards %s are not 1/N..N/N of one N" % ", ".join(n["shard"] for n in notes)
    # Shard K holds plan rows K, K+N, ...; its results keep the order of its rows.
    return [f for _, f in sorted(zip((k for k, _ in parts), folders))], None


def scene_order(notes, folders, plan):
    """The folders as given when each swept part of PLAN and together all of it, else an error."""
    shas = {n.get("git_sha") for n in notes}
    if len(shas) != 1:
        return None, "the folders differ in git_sha (%s): they are not one sweep" % ", ".join(sorted(map(str, shas)))
    if not os.path.exists(plan):
        return None, "--plan %s does not exist" % plan
    want = collections.Counter(plan_rows(open(plan, encoding="utf-8").read()))
    got = collections.Counter()
    for note, folder in zip(notes, folders):
        path = os.path.join(folder, "plan.csv")
        if note.get("shard") != "1/1":
            return None, "%s is shard %s: merge a folder's shards first" % (folder, note.get("shard"))
        if not os.path.exists(path):
            return None, "%s has no plan.csv: which rows it swept is unknown" % folder
        data = open(path, "rb").read()
        if fnv1a64(data) != note.get("plan_hash"):
            return None, "%s/plan.csv is not the plan its sweep.txt names (hash %s)" % (folder, note.get("plan_hash"))
        got.update(plan_rows(data.decode("utf-8")))
    if got != want:
        extra, missing = got - want, want - got
        what = ("%d rows twice or not in %s" % (sum(extra.values()), plan) if extra else
                "%d rows of %s missing, e.g. %s" % (sum(missing.values()), plan, next(iter(missing))))
        return None, "the folders' plans are not %s: %s" % (plan, what)
    return list(folders), None


def main(argv):
    plan = None
    if argv[:1] == ["--plan"] and len(argv) > 1:
        plan, argv = argv[1], argv[2:]
    if len(argv) < 2 or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 2
    out, folders = argv[0], argv[1:]
    notes = [read_note(s) for s in folders]
    ordered, error = scene_order(notes, folders, plan) if plan else shard_order(notes, folders)
    if error:
        print("merge: " + error, file=sys.stderr)
        return 2
    if any("-dirty" in n["git_sha"] or n["git_sha"] == "unknown" for n in notes):
        print("merge: warning: the folders were measured at %s, not a clean commit" % notes[0]["git_sha"],
              file=sys.stderr)
    rows = {s: lsbresults.read_rows(s, ("scene", "structure"), "merge") for s in ordered}
    header = None
    for s in ordered:
        with open(lsbresults.results_path(s), newline="") as f:
            first = f.readline()
        if header is None:
            header = first
        elif first != header:
            print("merge: %s has other columns than %s" % (s, ordered[0]), file=sys.stderr)
            return 2
    os.makedirs(out, exist_ok=True)
    fields = next(csv.reader([header]))
    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        writer.writeheader()
        for s in ordered:
            writer.writerows(rows[s])
    plan_name, plan_hash = ((plan, fnv1a64(open(plan, "rb").read())) if plan else
                            (notes[0]["plan"], notes[0]["plan_hash"]))
    with open(os.path.join(out, "sweep.txt"), "w") as f:
        f.write("plan=%s\nplan_hash=%s\nshard=1/1\ngit_sha=%s\nmerged_from=%s\n"
                % (plan_name, plan_hash, notes[0]["git_sha"], " ".join(folders)))
    count = sum(len(r) for r in rows.values())
    print("merge: %d rows of %d folders into %s" % (count, len(folders), os.path.join(out, "results.csv")))
    return 0
