"""The performance targets of `lsb perf` (lsb/perf.py), one section each: over Embree, the
line-space variants over their N-tree, the memory they add, build times, the incoherent kinds,
scaling, Embree's query modes and the strongest N-tree-family structure. Each section takes the
PerfSweep, an `emit(text)` and (where it judges a target) the summary's list of (target, result)."""
from collections import defaultdict

from lsb.perf_sweep import (NTREE_FAMILY, decimal, kind_batches, kind_ratio, line_space_variant, lowest_batch, mark,
                            ratio_cell, variant_label, verdict)
from lsb.results import geomean, label_of, ratio
from lsb.tables import table

INCOHERENT_KINDS = ("primary", "diffuse", "ao", "random")
TARGET_EMBREE = {"primary": 0.7, "bounce": 0.5, "shadow": 0.5}  # structure / Embree, geometric mean
TARGET_VARIANT = {"bounce": 1.25, "shadow": 1.25}                # best variant / N-tree, every scene
TARGET_VARIANT_LOWEST = 1.0                                      # ... and on every single batch
TARGET_MEMORY_PCT = 30.0                                         # variant adds to the N-tree
LEAN_MEMORY_PCT = 10.0                                           # the lean variants
TARGET_BUILD = 3.0                                               # build / Embree's
TARGET_SCALING_PER_THREAD = 0.9                                  # T threads over 1: >= 0.9 T
TARGET_STRONGEST = 0.6                                           # best family member / Embree, geomean
STRONGEST_SCENE, TARGET_STRONGEST_SCENE = "sphereflake", 0.4     # ... and there on every kind


def over_embree(run, emit, summary):
    kinds = run.kinds
    emit("## 1. N-tree and line space over Embree\n")
    emit(f"Throughput of every N-tree and line-space structure over Embree's ({run.embree_label}) on the same "
         "rays, per scene and kind, and the geometric mean over the scenes.\n")
    emit("Target: on the geometric mean over the scenes, " + ", ".join(
        f">= {t} on {k}" for k, t in TARGET_EMBREE.items()) + ".\n")
    rows, per_variant = [], defaultdict(lambda: defaultdict(list))  # variant -> kind -> [ratio per scene]
    variant_scenes = defaultdict(set)
    for scene in run.scenes:
        embree = run.embree(scene)
        for structure, params, r in run.of(scene, NTREE_FAMILY):
            variant = variant_label(structure, params)
            variant_scenes[variant].add(scene)
            cells = []
            for kind in kinds:
                v, partial = kind_ratio(r, embree, kind)
                cells.append(ratio_cell(v, partial, TARGET_EMBREE.get(kind)))
                if v is not None:
                    per_variant[variant][kind].append(v)
            rows.append([scene, label_of(structure, params)] + cells)
    if not rows:
        emit("No N-tree or line-space rows.\n")
        return
    results = []
    for variant in variant_scenes:
        cells, ok = [], True
        for kind in kinds:
            g = geomean(per_variant[variant][kind])
            target = TARGET_EMBREE.get(kind)
            cells.append("**" + decimal(g) + "**" + (mark(g >= target) if target and g is not None else ""))
            if target:
                ok = ok and g is not None and g >= target
        rows.append([f"geomean ({len(variant_scenes[variant])} of {len(run.scenes)} scenes)", variant] + cells)
        n = len(variant_scenes[variant])
        results.append((variant, ok, "" if n == len(run.scenes) else f" (on the {n} of {len(run.scenes)} scenes "
                                                                     "it has)"))
    emit(table(["scene", "structure"] + kinds, rows))
    for variant, ok, note in results:
        emit(f"- {variant}: {verdict(ok)}{note}")
    emit("")
    any_ratio = any(any(per.values()) for per in per_variant.values())
    summary.append(("1. N-tree and line space over Embree: geomean " + ", ".join(
        f">= {t} {k}" for k, t in TARGET_EMBREE.items()), reached_by(results if any_ratio else [])))


def per_scene_results(per_variant, scenes):
    """[(variant, reached, note)] from variant -> {scene: reached}: reached on every scene it has."""
    out = []
    for v, per in per_variant.items():
        note = "" if len(per) == len(scenes) else f" (on the {len(per)} of {len(scenes)} scenes it has)"
        out.append((v, all(per.values()), note))
    return out


def reached_by(results):
    if not results:
        return "no ratios"
    yes = [v for v, ok, *_ in results if ok]
    no = [v for v, ok, *_ in results if not ok]
    return verdict(bool(yes)) + (f" by {', '.join(yes)}" if yes else "") + (
        f"; not by {', '.join(no)}" if no and yes else "")


