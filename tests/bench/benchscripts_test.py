#!/usr/bin/env python3
"""Laws of app/bench/scripts as a whole: every file there is reached from `make bench` or a
`make bench-*` target (named in its recipe, or by a file so reached), and each opens with a
header of at most ten lines (a docstring or a comment block) that says what it measures."""
import os
import re
import unittest

SOURCE = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCRIPTS = os.path.join(SOURCE, "app", "bench", "scripts")


def bench_recipes():
    """The recipe text of every Makefile target named bench or bench-*."""
    text, target = {}, None
    with open(os.path.join(SOURCE, "Makefile")) as f:
        for line in f:
            m = re.match(r"^([A-Za-z0-9_.-]+):", line)
            if m:
                target = m.group(1)
            elif not line.startswith("\t"):
                target = None if line.strip() and not line.startswith("#") else target
            if target and (target == "bench" or target.startswith("bench-")):
                text[target] = text.get(target, "") + line
    return text


def header(path):
    """The lines of the file's opening docstring or comment block, closing quotes left out."""
    with open(path) as f:
        lines = f.read().split("\n")
    if lines and lines[0].startswith("#!"):
        lines = lines[1:]
    if lines and lines[0].startswith('"""'):
        end = next(k for k, l in enumerate(lines) if l.rstrip().endswith('"""') and (k > 0 or l.count('"""') == 2))
        return lines[:end + 1] if lines[end].strip() != '"""' else lines[:end]
    marks = ("/*", "*", "*/") if path.endswith(".c") else ("#",)
    return lines[:next((k for k, l in enumerate(lines) if not l.lstrip().startswith(marks)), len(lines))]


class BenchScripts(unittest.TestCase):
    def test_everyScriptIsReachedFromAMakeBenchTarget(self):
        files = sorted(f for f in os.listdir(SCRIPTS) if not f.startswith(".") and f != "__pycache__")
        reached, todo = set(), [" ".join(bench_recipes().values())]
        while todo:
            text = todo.pop()
            for f in files:
                stem = os.path.splitext(f)[0]
                if f not in reached and (f in text or re.search(r"\bimport %s\b" % re.escape(stem), text)):
                    reached.add(f)
                    with open(os.path.join(SCRIPTS, f)) as g:
                        todo.append(g.read())
        self.assertEqual(sorted(set(files) - reached), [], "not run by make bench or a make bench-* target")

    def test_everyScriptOpensWithAShortHeader(self):
        for f in sorted(os.listdir(SCRIPTS)):
            if f.startswith(".") or f == "__pycache__":
                continue
            with self.subTest(script=f):
                h = header(os.path.join(SCRIPTS, f))
                self.assertGreaterEqual(len(h), 1, "no header")
                self.assertLessEqual(len(h), 10, "a header of more than ten lines: move the reasoning to a README")


if __name__ == "__main__":
    unittest.main()
