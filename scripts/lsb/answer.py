"""The answer, in the words every report, the README and results/VERDICTS.md open with: one table
row per claim (a)-(j) and, per claim, a short section with its reason, its rows and its evidence
(lsb.verdicts makes the records; all three documents print these same records)."""
import os

from lsb.decide import DOES_NOT_HOLD, HOLDS, MEASURED, NOT_MEASURED
from lsb.evidence import command_of, deferral
from lsb.tables import table
from lsb.verdicts import all_verdicts

ANSWER_HEADER = ["", "claim", "paper", "ours [95 %]", "verdict"]


def verdicts_of(an):
    """The verdicts of an analysis, computed once."""
    if getattr(an, "verdict_records", None) is None:
        an.verdict_records = all_verdicts(an)
    return an.verdict_records


def anchor(key):
    return "claim-%s" % key


def folder_text(src, relative_to):
    """`path/` of a Source relative to a folder, in forward slashes."""
    path = src.folder if os.path.basename(src.path) == "results.csv" else os.path.abspath(src.path)
    rel = os.path.relpath(path, relative_to).replace(os.sep, "/")
    return "`%s%s`" % (rel, "/" if os.path.basename(src.path) == "results.csv" else "")


def measured(v):
    return v.status != NOT_MEASURED and bool(v.rows)


def answer_rows(vs, link):
    """The answer table's rows, each claim linked to its section in `link` (a document, or "")."""
    return [["[(%s)](%s#%s)" % (v.key, link, anchor(v.key)), v.short, v.paper, v.ours if measured(v) else "-",
             "**%s**" % v.status if measured(v) else "not measured here"] for v in vs]


def answer_table(an, link=""):
    """The Markdown answer table of an analysis and, under it, where each claim these rows do not
    measure is decided; `link` is the document holding the claims' sections."""
    vs = verdicts_of(an)
    md = table(ANSWER_HEADER, answer_rows(vs, link))
    later = ["- (%s): %s." % (v.key, deferral(v.key)) for v in vs if not measured(v)]
    return md + ("\nNot measured by these rows:\n\n" + "\n".join(later) + "\n" if later else "")


def lead_text(an):
    """The answer's first sentences, from the records of (a) and (b): the paper's gain, whether it
    holds, the range of ours over Tables 1 and 2, and on how many scenes the paper's gain lies at or
    beyond the bound of a free and perfect node skip (the lean tree's, results/explain/)."""
    vs = {v.key: v for v in verdicts_of(an)}
    a, b = vs["a"], vs["b"]
    if not measured(b):
        return "The paper claims its line space makes the N-tree %s× faster; these runs do not measure it." % b.paper
    verb = {HOLDS: "it does", DOES_NOT_HOLD: "it does not"}.get(b.status, "it is not decided")
    ours = (a if measured(a) else b).ours.split(": ")[-1].split(" [")[0]
    text = ("The paper claims its line space makes the N-tree %s× faster. On our runs of its workload %s: the line "
            "space runs at %s× of its own N-tree" % (b.paper, verb, ours))
    col = {name: b.header.index(name) for name in ("scene", "tree", "paper", "perfect skip at most")}
    priced = [r for r in b.rows if r[col["tree"]] == "lean" and r[col["perfect skip at most"]] != "-"]
    beyond = [r[col["scene"]] for r in priced if float(r[col["paper"]]) >= float(r[col["perfect skip at most"]])]
    if priced:
        text += (", and on %d of %d scenes (%s) the paper's gain lies at or beyond what a free and perfect node "
                 "skip could give" % (len(beyond), len(priced), ", ".join(beyond) or "none"))
    return text + "."


def sources_line(an, relative_to):
    """"From `results/x/` (commit abc), ...": the folders the verdicts were computed from, one a line."""
    parts = ["%s (commit %s)" % (folder_text(s, relative_to), ", ".join(c[:12] for c in s.commits()) or "unknown")
             for s in an.sources]
    return "From %s;\nT_ntree/T_LS > 1 where the line space is faster." % ",\n".join(parts)


def evidence_lines(v, relative_to):
    """The folders a verdict rests on, each with the command that remakes it; where it is not
    measured, the folder that decides it."""
    if not measured(v):
        return ["Not measured by these results: %s." % deferral(v.key)]
    out = []
    for src in v.sources:
        folder = folder_text(src, relative_to)
        command = command_of(folder.strip("`"))
        commits = ", ".join(c[:12] for c in src.commits()) or "unknown"
        out.append("- %s (commit %s)%s" % (folder, commits, ": `%s`" % command if command else ""))
    return ["Evidence:", ""] + out if out else []


def claim_section(v, relative_to):
    """One claim: heading, verdict and reason, its table, how it was judged, its evidence."""
    md = ['### <a id="%s"></a>(%s) %s\n' % (anchor(v.key), v.key, v.claim),
          "**%s**: %s. Paper: %s. Ours: %s.\n" % (v.status, v.reason, v.paper, v.ours)]
    if v.rows:
        md.append(table(v.header, v.rows))
    if v.note:
        md.append("How: %s.\n" % v.note)
    md.append("\n".join(evidence_lines(v, relative_to)) + "\n")
    return md


def claim_sections(an, relative_to):
    """Every claim's section, (a)-(j); future work (i, j) is measured, not held against figures."""
    md = []
    for v in verdicts_of(an):
        if v.key == "i":
            md.append("### The paper's future work\n\nThe paper gives no figures for it: the verdict is %s or %s.\n"
                      % (MEASURED, NOT_MEASURED))
        md += claim_section(v, relative_to)
    return md


def verdict_line(v):
    """One claim as one line of text (its status, figures, reason and rows), for logs and tests."""
    rows = "; ".join(" ".join(str(c) for c in row) for row in v.rows)
    return "- (%s) %s: **%s**. Ours: %s. Paper: %s. Why: %s.%s%s" % (
        v.key, v.claim, v.status, v.ours, v.paper, v.reason, " Rows: %s." % rows if rows else "",
        " How: %s." % v.note if v.note else "")
