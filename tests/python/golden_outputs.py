"""The golden outputs: `scripts/lsb report` and `scripts/lsb perf` run over the committed results/, as
README's Reproduction and results/*/README.md make them. One place for the invocations, shared by
test_golden_reports.py (compares) and golden/regenerate (rewrites the goldens on purpose)."""
import glob
import hashlib
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GOLDEN = os.path.join(ROOT, "tests", "python", "golden")
MANIFEST = os.path.join(GOLDEN, "figures.txt")
BEGIN, END = "<!-- reproduction:begin -->", "<!-- reproduction:end -->"


def invocations():
    """(output folder, arguments of the script) per run, paths relative to a work folder whose
    `results` is the committed results/ (so the Markdown names them as README.md does)."""
    updates = sorted(os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "results", "future", "update", "*.csv")))
    return [
        ("readme", ["scripts/lsb", "report", "results/paper-table1", "results/paper-table2-512", "results/future",
                    "--update"] + updates + ["--explain", "results/explain", "--what-if", "results/what-if/leaves.csv",
                                             "results/what-if/walk.csv", "--what-if-check",
                                             "results/what-if-check/check.csv", "--memory", "results/memory/memory.csv",
                                             "--tiles", "results/tiles64",
                                             "--readme", "README.md", "--verdicts",
                                             "results/VERDICTS.md", "--out", "out/readme"]),
        ("perf-report", ["scripts/lsb", "report", "results/perf-256", "--out", "out/perf-report"]),
        ("perf-table", ["scripts/lsb", "perf", "results/perf-256", "--out", "out/perf-table/perf.md"]),
    ]


def produce(work):
    """Runs every invocation in `work` with this interpreter (the report finds matplotlib
    itself). Returns {golden file name: produced text} and {figure path: sha256}; raises
    RuntimeError naming the command that failed."""
    # results/ of links to the committed folders: VERDICTS.md and forest.png are written into the work folder
    os.makedirs(os.path.join(work, "results"))
    for name in os.listdir(os.path.join(ROOT, "results")):
        if os.path.isdir(os.path.join(ROOT, "results", name)):
            os.symlink(os.path.join(ROOT, "results", name), os.path.join(work, "results", name))
    with open(os.path.join(ROOT, "README.md"), "rb") as f:
        readme = f.read()
    with open(os.path.join(work, "README.md"), "wb") as f:
        f.write(readme)
    os.makedirs(os.path.join(work, "out", "perf-table"))
    # Python's random hash seed, unless LSB_GOLDEN_HASH_SEED fixes one: no output may follow the
    # order of a set (a frame time once summed its batches in it; lsb/results.py sorts them).
    env = dict(os.environ, PYTHONHASHSEED=os.environ.get("LSB_GOLDEN_HASH_SEED", "random"))
    for _, args in invocations():
        cmd = [sys.executable, os.path.join(ROOT, args[0])] + args[1:]
        done = subprocess.run(cmd, cwd=work, capture_output=True, text=True, env=env)
        if done.returncode != 0:
            raise RuntimeError("%s exited %d: %s" % (" ".join(args), done.returncode, done.stderr.strip()))
    texts = {"report.md": read(work, "out/readme/report.md"), "perf-report.md": read(work, "out/perf-report/report.md"),
             "perf.md": read(work, "out/perf-table/perf.md"), "readme-block.md": readme_block(read(work, "README.md")),
             "VERDICTS.md": read(work, "results/VERDICTS.md")}
    shas = figures(os.path.join(work, "out"))
    with open(os.path.join(work, "results", "forest.png"), "rb") as f:
        shas["results/forest.png"] = hashlib.sha256(f.read()).hexdigest()
    return texts, shas


def read(work, path):
    with open(os.path.join(work, path), encoding="utf-8") as f:
        return f.read()


def readme_block(text):
    """The text between the reproduction markers."""
    return text.split(BEGIN, 1)[1].split(END, 1)[0]


def figures(out):
    """{"readme/throughput.png": sha256 hex} of every figure under `out`."""
    found = {}
    for path in sorted(glob.glob(os.path.join(out, "*", "*.png"))):
        with open(path, "rb") as f:
            found[os.path.relpath(path, out).replace(os.sep, "/")] = hashlib.sha256(f.read()).hexdigest()
    return found


# What a figure's pixels depend on besides the data: matplotlib, its FreeType and the fonts it
# finds (a fresh Debian machine drew one figure differently with the same matplotlib 3.6.3).
PLOTTER = """
import hashlib, os, matplotlib, matplotlib.ft2font, matplotlib.font_manager as fm
fonts = sorted((os.path.basename(f.fname), os.path.getsize(f.fname)) for f in fm.fontManager.ttflist)
print(matplotlib.__version__, "freetype", matplotlib.ft2font.__freetype_version__,
      "fonts", hashlib.sha256(repr(fonts).encode()).hexdigest()[:12])
"""


def matplotlib_version():
    """The matplotlib the report plots with, with its FreeType and fonts (PLOTTER): this
    interpreter's, else /usr/bin/python3's (where the report re-executes itself); None without one."""
    for python in (sys.executable, "/usr/bin/python3"):
        if not os.path.exists(python):
            continue
        done = subprocess.run([python, "-c", PLOTTER], capture_output=True, text=True)
        if done.returncode == 0:
            return done.stdout.strip()
    return None


def read_manifest():
    """(matplotlib version, {figure path: sha256}) of golden/figures.txt."""
    with open(MANIFEST) as f:
        lines = f.read().splitlines()
    version = lines[0].split(" ", 1)[1]
    return version, dict(reversed(line.split("  ", 1)) for line in lines[1:] if line)


def write_manifest(version, shas):
    with open(MANIFEST, "w") as f:
        f.write("matplotlib %s\n" % version)
        f.writelines("%s  %s\n" % (sha, name) for name, sha in sorted(shas.items()))
