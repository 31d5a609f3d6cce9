"""scripts/lsb/registry.py: the structures' defaults and canonical naming come from the lsbench
binary (`lsbench structures --json`), not from a copy in the scripts; `lsb perf` names its
variants with them; without a binary the tools say how to get one."""
import json
import os
import stat
import subprocess
import sys
import unittest

from fixtures import LSB, ROOT, SCRIPTS, TempTree

CODE = "import sys; sys.path.insert(0, %r); from lsb import registry, perf_sweep; print(%s)"


def ask(expression, lsbench=None):
    """Evaluates `expression` with lsb.registry and lsb.perf_sweep in a fresh interpreter whose
    LSBENCH is `lsbench` (default: the environment's); (exit status, stdout, stderr)."""
    env = dict(os.environ)
    if lsbench is not None:
        env["LSBENCH"] = lsbench
    p = subprocess.run([sys.executable, "-c", CODE % (SCRIPTS, expression)], capture_output=True, text=True, env=env,
                       cwd=ROOT)
    return p.returncode, p.stdout.strip(), p.stderr.strip()


class Registry(unittest.TestCase):
    def setUp(self):
        self.tree = TempTree("lsb_registry_")

    def tearDown(self):
        self.tree.remove()

    def fake_lsbench(self, leaf_default):
        """A stand-in lsbench whose registry says the N-tree's leaf defaults to `leaf_default`."""
        keys = [{"key": "N", "accepted": "N=2..16", "default": "8", "canonical": True, "help": ""},
                {"key": "leaf", "accepted": "leaf=1..4096", "default": leaf_default, "canonical": False, "help": ""}]
        doc = {"structures": [{"name": n, "help": "", "keys": keys} for n in ("ntree", "linespace")]}
        path = self.tree.write("lsbench", "#!/bin/sh\necho '%s'\n" % json.dumps(doc))
        os.chmod(path, os.stat(path).st_mode | stat.S_IEXEC)
        return path

    @unittest.skipUnless(os.environ.get("LSBENCH"), "needs LSBENCH (the CTest test sets it)")
    def test_the_real_registry_leaves_the_extensions_out_at_their_defaults(self):
        status, out, err = ask('registry.named_keys("linespace", "N=9,d=3,leaf=128,share=0,mode=paper,leaf=16,'
                               'share=10,mode=table", ("N",))')
        self.assertEqual(status, 0, err)
        self.assertEqual(out, "['d=3', 'leaf=16', 'share=10', 'mode=table']")
        status, out, err = ask('registry.default_of("ntree", "leaf"), registry.default_of("linespace", "mode")')
        self.assertEqual((status, out), (0, "128 paper"), err)

    def test_the_defaults_are_the_binarys_not_a_copy(self):
        fake = self.fake_lsbench("64")
        status, out, err = ask('perf_sweep.nd_leaf("ntree", "N=9,d=3"), perf_sweep.variant_label("ntree", '
                               '"N=9,d=3,leaf=64"), perf_sweep.variant_label("ntree", "N=9,d=3,leaf=128")', fake)
        self.assertEqual(status, 0, err)
        self.assertEqual(out, "('9', '3', '64') ntree ntree:leaf=128")

    def test_without_a_binary_it_says_how_to_get_one(self):
        status, _, err = ask('registry.default_of("ntree", "leaf")', os.path.join(self.tree.root, "none"))
        self.assertEqual(status, 1)
        self.assertIn("cannot run", err)
        self.assertIn("set LSBENCH", err)

    def test_a_binary_that_cannot_say_is_named(self):
        path = self.tree.write("old-lsbench", "#!/bin/sh\necho 'unknown command' >&2\nexit 2\n")
        os.chmod(path, os.stat(path).st_mode | stat.S_IEXEC)
        status, _, err = ask('registry.default_of("ntree", "leaf")', path)
        self.assertEqual(status, 1)
        self.assertIn("structures --json` exited 2", err)

    def test_lsb_lists_its_commands(self):
        p = subprocess.run([sys.executable, LSB, "--help"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        for name in ("report", "perf", "compare", "merge", "gate", "skip-table", "check"):
            self.assertIn("\n  %s " % name, p.stdout)
        p = subprocess.run([sys.executable, LSB, "no-such-command"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("unknown command 'no-such-command'", p.stderr)


if __name__ == "__main__":
    unittest.main()
