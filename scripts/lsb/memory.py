"""Claim (f), "N > 10 or d > 5 is too memory consuming", measured: a build-only sweep of the N-tree
and the line space over (N, d) through `lsbench stats` (scripts/memory-sweep), its CSV, the table
and summary of memory.md and the plot memory.png (matplotlib imported only in draw_figure)."""
import csv
import hashlib
import os
import re
import subprocess
import sys
from dataclasses import dataclass

from lsb.tables import binary_unit

SCENES = ("bunny", "dragon", "sphereflake", "sponza", "conference")
STRUCTURES = ("ntree", "linespace")
VARIANTS = (("lean", ""), ("faithful", ",leaf=10,dense=1"))  # faithful: the paper's leaves and dense nodes
NAME = {"ntree": "N-tree", "linespace": "line space"}
COLUMNS = ("scene", "structure", "params", "N", "d", "variant", "status", "memory_bytes", "estimate_bytes", "build_s",
           "inner_nodes", "levels", "budget_bytes", "machine_ram_bytes", "git_sha", "lsbench", "lsbench_sha256", "note")
SKIPPED = "refused at a smaller d (d=%d): not built"
SAME_TREE = "same tree as d=%d (its %d levels stop short of that cap): not built"
UNITS = {"bytes": 1, "KiB": 1 << 10, "MiB": 1 << 20, "GiB": 1 << 30, "TiB": 1 << 40}
# The two refusals of lsbench (core/budget.h, harness/built_accel.cpp): exit status 2 and one of
STRUCTURE_REFUSED = re.compile(r"structure '([^']+)' needs at least ([\d.]+) (bytes|[KMGT]iB)")
BUILT_REFUSED = re.compile(r"(\S+) holds ([\d.]+) (bytes|[KMGT]iB), above the memory budget")
BUILT = re.compile(r"^(\S+): built in ([\d.]+) s, .*\((\d+) bytes\)$")
SHAPE = re.compile(r"^  (inner nodes|levels of inner nodes): (\d+)$")
MIB = float(1 << 20)
SWEEPS = "sweeps.txt"  # one line per sweep into the folder: its start, end, builds and command


@dataclass(frozen=True)
class Config:
    """One build of the sweep: a structure, variant, N and d on a scene."""
    scene: str
    structure: str
    variant: str
    n: int
    d: int

    @property
    def params(self):
        return "N=%d,d=%d%s" % (self.n, self.d, dict(VARIANTS)[self.variant])

    @property
    def spec(self):
        return "%s:%s" % (self.structure, self.params)

    @property
    def key(self):
        return (self.scene, self.structure, self.variant, str(self.n), str(self.d))

    @property
    def group(self):
        """The (scene, structure, variant, N) whose depths are built one after the other."""
        return self.key[:4]


def row_key(row):
    return (row["scene"], row["structure"], row["variant"], row["N"], row["d"])


def parse_range(text, lo, hi, what):
    """"4-16" or "4,6,8" (or "5") -> sorted ints, each within lo..hi; ValueError otherwise."""
    out = set()
    for part in text.split(","):
        a, sep, b = part.strip().partition("-")
        if not a.isdigit() or (sep and not b.isdigit()):
            raise ValueError("%s: %r is not a number or a range A-B" % (what, part))
        first, last = int(a), int(b) if sep else int(a)
        if first > last or first < lo or last > hi:
            raise ValueError("%s: %r is outside %d..%d (or runs backwards)" % (what, part, lo, hi))
        out.update(range(first, last + 1))
    return sorted(out)


def check_scene(scene):
    """An error message for a scene lsbench would not load, else None."""
    if scene in SCENES or os.path.isfile(scene):
        return None
    kind, _, value = scene.partition(":")
    if kind in ("sparse", "sphereflake") and re.fullmatch(r"[\d.]+", value):
        return None
    return "unknown scene %r (one of %s, sphereflake:L, sparse:F or a mesh file)" % (scene, ", ".join(SCENES))


def machine_ram():
    """The machine's physical memory in bytes, as lsbench's default budget counts it (half of it)."""
    return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def git_sha(root):
    """The checkout's commit as lsbench writes it (12 digits, -dirty with tracked changes)."""
    def git(*args):
        r = subprocess.run(["git", "-C", root] + list(args), capture_output=True, text=True)
        return r.stdout.strip() if r.returncode == 0 else ""
    sha = git("rev-parse", "--short=12", "HEAD") or "unknown"
    return sha + "-dirty" if sha != "unknown" and git("status", "--porcelain", "--untracked-files=no") else sha


