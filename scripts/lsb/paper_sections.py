"""The report's sections on the paper: its Table 1 and Table 2 beside ours, the equal-resolution
comparison, the best-parameter search and its future work. Each section is f(an, out) -> Markdown
lines (an: lsb.analysis.Analysis, out: lsb.sections.ReportDir); the *_markdown parts draw nothing."""
from lsb.analysis import gain_cells
from lsb.groups import VARIANTS, nd_of
from lsb.paper import EQUAL_RESOLUTION, NAME, paper_table1
from lsb.results import params_dict, view_order
from lsb.tables import dash, fmt_ft, fmt_fraction, fmt_mb, fmt_nd, fmt_ratio, fmt_s, ms, names_list, table


def table1_section(an, out):
    md = table1_markdown(an)
    if any(v is not None for e in an.t1 for o in e.ours.values() for v in list(o.ratio.values()) + [o.mem_ratio]):
        out.plots.plot_table1(an.t1, out.path("paper_table1.png"))
        md.append("![paper table 1](paper_table1.png)\n")
    else:
        md.append("(no figure: these results hold none of the paper's Table 1 rows; run harness/plans/paper-table1.csv)\n")
    return md


def table1_markdown(an):
    md = ["## The paper's Table 1 and ours\n",
          "Time per frame in seconds (ours: 512x512 as the plan records it, averaged over the views; the paper's: "
          "its machine) and the ratios T_X / T_LS (> 1 when the line space is faster) at the paper's parameters, "
          "for our lean N-tree and line space (our default) and the paper-faithful ones (`leaf=10,dense=1`); the "
          "grid, octree and Embree are the same in both rows. Memory in MB (10^6 bytes) of the structure alone.\n"]
    rows = []
    for e in an.t1:
        p = e.paper
        params = p.params
        nd = params_dict(params["ntree"])
        rows.append([e.scene, "paper (grid %s³, octree d %s, N %s, d %s)" % (
                         params_dict(params["grid"]).get("res"), params_dict(params["octree"]).get("depth"), nd.get("N"),
                         nd.get("d")),
                     fmt_ratio(p.ratio["ntree"]), fmt_ratio(p.ratio["grid"]), fmt_ratio(p.ratio["octree"]),
                     fmt_ratio(p.mem_ratio), fmt_s(p.time["linespace"]), fmt_s(p.time["ntree"]),
                     fmt_s(p.time["grid"]), fmt_s(p.time["octree"]), "-", fmt_mb(p.mem["linespace"]),
                     fmt_mb(p.mem["ntree"])])
        for v in VARIANTS:
            o = e.ours[v]
            t = o.time
            if v != "lean" and not (o.runs["ntree"] or o.runs["linespace"]):
                continue
            rows.append(["", "ours, %s%s" % (v, " [%s]" % e.group.source.name if e.group and
                                               e.group.name != e.scene else ""),
                         fmt_ratio(o.ratio["ntree"]), fmt_ratio(o.ratio["grid"]), fmt_ratio(o.ratio["octree"]),
                         fmt_ratio(o.mem_ratio), fmt_ft(t["linespace"]), fmt_ft(t["ntree"]), fmt_ft(t["grid"]),
                         fmt_ft(t["octree"]), fmt_ft(e.embree), fmt_mb(o.mem["linespace"]), fmt_mb(o.mem["ntree"])])
    md.append(table(["scene", "", "T_ntree/T_LS", "T_grid/T_LS", "T_octree/T_LS", "memory LS/N-tree", "LS s", "N-tree s",
                     "grid s", "octree s", "Embree s", "LS MB", "N-tree MB"], rows))
    return md


def equal_resolution_section(an, out):
    md = ["## Equal resolution (512 cells per axis)\n"]
    if not an.eqres:
        return md + ["(not in these results: run harness/plans/paper-table1.csv)\n"]
    keys = [k for *_, k in EQUAL_RESOLUTION]
    md.append("Section 4: the grid at 512³, the octree at depth 9 and the N-tree and line space at N 8, d 3 resolve "
              "the scene alike; the paper finds the N-tree \"way better\" in size and time. Time per frame on one view "
              "(s), memory (MB).\n")
    rows = []
    for e in an.eqres:
        timed = {k: t for k, t in e.time.items() if t is not None}
        fastest = min(timed, key=lambda k: timed[k].seconds) if timed else None
        rows.append([e.scene, e.view] + [fmt_ft(e.time[k]) for k in keys] + [fmt_mb(e.mem[k]) for k in keys]
                    + [fastest or "-"])
    md.append(table(["scene", "view"] + ["%s s" % k for k in keys] + ["%s MB" % k for k in keys] + ["fastest"], rows))
    return md


