"""tests/MODULES.csv: every module of the layer folders has a test file that names it.

A module is a path of core/ io/ rays/ baselines/ linespace/ harness/ without its ending
(core/aabb for core/aabb.h and core/aabb.cpp). The table gives each module its test file;
a .cpp without a header of its own (a command, main.cpp) gives the module whose header it
implements as `part_of`. Checked both ways: every module has exactly one row and every row
a module; the test file exists and names the module (or its part_of): it is
tests/test_<name>.cpp, or its text holds <module>.h or <module>.cpp; and a test file named
after a module is that module's test in the table. The checks are also run on a small tree
here, so that each kind of gap is seen to fail.
"""
import csv
import os
import unittest

from fixtures import TempTree

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LAYERS = ("core", "io", "rays", "baselines", "linespace", "harness")
TABLE = os.path.join("tests", "MODULES.csv")


def modules_of(root):
    """{module: whether it has a header}, for every .h and .cpp of the layer folders."""
    found = {}
    for layer in LAYERS:
        for folder, _, files in os.walk(os.path.join(root, layer)):
            for name in files:
                stem, ending = os.path.splitext(name)
                if ending in (".h", ".cpp"):
                    module = os.path.relpath(os.path.join(folder, stem), root).replace(os.sep, "/")
                    found[module] = found.get(module, False) or ending == ".h"
    return found


def read_table(root):
    """The table's rows as dicts (module, test, part_of); lines starting with # are comments."""
    with open(os.path.join(root, TABLE), newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def names(test_path, text, module):
    """Whether the test file names the module: by its own name or by the module's files."""
    base = module.rsplit("/", 1)[-1]
    return os.path.basename(test_path) == f"test_{base}.cpp" or f"{module}.h" in text or f"{module}.cpp" in text


def row_problems(root, row, modules):
    """What is wrong with one row of the table."""
    module, test, part_of = row["module"], row["test"], (row.get("part_of") or "").strip()
    if module not in modules:
        return [f"{TABLE}: {module} is no module of the layer folders"]
    if part_of and (modules[module] or not modules.get(part_of)):
        return [f"{TABLE}: {module} has part_of {part_of}, but only a .cpp without a header may be part "
                f"of a module with one"]
    path = os.path.join(root, test)
    if not os.path.isfile(path):
        return [f"{TABLE}: {module}: no test file {test}"]
    with open(path, errors="replace") as f:
        text = f.read()
    if not names(test, text, part_of or module):
        return [f"{test} does not name {part_of or module} (include {part_of or module}.h or mention it)"]
    return []


def problems(root):
    """Every gap between the layer folders, the table and the test files; empty when none."""
    modules, rows = modules_of(root), read_table(root)
    out, seen = [], {}
    for row in rows:
        if row["module"] in seen:
            out.append(f"{TABLE}: {row['module']} has two rows")
        seen[row["module"]] = row["test"]
        out += row_problems(root, row, modules)
    out += [f"{TABLE}: no row for {m}" for m in sorted(set(modules) - set(seen))]
    by_base = {}
    for m in modules:
        by_base.setdefault(m.rsplit("/", 1)[-1], []).append(m)
    for name in sorted(os.listdir(os.path.join(root, "tests"))):
        base = name[len("test_"):-len(".cpp")] if name.startswith("test_") and name.endswith(".cpp") else None
        for m in by_base.get(base, []):
            if seen.get(m, f"tests/{name}") != f"tests/{name}":
                out.append(f"tests/{name} is named after {m}, but {TABLE} gives {m} the test {seen[m]}")
    return out


class ModuleTests(unittest.TestCase):
    def test_every_module_of_the_repository_has_a_test_that_names_it(self):
        self.assertEqual(problems(ROOT), [])

    def test_the_table_holds_every_module_once(self):
        rows = read_table(ROOT)
        self.assertEqual(sorted(r["module"] for r in rows), sorted(modules_of(ROOT)))


class ChecksOnASmallTree(unittest.TestCase):
    """Each kind of gap, made on purpose in a tree of three modules, is reported."""

    def setUp(self):
        self.tree = TempTree("lsb_module_tests_")
        for rel, text in {"core/vec.h": "", "core/aabb.h": "", "core/aabb.cpp": "",
                          "harness/cli.h": "", "harness/main.cpp": "",
                          "tests/test_vec.cpp": "// the vectors\n",
                          "tests/test_boxes.cpp": '#include "core/aabb.h"\n',
                          "tests/test_cli.cpp": "// the command line\n"}.items():
            self.tree.write(rel, text)
        self.rows = {"core/vec": "tests/test_vec.cpp,", "core/aabb": "tests/test_boxes.cpp,",
                     "harness/cli": "tests/test_cli.cpp,", "harness/main": "tests/test_cli.cpp,harness/cli"}

    def tearDown(self):
        self.tree.remove()

    def check(self):
        lines = ["# a comment", "module,test,part_of"] + [f"{m},{t}" for m, t in self.rows.items()]
        self.tree.write(TABLE, "\n".join(lines) + "\n")
        return problems(self.tree.root)

    def test_a_complete_table_passes(self):
        self.assertEqual(self.check(), [])

    def test_a_module_without_a_row_fails(self):
        del self.rows["core/aabb"]
        self.assertEqual(self.check(), [f"{TABLE}: no row for core/aabb"])

    def test_a_row_without_a_module_fails(self):
        self.rows["core/gone"] = "tests/test_vec.cpp,"
        self.assertIn("core/gone is no module", " ".join(self.check()))

    def test_a_missing_test_file_fails(self):
        self.rows["core/aabb"] = "tests/test_aabb.cpp,"
        self.assertIn("no test file tests/test_aabb.cpp", " ".join(self.check()))

    def test_a_test_that_does_not_name_its_module_fails(self):
        self.rows["core/aabb"] = "tests/test_vec.cpp,"
        self.assertIn("tests/test_vec.cpp does not name core/aabb", " ".join(self.check()))

    def test_a_test_named_after_a_module_must_be_its_test(self):
        self.tree.write("tests/test_aabb.cpp", '#include "core/aabb.h"\n')
        self.assertIn("tests/test_aabb.cpp is named after core/aabb", " ".join(self.check()))

    def test_part_of_is_only_for_a_cpp_without_a_header(self):
        self.rows["core/aabb"] = "tests/test_cli.cpp,harness/cli"
        self.assertIn("only a .cpp without a header", " ".join(self.check()))


if __name__ == "__main__":
    unittest.main()
