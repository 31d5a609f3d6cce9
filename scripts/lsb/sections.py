"""The report, report.md, one function per section: f(an, out) -> Markdown lines, drawing its
figure through out.plots (lsb.figures, handed in by the CLI once matplotlib is found). The
sections on the paper are in lsb.paper_sections."""
import os
from collections import defaultdict
from dataclasses import dataclass

from lsb.explain import explain_section
from lsb.paper_sections import (equal_resolution_section, future_work_section, search_section, table1_section,
                                table2_section)
from lsb.answer import answer_table, claim_sections
from lsb.forest import PAPER_BAND, forest_rows
from lsb.results import kind_of, label_of, number, ratio
from lsb.packets import has_packets, packet_tables
from lsb.skips import has_expansion, skip_tables
from lsb.tables import fmt, fmt_ft, fmt_mb, fmt_ratio, names_list, table

KINDS = ("primary", "bounce", "shadow", "frame")
# The incoherent kinds: a column of the kind tables only where the results have such batches.
INCOHERENT_KINDS = ("diffuse", "ao", "random")
COUNTERS = ("node_visits_per_ray", "prim_tests_per_ray", "ls_lookups_per_ray", "ls_skips_per_ray")


@dataclass
class ReportDir:
    """Where report.md and its figures go, and what draws the figures (the lsb.figures module)."""
    folder: str
    plots: object

    def path(self, name):
        return os.path.join(self.folder, name)


def kinds_of(groups):
    """The kinds of the tables: primary, bounce, shadow, the incoherent kinds the results have,
    frame."""
    present = {kind_of(batch) for g in groups for s in g.runs.values() for batch, _ in s.batches}
    return KINDS[:3] + tuple(k for k in INCOHERENT_KINDS if k in present) + KINDS[3:]


def has_coherence(groups):
    return any(s.batch_coherence for g in groups for s in g.runs.values())


def coherence_of(per, kind):
    """A kind's coherence on one scene: ray-weighted over its batches (the same for every structure)."""
    seen = {}
    for s in per.values():
        for b, c in s.batch_coherence.items():
            if kind_of(b[0]) == kind:
                seen.setdefault(b, (s.batch_traced.get(b, 0.0), c))
    rays = sum(n for n, _ in seen.values())
    return sum(n * c for n, c in seen.values()) / rays if rays > 0 else None


def all_rows(an):
    return [r for s in an.sources for r in s.rows]


def source_paragraph(an):
    """The folders, row counts by status, commits, CPUs, threads and dates of the results."""
    rows = all_rows(an)
    status = defaultdict(int)
    for r in rows:
        status[r["status"]] += 1

    def meta(column):
        return ", ".join(sorted({r[column] for r in rows if r.get(column)})) or "-"

    dates = sorted(r["date"] for r in rows if r.get("date"))
    return ("Source: %s: %d rows (%s). Commit %s; CPU %s; threads %s; measured %s.\n"
            % (names_list(["`%s`" % s.path for s in an.sources]), len(rows),
               ", ".join("%d %s" % (n, s) for s, n in sorted(status.items())), meta("git_sha"), meta("cpu"),
               meta("threads"), (dates[0] + " .. " + dates[-1]) if dates else "-"))


def answer_section(an, out):
    """The report opens with the answer: the claims' table from its own rows, then the forest plot."""
    md = ["# lsbench report\n", answer_table(an)]
    rows = forest_rows(an)
    if rows:
        out.plots.plot_forest(rows, out.path("forest.png"), PAPER_BAND)
        md.append("![T_ntree/T_LS per scene and batch kind](forest.png)\n")
    return md


def heading_section(an, out):
    fell_back = sum(1 for r in all_rows(an) if r["status"] == "ok" and number(r.get(an.rate_column)) is None
                    and number(r.get("mrays_per_s")) is not None)
    return ["## These results\n", source_paragraph(an),
            "Rates are each row's `%s` (`--rate %s`) over the repetitions of Google Benchmark's rate (real time, the "
            "shared trace loop, counters off)%s. A kind (bounce, frame) sums rays and times of its batches. The time "
            "per frame of a structure is, per view, the sum over its batches of traced rays / rate, averaged over "
            "the views; its spread runs from every batch at its max rate to every batch at its min rate. A ratio of "
            "rows timed in the same rounds (`timing_group`) is the median of the per-round ratios with its 95 %% "
            "interval in brackets (HARNESS.md, \"Paired ratios\"; 6 rounds at least); other ratios carry the old "
            "interval from the rows' extremes. A ratio whose interval holds 1.0 is marked *within noise*%s. Memory is the structure's own report; peak "
            "RSS is the process's (scene and rays included). Counters come from a separate counting pass and are "
            "per traced ray.\n"
            % (an.rate_column, an.rate, "; %d rows without it use mrays_per_s, the mean" % fell_back if fell_back else "",
               "" if an.has_spread else " (these results have no min/max rates: no noise marking)")]


