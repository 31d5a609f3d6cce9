"""Lists the functions longer than the house limit (CONTRIBUTING.md: "Functions stay under about 60 lines").

  python3 scripts/lsb check functions [--max N] [ROOT]     (default: 60 lines, this repository)

Reads the C++ of core/ io/ rays/ baselines/ linespace/ harness/ and the Python of scripts/
(files with a .py ending or a python shebang). A function's length is its lines from the
signature to the closing brace (C++) or to its last statement (Python); a lambda or a nested
function counts in the function that holds it. A function that is long by design (a hot
traversal loop that reads top to bottom, a data table) says so on the line above it:

    // long by design: <why>          (C++; Python: # long by design: <why>)

and is left out. Prints one line per function over the limit and exits 1 when there is any.
The C++ reading is a brace count after stripping comments and string literals, not a parser:
good enough for this codebase's formatting (clang-format), tested in tests/python.
Python 3 standard library only.
"""
import ast
import os
import re
import sys

from lsb.paths import ROOT

CPP_FOLDERS = ("core", "io", "rays", "baselines", "linespace", "harness", "examples")
CPP_ENDINGS = (".h", ".hpp", ".cpp", ".cc")
MARKER = "long by design:"
SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b[^()]*$")
STRIPPED = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)


def blank(match):
    """A comment or literal as spaces, keeping its newlines so line numbers stay."""
    return re.sub(r"[^\n]", " ", match.group(0))


def cpp_functions(text):
    """(name, first line, last line) of every function body at namespace or class scope."""
    code = STRIPPED.sub(blank, re.sub(r'R"(\w*)\((?:.|\n)*?\)\1"', blank, text))
    stack, out, since = [], [], 0  # stack: "scope", "function" or "block" per open brace
    line_of = lambda pos: code.count("\n", 0, pos) + 1
    for m in re.finditer(r"[{};]", code):
        ch, head = m.group(0), code[since:m.start()]
        since = m.end()
        if ch == ";":
            continue
        if ch == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "function":
                    out.append((name, start, line_of(m.start())))
            continue
        outer_is_scope = all(k == "scope" for k, _, _ in stack)
        if SCOPE.search(head.strip()) or (head.strip().startswith("extern") and "(" not in head):
            stack.append(("scope", 0, ""))
        elif outer_is_scope and "(" in head and not head.strip().startswith("="):
            name = re.findall(r"([~\w:]+)\s*\(", head)
            signature = re.sub(r"\b(public|private|protected)\s*:(?!:)", blank, head)
            start = line_of(m.start() - len(head) + (len(signature) - len(signature.lstrip())))
            stack.append(("function", start, name[0] if name else "?"))
        else:
            stack.append(("block", 0, ""))
    return out


def python_functions(text):
    tree = ast.parse(text)
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            first = min([node.lineno] + [d.lineno for d in node.decorator_list])
            yield node.name, first, node.end_lineno, node


def top_level_python(text):
    """Python functions not nested in another function (methods count as their own)."""
    nested = set()
    for name, first, last, node in python_functions(text):
        for inner in ast.walk(node):
            if inner is not node and isinstance(inner, (ast.FunctionDef, ast.AsyncFunctionDef)):
                nested.add(id(inner))
    return [(n, f, l) for n, f, l, node in python_functions(text) if id(node) not in nested]


def marked(lines, first):
    return first >= 2 and MARKER in lines[first - 2]


def files(root):
    for folder in CPP_FOLDERS:
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, folder)):
            dirnames.sort()
            for name in sorted(filenames):
                if name.endswith(CPP_ENDINGS):
                    yield os.path.join(dirpath, name), "cpp"
    for dirpath, dirnames, filenames in os.walk(os.path.join(root, "scripts")):
        dirnames[:] = sorted(d for d in dirnames if d != "__pycache__")
        for name in sorted(filenames):
            path = os.path.join(dirpath, name)
            with open(path, encoding="utf-8", errors="replace") as f:
                first = f.readline()
            if name.endswith(".py") or (first.startswith("#!") and "python" in first):
                yield path, "python"


def long_functions(root, limit):
    out = []
    for path, language in files(root):
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        lines = text.split("\n")
        found = cpp_functions(text) if language == "cpp" else top_level_python(text)
        rel = os.path.relpath(path, root).replace(os.sep, "/")
        for name, first, last in found:
            length = last - first + 1
            if length > limit and not marked(lines, first):
                out.append((rel, first, name, length))
    return out


def main(argv):
    args = argv[1:]
    limit = 60
    if args[:1] in (["-h"], ["--help"]) or len(args) > 3:
        print(__doc__)
        return 2
    if args[:1] == ["--max"]:
        if len(args) < 2 or not args[1].isdigit():
            print("check functions: --max takes a number of lines", file=sys.stderr)
            return 2
        limit, args = int(args[1]), args[2:]
    root = args[0] if args else ROOT
    found = long_functions(root, limit)
    for rel, line, name, length in found:
        print("%s:%d: %s is %d lines (limit %d)" % (rel, line, name, length, limit))
    if found:
        print("check functions: %d function(s) over %d lines; cut them at their seams, or mark a "
              "hot loop or a data table '%s <why>' on the line above" % (len(found), limit, MARKER))
        return 1
    return 0