def search_params(run):
    p = params_dict(run.params)
    if run.structure == "grid":
        return "res=%s" % p.get("res", "0")
    if run.structure == "octree":
        return "depth=%s" % p.get("depth", "?")
    return fmt_nd(nd_of(run))


def search_section(an, out):
    md = ["## Best parameters (search)\n"]
    if not an.search:
        return md + ["(not in these results: run harness/plans/paper-table1.csv)\n"]
    md.append("Per scene and structure (the lean N-tree and line space), the parameters with the lowest time per frame "
              "on view %s among those measured, against the paper's choice (Table 1). \"within noise\": the paper's "
              "choice is not slower beyond noise.\n" % names_list(sorted({s.view for s in an.search}, key=view_order)))
    rows = []
    for s in an.search:
        prow = paper_table1(an.paper).get(s.scene, {})
        for st, e in s.structures.items():
            paper_params = prow[st]["params"] if st in prow else "-"
            match = e.match or "-"
            if match == "no":
                match += " (paper's choice %.0f %% slower)" % (100 * (e.paper_ratio.value - 1))
            rows.append([s.scene, NAME[st], " ".join(search_params(r) for r, _ in e.ranked),
                         search_params(e.best) + (" (runner-up within noise)" if e.runner_up_noise else ""),
                         fmt_ft(e.best_time), paper_params, fmt_ft(e.paper_time), match])
    md.append(table(["scene", "structure", "measured (fastest first)", "best", "best s", "paper's", "paper's s",
                     "matches the paper"], rows))
    t2best = an.t2.best
    if t2best:
        md.append("Table 2's rows (Bunny%s), best (N, d) over the views: %s.\n" % (
            " [%s]" % an.t2.group.source.name if an.t2.group.name != "bunny" else "",
            "; ".join("%s %s %s (%s s)" % (v, NAME[st], fmt_nd(nd_of(e.best)), fmt_s(e.best_time.seconds))
                      for (v, st), e in t2best.items())))
    return md


def table2_section(an, out):
    t2 = an.t2
    md = table2_markdown(an)
    if any(e.ours[v].ratio is not None or e.ours[v].ls_mb is not None for e in t2.rows for v in VARIANTS):
        out.plots.plot_table2(t2, out.path("paper_table2.png"))
        md.append("![paper table 2](paper_table2.png)\n")
    else:
        md.append("(no figure: these results hold none of the paper's Table 2 rows; run harness/plans/paper-table2.csv)\n")

    # The gain heat map: the group with the most (N, d) pairs.
    best = max(an.groups, key=lambda g: sum(len(gain_cells(g, v)) for v in VARIANTS), default=None)
    if best is not None and max(len(gain_cells(best, v)) for v in VARIANTS) >= 2:
        paper_cells = {(e.N, e.d): e.paper.ratio for e in t2.rows}
        out.plots.plot_gain_heatmap(best.name, [(v, gain_cells(best, v)) for v in VARIANTS], paper_cells,
                                    out.path("table2_gain.png"))
        md.append("## Line-space gain over the N-tree by (N, d)\n\n![gain](table2_gain.png)\n")
    return md


