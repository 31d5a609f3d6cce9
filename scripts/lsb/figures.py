"""The report's figures, one function per PNG; the only module that imports matplotlib (the CLI,
scripts/report, finds one first). scene_panels and finish are the set-up every figure shares."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402

from lsb.groups import VARIANTS  # noqa: E402
from lsb.paper import NAME  # noqa: E402
from lsb.results import TimeRatio, ratio  # noqa: E402

DPI = 110
MARKERS = "os^Dv<>PX*"
SERIES = (("paper", "tab:orange"), ("ours lean", "tab:blue"), ("ours faithful", "tab:green"))


def grid_of(n):
    """(rows, columns) of n panels, at most three a row."""
    cols = min(3, n)
    return (n + cols - 1) // cols, cols


def series_style(i):
    """(marker, colour) of a figure's i-th series: no two of the first 100 alike (the colour
    cycle and the markers both have 10, so the colour shifts by one every 10 series)."""
    return MARKERS[i % 10], "C%d" % ((i + i // 10) % 10)


def legend_below(ax, entries, y, fontsize):
    """The legend under a panel; in two columns and at most 6 points past 9 entries, so that long
    structure names stay within the panel's width instead of running into the next legend."""
    ax.legend(fontsize=min(fontsize, 6) if entries > 9 else fontsize, loc="upper center", bbox_to_anchor=(0.5, y),
              ncol=2 if entries > 9 else 3, frameon=False)


def finish(fig, path, title, tight=True):
    """Titles the figure, saves it to `path` (laid out tight, or cropped tight) and closes it."""
    fig.suptitle(title)
    if tight:
        fig.tight_layout()
        fig.savefig(path, dpi=DPI)
    else:
        fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


def scene_panels(path, title, groups, width, height):
    """Yields (axes, group) per scene on a grid of panels width x height inches; once the caller
    has drawn them all, blanks the spare panels and saves the figure (finish)."""
    rows, cols = grid_of(len(groups))
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    yield from zip(axes.flat, groups)
    for ax in list(axes.flat)[len(groups):]:
        ax.axis("off")
    finish(fig, path, title)


def plot_throughput(groups, path, kinds):
    title = "Throughput per structure and batch kind (higher is better)"
    for ax, g in scene_panels(path, title, groups, 5.5, 5):
        labels = list(g.runs)
        width = 0.8 / max(1, len(labels))
        for i, label in enumerate(labels):
            values = [g.runs[label].mrays(k) or 0 for k in kinds]
            ax.bar([x + i * width for x in range(len(kinds))], values, width, label=label,
                   color=series_style(i)[1], hatch="//" if i >= 10 else None)
        ax.set_xticks([x + 0.4 - width / 2 for x in range(len(kinds))], kinds)
        ax.set_yscale("log")
        ax.set_ylabel("Mrays/s")
        ax.set_title(g.name)
        legend_below(ax, len(labels), -0.08, 6)


def plot_frame_times(groups, path):
    """Time per frame per structure, with the spread of the repetitions as whiskers."""
    height = max(4.0, 0.22 * max(len(g.runs) for g in groups) + 1.5)
    title = "Time per frame (lower is better; whiskers: every batch at its max .. min rate)"
    for ax, g in scene_panels(path, title, groups, 6, height):
        timed = [(label, g.frame(s), g.complete_views(s)) for label, s in g.runs.items()]
        timed = [(label, t, v) for label, t, v in timed if t is not None]
        ys = list(range(len(timed)))
        ax.barh(ys, [t.seconds for _, t, _ in timed], color=["tab:green" if l.startswith("linespace") else "tab:blue"
                                                             for l, _, _ in timed])
        spread = [(t.seconds - t.fastest, t.slowest - t.seconds) if t.has_spread else (0, 0) for _, t, _ in timed]
        if timed and any(a or b for a, b in spread):
            ax.errorbar([t.seconds for _, t, _ in timed], ys, xerr=list(zip(*spread)), fmt="none", ecolor="black",
                        linewidth=0.8, capsize=2)
        ax.set_yticks(ys, ["%s (v %s)" % (l, ",".join(v)) for l, _, v in timed], fontsize=6)
        ax.invert_yaxis()
        ax.set_xscale("log")
        ax.set_xlabel("seconds per frame")
        ax.set_title(g.name)


