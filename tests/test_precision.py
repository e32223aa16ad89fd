"""Published numbers carry the precision of their quantity, declared once (dcfpb.audit.precision)."""

from __future__ import annotations

import csv
import io
import math
import random
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from dcfpb.audit.precision import (
    COUNT,
    DEFAULT,
    GRID_CELL,
    LENGTH,
    OPTIMISED,
    RESIDUAL,
    TEMPERATURE,
    THESIS,
    cell_columns,
    format_cell,
    precision_for,
    published_frame,
    published_json,
    significant_digits,
)
from dcfpb.audit.provenance.writers import markdown_table
from dcfpb.audit.report_check import NOT_PIPELINE, NUMBER, cells, comparable, compare_text

REPO = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    ("column", "table", "value", "text"),
    [
        ("d_1d_mm_thesis_mu0", "table_4-10", 322.68087738689667, "322.7"),
        ("T_1D_C_thesis_mu0", "table_B-1", 75.34309149536577, "75.3"),
        ("a_1d_g_thesis_mu0", "table_4-10", 0.03159663171228562, "0.0316"),
        ("mu0_calibrated_mu0", "table_4-10", 0.018511272778885306, "0.01851"),
        ("d2d_d1d_thesis_mu0", "table_4-10", 1.286443178334458, "1.286"),
        ("E_input_1D_J", "decomposition_set_cases", 315515.44413548365, "315500"),
        ("d_1d_gap_pct_thesis_mu0", "table_4-10", -27.946240530320154, "-27.9"),
        ("mu_n_T05_thesis_mu0_simplified", "table_4-7", 0.01499999960235106, "0.015"),
        ("amplitude_protocol_mm", "table_2-2", 199.9999999907941, "200.0"),
        ("period_protocol_s", "table_2-2", 62.83185307179639, "62.832"),
        ("n_records", "table_4-10", 20.0, "20"),
        ("mu0_thesis", "table_4-7", 0.40800000000000003, "0.408"),
        ("T0_listed_phi200_c", "table_2-2", 19.81, "19.81"),  # a thesis value keeps the thesis's digits
        ("top_shrink", "bench", 0.977665, "0.978"),
        ("d_1d_mm", "t", -1e-9, "0.0"),
    ],
)
def test_quantities_print_at_their_precision(column, table, value, text):
    assert format_cell(value, column, table) == text


def test_rules_name_the_quantity_by_its_unit():
    assert precision_for("d_max_1D_mm") is LENGTH
    assert precision_for("T_max_C_precise") is TEMPERATURE
    assert precision_for("T_1D_C_thesis_mu0") is TEMPERATURE  # computed with the thesis's mu0
    assert precision_for("d_1d_mm_thesis") is THESIS  # the thesis's own value
    assert precision_for("mu_n_thesis_mu0") is GRID_CELL and GRID_CELL.exact
    assert precision_for("rsn") is COUNT and COUNT.exact
    assert precision_for("planted_params", "bench") is OPTIMISED
    assert precision_for("planted_params", "table_4-10") is DEFAULT


def test_missing_values_text_and_bools_are_published_as_they_are():
    assert format_cell(float("nan"), "d_mm") == ""
    assert format_cell(pd.NA, "d_mm") == ""
    assert format_cell(None, "d_mm") == ""
    assert format_cell("withheld", "T_1D_C") == "withheld"
    assert format_cell(np.bool_(True), "cooler_2d") == "True"
    assert format_cell(np.int64(7), "n_records") == "7"
    assert format_cell({"strength": 0.34738018915353597}, "planted_params", "bench") == "{'strength': 0.347}"


def test_formatting_is_idempotent_and_within_half_a_unit():
    """Printing a printed value again gives the same text; the rounding error is at most half a unit."""
    rng = random.Random(7)
    for column in ("d_1d_mm", "a_1d_g", "mu0", "T_C", "Tb_s", "x_pct", "E_kJ", "ratio"):
        prec = precision_for(column)
        for _ in range(300):
            v = rng.choice([-1, 1]) * 10 ** rng.uniform(-4, 5)
            text = prec.format(v)
            assert prec.format(float(text)) == text, (column, v, text)
            assert abs(float(text) - v) <= 0.5 * 10 ** -prec.places(v) * (1 + 1e-9), (column, v, text)


