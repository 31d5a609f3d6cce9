"""`lsb what-if-check OLD NEW [--out DIR]`: the what-if held to a measured change (issue 36, item 4;
HARNESS.md, "Cost model"). OLD and NEW are two `scripts/explain` folders of one plan, traced by two
builds that differ in unit costs only: their rows must have the same counts. Each part's factor is
NEW's calibrated cost over OLD's; `lsbench explain --what-if` prices OLD's counts with them, and the
T_ntree / T_LS it predicts is set against the one NEW measured in paired rounds. scripts/what-if-check
makes both folders and calls this."""
import argparse
import csv
import os
import subprocess
import sys

from lsb.explain import PARTS, line_space_pairs
from lsb.paired import paired_ratio, parse_rounds
from lsb.paths import lsbench
from lsb.results import number, read_rows
from lsb.tables import fmt, table

# The counters that depend on the walk alone, not on addresses: equal in OLD and NEW when the
# change is one of unit costs only (the cache counters follow the allocator, so they are left out).
COUNTS = ("node_visits_per_ray", "prim_tests_per_ray", "ls_lookups_per_ray", "ls_skips_per_ray",
          "empty_cells_per_ray", "leaf_visits_per_ray", "blocks_per_ray", "lanes_kept_per_ray",
          "exact_tests_per_ray", "sphere_blocks_per_ray", "sphere_exact_tests_per_ray", "node_entries_per_ray")
TOLERANCE = 0.05  # the bound on |predicted - measured| T_ntree / T_LS


def read_calibration(path):
    """{part: ns} of a calibration.csv (lines starting with # skipped)."""
    with open(path, newline="") as f:
        return {r["part"]: float(r["ns"]) for r in csv.DictReader(line for line in f if not line.startswith("#"))}


def factors(old, new):
    """({part: NEW's cost / OLD's}, [parts OLD's fit put at 0, left at 1: no factor can price them])."""
    out, unpriced = {}, []
    for part in PARTS:
        if old.get(part, 0.0) > 0:
            out[part] = new.get(part, 0.0) / old[part]
        else:
            unpriced.append(part)
    return out, unpriced


def what_if_arg(fs):
    return ",".join("%s=%.4g" % (p, f) for p, f in fs.items())


def key(r):
    return (r["scene"], r["structure"], r["params"], r["batch"], r["view"])


def same_count(a, b):
    """Whether two cells of a count column agree: the same text, or numbers equal to 1e-9 (a
    column such as node_entries_per_ray holds one number per level, "0.95;0.97")."""
    if a == b:
        return True
    xs, ys = a.split(";"), b.split(";")
    try:
        return len(xs) == len(ys) and all(abs(float(x) - float(y)) <= 1e-9 * max(abs(float(x)), abs(float(y)))
                                          for x, y in zip(xs, ys))
    except ValueError:
        return False


def count_differences(old_rows, new_rows):
    """["scene structure params batch: column old -> new"] for every count that differs; rows only one has too."""
    new = {key(r): r for r in new_rows}
    out = []
    for r in old_rows:
        n = new.get(key(r))
        if n is None:
            out.append("%s: not in NEW" % " ".join(key(r)))
            continue
        for c in COUNTS:
            if not same_count(r.get(c) or "", n.get(c) or ""):
                out.append("%s: %s %s -> %s" % (" ".join(key(r)), c, r.get(c), n.get(c)))
    return out


def measured_ratio(rows):
    """{(scene, N-tree params, batch, view): PairedRatio of T_ntree / T_LS} from the rounds of a results folder."""
    # T_ntree / T_LS is the line space's rate over the N-tree's, round by round.
    return {k: paired_ratio(parse_rounds(space["round_mrays_per_s"]), parse_rounds(tree["round_mrays_per_s"]))
            for k, tree, space in line_space_pairs(rows)}


def predicted_ratio(explain_csv, column):
    """{(scene, N-tree params, batch, view): T_ntree / T_LS} as an explain CSV's `column` prices it."""
    rows = read_rows(explain_csv, required=(column,), who="what-if-check")
    return {k: number(tree[column]) / number(space[column])
            for k, tree, space in line_space_pairs(rows) if number(space[column])}


def explain(binary, folder, calibration, out_csv, out_txt, what_if=None):
    cmd = [binary, "explain", "--results", os.path.join(folder, "results.csv"), "--calibration", calibration,
           "--csv", out_csv] + (["--what-if", what_if] if what_if else [])
    if os.path.exists(out_csv):
        os.remove(out_csv)  # explain appends
    with open(out_txt, "w") as f:
        subprocess.run(cmd, stdout=f, check=True)


def check_rows(old_measured, new_measured, plain_old, what_if, plain_new):
    """[(key, OLD measured, NEW measured, model on OLD, what-if from OLD, model on NEW)] over the keys all have."""
    keys = sorted(k for k in new_measured if k in old_measured and k in what_if and k in plain_new and k in plain_old)
    return [(k, old_measured[k], new_measured[k], plain_old[k], what_if[k], plain_new[k]) for k in keys]


