"""The GitHub Actions workflows (.github/workflows/): each passes the workflow schema checker
that scripts/setup installs from npm (@action-validator/cli, tools/package.json), the checker
fails a broken one, the test job runs the README's test command, and the benchmark job merges
every shard its matrix sweeps."""
import glob
import os
import re
import shutil
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VALIDATOR = os.path.join(ROOT, "tools", "node_modules", ".bin", "action-validator")
WORKFLOWS = os.path.join(ROOT, ".github", "workflows")


def validate(path):
    return subprocess.run([VALIDATOR, path], capture_output=True, text=True)


def read(name):
    with open(os.path.join(WORKFLOWS, name), encoding="utf-8") as f:
        return f.read()


class Workflows(unittest.TestCase):
    def setUp(self):
        # Not a skip: scripts/setup installs the checker, and scripts/test runs setup first.
        self.assertTrue(os.access(VALIDATOR, os.X_OK), "no %s: run scripts/setup" % VALIDATOR)

    def test_every_workflow_passes_the_schema(self):
        files = sorted(glob.glob(os.path.join(WORKFLOWS, "*.yml")))
        self.assertEqual([os.path.basename(f) for f in files], ["benchmark.yml", "test.yml"])
        for path in files:
            r = validate(path)
            self.assertEqual(r.returncode, 0, "%s:\n%s%s" % (path, r.stdout, r.stderr))

    def test_the_checker_fails_a_broken_workflow(self):
        folder = tempfile.mkdtemp(prefix="lsb_workflow_")
        try:
            broken = os.path.join(folder, "test.yml")
            with open(broken, "w", encoding="utf-8") as f:
                f.write(read("test.yml").replace("runs-on:", "runs_on:", 1))
            r = validate(broken)
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            self.assertIn("runs_on", r.stdout + r.stderr)
        finally:
            shutil.rmtree(folder)

    def test_the_test_job_runs_the_readmes_test_command(self):
        with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
            readme = f.read()
        command = re.search(r"^(bash scripts/test)\s+#", readme, re.M)
        self.assertIsNotNone(command, "README's two commands have no test command")
        self.assertRegex(read("test.yml"), r"\n\s+run: %s\n" % re.escape(command.group(1)))

    def test_the_benchmark_merges_every_shard_it_sweeps(self):
        text = read("benchmark.yml")
        shards = [int(k) for k in re.search(r"shard: \[([0-9, ]+)\]", text).group(1).split(",")]
        n = len(shards)
        self.assertEqual(shards, list(range(1, n + 1)))
        self.assertIn("--shard ${{ matrix.shard }}/%d" % n, text)
        merge = re.search(r"scripts/lsb merge merged((?: shards/shard-[0-9]+)+)\n", text)
        self.assertIsNotNone(merge)
        self.assertEqual(merge.group(1).split(), ["shards/shard-%d" % k for k in shards])
        self.assertIn("scripts/lsb gate --results merged", text)


if __name__ == "__main__":
    unittest.main()