def test_published_frame_keeps_strings_and_formats_the_index():
    df = pd.DataFrame({"d_1d_mm": [1.25, np.nan], "status": ["ok", "missing"]}, index=pd.Index([3.0, 6.0], name="Tb_s"))
    out = published_frame(df, "t")
    assert out.to_dict("list") == {"Tb_s": ["3.0", "6.0"], "d_1d_mm": ["1.2", ""], "status": ["ok", "missing"]}


def _long_table(residual_mm: float, peak_mm: float) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "quantity": ["mu_upper", "D_M_lower_mm", "residual_lower_mm"],
            "value": [0.111312, peak_mm, residual_mm],
            "unit": ["1", "mm", "mm"],
        }
    )


def test_a_long_table_publishes_each_value_at_the_precision_of_its_quantity():
    df = _long_table(29.884, 525.9137)
    assert published_frame(df, "t")["value"].tolist() == ["0.1113", "525.9", "30"]
    assert "| residual_lower_mm | 30 | mm |" in markdown_table(df, "t")
    assert cell_columns(["quantity", "value", "unit"], ["residual_lower_mm", "30", "mm"])[1] == "residual_lower_mm"
    assert precision_for("residual (mm), mean / max") is RESIDUAL
    assert precision_for("share of residual") is DEFAULT  # a diagnosis' force residual is not a displacement


@pytest.mark.parametrize("suffix", [".csv", ".md"])
def test_a_residual_moves_within_its_precision_where_a_peak_displacement_may_not(suffix):
    """A residual displacement ends a stick-slip history (20 % or 1 mm); a peak displacement carries 0.1 mm."""

    def text(df):
        return published_frame(df, "t").to_csv(index=False) if suffix == ".csv" else markdown_table(df, "t")

    committed = text(_long_table(29.45, 525.9))
    assert compare_text(committed, text(_long_table(25.0, 525.9)), suffix, "t").ok
    assert not compare_text(committed, text(_long_table(22.0, 525.9)), suffix, "t").ok
    assert not compare_text(committed, text(_long_table(29.45, 526.2)), suffix, "t").ok


def test_published_json_rounds_by_key():
    obj = {"d_1d_mm": 180.13439867419962, "n_records": 20, "Rs_mm": [1117.8240587618982], "rule": "x"}
    assert published_json(obj) == {"d_1d_mm": 180.1, "n_records": 20, "Rs_mm": [1117.8], "rule": "x"}


# --------------------------------------------------------------------------- every published table
def _published() -> list[str]:
    out = subprocess.run(["git", "ls-files", "reports"], cwd=REPO, capture_output=True, text=True, check=True)
    return [p for p in out.stdout.split() if p.endswith((".csv", ".md")) and not p.startswith(NOT_PIPELINE)]


def _is_number(text: str) -> bool:
    try:
        return math.isfinite(float(text)) and NUMBER.fullmatch(text.strip()) is not None
    except ValueError:
        return False


def _assert_within_precision(cell: str, col: str, table: str, where: str) -> None:
    """``cell`` shows no more decimal places than its column's rule keeps (fewer: a thesis value's text)."""
    prec = precision_for(col, table)
    shown = len(cell.lower().split("e")[0].split(".")[1]) if "." in cell else 0
    assert shown <= max(prec.places(float(cell)), 0), f"{where} column {col}: {cell} ({prec.quantity})"


@pytest.mark.parametrize("path", _published())
def test_no_published_number_carries_more_digits_than_its_quantity(path):
    """Every number of a table column prints as its precision rule prints it; free text at most 6 digits."""
    text = (REPO / path).read_text(encoding="utf-8")
    lines = comparable(text)
    table = Path(path).stem
    if path.endswith(".csv"):
        rows = list(csv.reader(io.StringIO(text)))
        header = rows[0] if rows else []
        for i, row in enumerate(rows[1:], start=2):
            names = cell_columns(header, row)
            for col, cell in zip(names, row, strict=False):
                if _is_number(cell) and "." in cell:
                    _assert_within_precision(cell, col, table, f"{path}:{i}")
        return
    for i, line_cells in enumerate(cells(lines, ".md"), start=1):
        for col, cell in line_cells:
            for tok in NUMBER.findall(cell):
                if "." not in tok:
                    continue  # integers: counts, identifiers, years
                assert significant_digits(tok) <= 6, f"{path}:{i} {tok} ({col or 'text'})"
                if col and col != "\0header" and _is_number(cell):
                    _assert_within_precision(cell, col, table, f"{path}:{i}")
