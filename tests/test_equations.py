"""docs/equations.md is what the docstrings cite (regenerate: python -m dcfpb.equations > docs/equations.md)."""

from pathlib import Path

from dcfpb.equations import cited_equations, markdown

DOC = Path(__file__).resolve().parents[1] / "docs" / "equations.md"


def test_citation_forms_and_ranges():
    assert cited_equations("eqs 2-4..2-6; eq. 2-18 and equations (2-4)/(2-5)") == ["2-4", "2-5", "2-6", "2-18"]
    assert cited_equations("(eqs 2-22, 3-11..3-13, 3-18)") == ["2-22", "3-11", "3-12", "3-13", "3-18"]
    assert cited_equations("no equation here, see Fig 2-7") == []


def test_committed_equation_map_matches_the_docstrings():
    assert DOC.read_text(encoding="utf-8") == markdown(), (
        "docs/equations.md is stale: python -m dcfpb.equations > docs/equations.md"
    )