def not_ok_section(an, out):
    bad = [r for r in all_rows(an) if r["status"] != "ok"]
    if not bad:
        return []
    return ["## Rows that are not ok\n",
            table(["scene", "structure", "batch", "view", "status", "mismatches"],
                  [[r["scene"], label_of(r["structure"], r["params"]), r["batch"], r["view"], r["status"],
                    r["mismatches"] or "-"] for r in bad])]


def reproduction_section(an, out):
    return ["## The paper's claims, one by one\n"] + claim_sections(an, out.folder)


def throughput_section(an, out):
    kinds = kinds_of(an.groups)
    md = ["## Throughput (Mrays/s)\n"]
    for g in an.groups:
        md.append("### %s\n" % g.name)
        md.append(table(["structure"] + list(kinds), [[s.label] + [fmt(s.mrays(k)) for k in kinds]
                                                      for s in g.runs.values()]))
    if an.groups:
        out.plots.plot_throughput(an.groups, out.path("throughput.png"), kinds)
        md.append("![throughput](throughput.png)\n")
    return md


def frame_time_section(an, out):
    md = ["## Time per frame (s)\n",
          "Per view the sum of the batches' times, averaged over the views the structure has complete; in "
          "brackets every batch at its max rate .. at its min rate.\n"]
    for g in an.groups:
        md.append("### %s\n" % g.name)
        md.append(table(["structure", "views", "time per frame s", "memory MB", "inner nodes"],
                        [[s.label, ",".join(g.complete_views(s)) or "-", fmt_ft(g.frame(s), True), fmt_mb(s.memory_mb),
                          s.shape.get("inner nodes", "-")] for s in g.runs.values()]))
    if any(g.frame(s) for g in an.groups for s in g.runs.values()):
        out.plots.plot_frame_times(an.groups, out.path("frame_time.png"))
        md.append("![time per frame](frame_time.png)\n")
    return md


def coherence_section(an, out):
    if not has_coherence(an.groups):
        return []
    kinds = [k for k in kinds_of(an.groups) if k != "frame"]
    out.plots.plot_coherence(an.groups, out.path("coherence.png"))
    return ["## Throughput against coherence\n",
            "Each point is one batch of one structure: its throughput (log scale) against the batch's "
            "coherence, computed from the rays alone (HARNESS.md: 1 for rays from one point in one "
            "direction, about 0 for random rays). The coherence per kind, ray-weighted over its batches:\n",
            table(["scene"] + kinds, [[g.name] + [fmt(coherence_of(g.runs, k), 2) for k in kinds] for g in an.groups]),
            "![coherence](coherence.png)\n"]


def line_space_section(an, out):
    kinds = kinds_of(an.groups)
    rows = []
    for g in an.groups:
        emb = g.runs.get("embree")
        for s in g.runs.values():
            if s.structure != "linespace":
                continue
            nt = g.runs.get(label_of("ntree", s.params))
            rows.append([g.name, s.label, fmt_ratio(g.pair(nt, s)), fmt_ratio(g.pair(emb, s))]
                        + [fmt(ratio(s.mrays(k), nt and nt.mrays(k)), 2) for k in kinds]
                        + [fmt(ratio(s.mrays(k), emb and emb.mrays(k)), 2) for k in kinds])
    md = ["## Line space against the N-tree (same N, d) and Embree\n"]
    if not rows:
        return md + ["No line-space rows.\n"]
    return md + ["Time per frame T_ntree / T_LS and T_embree / T_LS, then throughput ratios LS / X per kind "
                 "(all > 1 when the line space is faster).\n",
                 table(["scene", "line space", "T_ntree/T_LS", "T_embree/T_LS"] + ["/ntree %s" % k for k in kinds]
                       + ["/embree %s" % k for k in kinds], rows)]


