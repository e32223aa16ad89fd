"""reports/index.md rows: regenerated, not reproducible, reproducible but not made, an optional stage skipped."""

from dcfpb.opensees.stage import SKIP_REASON
from dcfpb.thesis_index import build_index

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