def target_score(cells):
    """How far a variant is from the variant target: min over bounce/1.25, shadow/1.25 and the
    lowest batch/1.0 (>= 1 when reached); None when none of them is known."""
    parts = [cells[k][0] / t for k, t in TARGET_VARIANT.items() if cells.get(k, (None,))[0] is not None]
    if cells.get("lowest", (None,))[0] is not None:
        parts.append(cells["lowest"][0] / TARGET_VARIANT_LOWEST)
    return min(parts) if parts else None


def variant_reached(cells, kinds):
    """The variant target on one scene: bounce and shadow (where the run has them) and every batch."""
    for k, t in TARGET_VARIANT.items():
        if k in kinds and (cells.get(k, (None,))[0] is None or cells[k][0] < t):
            return False
    low = cells.get("lowest", (None,))[0]
    return low is not None and low >= TARGET_VARIANT_LOWEST


def variants_over_ntree(run, emit, summary):
    kinds = run.kinds
    emit("## 2. Line-space variants over the N-tree\n")
    emit("Throughput of every line-space variant over the N-tree of the same N, d and leaf, per scene and kind, "
         "with the lowest single-batch ratio. Best per scene: the variant with the largest min(bounce / "
         f"{TARGET_VARIANT['bounce']}, shadow / {TARGET_VARIANT['shadow']}, lowest batch / "
         f"{TARGET_VARIANT_LOWEST}) (>= 1 when it reaches the target).\n")
    emit(f"Target: on every scene the best variant >= {TARGET_VARIANT['bounce']} on bounce and shadow and "
         f">= {TARGET_VARIANT_LOWEST} on every batch.\n")
    rows, best, per_variant_ok, missing = [], {}, defaultdict(dict), []
    for scene in run.scenes:
        scored = []
        for _, params, ls in run.of(scene, ("linespace",)):
            nt = run.ntree_of(scene, params)
            name = line_space_variant(params)
            if nt is None:
                missing.append(f"{scene} {label_of('linespace', params)}")
                continue
            cells = {k: kind_ratio(ls, nt, k) for k in kinds}
            low, low_batch = lowest_batch(ls, nt)
            cells["lowest"] = (low, False)
            ok = variant_reached(cells, kinds)
            per_variant_ok[name][scene] = ok
            scored.append((target_score(cells), name, params, cells, low_batch, ok, nt))
        known = [s for s in scored if s[0] is not None]
        top = max(known, key=lambda s: s[0]) if known else None
        if top:
            best[scene] = (top[1], top[5])
        for score, name, params, cells, low_batch, ok, nt in scored:
            row = [scene, name, nt.params]
            row += [ratio_cell(*cells[k], TARGET_VARIANT.get(k)) for k in kinds]
            low = cells["lowest"][0]
            row.append(decimal(low) + (f" ({low_batch})" if low_batch else "") +
                       (mark(low >= TARGET_VARIANT_LOWEST) if low is not None else ""))
            row.append(("**best**, " if top and name == top[1] else "") + verdict(ok))
            rows.append(row)
    if not rows:
        emit("No line-space variant with an N-tree of the same N, d and leaf.\n")
        summary.append(("2. best line-space variant over the N-tree", "no rows"))
        return
    emit(table(["scene", "variant", "N-tree"] + kinds + ["lowest batch", "target"], rows))
    for scene in run.scenes:
        if scene in best:
            emit(f"- {scene}: best {best[scene][0]}, {verdict(best[scene][1])}")
    everywhere = [v for v, per in per_variant_ok.items() if len(per) == len(run.scenes) and all(per.values())]
    n_ok = sum(1 for _, ok in best.values() if ok)
    emit(f"- the best variant reaches it on {n_ok} of {len(run.scenes)} scenes: "
         f"{verdict(n_ok == len(run.scenes))}; one variant on every scene: {', '.join(everywhere) or 'none'}")
    if missing:
        emit(f"- without an N-tree of the same N, d, leaf (left out): {', '.join(missing)}")
    emit("")
    summary.append((f"2. best line-space variant over the N-tree: >= {TARGET_VARIANT['bounce']} bounce and "
                    f"shadow, >= {TARGET_VARIANT_LOWEST} every batch, every scene",
                    f"{verdict(n_ok == len(run.scenes))} ({n_ok} of {len(run.scenes)} scenes; best: " +
                    ", ".join(f"{s} {b[0]}" for s, b in best.items()) + ")"))


