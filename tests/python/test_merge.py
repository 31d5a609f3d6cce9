"""lsbench sweep --shard K/N and scripts/lsb merge: two shards, or two folders of one scene each
(`merge --plan`), merged give the rows of the whole sweep (every deterministic column), and
folders that are not one sweep are refused."""
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LSBENCH = os.environ.get("LSBENCH", os.path.join(ROOT, "build", "harness", "lsbench"))
MERGE = [os.path.join(ROOT, "scripts", "lsb"), "merge"]
PLAN = """scene,accel,batches,res,bounces,view
sphereflake:2,embree,all,16,1,0
sphereflake:2,grid:res=4,all,16,1,0
sphereflake:2,"ntree:N=3,d=2,leaf=4",all,16,1,0
sphereflake:2,"linespace:N=3,d=2,leaf=4",all,16,1,0
sphereflake:2,octree:depth=3,all,16,1,0
"""
DETERMINISTIC = ("scene", "prims", "structure", "params", "batch", "rays", "threads", "memory_bytes",
                 "node_visits_per_ray", "prim_tests_per_ray", "ls_lookups_per_ray", "ls_skips_per_ray",
                 "mismatches", "ties", "view", "untraceable", "status", "coherence", "shape")


@unittest.skipUnless(os.path.exists(LSBENCH), "no lsbench binary at " + LSBENCH)
class ShardAndMerge(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="lsb_merge_")
        cls.plan = os.path.join(cls.dir, "plan.csv")
        with open(cls.plan, "w") as f:
            f.write(PLAN)
        for name, shard in (("whole", None), ("s1", "1/2"), ("s2", "2/2")):
            cls.sweep(name, shard)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir)

    @classmethod
    def sweep(cls, name, shard, plan=None):
        cmd = [LSBENCH, "sweep", "--plan", plan or cls.plan, "--out", os.path.join(cls.dir, name), "--threads", "2",
               "--repetitions", "1", "--min-time", "0.01"]
        if shard:
            cmd += ["--shard", shard]
        done = subprocess.run(cmd, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr

    def merge(self, out, *shards):
        return subprocess.run([sys.executable, *MERGE, os.path.join(self.dir, out)] +
                              [os.path.join(self.dir, s) for s in shards], capture_output=True, text=True)

    def rows(self, name):
        with open(os.path.join(self.dir, name, "results.csv"), newline="") as f:
            return sorted(tuple(r[c] for c in DETERMINISTIC) for r in csv.DictReader(f))

    def test_merged_shards_give_the_rows_of_the_whole_sweep(self):
        done = self.merge("merged", "s1", "s2")
        self.assertEqual(done.returncode, 0, done.stderr)
        whole, merged = self.rows("whole"), self.rows("merged")
        self.assertEqual(len(whole), 5 * 3)  # 5 structures x primary, bounce1, shadow
        self.assertEqual(merged, whole)
        self.assertLess(len(self.rows("s1")), len(whole))  # a shard is part of the plan

    def test_a_shard_twice_or_missing_is_refused(self):
        done = self.merge("twice", "s1", "s1")
        self.assertEqual(done.returncode, 2)
        self.assertIn("not 1/N..N/N", done.stderr)
        self.assertEqual(self.merge("half", "s1").returncode, 2)

    def test_shards_of_another_plan_are_refused(self):
        other = os.path.join(self.dir, "other.csv")
        with open(other, "w") as f:
            f.write(PLAN.replace("grid:res=4", "grid:res=5"))
        self.sweep("o2", "2/2", other)
        done = self.merge("mixed", "s1", "o2")
        self.assertEqual(done.returncode, 2)
        self.assertIn("plan_hash", done.stderr)

    def test_a_bad_shard_argument_is_refused(self):
        done = subprocess.run([LSBENCH, "sweep", "--plan", self.plan, "--out", os.path.join(self.dir, "bad"),
                               "--shard", "3/2"], capture_output=True, text=True)
        self.assertEqual(done.returncode, 2)
        self.assertIn("--shard '3/2'", done.stderr)


@unittest.skipUnless(os.path.exists(LSBENCH), "no lsbench binary at " + LSBENCH)
class ScenesAndMerge(unittest.TestCase):
    """What `SCENES=... scripts/reproduce` writes: each folder sweeps its plan.csv, some scenes'
    rows of the whole plan."""
    WHOLE = "# two scenes\n" + PLAN + PLAN.split("\n", 1)[1].replace("sphereflake:2", "sphereflake:1")

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="lsb_merge_scenes_")
        cls.plan = os.path.join(cls.dir, "plan.csv")
        with open(cls.plan, "w") as f:
            f.write(cls.WHOLE)
        cls.sweep("whole", cls.WHOLE)
        lines = cls.WHOLE.splitlines(keepends=True)
        for level in ("1", "2"):
            cls.sweep("sf" + level, "".join(l for l in lines if not l.startswith("sphereflake:")
                                            or l.startswith("sphereflake:%s," % level)))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir)

    @classmethod
    def sweep(cls, name, plan):
        folder = os.path.join(cls.dir, name)
        os.makedirs(folder)
        with open(os.path.join(folder, "plan.csv"), "w") as f:
            f.write(plan)
        done = subprocess.run([LSBENCH, "sweep", "--plan", os.path.join(folder, "plan.csv"), "--out", folder,
                               "--threads", "2", "--repetitions", "1", "--min-time", "0.01"],
                              capture_output=True, text=True)
        assert done.returncode == 0, done.stderr

    def merge(self, out, *folders, plan=None):
        return subprocess.run([sys.executable, *MERGE, "--plan", plan or self.plan, os.path.join(self.dir, out)] +
                              [os.path.join(self.dir, s) for s in folders], capture_output=True, text=True)

    def rows(self, name):
        return ShardAndMerge.rows(self, name)

    def test_scene_folders_merged_give_the_rows_of_the_whole_sweep(self):
        done = self.merge("merged", "sf1", "sf2")
        self.assertEqual(done.returncode, 0, done.stderr)
        whole = self.rows("whole")
        self.assertEqual(len(whole), 2 * 5 * 3)
        self.assertEqual(self.rows("merged"), whole)
        with open(os.path.join(self.dir, "merged", "sweep.txt")) as f, open(os.path.join(self.dir, "whole", "sweep.txt")) as w:
            hash_of = lambda text: [l for l in text.splitlines() if l.startswith("plan_hash=")]
            self.assertEqual(hash_of(f.read()), hash_of(w.read()))  # the whole plan's hash, as sweep writes it

    def test_without_the_plan_scene_folders_are_refused_with_a_hint(self):
        done = subprocess.run([sys.executable, *MERGE, os.path.join(self.dir, "x"), os.path.join(self.dir, "sf1"),
                               os.path.join(self.dir, "sf2")], capture_output=True, text=True)
        self.assertEqual(done.returncode, 2)
        self.assertIn("--plan", done.stderr)

    def test_a_missing_or_doubled_scene_is_refused(self):
        done = self.merge("half", "sf1")
        self.assertEqual(done.returncode, 2)
        self.assertIn("missing", done.stderr)
        done = self.merge("twice", "sf1", "sf1", "sf2")
        self.assertEqual(done.returncode, 2)
        self.assertIn("twice", done.stderr)

    def test_a_plan_csv_that_is_not_the_swept_one_is_refused(self):
        folder = os.path.join(self.dir, "edited")
        shutil.copytree(os.path.join(self.dir, "sf2"), folder)
        with open(os.path.join(folder, "plan.csv"), "a") as f:
            f.write("# edited after the sweep\n")
        done = self.merge("edited-merge", "sf1", "edited")
        self.assertEqual(done.returncode, 2)
        self.assertIn("not the plan its sweep.txt names", done.stderr)


if __name__ == "__main__":
    unittest.main()
