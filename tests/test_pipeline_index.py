"""reports/index.md rows: regenerated, not reproducible, reproducible but not made, an optional stage skipped."""

from dcfpb.audit.thesis_index import build_index
from dcfpb.opensees.stage import SKIP_REASON

ITEMS = [
    {
        "id": "fig_1-1",
        "kind": "figure",
        "number": "1-1",
        "chapter": "1",
        "section": "1.1",
        "caption": "photo",
        "status": "not_reproducible",
        "stage": "",
        "reason": "photo, nothing to compute",
        "note": "",
    },
    {
        "id": "fig_4-11",
        "kind": "figure",
        "number": "4-11",
        "chapter": "4",
        "section": "4.5",
        "caption": "spectra",
        "status": "reproducible",
        "stage": "spectra",
        "reason": "",
        "note": "",
    },
]


def test_an_optional_stage_that_is_not_installed_is_listed_as_skipped():
    extras = {
        "opensees": {
            "path": "reports/opensees/opensees.md",
            "rule": "",
            "caption": "dcfpb vs OpenSees",
            "skipped": SKIP_REASON,
        }
    }
    md, rows = build_index(
        ITEMS, {"fig_4-11": {"path": "reports/figures/fig_4-11.png", "rule": "plot_spectra_1d"}}, extras
    )
    assert (
        "| `reports/opensees/opensees.md` | dcfpb vs OpenSees (skipped: openseespy not installed "
        "(`pip install -e .[opensees]`)) |" in md
    )
    assert [r["state"] for r in rows] == ["not reproducible", "regenerated"]


def test_an_installed_optional_stage_links_its_output():
    extras = {"opensees": {"path": "reports/opensees/opensees.md", "rule": "compare_opensees", "caption": "x"}}
    md, _ = build_index(ITEMS, {}, extras)
    assert "| [`reports/opensees/opensees.md`](opensees/opensees.md) | x (rule `compare_opensees`) |" in md


def test_no_item_is_called_not_reproducible_for_want_of_a_rule():
    """A reason that says the inputs are there but nothing draws it is a missing rule, not a missing input."""
    import re
    from pathlib import Path

    from dcfpb.audit.thesis_index import load_thesis_items

    items = load_thesis_items(Path(__file__).resolve().parents[1] / "data" / "raw" / "thesis_items.csv")
    drawable = re.compile(r"not drawn yet|no rule (draws|makes|writes)|is now shipped|could be (drawn|made)", re.I)
    offenders = [it["id"] for it in items if it["status"] == "not_reproducible" and drawable.search(it["reason"])]
    assert not offenders, offenders


def test_the_index_counts_a_reproducible_item_without_a_file_as_not_yet_implemented():
    from dcfpb.audit.thesis_index import index_rows

    items = [
        {"id": "fig_4-6", "kind": "figure", "number": "4-6", "chapter": "4", "caption": "c", "status": "reproducible",
         "stage": "ground_motions", "reason": "", "note": ""},
    ]  # fmt: skip
    (row,) = index_rows(items, {})
    assert row["state"] == "not yet implemented" and "ground_motions" in row["detail"]
