"""docs/equations.md is what the docstrings cite and data/raw/thesis_equations.csv says
(regenerate: python -m dcfpb.audit.equations > docs/equations.md); the table covers every numbered
equation of the thesis and every `implemented` row is cited by a docstring."""

from pathlib import Path

import pytest

from dcfpb.audit.equations import (
    EQUATIONS_CSV,
    cited_equations,
    equation_map,
    equation_table,
    markdown,
    thesis_equation_numbers,
)

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "equations.md"
THESIS = REPO.parent / "shared" / "thesis" / "thesis.md"  # the thesis text beside the checkout (shared/)


def test_citation_forms_and_ranges():
    assert cited_equations("eqs 2-4..2-6; eq. 2-18 and equations (2-4)/(2-5)") == ["2-4", "2-5", "2-6", "2-18"]
    assert cited_equations("(eqs 2-22, 3-11..3-13, 3-18)") == ["2-22", "3-11", "3-12", "3-13", "3-18"]
    assert cited_equations("no equation here, see Fig 2-7") == []


def test_thesis_equation_numbers_of_a_synthetic_text():
    text = "\n".join(
        [
            r"$$F = m a \tag{2-3}$$",
            r"$$\beta = 1.13 e^{-0.007 T}$$",
            "(2-6)",
            r"$$\mu \approx 0.79 \quad (2-14)$$",
            "garbled image text of an equation (3-4)",
            "Figure 2-21. A caption (2-9)",
            "as shown in Equation (2-8), the factor is",
            "Table 3-1. Orbit inputs (3-2)",
        ]
    )
    assert thesis_equation_numbers(text) == ["2-3", "2-6", "2-14", "3-4"]


def test_every_implemented_row_is_cited_and_every_citation_has_a_row():
    rows = {r["equation"]: r for r in equation_table()}
    cited = equation_map()
    assert [e for e, r in rows.items() if r["status"] == "implemented" and e not in cited] == []
    assert [e for e in cited if e not in rows] == []


def test_a_bad_status_is_refused_naming_the_row(tmp_path):
    bad = tmp_path / "eq.csv"
    bad.write_text("equation,quantity,status,reason\n2-4,gamma,done,x\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"eq.csv:2: status 'done'"):
        equation_table(bad)


@pytest.mark.skipif(not THESIS.is_file(), reason=f"thesis text not found at {THESIS}")
def test_every_numbered_equation_of_the_thesis_has_a_row():
    rows = {r["equation"] for r in equation_table(EQUATIONS_CSV)}
    numbers = thesis_equation_numbers(THESIS.read_text(encoding="utf-8"))
    assert len(numbers) > 40
    assert [e for e in numbers if e not in rows] == []


def test_committed_equation_map_matches_the_docstrings():
    assert DOC.read_text(encoding="utf-8") == markdown(), (
        "docs/equations.md is stale: python -m dcfpb.audit.equations > docs/equations.md"
    )
