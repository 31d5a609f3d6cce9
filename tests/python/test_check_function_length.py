"""`scripts/lsb check functions` (lsb/checks/functions.py): the real tree keeps its functions short, a long one fails,
and what only looks like a function body (strings, comments, lambdas, marked hot loops) does not."""
import os
import subprocess
import sys
import unittest

from fixtures import TempTree

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CHECK = [os.path.join(ROOT, "scripts", "lsb"), "check", "functions"]


def run(root, *flags):
    p = subprocess.run([sys.executable, *CHECK, *flags, root], capture_output=True, text=True)
    return p.returncode, p.stdout


def cpp_function(name, body_lines, indent=""):
    body = "".join("%s    x += %d;\n" % (indent, i) for i in range(body_lines))
    return "%sint %s(int x) {\n%s%s    return x;\n%s}\n" % (indent, name, body, indent, indent)


class CheckFunctionLength(unittest.TestCase):
    def setUp(self):
        self.tree = TempTree("lsb_fnlen_")
        self.root = self.tree.root

    def tearDown(self):
        self.tree.remove()

    def write(self, rel, text):
        self.tree.write(rel, text)

    def test_the_repository_keeps_its_functions_short(self):
        status, out = run(ROOT)
        self.assertEqual(status, 0, out)

    def test_a_function_at_the_limit_passes_and_one_line_more_fails(self):
        self.write("core/a.cpp", "namespace lsb {\n" + cpp_function("fits", 57) + "}\n")  # 60 lines
        self.assertEqual(run(self.root), (0, ""))
        self.write("core/a.cpp", "namespace lsb {\n" + cpp_function("too_long", 58) + "}\n")
        status, out = run(self.root)
        self.assertEqual(status, 1, out)
        self.assertIn("core/a.cpp:2: too_long is 61 lines (limit 60)", out)

    def test_methods_after_access_specifiers_and_nested_scopes(self):
        text = ("namespace lsb {\nnamespace {\nclass Walker {\npublic:\n    int ok() { return 1; }\n\nprivate:\n"
                + cpp_function("Walker_step", 70, indent="    ") + "};\n}  // namespace\n}  // namespace lsb\n")
        self.write("linespace/w.h", text)
        status, out = run(self.root)
        self.assertEqual(status, 1, out)
        self.assertIn("linespace/w.h:8: Walker_step is 73 lines", out)

    def test_braces_in_strings_comments_and_lambdas_do_not_split_a_function(self):
        lines = ['    const char* s = "}}}{";  // } {\n', "    auto f = [&](int y) { return y + 1; };\n",
                 "    /* } */ char c = '}';\n"] * 22
        self.write("harness/s.cpp", "int tricky(int x) {\n" + "".join(lines) + "    return x;\n}\nint next() { return 0; }\n")
        status, out = run(self.root)
        self.assertEqual(status, 1, out)
        self.assertIn("harness/s.cpp:1: tricky is 69 lines", out)
        self.assertNotIn("next", out)

    def test_a_marked_function_is_left_out(self):
        self.write("linespace/t.cpp", "// long by design: the hot loop\n" + cpp_function("enter", 80))
        self.assertEqual(run(self.root), (0, ""))

    def test_python_scripts_by_ending_or_shebang(self):
        body = "".join("    x += %d\n" % i for i in range(70))
        self.write("scripts/tool", "#!/usr/bin/env python3\ndef main(x):\n" + body + "    return x\n")
        self.write("scripts/lib/mod.py", "class A:\n    def method(self, x):\n" + body.replace("    ", "        ")
                   + "        return x\n")
        self.write("scripts/run", "#!/usr/bin/env bash\n" + "echo\n" * 100)
        status, out = run(self.root)
        self.assertEqual(status, 1, out)
        self.assertIn("scripts/tool:2: main is 72 lines", out)
        self.assertIn("scripts/lib/mod.py:2: method is 72 lines", out)
        self.assertNotIn("scripts/run", out)

    def test_max_sets_the_limit(self):
        self.write("io/b.cpp", cpp_function("mid", 40))
        self.assertEqual(run(self.root)[0], 0)
        self.assertEqual(run(self.root, "--max", "30")[0], 1)


if __name__ == "__main__":
    unittest.main()
