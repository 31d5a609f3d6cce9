"""python/lsbench_files.py against lsbench itself: it reads the batches `lsbench record` writes
and the hit files `lsbench trace` writes, writes byte-identical hit files from what it read,
and `lsbench check` passes them, and fails a wrong answer written with it. Both paths: the
standard library's lists, and numpy's arrays (the same rays, the same bytes, the same errors).
Debian's python3-numpy belongs to /usr/bin/python3: under another python3 without numpy (CTest's
may be pyenv's) the test runs itself again under /usr/bin/python3, as scripts/report does."""
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
from unittest import mock

try:
    import numpy as np
except ImportError:
    np = None
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(__file__)] + sys.argv[1:])

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
import lsbench_files as lf  # noqa: E402

LSBENCH = os.environ.get("LSBENCH", os.path.join(ROOT, "build", "harness", "lsbench"))


def lsbench(*args):
    return subprocess.run([LSBENCH, *args], capture_output=True, text=True)


class Recorded(unittest.TestCase):
    """A batch set of sphereflake:1 from `lsbench record` and the grid's hit files to it."""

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


@unittest.skipUnless(os.path.exists(LSBENCH), "needs the lsbench binary (LSBENCH)")
class LsbenchFiles(Recorded):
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

    def test_the_standard_library_path_needs_no_numpy_and_numpy_true_says_what_is_missing(self):
        path = os.path.join(self.rays, "primary.rays")
        with mock.patch.dict(sys.modules, {"numpy": None}):  # import numpy fails as where it is absent
            batch = lf.read_batch(path)
            self.assertIsInstance(batch.rays, list)
            lf.write_hits(os.path.join(self.dir, "nonumpy.hits"), batch, lf.read_hits(os.path.join(self.hits, "primary.hits"), batch))
            with self.assertRaisesRegex(ImportError, r"read_batch\(numpy=True\) needs numpy .*python3-numpy"):
                lf.read_batch(path, numpy=True)
            with self.assertRaisesRegex(ImportError, "needs numpy"):
                lf.write_hits(os.path.join(self.dir, "x.hits"), batch, t=[1.0] * 256, prim=[0] * 256)

    def test_numpy_is_exercised_where_scripts_setup_installed_it(self):
        status = subprocess.run(["dpkg-query", "-W", "-f=${Status}", "python3-numpy"], capture_output=True, text=True)
        if "install ok installed" in status.stdout:
            self.assertIsNotNone(np, "python3-numpy is installed but %s cannot import it" % sys.executable)


def as_records(rays):
    """The list path's rays packed back into the file's 32-byte records."""
    return b"".join(struct.pack("<8f", *org, tnear, *dir_, tfar) for org, tnear, dir_, tfar in rays)


@unittest.skipUnless(os.path.exists(LSBENCH), "needs the lsbench binary (LSBENCH)")
@unittest.skipIf(np is None, "numpy is absent here (python3-numpy, for /usr/bin/python3): only the standard-library path")
class LsbenchFilesNumpy(Recorded):
    def test_the_same_rays_as_the_lists(self):
        for name in ("primary", "bounce1", "shadow"):
            path = os.path.join(self.rays, name + ".rays")
            listed, arrays = lf.read_batch(path), lf.read_batch(path, numpy=True)
            for field in ("kind", "name", "scene_hash", "view", "resolution", "rays_crc", "any_hit"):
                self.assertEqual(getattr(listed, field), getattr(arrays, field), field)
            rays = arrays.rays
            self.assertEqual((rays.shape, rays.dtype.itemsize), ((len(listed.rays),), 32), name)
            self.assertEqual((rays["org"].shape, rays["dir"].dtype, rays["tfar"].shape), ((len(rays), 3), np.float32, (len(rays),)))
            self.assertEqual(rays.tobytes(), as_records(listed.rays), name)
            org, tnear, dir_, tfar = listed.rays[-1]
            self.assertEqual((tuple(rays["org"][-1]), rays["tnear"][-1], tuple(rays["dir"][-1]), rays["tfar"][-1]),
                             (org, tnear, dir_, tfar), name)
            rays["tfar"][0] = 1.0  # the array is the caller's: writable

    def test_the_same_hit_file_bytes_as_the_lists_and_check_passes_them(self):
        out = os.path.join(self.dir, "numpy")
        os.makedirs(out, exist_ok=True)
        misses = 0
        for name in ("primary", "bounce1", "shadow"):
            batch = lf.read_batch(os.path.join(self.rays, name + ".rays"), numpy=True)
            answers = lf.read_hits(os.path.join(self.hits, name + ".hits"), batch)
            misses += sum(a is None for a in answers)
            t = np.array([0.0 if a is None else a[0] for a in answers])  # a miss's t is not read: any
            prim = np.array([-1 if a is None else a[1] for a in answers], dtype=np.int64)  # -1: a miss
            lf.write_hits(os.path.join(out, name + ".hits"), batch, t=t, prim=prim)
            with open(os.path.join(self.hits, name + ".hits"), "rb") as a, open(os.path.join(out, name + ".hits"), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)
        self.assertGreater(misses, 0, "no miss written: the test tests half")
        r = self.check(out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("primary: 256 rays, 0 mismatches", r.stdout)
        with self.assertRaises(ValueError):  # one answer short
            lf.write_hits(os.path.join(out, "x.hits"), batch, t=t[:-1], prim=prim[:-1])
        with self.assertRaises(ValueError):  # both kinds of answers at once
            lf.write_hits(os.path.join(out, "x.hits"), batch, answers, t=t, prim=prim)

    def test_a_corrupt_batch_raises_the_same_error_on_both_paths(self):
        with open(os.path.join(self.rays, "primary.rays"), "rb") as f:
            data = bytearray(f.read())
        for offset, what in ((len(data) - 1, "corrupt rays"), (20, "corrupt header"), (0, "bad magic")):
            bad = bytearray(data)
            bad[offset] ^= 0x01
            path = os.path.join(self.dir, "bad.rays")
            with open(path, "wb") as f:
                f.write(bad)
            with self.subTest(what):
                with self.assertRaises(ValueError) as listed:
                    lf.read_batch(path)
                with self.assertRaises(ValueError) as arrays:
                    lf.read_batch(path, numpy=True)
                self.assertIn(what, str(listed.exception))
                self.assertEqual(str(listed.exception), str(arrays.exception))


if __name__ == "__main__":
    unittest.main()