def memory(run, emit, summary):
    emit("## 3. Memory the line-space variants add to the N-tree\n")
    emit("The structure's own bytes (its memory report) of every line-space variant over the N-tree of the same "
         "N, d and leaf, as what it adds in % of the N-tree; and per scene the best variant (as in 2) among "
         f"those within +{LEAN_MEMORY_PCT:.0f} %.\n")
    emit(f"Target: <= +{TARGET_MEMORY_PCT:.0f} %.\n")
    rows, per_variant, lean = [], defaultdict(dict), []
    for scene in run.scenes:
        candidates = []
        for _, params, ls in run.of(scene, ("linespace",)):
            nt = run.ntree_of(scene, params)
            if nt is None or not nt.memory_bytes or ls.memory_bytes is None:
                continue
            name = line_space_variant(params)
            pct = 100.0 * (ls.memory_bytes - nt.memory_bytes) / nt.memory_bytes
            per_variant[name][scene] = pct <= TARGET_MEMORY_PCT
            rows.append([scene, name, decimal(nt.memory_mb), decimal(ls.memory_mb),
                         f"{pct:+.1f} %{mark(pct <= TARGET_MEMORY_PCT)}"])
            if pct <= LEAN_MEMORY_PCT:
                cells = {k: kind_ratio(ls, nt, k) for k in run.kinds}
                low, low_batch = lowest_batch(ls, nt)
                cells["lowest"] = (low, False)
                candidates.append((target_score(cells), name, pct, cells, low_batch))
        known = [c for c in candidates if c[0] is not None]
        if known:
            score, name, pct, cells, low_batch = max(known, key=lambda c: c[0])
            ok = variant_reached(cells, run.kinds)
            lean.append(f"- {scene}: {name} ({pct:+.1f} %): " + ", ".join(
                f"{k} {ratio_cell(*cells[k])}" for k in ("primary", "bounce", "shadow", "paper-frame")
                if k in run.kinds) + f", lowest batch {decimal(cells['lowest'][0])} ({low_batch}) over the N-tree: "
                f"{verdict(ok)}")
        elif any(r[0] == scene for r in rows):
            lean.append(f"- {scene}: no variant within +{LEAN_MEMORY_PCT:.0f} %")
    if not rows:
        emit("No line-space variant with an N-tree of the same N, d and leaf.\n")
        summary.append((f"3. memory a variant adds to the N-tree: <= +{TARGET_MEMORY_PCT:.0f} %", "no rows"))
        return
    emit(table(["scene", "variant", "N-tree MB", "variant MB", "adds"], rows))
    results = per_scene_results(per_variant, run.scenes)
    for v, ok, note in results:
        emit(f"- {v}: {verdict(ok)}{note}")
    emit(f"\nBest within +{LEAN_MEMORY_PCT:.0f} % (its throughput over the N-tree):\n")
    emit("\n".join(lean) + "\n")
    summary.append((f"3. memory a variant adds to the N-tree: <= +{TARGET_MEMORY_PCT:.0f} %, every scene",
                    reached_by(results)))


def build(run, emit, summary):
    emit("## 4. Build time over Embree's\n")
    emit(f"Wall clock of the build (in the pinned arena, {run.threads} thread{'s' if run.threads != 1 else ''}) of "
         f"every N-tree and line-space structure over Embree's ({run.embree_label}) on the same scene.\n")
    emit(f"Target: <= {TARGET_BUILD:g}x.\n")
    rows, per_variant = [], defaultdict(dict)
    for scene in run.scenes:
        embree = run.embree(scene)
        for structure, params, r in run.of(scene, NTREE_FAMILY):
            v = ratio(r.build_s, embree.build_s if embree else None)
            if v is not None:
                per_variant[variant_label(structure, params)][scene] = v <= TARGET_BUILD
            rows.append([scene, label_of(structure, params), decimal(r.build_s, 3), decimal(embree and embree.build_s, 3),
                         decimal(v) + (mark(v <= TARGET_BUILD) if v is not None else "")])
    if not rows:
        emit("No N-tree or line-space rows.\n")
        return
    emit(table(["scene", "structure", "build s", "Embree build s", "ratio"], rows))
    results = per_scene_results(per_variant, run.scenes)
    for v, ok, note in results:
        emit(f"- {v}: {verdict(ok)}{note}")
    emit("")
    summary.append((f"4. build over Embree's: <= {TARGET_BUILD:g}x, every scene", reached_by(results)))