def plot_coherence(groups, path):
    """Throughput against coherence: one scatter per scene, one series per structure, one point
    per timed batch that has a coherence."""
    title = "Throughput against coherence (each point one batch; higher is better)"
    for ax, g in scene_panels(path, title, groups, 5.5, 5):
        for i, (label, s) in enumerate(g.runs.items()):
            points = [(s.batch_coherence[b], s.batch_rate[b]) for b in s.batch_rate if b in s.batch_coherence]
            if points:
                marker, colour = series_style(i)
                ax.scatter([x for x, _ in points], [y for _, y in points], s=20, alpha=0.8, label=label,
                           marker=marker, color=colour)
        ax.set_yscale("log")
        ax.set_xlim(-0.02, 1.02)
        ax.set_xlabel("coherence of the batch")
        ax.set_ylabel("Mrays/s")
        ax.set_title(g.name)
        ax.grid(True, which="both", linewidth=0.3, alpha=0.5)
        legend_below(ax, len(g.runs), -0.12, 7)


def plot_memory(groups, path):
    for ax, g in scene_panels(path, "Memory of each structure", groups, 5.5, 4):
        labels = list(g.runs)
        ax.bar(range(len(labels)), [max(g.runs[l].memory_mb or 0, 1e-3) for l in labels], color="tab:purple")
        ax.set_xticks(range(len(labels)), labels, rotation=35, ha="right", fontsize=6)
        ax.set_yscale("log")
        ax.set_ylabel("MB (structure only)")
        ax.set_title(g.name)


def ratio_bars(ax, names, series, title, ylabel):
    """Grouped bars of ratios; `series` is [(label, colour, values)], a value a number, a TimeRatio
    (hatched grey where within noise, whiskers for its interval) or None (n/a)."""
    width = 0.8 / len(series)
    noise_seen = False
    for i, (label, colour, values) in enumerate(series):
        xs = [x - 0.4 + width * (i + 0.5) for x in range(len(names))]
        heights = [(v.value if isinstance(v, TimeRatio) else v) if v is not None else math.nan for v in values]
        bars = ax.bar(xs, heights, width, label=label, color=colour)
        for bar, v, x in zip(bars, values, xs):
            if v is None:
                ax.text(x, 0.02, "n/a", ha="center", va="bottom", fontsize=6, rotation=90,
                        transform=ax.get_xaxis_transform())
            elif isinstance(v, TimeRatio):
                if v.within_noise:
                    noise_seen = True
                    bar.set_facecolor("lightgrey")
                    bar.set_edgecolor(colour)
                    bar.set_hatch("///")
                if v.low is not None:
                    ax.errorbar([x], [v.value], yerr=[[v.value - v.low], [v.high - v.value]], fmt="none",
                                ecolor="black", linewidth=0.7, capsize=2)
    ax.axhline(1.0, color="black", linewidth=0.8)
    ax.set_xticks(list(range(len(names))), names, rotation=30, ha="right", fontsize=8)
    ax.set_title(title, fontsize=10)
    ax.set_ylabel(ylabel, fontsize=8)
    handles, labels = ax.get_legend_handles_labels()
    if noise_seen:
        handles.append(Patch(facecolor="lightgrey", edgecolor="grey", hatch="///"))
        labels.append("within noise")
    ax.legend(handles, labels, fontsize=7)