def table2_markdown(an):
    t2 = an.t2
    md = ["## The paper's Table 2 and ours (Bunny)\n",
          "Per (N, d): inner nodes (ours from the `shape` column; the paper's implied by its memory, (LS MB - N-tree "
          "MB) x 10^6 x 8 / (15 N^4), as scripts/paper-tree), T_ntree / T_LS (time per frame, > 1 when the line "
          "space is faster) and memory (MB), for the lean and the paper-faithful tree side by side.%s\n"
          % (" From `%s`." % t2.group.source.path if t2.group else "")]
    rows = []
    for e in t2.rows:
        p, lean, faithful = e.paper, e.ours["lean"], e.ours["faithful"]
        rows.append(["%d, %d" % (e.N, e.d), "%.0f" % p.inner, lean.inner if lean.inner is not None else "-",
                     faithful.inner if faithful.inner is not None else "-", fmt_ratio(p.ratio),
                     fmt_ratio(lean.ratio), fmt_ratio(faithful.ratio), fmt_mb(p.ntree_mb),
                     fmt_mb(lean.ntree_mb), fmt_mb(faithful.ntree_mb), fmt_mb(p.ls_mb), fmt_mb(lean.ls_mb),
                     fmt_mb(faithful.ls_mb)])
    md.append(table(["N, d", "inner nodes: paper", "lean", "faithful", "T_ntree/T_LS: paper", "lean", "faithful",
                     "N-tree MB: paper", "lean", "faithful", "LS MB: paper", "lean", "faithful"], rows))
    return md


def future_work_section(an, out):
    md = ["## The paper's future work\n"]
    md += approx_markdown(an)
    timed = [e for e in an.approx if e.exact is not None and e.occlusions is not None]
    if timed:
        out.plots.plot_approx_error_speed(timed, out.path("approx_error_speed.png"))
        md.append("![approximate shadows: error against speed-up](approx_error_speed.png)\n")
    elif an.approx:
        md.append("(no figure: no approximate row has its exact line space timed on the same batch)\n")
    return md + update_markdown(an)


def subsection(heading, missing, intro, header, rows):
    """A future-work subsection: its heading, then its intro and table; `missing` without rows."""
    if not rows:
        return [heading, missing]
    return [heading, intro, table(header, rows)]


def approx_markdown(an):
    return subsection(
        "### Approximate shadows\n", "(not in these results: sweep `linespace:...,approx=A` on shadow or ao batches)\n",
        "Per scene, approximate line space (`approx=A`) and any-hit batch, over its views: false occlusions and "
        "false visibilities against Embree in %% of the traced rays (rays - untraceable), and the speed-up, "
        "the time on the batch (traced rays / `%s`) of the exact line space with the same parameters, and of "
        "Embree, over the approximation's (> 1 when the approximation is faster; over the views both have). "
        "\"—\": no such row.\n" % an.rate_column,
        ["scene", "structure", "batch", "traced rays", "false occlusions", "false visibilities",
         "speed-up over the exact line space", "speed-up over Embree"],
        [[e.group.name, e.run.label, e.batch, "%.0f" % e.traced, dash(e.occlusions, "%.2f %%"),
          dash(e.visibilities, "%.2f %%"), dash(e.exact), dash(e.embree)] for e in an.approx])


def update_markdown(an):
    sources = names_list(["`%s` (commit %s)" % (src.path, ", ".join(c[:12] for c in src.commits()) or "unknown")
                          for src in an.update_sources])
    return subsection(
        "### Counting line space updated in place\n",
        "(no update CSVs: `lsbench update --csv FILE`, then `scripts/report ... --update FILE`)\n",
        "From %s. Per scene, structure and moved fraction (`lsbench update`; `embree:refit=1` is Embree's refit): "
        "medians over the steps of the update in place, of a rebuild of the same structure and of Embree's "
        "rebuild (ms), and the update of the first step alone (it grows the capacity); mismatches against "
        "Embree and rays answered otherwise than the rebuild, summed over the steps; memory after the last step "
        "(MiB, 2^20 bytes); the throughput of the updated structure over the rebuilt one after the last step "
        "(geometric mean over the batches).\n" % sources,
        ["scene", "structure", "moved", "moved prims", "steps", "update ms", "first step ms", "rebuild ms",
         "rebuild/update", "Embree rebuild ms", "Embree rebuild/update", "mismatches", "rebuild differences",
         "memory MiB", "rebuilt MiB", "throughput updated/rebuilt", "after step"],
        [[e.run.name, e.run.label, fmt_fraction(e.run.fraction) + ("" if e.run.motion == "band" else ", " + e.run.motion),
          e.run.moved, e.steps, ms(e.update), ms(e.first),
          ms(e.rebuild), dash(e.rebuild_ratio), ms(e.embree), dash(e.embree_ratio), dash(e.mismatches, "%d"),
          dash(e.differences, "%d"), dash(e.memory_mib), dash(e.rebuilt_mib), dash(e.throughput), dash(e.after, "%d")]
         for e in an.updates])
