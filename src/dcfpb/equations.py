"""Map of the thesis equations to the code: which module, class or function cites each one.

The docstrings of dcfpb name the thesis equations they implement ("eq 2-7", "eqs 2-4..2-6",
"eq. 2-18", "equations (2-4)/(2-5)").  This module collects them into ``docs/equations.md``::

    python -m dcfpb.equations > docs/equations.md

tests/test_equations.py regenerates the map and compares it with the committed file, so a docstring
that starts or stops citing an equation shows up as a change of the map.
"""

from __future__ import annotations

import ast
import re
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent
_REF = r"\(?([0-9]+|[A-Z])-([0-9]+)\)?"
_SEP = r"\s*(?:\.\.|–|/|,|\band\b|\bto\b)\s*"
_CITATION = re.compile(r"\b(?:eqs?|eqns?|equations?)\.?\s*(" + _REF + r"(?:" + _SEP + _REF + r")*)", re.IGNORECASE)
_ONE = re.compile(_REF)


def cited_equations(text: str) -> list[str]:
    """Equation numbers cited in ``text``, ranges ("2-4..2-6") expanded, in order of appearance."""
    out: list[str] = []
    for m in _CITATION.finditer(text or ""):
        group = m.group(1)
        refs = [(r.group(1), int(r.group(2)), r.end()) for r in _ONE.finditer(group)]
        for i, (chapter, number, end) in enumerate(refs):
            out.append(f"{chapter}-{number}")
            nxt = refs[i + 1] if i + 1 < len(refs) else None
            if nxt and nxt[0] == chapter and re.match(r"\s*(?:\.\.|–|\bto\b)", group[end:]) and nxt[1] > number:
                out.extend(f"{chapter}-{k}" for k in range(number + 1, nxt[1]))
    return list(dict.fromkeys(out))


def _module_name(path: Path) -> str:
    parts = ["dcfpb", *path.relative_to(ROOT).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def equation_map(root: Path = ROOT) -> dict[str, list[str]]:
    """{equation: sorted names of the modules/classes/functions whose docstring cites it}."""
    found: dict[str, set[str]] = defaultdict(set)
    for path in sorted(root.rglob("*.py")):
        if "__pycache__" in path.parts or path == Path(__file__).resolve():
            continue  # this module's own docstring only shows the citation forms
        module = _module_name(path)
        tree = ast.parse(path.read_text(encoding="utf-8"))

        def visit(node, prefix):
            for child in ast.iter_child_nodes(node):
                if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                    name = f"{prefix}.{child.name}"
                    for eq in cited_equations(ast.get_docstring(child) or ""):
                        found[eq].add(name)
                    visit(child, name)

        for eq in cited_equations(ast.get_docstring(tree) or ""):
            found[eq].add(module)
        visit(tree, module)
    return {eq: sorted(found[eq]) for eq in sorted(found, key=_equation_order)}


def _equation_order(eq: str):
    chapter, number = eq.split("-")
    return (chapter.isalpha(), int(chapter) if chapter.isdigit() else chapter, int(number))


def markdown(mapping: dict[str, list[str]] | None = None) -> str:
    """docs/equations.md: one row per cited equation, the code that cites it."""
    mapping = equation_map() if mapping is None else mapping
    lines = [
        "# Thesis equations in the code",
        "",
        "Every equation of the thesis (numbered chapter-number, appendices A/B) that a docstring of `dcfpb` cites, "
        "with the modules, classes and functions whose docstring cites it. "
        "Generated from the docstrings by `python -m dcfpb.equations > docs/equations.md`; "
        "`tests/test_equations.py` fails when this file and the docstrings disagree.",
        "",
        f"{len(mapping)} equations.",
        "",
        "| Equation | Cited by |",
        "|---|---|",
    ]
    for eq, names in mapping.items():
        lines.append(f"| {eq} | " + ", ".join(f"`{n}`" for n in names) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    sys.stdout.write(markdown())
    return 0


if __name__ == "__main__":
    sys.exit(main())