def plot_table1(t1, path):
    names = [e.scene for e in t1]
    fig, axes = plt.subplots(1, 4, figsize=(20, 4.5))
    for ax, other in zip(axes, ("ntree", "grid", "octree")):
        values = [[e.paper.ratio[other] for e in t1]] + [[e.ours[v].ratio[other] for e in t1] for v in VARIANTS]
        ratio_bars(ax, names, [(l, c, vals) for (l, c), vals in zip(SERIES, values)],
                   "line space vs %s: T_%s / T_LS" % (NAME[other], other), "time ratio (> 1: line space faster)")
    values = [[e.paper.mem_ratio for e in t1]] + [[e.ours[v].mem_ratio for e in t1] for v in VARIANTS]
    ratio_bars(axes[3], names, [(l, c, vals) for (l, c), vals in zip(SERIES, values)], "memory line space / N-tree",
               "ratio")
    axes[3].set_yscale("log")
    finish(fig, path, "The paper's Table 1 and ours, as ratios of time per frame (hatched grey: within noise)")


def plot_table2(t2, path):
    rows = t2.rows
    names = ["N=%d,d=%d" % (e.N, e.d) for e in rows]
    fig, axes = plt.subplots(1, 2, figsize=(15, 4.5))
    values = [[e.paper.ratio for e in rows]] + [[e.ours[v].ratio for e in rows] for v in VARIANTS]
    ratio_bars(axes[0], names, [(l, c, vals) for (l, c), vals in zip(SERIES, values)],
               "line space vs N-tree: T_ntree / T_LS", "time ratio (> 1: line space faster)")
    values = [[e.paper.ls_mb / e.paper.ntree_mb for e in rows]] + \
        [[ratio(e.ours[v].ls_mb, e.ours[v].ntree_mb) for e in rows] for v in VARIANTS]
    ratio_bars(axes[1], names, [(l, c, vals) for (l, c), vals in zip(SERIES, values)], "memory line space / N-tree",
               "ratio")
    axes[1].set_yscale("log")
    finish(fig, path, "The paper's Table 2 (Bunny) and ours (hatched grey: within noise)")


def plot_gain_heatmap(name, panels_in, paper_cells, path):
    """Line-space gain over the N-tree by (N, d): one panel per variant measured and the paper's;
    within-noise cells hatched and marked ≈."""
    panels = [("ours %s (%s)" % (v, name), c) for v, c in panels_in if c] + [("paper (Bunny)", paper_cells)]
    cells_all = [c for _, c in panels]
    ns = sorted({n for c in cells_all for n, _ in c})
    ds = sorted({d for c in cells_all for _, d in c})

    def pct(v):
        return None if v is None else 100 * ((v.value if isinstance(v, TimeRatio) else v) - 1)

    values = [pct(v) for c in cells_all for v in c.values() if v is not None]
    span = max([abs(v) for v in values] + [1.0])
    fig, axes = plt.subplots(1, len(panels), figsize=(1.1 * len(ns) * len(panels) + 2, 0.9 * len(ds) + 1.8),
                             squeeze=False)
    im = None
    for ax, (title, c) in zip(axes.flat, panels):
        grid = [[pct(c.get((n, d))) if c.get((n, d)) is not None else math.nan for n in ns] for d in ds]
        im = ax.imshow(grid, cmap="RdYlGn", vmin=-span, vmax=span, origin="lower")
        ax.set_xticks(range(len(ns)), ["N=%d" % n for n in ns])
        ax.set_yticks(range(len(ds)), ["d=%d" % d for d in ds])
        for yi, d in enumerate(ds):
            for xi, n in enumerate(ns):
                v = c.get((n, d))
                noise = isinstance(v, TimeRatio) and v.within_noise
                if noise:
                    ax.add_patch(Rectangle((xi - 0.5, yi - 0.5), 1, 1, fill=False, hatch="///", edgecolor="grey",
                                           linewidth=0))
                ax.text(xi, yi, "-" if v is None else ("≈" if noise else "") + "%+.0f%%" % pct(v), ha="center",
                        va="center", fontsize=8)
        ax.set_title(title, fontsize=10)
    fig.colorbar(im, ax=list(axes.flat), label="line-space gain over the N-tree, T_ntree/T_LS - 1, %")
    finish(fig, path, "Line-space gain over the N-tree by (N, d) (hatched, ≈: within noise)", tight=False)