def incoherent(run, emit):
    emit("## 5. Incoherent workloads\n")
    kinds = [k for k in INCOHERENT_KINDS if k in run.kinds]
    if not any(k in kinds for k in INCOHERENT_KINDS[1:]):
        emit("These results have no diffuse, ao or random batches.\n")
        return
    fall = "random" in kinds and "primary" in kinds
    emit(f"Every structure over Embree ({run.embree_label}) on " + ", ".join(kinds) +
         (", and each structure's fall from primary to random (its own random rate over its primary rate)"
          if fall else "") + "; Embree's row gives its Mrays/s. Coherence (HARNESS.md: 1 = one point, one "
         "direction; about 0 = random) is the batches', the same for every structure.\n")
    emit("Target: none; how far each structure is from Embree where the rays stop being coherent.\n")
    rows = []
    for scene in run.scenes:
        embree = run.embree(scene)
        if any((scene, k) in run.coherence for k in kinds):
            rows.append([scene, "*coherence*"] + [decimal(run.coherence.get((scene, k))) for k in kinds] +
                        (["-"] if fall else []))
        for structure, params, r in run.of(scene, None):
            label = label_of(structure, params)
            if r is embree:
                cells = [decimal(r.mrays(k), 3) for k in kinds]
                label += " (Mrays/s)"
            else:
                cells = [ratio_cell(*kind_ratio(r, embree, k)) for k in kinds]
            if fall:
                cells.append(decimal(ratio(r.mrays("random"), r.mrays("primary")), 3))
            rows.append([scene, label] + cells)
    emit(table(["scene", "structure"] + [f"{k} / Embree" for k in kinds] + (["random / primary"] if fall else []),
               rows))


def scaling(run, emit, summary):
    base = run.threads
    more = [t for t in run.thread_counts if t > base]
    if not more:
        return
    kinds = run.kinds
    for t in more:
        target = TARGET_SCALING_PER_THREAD * t / base
        emit(f"## 6. Scaling: {t} threads over {base}\n")
        emit(f"Throughput at {t} threads over {base} of every structure that has both rows, per kind.\n")
        emit(f"Target: >= {target:.2g} (paper-frame).\n")
        rows, results = [], []
        for scene in run.scenes:
            for structure, params in run.structures[scene]:
                one, many = run.get(scene, structure, params, base), run.get(scene, structure, params, t)
                if not one or not many:
                    continue
                cells = []
                for k in kinds:
                    v, partial = kind_ratio(many, one, k)
                    cells.append(ratio_cell(v, partial, target if k == "paper-frame" else None))
                    if k == "paper-frame" and v is not None:
                        results.append((f"{scene} {label_of(structure, params)}", v >= target))
                pf = "paper-frame" in kinds
                rows.append([scene, label_of(structure, params)] + cells +
                            ([decimal(one.mrays_over(kind_batches(one, "paper-frame")), 3),
                              decimal(many.mrays_over(kind_batches(many, "paper-frame")), 3)] if pf else []))
        if not rows:
            emit("No structure has rows at both thread counts.\n")
            continue
        pf = "paper-frame" in kinds
        emit(table(["scene", "structure"] + kinds +
                   ([f"paper-frame Mrays/s, {base}", f"paper-frame Mrays/s, {t}"] if pf else []), rows))
        n_ok = sum(1 for _, ok in results if ok)
        emit(f"- {n_ok} of {len(results)} reach it: {verdict(results and n_ok == len(results))}\n")
        summary.append((f"6. scaling {t} over {base} threads: >= {target:.2g}",
                        f"{verdict(results and n_ok == len(results))} ({n_ok} of {len(results)})"))



EMBREE_MODES = (("single", ""), ("packet8", "mode=packet8"), ("stream", "mode=stream"))
CHOSEN_KEYS = ("M", "auto_N")  # of accel_settings: what the structure chose at build time


def chosen_of(settings):
    """'M=5, N=7' from accel_settings 'M=5,auto_N=7,...'; '-' when it chose nothing."""
    parts = dict(p.partition("=")[::2] for p in (settings or "").split(",") if "=" in p)
    picked = ["%s=%s" % (k.replace("auto_", ""), parts[k]) for k in CHOSEN_KEYS if k in parts]
    return ", ".join(picked) or "-"


