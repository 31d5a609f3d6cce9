"""The README's answer block and results/VERDICTS.md: the same verdict records (lsb.answer) as the
answer table with the forest plot, written between the README's markers (the rest byte for byte)
and, with every claim's section, into VERDICTS.md."""
import os
import textwrap

from lsb.answer import answer_table, claim_sections, lead_text, sources_line
from lsb.forest import PAPER_BAND, forest_rows
from lsb.packets import tiles_line
from lsb.what_if import ANCHOR, check_line, what_if_lines, what_if_section

BEGIN, END = "<!-- reproduction:begin -->", "<!-- reproduction:end -->"
FOREST = "forest.png"


def relative(path, folder):
    return os.path.relpath(path, folder).replace(os.sep, "/")


def reproduction_block(an, readme_dir, verdicts_path):
    """The README's block: the answer in a sentence, where the verdicts come from, the answer table
    linking each claim to its section of VERDICTS.md, and the forest plot drawn beside VERDICTS.md."""
    link = relative(verdicts_path, readme_dir)
    lead = lead_text(an) + (" Claim by claim, generated from the committed runs (a claim on time holds or fails "
                            "only by paired intervals, corrected for the rows it is judged over):")
    lines = [textwrap.fill(lead, 100, break_on_hyphens=False), "",
             sources_line(an, readme_dir), "", answer_table(an, link)]
    if os.path.exists(os.path.join(os.path.dirname(verdicts_path), FOREST)):
        lines.append("![T_ntree/T_LS per scene and batch kind, with the paper's values](%s)"
                     % relative(os.path.join(os.path.dirname(verdicts_path), FOREST), readme_dir))
    skeptic = what_if_lines(an, getattr(an, "what_if_files", []))
    measured = check_line(getattr(an, "what_if_check", None), readme_dir)
    tiles = tiles_line(getattr(an, "tiles", None), readme_dir)
    if skeptic:
        lines += ["", "Were our leaves or our walk faster? The cost model's estimates over the five scenes%s"
                  % (", then a" if measured else ""),
                  "%s([the skeptic's question](%s#%s)):" % ("measurement " if measured else "", link, ANCHOR), ""]
        lines += [textwrap.fill(line, 100, initial_indent="- ", subsequent_indent="  ", break_on_hyphens=False)
                  for line in skeptic + ([measured] if measured else []) + ([tiles] if tiles else [])]
    return "\n".join(lines)


def write_verdicts(an, path, plots):
    """VERDICTS.md at `path`, with forest.png beside it: the answer table, the plot, every claim."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    md = ["# What holds of the paper's claims\n",
          "Written by `scripts/report` from the committed runs below; not edited by hand. A claim on time holds or "
          "does not hold only where paired intervals exclude the other side, corrected for the number of rows it is "
          "judged over (HARNESS.md, \"Verdicts\"); lean is our default N-tree, faithful `leaf=10,dense=1`.\n",
          sources_line(an, folder) + "\n", answer_table(an)]
    rows = forest_rows(an)
    if rows:
        plots.plot_forest(rows, os.path.join(folder, FOREST), PAPER_BAND)
        md.append("![T_ntree/T_LS per scene and batch kind](%s)\n" % FOREST)
    md += ["## The paper's claims\n"] + claim_sections(an, folder)
    md += what_if_section(an, getattr(an, "what_if_files", []), folder)
    measured = check_line(getattr(an, "what_if_check", None), folder)
    if measured:
        md.append(measured + "\n")
    tiles = tiles_line(getattr(an, "tiles", None), folder)
    if tiles:
        md.append(tiles + "\n")
    with open(path, "w") as f:
        f.write("\n".join(md))
    return path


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