def plot_approx_error_speed(entries, path):
    """Approximate shadows: error rate against speed-up over the exact line space, one series per
    scene, each point labelled with its A and batch."""
    fig, ax = plt.subplots(figsize=(7, 5))
    scenes = list(dict.fromkeys(e.group.name for e in entries))
    for i, scene in enumerate(scenes):
        points = [e for e in entries if e.group.name == scene]
        xs = [e.occlusions + e.visibilities for e in points]
        ys = [e.exact.value for e in points]
        ax.scatter(xs, ys, s=30, marker=MARKERS[i % 10], label=scene)
        for e, x, y in zip(points, xs, ys):
            ax.annotate("A=%s %s" % (e.A, e.batch), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.axhline(1.0, color="black", linewidth=0.8)
    ax.margins(0.15)  # room for the labels of the outer points
    ax.set_xlabel("false occlusions + false visibilities, % of the traced rays")
    ax.set_ylabel("speed-up over the exact line space, T_exact / T_approx")
    ax.grid(True, linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=8)
    finish(fig, path, "Approximate shadows: error against speed-up (> 1: the approximation is faster)")



def forest_panel(ax, rows, band, title):
    """One tree's forest: a line per (scene, kind), top to bottom, its 95 % interval as a bar."""
    for y, r in enumerate(rows):
        ratio = r.ratio
        if ratio.decides:
            ax.plot([ratio.low, ratio.high], [y, y], color="tab:blue", lw=2, solid_capstyle="butt")
        ax.plot([ratio.value], [y], "o", color="tab:blue", ms=4, mfc="tab:blue" if ratio.decides else "white")
        if r.paper is not None:
            ax.plot([r.paper], [y], "D", color="tab:orange", ms=5)
        if r.bound is not None:
            ax.plot([r.bound], [y], "^", color="tab:green", ms=5)
    for y in range(1, len(rows)):
        if rows[y].scene != rows[y - 1].scene:
            ax.axhline(y - 0.5, color="grey", lw=0.5, alpha=0.5)
    ax.axvspan(band[0], band[1], color="tab:orange", alpha=0.12, lw=0)
    ax.axvline(1.0, color="black", lw=0.8)
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("T_ntree / T_LS (> 1: the line space is faster)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(axis="x", alpha=0.3)


def plot_forest(rows, path, band):
    """T_ntree/T_LS per scene and batch kind with its paired 95 % interval, the paper's value, the
    paper's range shaded, 1.0 and the bound of a perfect node skip; lean and faithful side by side."""
    variants = [v for v in VARIANTS if any(r.variant == v for r in rows)]
    per = {v: [r for r in rows if r.variant == v] for v in variants}
    n = max(len(p) for p in per.values())
    wide = len(variants) > 1  # one panel alone is widened, and its legend takes two rows
    size = (4.6 * len(variants), 0.2 * n + 1.6) if wide else (6.4, 0.2 * n + 1.9)
    fig, axes = plt.subplots(1, len(variants), figsize=size, squeeze=False, sharex=True)
    for ax, v in zip(axes[0], variants):
        forest_panel(ax, per[v], band, "%s tree" % v)
        ax.set_yticks(range(len(per[v])), ["%s %s" % (r.scene, r.kind) if r.kind == "frame" else r.kind
                                           for r in per[v]])
    handles = [plt.Line2D([], [], color="tab:blue", marker="o", lw=2, label="ours, 95 % paired interval"),
               plt.Line2D([], [], color="tab:orange", marker="D", lw=0, label="paper (frame)"),
               plt.Line2D([], [], color="tab:green", marker="^", lw=0, label="a perfect node skip at most"),
               Patch(color="tab:orange", alpha=0.12, label="paper's range %.2f-%.2f" % band)]
    fig.legend(handles=handles, loc="lower center", ncol=4 if wide else 2, fontsize=7, frameon=False)
    fig.suptitle("The line space over its N-tree, per scene and batch kind", fontsize=10)
    fig.tight_layout(rect=(0, 0.05 if wide else 0.08, 1, 1))
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
