"""Map of the thesis equations to the code: which module, class or function cites each one.

The docstrings of dcfpb name the thesis equations they implement ("eq 2-7", "eqs 2-4..2-6",
"eq. 2-18", "equations (2-4)/(2-5)").  ``data/raw/thesis_equations.csv`` lists every numbered
equation of the thesis with its status (implemented / not needed / not reproducible) and a
one-line reason.  This module joins the two into ``docs/equations.md``::

    python -m dcfpb.audit.equations > docs/equations.md

tests/test_equations.py regenerates the map and compares it with the committed file, so a docstring
that starts or stops citing an equation shows up as a change of the map; it also checks that every
numbered equation of the thesis text has a row and every ``implemented`` row is cited.
"""

from __future__ import annotations

import ast
import csv
import re
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]  # the dcfpb package
EQUATIONS_CSV = ROOT.parents[1] / "data" / "raw" / "thesis_equations.csv"
STATUSES = ("implemented", "not needed", "not reproducible")
# numbered display equations of the thesis text: \tag{2-4}, or a line ending in "(2-6)" (alone, after
# "\quad" inside $$, or after the garbled text of an equation image), never a figure or table caption
_THESIS_NUMBER = re.compile(
    r"\\tag\{([0-9]+|[A-Z])-([0-9]+)\}"
    r"|^(?![ \t]*(?:\*\*)?(?:Figure|Table))[^\n]*?\(([0-9]+|[A-Z])-([0-9]+)\)[ \t]*(?:\$\$)?[ \t]*$",
    re.MULTILINE,
)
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


def thesis_equation_numbers(text: str) -> list[str]:
    """Numbers of the display equations of the thesis text (markdown), in thesis order, each once."""
    found = []
    for m in _THESIS_NUMBER.finditer(text):
        groups = [g for g in m.groups() if g is not None]
        found.append(f"{groups[0]}-{int(groups[1])}")
    return sorted(dict.fromkeys(found), key=_equation_order)


def equation_table(path: Path = EQUATIONS_CSV) -> list[dict[str, str]]:
    """Rows of data/raw/thesis_equations.csv (equation, quantity, status, reason); ValueError names a bad row."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    for i, row in enumerate(rows, start=2):
        if row.get("status") not in STATUSES:
            raise ValueError(f"{path}:{i}: status {row.get('status')!r}; expected one of {', '.join(STATUSES)}")
        if not (row.get("reason") or "").strip():
            raise ValueError(f"{path}:{i}: equation {row.get('equation')}: empty reason; expected one line")
    return rows


def markdown(mapping: dict[str, list[str]] | None = None, table: list[dict[str, str]] | None = None) -> str:
    """docs/equations.md: one row per thesis equation, its status, reason and the code that cites it."""
    mapping = equation_map() if mapping is None else mapping
    table = equation_table() if table is None else table
    rows = {r["equation"]: r for r in table}
    counts = {s: sum(r["status"] == s for r in table) for s in STATUSES}
    lines = [
        "# Thesis equations in the code",
        "",
        "Every numbered equation of the thesis (chapter-number) with its status and the modules, classes and "
        "functions of `dcfpb` whose docstring cites it. Status and reason: `data/raw/thesis_equations.csv`; "
        "citations: the docstrings. Generated by `python -m dcfpb.audit.equations > docs/equations.md`; "
        "`tests/test_equations.py` fails when this file, the table and the docstrings disagree.",
        "",
        f"{len(table)} equations: " + ", ".join(f"{n} {s}" for s, n in counts.items()) + f"; {len(mapping)} cited.",
        "",
        "| Equation | Quantity | Status | Reason | Cited by |",
        "|---|---|---|---|---|",
    ]
    for eq in sorted(set(rows) | set(mapping), key=_equation_order):
        row = rows.get(eq, {"quantity": "", "status": "(no row)", "reason": ""})
        cited = ", ".join(f"`{n}`" for n in mapping.get(eq, []))
        lines.append(f"| {eq} | {row['quantity']} | {row['status']} | {row['reason']} | {cited} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    sys.stdout.write(markdown())
    return 0


if __name__ == "__main__":
    sys.exit(main())
