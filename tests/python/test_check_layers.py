"""`scripts/lsb check layers` (lsb/checks/layers.py): the real tree keeps to its layers, and each kind of breach fails."""
import os
import subprocess
import sys
import unittest

from fixtures import TempTree

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CHECK = [os.path.join(ROOT, "scripts", "lsb"), "check", "layers"]


def run(root):
    p = subprocess.run([sys.executable, *CHECK, root], capture_output=True, text=True)
    return p.returncode, p.stdout


class CheckLayers(unittest.TestCase):
    def setUp(self):
        self.tree = TempTree("lsb_layers_")
        self.root = self.tree.root
        for f in ("core/ray.h", "io/obj_reader.h", "rays/batch_file.h", "baselines/grid.h",
                  "linespace/shaft.h", "harness/registry.cpp", "harness/bench.cpp",
                  "harness/commands/commands.h"):
            self.write(f, "#pragma once\n")

    def tearDown(self):
        self.tree.remove()

    def write(self, rel, text):
        self.tree.write(rel, text)

    def assert_breach(self, rel, include, words):
        self.write(rel, '#include <vector>\n#include "%s"\n' % include)
        status, out = run(self.root)
        self.assertEqual(status, 1, out)
        self.assertIn("%s:2:" % rel, out)
        self.assertIn(words, out)

    def test_the_repository_keeps_to_its_layers(self):
        status, out = run(ROOT)
        self.assertEqual(status, 0, out)

    def test_a_clean_tree_passes(self):
        self.write("linespace/ntree.cpp", '#include "core/ray.h"\n#include "io/obj_reader.h"\n')
        self.write("harness/registry.cpp", '#include "baselines/grid.h"\n#include "linespace/shaft.h"\n')
        self.write("harness/cli.cpp", '#include "harness/commands/commands.h"\n')
        self.write("harness/commands/bench_command.cpp", '#include "harness/commands/commands.h"\n')
        self.write("tests/test_bench.cpp", '#include "harness/commands/commands.h"\n')
        self.assertEqual(run(self.root)[0], 0)

    def test_core_includes_nothing_above_it(self):
        self.assert_breach("core/scene.h", "io/obj_reader.h", "core/ may include only core/")

    def test_io_does_not_reach_the_harness(self):
        self.assert_breach("io/loader.cpp", "harness/bench.cpp", "io/ may include only core/, io/")

    def test_structures_do_not_include_each_other(self):
        self.assert_breach("baselines/grid.cpp", "linespace/shaft.h", "baselines/ may include only")
        self.write("baselines/grid.cpp", "\n")
        self.assert_breach("linespace/tree.cpp", "baselines/grid.h", "linespace/ may include only")

    def test_only_the_registry_includes_the_structures(self):
        self.assert_breach("harness/bench.cpp", "linespace/shaft.h", "only harness/registry.cpp")

    def test_only_the_dispatcher_includes_the_commands(self):
        self.assert_breach("harness/bench.cpp", "harness/commands/commands.h", "only harness/cli.cpp")

    def test_examples_include_only_what_is_installed(self):
        self.write("harness/bench.h", "#pragma once\n")
        self.assert_breach("examples/bvh2/bvh2.cpp", "harness/bench.h", "only the installed")
        self.assert_breach("examples/bvh2/bvh2.cpp", "linespace/shaft.h", "examples/ may include only")

    def test_includes_are_written_from_the_root(self):
        self.assert_breach("core/aabb.h", "ray.h", "from the repository root")

    def test_an_include_names_an_existing_file(self):
        self.assert_breach("rays/recorder.cpp", "core/no_such.h", "no such file")


if __name__ == "__main__":
    unittest.main()