def report(rows, fs, unpriced, differences, old, new):
    within = sum(abs(w - m.value) <= TOLERANCE for _, _, m, _, w, _ in rows if m)
    within_new = sum(abs(p - m.value) <= TOLERANCE for _, _, m, _, _, p in rows if m)
    shift_sign = sum((w - po) * (m.value - o.value) > 0 for _, o, m, po, w, _ in rows if m and o)
    lines = ["# The what-if held to a measured change\n",
             "OLD `%s`, NEW `%s`: the same plan's rows, priced by OLD's calibration with every part scaled by "
             "NEW's cost over OLD's (`lsbench explain --what-if`), against the T_ntree / T_LS NEW measured "
             "(median of paired rounds, 95 %% interval).\n" % (old, new),
             "- counts: %s" % ("the same in every row of both (%s)" % ", ".join(COUNTS) if not differences else
                               "%d differences, first: %s" % (len(differences), differences[0])),
             "- factors (NEW / OLD): " + ", ".join("%s %.3g" % (p, f) for p, f in fs.items()),
             "- parts OLD's fit put at 0, which no factor can price (left at 1): %s" % (", ".join(unpriced) or "none"),
             "- the what-if's T_ntree / T_LS within ±%.2f of NEW's measured: **%d of %d**; the plain model "
             "with NEW's own calibration: %d of %d" % (TOLERANCE, within, len(rows), within_new, len(rows)),
             "- the what-if moves the ratio the way the measurement moved from OLD to NEW on %d of %d rows\n"
             % (shift_sign, len(rows)),
             table(["scene", "N-tree", "batch", "OLD measured", "NEW measured [95 %]", "model on OLD",
                    "what-if", "what-if - NEW", "model on NEW"],
                   [[s, p, b, fmt(o.value if o else None, 3),
                     "%s [%s, %s]" % (fmt(m.value, 3), fmt(m.low, 3), fmt(m.high, 3)) if m else "-",
                     fmt(po, 3), fmt(w, 3), "%+.3f" % (w - m.value) if m else "-", fmt(pn, 3)]
                    for (s, p, b, _), o, m, po, w, pn in rows])]
    return "\n".join(lines) + "\n", within, len(rows)


CHECK_COLUMNS = ("scene", "params", "batch", "view", "old_measured", "new_measured", "new_low", "new_high",
                 "model_old", "what_if", "model_new")


def write_check_csv(path, rows, arg):
    """check.csv: one line per row of check.md, after a comment with the what-if's argument (lsb.what_if reads it)."""
    with open(path, "w", newline="") as f:
        f.write("# what_if=%s\n" % arg)
        w = csv.writer(f, lineterminator="\n")
        w.writerow(CHECK_COLUMNS)
        for (scene, params, batch, view), o, m, po, wi, pn in rows:
            w.writerow([scene, params, batch, view, "%.4f" % o.value if o else "", "%.4f" % m.value if m else "",
                        "%.4f" % m.low if m and m.low else "", "%.4f" % m.high if m and m.high else "",
                        "%.4f" % po, "%.4f" % wi, "%.4f" % pn])


def main(argv):
    p = argparse.ArgumentParser(prog="lsb what-if-check", description=__doc__.split("\n\n")[0])
    p.add_argument("old", help="scripts/explain folder of the build with the dearer part (results.csv, calibration.csv)")
    p.add_argument("new", help="the same plan's folder of the changed build")
    p.add_argument("--out", help="folder for what-if.csv, new.csv, their .txt, check.md and check.csv (default NEW)")
    args = p.parse_args(argv)
    out = args.out or args.new
    os.makedirs(out, exist_ok=True)
    binary = lsbench(who="what-if-check")
    old_rows = read_rows(args.old, required=COUNTS + ("round_mrays_per_s",), who="what-if-check")
    new_rows = read_rows(args.new, required=COUNTS + ("round_mrays_per_s",), who="what-if-check")
    differences = count_differences(old_rows, new_rows)
    fs, unpriced = factors(read_calibration(os.path.join(args.old, "calibration.csv")),
                           read_calibration(os.path.join(args.new, "calibration.csv")))
    what_if_csv, new_csv = os.path.join(out, "what-if.csv"), os.path.join(out, "new.csv")
    explain(binary, args.old, os.path.join(args.old, "calibration.csv"), what_if_csv,
            os.path.join(out, "what-if.txt"), what_if_arg(fs))
    explain(binary, args.new, os.path.join(args.new, "calibration.csv"), new_csv, os.path.join(out, "new.txt"))
    rows = check_rows(measured_ratio(old_rows), measured_ratio(new_rows), predicted_ratio(what_if_csv, "predicted_ns"),
                      predicted_ratio(what_if_csv, "what_if_predicted_ns"), predicted_ratio(new_csv, "predicted_ns"))
    text, _, _ = report(rows, fs, unpriced, differences, args.old, args.new)
    with open(os.path.join(out, "check.md"), "w") as f:
        f.write(text)
    write_check_csv(os.path.join(out, "check.csv"), rows, what_if_arg(fs))
    print(text)
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