def file_sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:12]


def plan(scenes, ns, ds):
    """Every Config, one scene after the other, each scene's from small to large: d, then N."""
    return [Config(s, st, v, n, d) for s in scenes for d in ds for n in ns
            for v, _ in VARIANTS for st in STRUCTURES]


def read_rows(path):
    """The rows of a memory.csv, [] when there is none; exits on a file that is not one."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if tuple(reader.fieldnames or ()) != COLUMNS:
            sys.exit("memory-sweep: %s has other columns than %s" % (path, ",".join(COLUMNS)))
        return list(reader)


def to_bytes(value, unit):
    return int(round(float(value) * UNITS[unit]))


def refusal(message):
    """(canonical spec, estimate in bytes) of a budget refusal in lsbench's stderr, else None. The
    estimate is lsbench's rounded figure (three significant digits) and a lower bound: the size
    the tree had reached when the budget check stopped it."""
    m = STRUCTURE_REFUSED.search(message) or BUILT_REFUSED.search(message)
    return (m.group(1), to_bytes(m.group(2), m.group(3))) if m else None


def run_stats(lsbench, scene, configs, budget):
    """Runs `lsbench stats` over the configs in order; yields (config, fields) per built one as
    soon as its lines arrive, then once (None, (exit status, stderr)). stdbuf makes lsbench's
    stdout line-buffered, so an interrupted run loses only the build under way."""
    cmd = [lsbench, "stats", "--scene", scene, "--memory-budget", str(budget), "--accel"] + [c.spec for c in configs]
    env = dict(os.environ)
    if os.path.exists("/usr/bin/stdbuf"):
        cmd = ["/usr/bin/stdbuf", "-oL"] + cmd
        # stdbuf preloads its library: an lsbench built with ASan (scripts/test-sanitize) would
        # refuse to start for not having its runtime first; the order does not matter here.
        env["ASAN_OPTIONS"] = ":".join(filter(None, [env.get("ASAN_OPTIONS"), "verify_asan_link_order=0"]))
    by_spec = {c.spec: c for c in configs}
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    current, fields = None, {}
    for line in proc.stdout:
        m, shape = BUILT.match(line.rstrip("\n")), SHAPE.match(line.rstrip("\n"))
        if m:
            if current:
                yield current, fields
            current = by_spec.get(m.group(1))
            if current is None:
                proc.kill()
                raise RuntimeError("lsbench built %r, which the sweep did not ask for" % m.group(1))
            fields = {"params": m.group(1).partition(":")[2], "build_s": m.group(2), "memory_bytes": m.group(3)}
        elif shape and current:
            fields["inner_nodes" if shape.group(1) == "inner nodes" else "levels"] = shape.group(2)
    if current:
        yield current, fields
    err = proc.stderr.read()
    yield None, (proc.wait(), err)


class Sweep:
    """The sweep into one memory.csv: waves of builds per scene (each group's next depth), rows
    appended as they come, refusals and the depths they rule out recorded, finished rows skipped."""

    def __init__(self, out, lsbench, budget, configs, root, same_tree=True):
        self.path = os.path.join(out, "memory.csv")
        self.lsbench, self.budget, self.configs, self.same_tree = lsbench, budget, configs, same_tree
        self.rows = {row_key(r): r for r in read_rows(self.path)}
        self.context = {"budget_bytes": str(budget), "machine_ram_bytes": str(machine_ram()),
                        "git_sha": git_sha(root), "lsbench": os.path.abspath(lsbench),
                        "lsbench_sha256": file_sha256(lsbench)}
        self.built = 0
        old = {r["budget_bytes"] for r in self.rows.values()} - {str(budget)}
        if old:
            print("memory-sweep: %s holds rows of other budgets (%s)" % (self.path, ", ".join(sorted(old))),
                  file=sys.stderr)

    def record(self, config, status, **fields):
        row = dict.fromkeys(COLUMNS, "")
        row.update(scene=config.scene, structure=config.structure, params=config.params, N=str(config.n),
                   d=str(config.d), variant=config.variant, status=status, **self.context)
        row.update({k: str(v) for k, v in fields.items()})
        new = not os.path.exists(self.path)
        with open(self.path, "a", newline="") as f:
            w = csv.DictWriter(f, COLUMNS)
            if new:
                w.writeheader()
            w.writerow(row)
        self.rows[config.key] = row
        what = {"ok": lambda: "%.1f MiB" % (int(row["memory_bytes"]) / MIB),
                "refused": lambda: "refused" + (" (needs at least %.1f MiB)" % (int(row["estimate_bytes"]) / MIB)
                                                if row["estimate_bytes"] else " at a smaller d"),
                "failed": lambda: "failed: " + row["note"]}[status]()
        done = sum(1 for c in self.configs if c.key in self.rows)
        print("[%d/%d] %s %s: %s%s" % (done, len(self.configs), config.scene, config.spec, what,
                                       " (not built)" if "not built" in row["note"] and status == "ok" else ""),
              file=sys.stderr, flush=True)

    def decided(self, config):
        """Records the config without building it when a smaller d of its group decides it:
        refused there, or (same_tree) a tree that stopped short of that d's cap. True if so."""
        for d in range(config.d - 1, 0, -1):
            prev = self.rows.get(config.key[:4] + (str(d),))
            if prev is None:
                continue
            if prev["status"] == "refused":
                origin = re.match(r"refused at a smaller d \(d=(\d+)\)", prev["note"])
                self.record(config, "refused", note=SKIPPED % (int(origin.group(1)) if origin else d))
                return True
            levels = int(prev["levels"] or 0)
            if self.same_tree and prev["status"] == "ok" and 0 < levels < d:
                self.record(config, "ok", memory_bytes=prev["memory_bytes"], inner_nodes=prev["inner_nodes"],
                            levels=prev["levels"], note=SAME_TREE % (d, levels))
                return True
            return False
        return False

    def run(self):
        for scene in dict.fromkeys(c.scene for c in self.configs):
            todo = [c for c in self.configs if c.scene == scene and c.key not in self.rows]
            while todo:
                wave = {}
                for c in todo:  # each group's smallest d still to do
                    wave.setdefault(c.group, c)
                wave = [c for c in wave.values() if not self.decided(c)]
                if wave:
                    self.build(scene, sorted(wave, key=lambda c: (c.d, c.n)))
                todo = [c for c in todo if c.key not in self.rows]
        return self.built

    def build(self, scene, wave):
        """Builds the wave in one `lsbench stats` call; after a refusal or a failure the rest of
        the wave runs in a new call."""
        while wave:
            status, err = 0, ""
            for config, fields in run_stats(self.lsbench, scene, wave, self.budget):
                if config is None:
                    status, err = fields
                    continue
                self.built += 1
                self.record(config, "ok", **fields)
            wave = [c for c in wave if c.key not in self.rows]
            if status == 0 or not wave:
                if wave:  # exit 0 yet builds missing: say so rather than loop
                    for c in wave:
                        self.record(c, "failed", note="lsbench stats printed no row for it")
                return
            self.settle(wave[0], status, err)
            wave = wave[1:]

    def settle(self, config, status, err):
        """Records the config a call stopped at: refused by the budget, or failed."""
        found = refusal(err)
        message = " ".join(err.replace("lsbench: error: ", "").split()) or "exit status %d" % status
        if status == 2 and found:
            if found[0] != config.spec:
                raise RuntimeError("lsbench refused %r, but %r was next" % (found[0], config.spec))
            self.built += 1
            self.record(config, "refused", estimate_bytes=found[1], note="needs at least (lower bound)")
        else:
            if status < 0:
                message = "killed by signal %d %s" % (-status, message)
            self.record(config, "failed", note=message[:300])


def mib(row):
    return int(row["memory_bytes"]) / MIB


def table_md(rows, ns, ds):
    """One structure+variant of one scene: MiB over N (rows) x d (columns)."""
    cell = {(r["N"], r["d"]): r for r in rows}
    out = ["| N \\ d | " + " | ".join(str(d) for d in ds) + " |", "|---|" + "---:|" * len(ds)]
    for n in ns:
        line = []
        for d in ds:
            r = cell.get((str(n), str(d)))
            if r is None:
                line.append("—")
            elif r["status"] == "ok":
                line.append("%.1f%s" % (mib(r), "=" if r["note"].startswith("same tree") else ""))
            elif r["status"] == "refused":
                line.append("≥ %.0f ✗" % (int(r["estimate_bytes"]) / MIB) if r["estimate_bytes"] else "✗")
            else:
                line.append("failed")
        out.append("| %d | %s |" % (n, " | ".join(line)))
    return out


def gib(b):
    """Bytes for people as lsbench writes them (core/units.h): binary units, three significant digits."""
    v, unit = binary_unit(b)
    if unit is None:
        return "%d bytes" % b
    return ("%.2f %s" if v < 10 else "%.1f %s" if v < 100 else "%.0f %s") % (v, unit)


def largest_of(rows, ram):
    """"X GiB (B bytes; N=.., d=.. on scene, P % of the RAM)" of the largest built row."""
    r = max(rows, key=lambda r: int(r["memory_bytes"]))
    b = int(r["memory_bytes"])
    return "%s (%d bytes; N=%s, d=%s on %s, %.1f %% of the RAM)" % (gib(b), b, r["N"], r["d"], r["scene"], 100.0 * b / ram)


def summary_line(rows, structure, variant, ram):
    """Where "too memory consuming" begins for one structure+variant, over every scene; beside it
    the largest build with N > 10 or d > 5 (the claim's range) and with N <= 10 and d <= 5."""
    mine = [r for r in rows if r["structure"] == structure and r["variant"] == variant]
    over = [r for r in mine if r["status"] == "refused" and r["estimate_bytes"]]
    built = [r for r in mine if r["status"] == "ok"]
    big = [r for r in built if int(r["N"]) > 10 or int(r["d"]) > 5]
    small = [r for r in built if r not in big]
    if over:
        r = min(over, key=lambda r: (int(r["estimate_bytes"]), int(r["N"]), int(r["d"])))
        e = int(r["estimate_bytes"])
        begins = ("over the budget of %s from N=%s, d=%s on %s (needs at least %s, %d bytes, %.0f %% of the "
                  "machine's %s); %d build%s refused" % (gib(int(r["budget_bytes"])), r["N"], r["d"], r["scene"],
                                                         gib(e), e, 100.0 * e / ram, gib(ram), len(over),
                                                         "" if len(over) == 1 else "s"))
    else:
        begins = "no build over the budget of %s" % gib(max({int(r["budget_bytes"]) for r in mine} or {0}))
    largest = ("the largest built with N > 10 or d > 5: " + largest_of(big, ram)) if big else \
        "nothing built with N > 10 or d > 5"
    if small:
        largest += "; with N <= 10 and d <= 5: " + largest_of(small, ram)
    return "- **%s %s**: %s; %s." % (NAME[structure], variant, begins, largest)


def write_markdown(path, rows, commands):
    """memory.md: the sweeps' commands, the summary lines, then per scene one table per structure+variant."""
    if not rows:
        return
    ram = int(rows[0]["machine_ram_bytes"])
    budgets = sorted({int(r["budget_bytes"]) for r in rows})
    ns = sorted({int(r["N"]) for r in rows})
    ds = sorted({int(r["d"]) for r in rows})
    out = ["# Memory over (N, d): claim (f), \"N > 10 or d > 5 is too memory consuming\"", "",
           "Build only (`lsbench stats`, no timing), %d rows; budget %s (%s bytes), machine RAM %s (%d bytes); "
           "commit%s %s, lsbench %s (sha256 %s). The sweeps (%s):" % (
               len(rows), " / ".join(gib(b) for b in budgets), " / ".join(map(str, budgets)), gib(ram), ram,
               "s" if len({r["git_sha"] for r in rows}) > 1 else "", ", ".join(sorted({r["git_sha"] for r in rows})), ", ".join(sorted({r["lsbench"] for r in rows})),
               ", ".join(sorted({r["lsbench_sha256"] for r in rows})), SWEEPS), ""]
    out += ["- `%s`" % c for c in commands] + ["",
           "## Where \"too memory consuming\" begins", ""]
    pairs = [(s, v) for s in STRUCTURES for v, _ in VARIANTS if any(r["structure"] == s and r["variant"] == v
                                                                   for r in rows)]
    out += [summary_line(rows, s, v, ram) for s, v in pairs]
    out += ["", "MiB of the structure once built. ≥ X ✗: refused by the budget, X the lower bound lsbench printed; "
            "✗: refused at a smaller d (not built); X=: the same tree as a smaller d, whose levels stop short of "
            "the cap (not built); —: not run.", ""]
    for scene in dict.fromkeys(r["scene"] for r in rows):
        out += ["## %s" % scene, ""]
        for s, v in pairs:
            mine = [r for r in rows if r["scene"] == scene and r["structure"] == s and r["variant"] == v]
            if mine:
                out += ["**%s %s** (`%s`)" % (NAME[s], v, s + ":N=..,d=.." + dict(VARIANTS)[v]), ""]
                out += table_md(mine, ns, ds) + [""]
    with open(path, "w") as f:
        f.write("\n".join(out))


def paper_points(paper_csv):
    """{structure: [(N, d, bytes)]} of the paper's Table 2 (the bunny; memory_mb in 10^6 bytes)."""
    out = {}
    with open(paper_csv, newline="") as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            if r["table"] == "2" and r["scene"] == "bunny":
                p = dict(kv.split("=") for kv in r["params"].split(","))
                out.setdefault(r["structure"], []).append((int(p["N"]), int(p["d"]), float(r["memory_mb"]) * 1e6))
    return out


def draw_figure(path, rows, paper_csv):
    """memory.png: a panel per scene (row) and structure+variant (column), bytes on a log scale
    over N, a line per d; refusals at their lower bound, the budget and the RAM as lines, the
    paper's Table 2 on the bunny's panels."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    pairs = [(s, v) for s in STRUCTURES for v, _ in VARIANTS]
    ds = sorted({int(r["d"]) for r in rows})
    colour = {d: "C%d" % i for i, d in enumerate(ds)}
    paper = paper_points(paper_csv)
    ram, budget = int(rows[0]["machine_ram_bytes"]), max(int(r["budget_bytes"]) for r in rows)
    fig, axes = plt.subplots(len(scenes), len(pairs), figsize=(3.6 * len(pairs), 2.7 * len(scenes) + 1.0),
                             squeeze=False, sharex=True, sharey=True)
    for i, scene in enumerate(scenes):
        for j, (s, v) in enumerate(pairs):
            ax = axes[i][j]
            mine = [r for r in rows if r["scene"] == scene and r["structure"] == s and r["variant"] == v]
            for d in ds:
                ok = sorted((int(r["N"]), int(r["memory_bytes"])) for r in mine
                            if r["d"] == str(d) and r["status"] == "ok")
                if ok:  # thick to thin as d grows, so that a deeper d of the same bytes leaves the smaller visible
                    k = ds.index(d)
                    ax.plot(*zip(*ok), "-o", color=colour[d], ms=max(1.5, 5.5 - 0.6 * k), lw=max(0.6, 3.6 - 0.5 * k))
                est = [(int(r["N"]), int(r["estimate_bytes"])) for r in mine
                       if r["d"] == str(d) and r["status"] == "refused" and r["estimate_bytes"]]
                if est:
                    ax.plot(*zip(*est), "x", color=colour[d], ms=5)
            if scene == "bunny":
                for n, d, b in paper.get(s, ()):
                    ax.plot(n, b, "*", color=colour.get(d, "k"), mec="k", mew=0.6, ms=9)
            ax.axhline(budget, color="tab:red", ls="--", lw=1)
            ax.axhline(ram, color="k", lw=1)
            ax.axvline(10.5, color="0.6", ls=":", lw=1)
            ax.set_yscale("log")
            ax.grid(True, which="major", alpha=0.3)
            ax.set_title("%s: %s %s" % (scene, NAME[s], v), fontsize=9)
            if i == len(scenes) - 1:
                ax.set_xlabel("N")
            if j == 0:
                ax.set_ylabel("bytes")
    handles = [Line2D([], [], color=colour[d], marker="o", ms=3, label="d=%d" % d) for d in ds]
    handles += [Line2D([], [], color="0.3", marker="x", ls="", label="refused (lower bound)"),
                Line2D([], [], color="0.5", marker="*", mec="k", ls="", ms=9, label="paper Table 2 (bunny)"),
                Line2D([], [], color="tab:red", ls="--", label="budget %s" % gib(budget)),
                Line2D([], [], color="k", label="machine RAM %s" % gib(ram)),
                Line2D([], [], color="0.6", ls=":", label="N = 10")]
    height = fig.get_figheight()
    fig.legend(handles=handles, loc="lower center", ncol=min(6, len(handles)), fontsize=8, frameon=False)
    fig.suptitle("Memory over (N, d), build only: claim (f); a deeper d that adds nothing runs thin inside the smaller")
    fig.tight_layout(rect=(0, 0.55 / height, 1, 1 - 0.1 / height))
    fig.savefig(path, dpi=100)
    plt.close(fig)


def note_sweep(out, start, end, built, command):
    with open(os.path.join(out, SWEEPS), "a") as f:
        f.write("%s to %s, %d builds: %s\n" % (start, end, built, command))


def sweeps_of(out):
    path = os.path.join(out, SWEEPS)
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [line.strip() for line in f if line.strip()]


def rows_in_plan_order(path, configs):
    """The CSV's rows, those of the plan first in its order (a resumed CSV may hold others)."""
    rows = {row_key(r): r for r in read_rows(path)}
    order = [c.key for c in configs if c.key in rows]
    return [rows[k] for k in order] + [r for k, r in rows.items() if k not in set(order)]
