"""Every function of the library reads as named steps: none is longer than a screen (80 lines)."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "dcfpb"
MAX_LINES = 80


def _functions(path: Path):
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            yield node.name, node.end_lineno - node.lineno + 1


def test_no_function_of_the_library_is_longer_than_80_lines():
    long = [
        f"{path.relative_to(SRC.parent)}: {name} ({lines} lines)"
        for path in sorted(SRC.rglob("*.py"))
        for name, lines in _functions(path)
        if lines > MAX_LINES
    ]
    assert not long, "split into named steps: " + "; ".join(long)


def test_the_length_check_sees_a_long_function(tmp_path):
    body = "\n".join(f"    x{i} = {i}" for i in range(MAX_LINES))
    (tmp_path / "m.py").write_text(f"def f():\n{body}\n", encoding="utf-8")
    assert [n for n, lines in _functions(tmp_path / "m.py") if lines > MAX_LINES] == ["f"]
