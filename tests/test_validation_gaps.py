"""Gap-table builder: relative gaps, claims, trend-line mu0, and rows from small real runs."""

import math

import numpy as np
import pytest
import xarray as xr

from dcfpb.bearing.calibration import trend_line_intercept
from dcfpb.thesis.lab_tests import load_dependency_tests, load_thesis_values
from dcfpb.validation.gaps import _claim_verdict, gap_table
from dcfpb.validation.runs import Friction, ragged_dataset, run_history, run_lab_test
from dcfpb.validation.stage import LAB_POINT_FIELDS, LAB_UNITS


def test_trend_line_intercept_exact_on_a_line():
    t = np.array([1.0, 2.0, 3.0, 4.0])
    assert trend_line_intercept(t, 0.075 - 0.002 * t) == pytest.approx(0.075)


def test_claim_verdict():
    assert "agrees" in _claim_verdict(">1", {"simplified": 1.1}) and "DISAGREES" in _claim_verdict(
        "<1", {"constant": 1.2}
    )
    assert _claim_verdict("0.043", {"constant": 0.043}) == ""


def test_thesis_values_file():
    v = load_thesis_values()
    assert v["mu_n_spec_m"]["value"] == "0.043" and v["mu_n_spec_m"]["source"] == "experiment"
    assert v["T_T05_d"]["value"] == "103" and v["T_T05_d"]["source"] == "analysis"
    assert v["ratio_mu50a_mu400d"]["value"] == "1.19"


@pytest.fixture(scope="module")
def small_lab():
    tests = {t.test: t for t in load_dependency_tests()}
    runs, hists = [], []
    for test in ("T02", "T05"):
        for kind in ("precise", "simplified", "constant"):
            ds, info = run_lab_test(tests[test], "phi200", 200.0, kind, Friction(0.075, 0.043), dt_s=0.005)
            runs.append(info)
            hists.append({"time": ds["time"].values[::10], "mu": ds["mu"].values[::10]})
    return ragged_dataset(runs, hists, 0.05, LAB_UNITS, LAB_POINT_FIELDS)


def test_ragged_roundtrip(small_lab, tmp_path):
    small_lab.to_netcdf(tmp_path / "lab.nc")
    back = xr.open_dataset(tmp_path / "lab.nc")
    h = run_history(back, 4)
    assert h.sizes["obs"] == int(back["run_count"].values[4])
    assert str(back["test"].values[4]) == "T05" and str(back["model"].values[4]) == "simplified"
    assert list(back["point_name"].values[:7]) == list("abcdefg")


def test_gap_rows(small_lab):
    ref = small_lab.copy()
    ref["friction_spec"] = ("run", np.array(["M"] * ref.sizes["run"]))
    df = gap_table(
        load_thesis_values(),
        small_lab,
        ref,
        None,
        None,
        implied_mu0={"phi200": {"precise": 0.1, "simplified": 0.12, "constant": 0.043}},
    )
    need = df[df["quantity"].str.startswith("mu0 the model needs")].iloc[0]
    assert need["thesis_value"] == "0.075" and need["gap_simplified"] == pytest.approx(0.6)
    mu_n = df[df["quantity"].str.startswith("mu_n: mean")].iloc[0]
    assert mu_n["model_constant"] == pytest.approx(0.043) and mu_n["gap_constant"] == pytest.approx(0.0, abs=1e-12)
    assert mu_n["gap_simplified"] == pytest.approx((mu_n["model_simplified"] - 0.043) / 0.043)
    t = df[df["quantity"].str.startswith("contact temperature at point d")].iloc[0]
    assert t["thesis_value"] == "103" and t["source"] == "analysis"
    assert 60 < t["model_simplified"] < 250  # heated well above T0
    ratio = df[df["quantity"].str.startswith("mu(50 mm/s; a)")].iloc[0]
    assert ratio["model_constant"] == pytest.approx(1.0)
    elim = df[df["quantity"].str.startswith("alpha(50 mm/s; a) after")].iloc[0]
    # dividing out beta(T_model) leaves alpha(50)/alpha(400) of eq 2-5 (up to the finite-difference speed)
    assert elim["model_simplified"] == pytest.approx(
        (1 - 0.55 * math.exp(-0.95)) / (1 - 0.55 * math.exp(-7.6)), rel=2e-3
    )