def skips_section(an, out):
    """Which empty-space skip pays where: only where the results hold a cell-expansion row."""
    rows = all_rows(an)
    if not has_expansion(rows):
        return []
    return ["## Which empty-space skip pays where\n",
            "Cell expansion (`expand=1`), the paper's line space and the shaft table, alone and together, over "
            "the plain N-tree of the same parameters: paired per-round ratios of the frame (every batch's "
            "seconds summed) and of every batch, median [95 % interval], 1 thread (`scripts/skip-table`).\n"] + \
        skip_tables(rows, heading="###")


def packets_section(an, out):
    """Packet traversal: only where the results hold a packet=8 row."""
    rows = all_rows(an)
    if not has_packets(rows):
        return []
    return ["## Packet traversal\n",
            "The N-tree-family structures in packets of 8 rays (`packet=8`) over their single-ray walks and over "
            "Embree's single-ray and packet8 modes: paired per-round ratios, median [95 % interval], 1 thread "
            "(`scripts/packet-table`).\n"] + packet_tables(rows, heading="###")


def rounds_section(an, out):
    """Per results folder, scene and view: the timing groups, the rounds they ran and the widest
    paired interval their rows reached (`ci_halfwidth`)."""
    per = defaultdict(list)
    for src in an.sources:
        for r in src.rows:
            if r["status"] == "ok" and r.get("timing_group"):
                per[(src.name, r["scene"], r.get("view", ""))].append(r)
    md = ["## Paired rounds\n"]
    if not per:
        return md + ["No rows with rounds to pair (results from before `round_mrays_per_s`): ratios carry the old "
                     "extremes interval, and the verdicts on time are not decided.\n"]
    rows = []
    for (name, scene, view), rs in per.items():
        rounds = sorted({int(r["repetitions"]) for r in rs if r.get("repetitions")})
        widths = [number(r.get("ci_halfwidth")) for r in rs if number(r.get("ci_halfwidth")) is not None]
        rows.append([name, scene, view, str(len({r["timing_group"] for r in rs})),
                     "-".join(map(str, (rounds[0], rounds[-1]) if len(rounds) > 1 else rounds)) or "-",
                     "±%.1f %%" % (100 * max(widths)) if widths else "-",
                     "±%.1f %%" % (100 * sorted(widths)[len(widths) // 2]) if widths else "-"])
    return md + ["Rows timed in the same rounds (`timing_group`) pair round by round. The rounds each group ran and "
                 "the widest and median half-width of its rows' 95 % paired frame intervals (`ci_halfwidth`, against "
                 "the rows `--ci-pairs` pairs them with) when timing stopped.\n",
                 table(["results", "scene", "view", "timing groups", "rounds", "widest ±", "median ±"], rows)]


def memory_section(an, out):
    md = ["## Memory and build time\n",
          table(["scene", "structure", "memory MB", "build s", "peak RSS MB"],
                [[g.name, s.label, fmt(s.memory_mb, 1), fmt(s.build_s), fmt(s.peak_mb, 0)]
                 for g in an.groups for s in g.runs.values()])]
    if an.groups:
        out.plots.plot_memory(an.groups, out.path("memory.png"))
        md.append("![memory](memory.png)\n")
    return md


def counters_section(an, out):
    return ["## Cost counters per traced ray (frame)\n",
            table(["scene", "structure", "node visits", "prim tests", "ls lookups", "ls skips"],
                  [[g.name, s.label] + [fmt(s.counter("frame", c), 2) for c in COUNTERS]
                   for g in an.groups for s in g.runs.values()])]


SECTIONS = (answer_section, heading_section, not_ok_section, reproduction_section, rounds_section, throughput_section,
            frame_time_section, coherence_section, line_space_section, skips_section, packets_section,
            memory_section, counters_section,
            explain_section, table1_section,
            equal_resolution_section, search_section, table2_section, future_work_section)


def write_report(an, out):
    """Writes out.folder/report.md, section by section, and the figures; returns its path."""
    md = []
    for section in SECTIONS:
        md.extend(section(an, out))
    path = out.path("report.md")
    with open(path, "w") as f:
        f.write("\n".join(md))
    return path
