"""python/lsbench_files.py against lsbench itself: it reads the batches `lsbench record` writes
and the hit files `lsbench trace` writes, writes byte-identical hit files from what it read,
and `lsbench check` passes them, and fails a wrong answer written with it."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
import lsbench_files as lf  # noqa: E402

LSBENCH = os.environ.get("LSBENCH", os.path.join(ROOT, "build", "harness", "lsbench"))


def lsbench(*args):
    return subprocess.run([LSBENCH, *args], capture_output=True, text=True)


@unittest.skipUnless(os.path.exists(LSBENCH), "needs the lsbench binary (LSBENCH)")
class LsbenchFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="lsb_files_")
        cls.rays, cls.hits = os.path.join(cls.dir, "rays"), os.path.join(cls.dir, "hits")
        for args in (("record", "--scene", "sphereflake:1", "--out", cls.rays, "--res", "16", "--bounces", "1"),
                     ("trace", "--scene", "sphereflake:1", "--rays", cls.rays, "--accel", "grid", "--out", cls.hits)):
            r = lsbench(*args)
            assert r.returncode == 0, r.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def check(self, hits):
        return lsbench("check", "--scene", "sphereflake:1", "--rays", self.rays, "--hits", hits)

    def test_hit_files_written_from_what_was_read_are_the_same_bytes_and_pass(self):
        out = os.path.join(self.dir, "again")
        os.makedirs(out, exist_ok=True)
        for name in ("primary", "bounce1", "shadow"):
            batch = lf.read_batch(os.path.join(self.rays, name + ".rays"))
            self.assertEqual(batch.name, name)
            self.assertEqual(len(batch.rays), 256 if name == "primary" else len(batch.rays))
            answers = lf.read_hits(os.path.join(self.hits, name + ".hits"), batch)
            self.assertTrue(any(a is not None for a in answers), name + ": nothing hit, the test tests little")
            lf.write_hits(os.path.join(out, name + ".hits"), batch, answers)
            with open(os.path.join(self.hits, name + ".hits"), "rb") as a, open(os.path.join(out, name + ".hits"), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)
        r = self.check(out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("primary: 256 rays, 0 mismatches", r.stdout)

    def test_a_wrong_answer_written_from_python_fails_the_check(self):
        out = os.path.join(self.dir, "wrong")
        shutil.copytree(self.hits, out, dirs_exist_ok=True)
        batch = lf.read_batch(os.path.join(self.rays, "primary.rays"))
        answers = lf.read_hits(os.path.join(out, "primary.hits"), batch)
        ray = next(i for i, a in enumerate(answers) if a is not None)
        answers[ray] = None  # a hit reported as a miss
        lf.write_hits(os.path.join(out, "primary.hits"), batch, answers)
        r = self.check(out)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("mismatch", r.stderr)
        shadow = lf.read_batch(os.path.join(self.rays, "shadow.rays"))
        with self.assertRaises(ValueError):  # another batch's answers
            lf.read_hits(os.path.join(out, "primary.hits"), shadow)
        with self.assertRaises(ValueError):
            lf.write_hits(os.path.join(out, "x.hits"), batch, answers[:-1])


if __name__ == "__main__":
    unittest.main()
