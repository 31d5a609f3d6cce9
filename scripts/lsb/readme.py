"""The README's reproduction block: the verdicts (lsb.verdicts) with the folders, update CSVs
and commits they come from, written between the markers of a README, the rest byte for byte."""
import os

from lsb.explain import explain_sources, gain_summary
from lsb.results import view_order
from lsb.tables import names_list
from lsb.verdicts import future_verdicts, verdict_line, verdicts

BEGIN, END = "<!-- reproduction:begin -->", "<!-- reproduction:end -->"
FUTURE_WORK = "The paper's future work (measured; the paper gives no figures to hold them against):"


def sources_line(an, relative_to=None):
    def where(src):
        path = src.folder if os.path.basename(src.path) == "results.csv" else os.path.abspath(src.path)
        path = os.path.relpath(path, relative_to if relative_to is not None else os.getcwd())
        path = path.replace(os.sep, "/")
        return "`%s%s`" % (path, "/" if os.path.basename(src.path) == "results.csv" else "")

    def parts(sources):
        return ["%s (commit %s)" % (where(s), ", ".join(c[:12] for c in s.commits()) or "unknown") for s in sources]

    views = sorted({v for g in an.groups for v in g.views()}, key=view_order)
    updates = " Updates in place from %s." % names_list(parts(an.update_sources)) if an.update_sources else ""
    return ("From %s; time per frame at the %s rate over the repetitions, %s; ratios are medians of paired "
            "per-round ratios with their 95 %% intervals in brackets where the rows were timed in the same rounds "
            "(HARNESS.md, \"Paired ratios\"); lean = our default N-tree, faithful = `leaf=10,dense=1`.%s"
            % (names_list(parts(an.sources)), an.rate, ("averaged over views %s" % names_list(views)) if len(views) > 1
               else "on view %s" % (views[0] if views else "-"), updates))


GAIN = ("Where the paper's gain went, from %s: `lsbench explain` prices each 1-thread row by its counts and unit "
        "costs calibrated on generated workloads, none of these rows (report, \"Where the paper's gain went\"):")


def reproduction_block(an, relative_to=None):
    gain = gain_summary(an)
    where = explain_sources(an, relative_to if relative_to is not None else os.getcwd())
    return "\n".join([sources_line(an, relative_to), ""] + [verdict_line(v) for v in verdicts(an)]
                     + (["", GAIN % where, ""] + gain if gain else [])
                     + ["", FUTURE_WORK, ""] + [verdict_line(v) for v in future_verdicts(an)])


def replace_readme(path, block):
    """Replaces the text between the markers of a README by `block`; everything else byte for byte.
    Returns an error message (or None)."""
    with open(path, "rb") as f:
        data = f.read()
    begin, end = BEGIN.encode(), END.encode()
    if data.count(begin) != 1 or data.count(end) != 1:
        return "%s lacks the markers %s and %s (once each)" % (path, BEGIN, END)
    start = data.index(begin) + len(begin)
    stop = data.index(end)
    if stop < start:
        return "%s has %s before %s" % (path, END, BEGIN)
    newline = b"\r\n" if data[start:start + 2] == b"\r\n" else b"\n"  # as the line of the begin marker ends
    text = block.replace("\n", newline.decode()).encode()
    with open(path, "wb") as f:
        f.write(data[:start] + newline + text + newline + data[stop:])
    return None


def check_readme(path):
    if not os.path.exists(path):
        return "%s does not exist" % path
    with open(path, "rb") as f:
        data = f.read()
    if data.count(BEGIN.encode()) != 1 or data.count(END.encode()) != 1:
        return "%s lacks the markers %s and %s (once each)" % (path, BEGIN, END)
    if data.index(END.encode()) < data.index(BEGIN.encode()):
        return "%s has %s before %s" % (path, END, BEGIN)
    return None