def beside_embree_modes(run, emit):
    modes = [(name, params) for name, params in EMBREE_MODES
             if any(run.get(scene, "embree", params) for scene in run.scenes)]
    kind = "paper-frame" if "paper-frame" in run.kinds else (run.kinds[-1] if run.kinds else None)
    emit("## 7. Beside Embree's query modes\n")
    if kind is None or not any(run.of(scene, NTREE_FAMILY) for scene in run.scenes):
        emit("No N-tree or line-space rows.\n")
        return
    emit(f"Throughput of every N-tree and line-space structure over each of Embree's query modes in the run "
         f"({', '.join(name for name, _ in modes)}) on the same rays, on the {kind}, and what it chose at build "
         "time (accel_settings: the shaft table's M, auto=1's N).\n")
    rows = []
    for scene in run.scenes:
        for structure, params, r in run.of(scene, NTREE_FAMILY):
            cells = [ratio_cell(*kind_ratio(r, run.get(scene, "embree", p), kind)) if run.get(scene, "embree", p)
                     else "n/a" for _, p in modes]
            rows.append([scene, label_of(structure, params), chosen_of(run.settings.get((scene, structure, params)))]
                        + cells)
    emit(table(["scene", "structure", "chose"] + ["over " + name for name, _ in modes], rows))
    emit("")


def strongest(run, emit, summary):
    """Issue 21's targets: per scene and kind the fastest N-tree-family structure over Embree
    single-ray, and the geometric mean of those bests over the scenes."""
    kinds = [k for k in run.kinds if k != "paper-frame"]
    emit("## 8. The strongest N-tree-family structure over Embree\n")
    emit(f"Per scene and kind, the N-tree or line-space structure of the run with the highest throughput over "
         f"{run.embree_label} (the ratio, then the structure), and the geometric mean of those bests over the "
         f"scenes. Targets: geomean >= {TARGET_STRONGEST} on every kind, >= 1.0 on at least one scene and kind, "
         f"the {STRONGEST_SCENE} >= {TARGET_STRONGEST_SCENE} on every kind.\n")
    rows, bests = [], defaultdict(list)
    for scene in run.scenes:
        embree = run.embree(scene)
        family = run.of(scene, NTREE_FAMILY)
        if embree is None or not family:
            continue
        cells = []
        for kind in kinds:
            found = [(kind_ratio(r, embree, kind)[0], label_of(structure, params)) for structure, params, r in family]
            found = [x for x in found if x[0] is not None]
            if not found:
                cells.append("-")
                continue
            v, which = max(found, key=lambda x: float(x[0]))
            bests[kind].append((scene, float(v)))
            cells.append(f"{decimal(v)} {which}")
        rows.append([scene] + cells)
    if not rows:
        emit("No N-tree or line-space rows beside Embree.\n")
        summary.append((f"8. strongest N-tree family over Embree: geomean >= {TARGET_STRONGEST} every kind", "no ratios"))
        return
    means = {k: geomean([v for _, v in bests[k]]) for k in kinds}
    rows.append([f"geomean ({len(rows)} of {len(run.scenes)} scenes)"] + [
        "**" + decimal(means[k]) + "**" + (mark(means[k] >= TARGET_STRONGEST) if means[k] is not None else "")
        for k in kinds])
    emit(table(["scene"] + kinds, rows))
    every = all(means[k] is not None and means[k] >= TARGET_STRONGEST for k in kinds)
    top = max(((v, scene, k) for k in kinds for scene, v in bests[k]), default=None)
    flake = [v for k in kinds for scene, v in bests[k] if scene == STRONGEST_SCENE]
    emit(f"- geomean >= {TARGET_STRONGEST} on every kind: {verdict(every)} (lowest: " +
         decimal(min((m for m in means.values() if m is not None), default=None)) + ")")
    if top:
        emit(f"- >= 1.0 on a scene and kind: {verdict(top[0] >= 1.0)} (highest: {top[0]:.2f}, {top[1]} {top[2]})")
    if flake:
        emit(f"- {STRONGEST_SCENE} >= {TARGET_STRONGEST_SCENE} on every kind: "
             f"{verdict(min(flake) >= TARGET_STRONGEST_SCENE)} (lowest: {min(flake):.2f})")
    emit("")
    summary.append((f"8. strongest N-tree family over Embree: geomean >= {TARGET_STRONGEST} every kind, >= 1.0 "
                    f"somewhere, {STRONGEST_SCENE} >= {TARGET_STRONGEST_SCENE}",
                    verdict(every) + (f"; highest {top[0]:.2f}" if top else "") +
                    (f"; {STRONGEST_SCENE} lowest {min(flake):.2f}" if flake else "")))


