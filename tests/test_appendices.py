"""Appendices A-B: strong-excitation rule, cumulated contact area, 1D vs 2D bookkeeping."""

import math

import numpy as np
import pytest

from dcfpb.bearing.calibration import mu_n_from_mu0
from dcfpb.bearing.intensity import velocity_mm_s
from dcfpb.bearing.model import BearingModel, radius_from_period
from dcfpb.bearing.simulate import simulate_sdof
from dcfpb.dependency.appendix_a import (
    WITHHELD,
    delivered_energy,
    energy_fraction_window,
    run_appendix_a,
    strong_excitation_windows,
    table_a_1,
)
from dcfpb.dependency.appendix_b import (
    appendix_b_bearing,
    contact_patch_side_mm,
    cumulated_contact_area_mm2,
    plate_coordinates,
    run_appendix_b,
    table_b_1,
)
from dcfpb.dependency.study import ThesisRecord
from dcfpb.ground_motions import Record

T = np.arange(0.0, 40.0, 0.01)


def ramps(points):
    """Piecewise-linear energy history through (t, E) points."""
    t, e = zip(*points, strict=False)
    return np.interp(T, t, e)


# --------------------------------------------------------------------------- strong excitation
def test_two_bursts_give_two_windows():
    e = ramps([(0, 0), (5, 0), (10, 100), (30, 100), (32, 150), (40, 150)])
    w = strong_excitation_windows(T, e, smooth_s=1.0, rate_fraction=0.25, merge_gap_s=2.0)
    assert len(w) == 2
    # rate 20 J/s on [5, 10]: the centred 1 s average stays above 0.25 * 25 J/s until 0.1875 s outside
    assert w[0] == pytest.approx((5 - 0.1875, 10 + 0.1875), abs=0.011)
    assert w[1] == pytest.approx((30 - 0.25, 32 + 0.25), abs=0.011)


def test_close_bursts_merge_and_weak_rise_is_ignored():
    e = ramps([(0, 0), (5, 0), (10, 100), (11, 100), (13, 150), (20, 150), (40, 160)])
    w = strong_excitation_windows(T, e, merge_gap_s=2.0)
    assert len(w) == 1 and w[0][0] == pytest.approx(4.81, abs=0.02) and w[0][1] == pytest.approx(13.25, abs=0.02)
    # 0.5 J/s tail is far below 25 % of the 25 J/s peak rate
    assert w[0][1] < 14


def test_dips_of_the_relative_input_energy_do_not_open_windows():
    e = ramps([(0, 0), (5, 0), (10, 100), (40, 100)]) - 30.0 * np.sin(np.pi * T / 2.0) ** 2 * (T > 12)
    w = strong_excitation_windows(T, e)
    assert len(w) == 1 and w[0][1] < 10.5
    assert np.all(np.diff(delivered_energy(e)) >= 0)


def test_no_energy_no_window_and_bad_rule_rejected():
    assert strong_excitation_windows(T, np.zeros_like(T)) == []
    with pytest.raises(ValueError, match="rate_fraction"):
        strong_excitation_windows(T, T, rate_fraction=0.0)


def test_energy_fraction_window_on_a_ramp():
    e = ramps([(0, 0), (10, 0), (30, 200), (40, 200)])
    t05, t95 = energy_fraction_window(T, e)
    assert t05 == pytest.approx(11.0, abs=0.011) and t95 == pytest.approx(29.0, abs=0.011)


# --------------------------------------------------------------------------- contact area
PHI = 100.0
SIDE = contact_patch_side_mm(PHI)


def test_patch_side_is_equal_area():
    assert SIDE**2 == pytest.approx(math.pi * PHI**2 / 4)


def test_stationary_slider_covers_its_patch():
    assert cumulated_contact_area_mm2([5.0, 5.0], [0.0, 0.0], PHI) == pytest.approx(SIDE**2, rel=0.02)
    assert cumulated_contact_area_mm2([5.0], [0.0], PHI, "circle") == pytest.approx(math.pi * PHI**2 / 4, rel=0.02)


def test_straight_sweep_and_repetition():
    x = 150.0 * np.sin(np.linspace(0, 6 * np.pi, 3000))  # three back-and-forth cycles over +-150 mm
    assert cumulated_contact_area_mm2(x, None, PHI) == pytest.approx(SIDE * (300 + SIDE), rel=0.02)
    assert cumulated_contact_area_mm2(x, None, PHI, "circle") == pytest.approx(
        PHI * 300 + math.pi * PHI**2 / 4, rel=0.02
    )
    one_pass = cumulated_contact_area_mm2(np.linspace(-150, 150, 50), None, PHI)
    assert cumulated_contact_area_mm2(x, None, PHI) == pytest.approx(one_pass, rel=1e-3)


def test_circular_orbit_sweeps_an_annulus():
    th = np.linspace(0, 2 * np.pi, 400)  # sparse samples: the path is densified
    rho = 200.0
    area = cumulated_contact_area_mm2(rho * np.cos(th), rho * np.sin(th), PHI, "circle")
    assert area == pytest.approx(math.pi * ((rho + PHI / 2) ** 2 - (rho - PHI / 2) ** 2), rel=0.02)


def test_plate_coordinates_halve_dcfp_displacement():
    x, y = plate_coordinates(np.array([100.0]), np.array([-40.0]), BearingModel())
    assert (x[0], y[0]) == (50.0, -20.0)
    x, _ = plate_coordinates(np.array([100.0]), np.array([0.0]), BearingModel(kinematics="single"))
    assert x[0] == 100.0


# --------------------------------------------------------------------------- runs
def _record(c2_scale):
    t = np.arange(0, 8, 0.01)
    env = np.exp(-(((t - 3.0) / 1.2) ** 2))
    c1 = 0.45 * np.sin(2 * np.pi * t / 1.4) * env
    c2 = c2_scale * 0.30 * np.cos(2 * np.pi * t / 0.9) * env
    rec = Record(rsn=0, dt_s=0.01, acc_c1_g=c1, acc_c2_g=c2, pgv_c1_mm_s=500.0, pgv_c2_mm_s=300.0 * c2_scale)
    return ThesisRecord("NCC", 960, "present", "synthetic stand-in", rec, "test")


@pytest.mark.integration
def test_appendix_b_without_second_component_is_the_1d_run():
    """C2 = 0: the 2D run must reproduce the 1D run (same T, energy, area; not 'cooler')."""
    ds = run_appendix_b([_record(0.0)], BearingModel(), phi_mm=[100.0], mu_n=0.045, Tb_s=6.0, models=("simplified",))
    s = ds.sel(record="NCC", phi=100.0, model="simplified")
    for q in ("T_max_C", "E_input_J", "contact_area_mm2", "d_max_mm"):
        assert float(s[q].sel(dims="2D")) == pytest.approx(float(s[q].sel(dims="1D")), rel=1e-12)
    row = table_b_1(ds, [_record(0.0)], "simplified").query("GM == 'NCC'").iloc[0]
    assert not row.cooler_2d and row.E_input_increase_pct == pytest.approx(0.0, abs=1e-9)
    assert row.thesis_T_1D_C == WITHHELD


def test_appendix_b_second_component_adds_energy_and_area():
    recs = [_record(1.0), ThesisRecord("TSD", None, "not_in_peer", "JMA record")]
    ds = run_appendix_b(recs, BearingModel(), phi_mm=[100.0], mu_n=0.045, Tb_s=6.0, models=("simplified",))
    tab = table_b_1(ds, recs, "simplified")
    ncc = tab.query("GM == 'NCC'").iloc[0]
    assert ncc.E_input_increase_pct > 0 and ncc.contact_area_ratio > 1
    assert ncc.mu0_source == "thesis"
    assert ncc.cooler_2d == (ncc.T_2D_C_thesis_mu0 < ncc.T_1D_C_thesis_mu0)
    tsd = tab.query("GM == 'TSD'").iloc[0]
    assert tsd.status == "not_in_peer" and np.isnan(tsd.get("T_1D_C_thesis_mu0", np.nan))


@pytest.mark.integration
def test_appendix_b_bearing_mu0_from_either_source():
    m = appendix_b_bearing(100.0, 0.045, 6.0, "simplified", BearingModel(), "calibrated")
    assert m.Rs_mm == pytest.approx(radius_from_period(6.0)) and m.phi_mm == 100.0
    assert mu_n_from_mu0(m) == pytest.approx(0.045, rel=1e-5)
    assert appendix_b_bearing(100.0, 0.045, 6.0, "simplified", BearingModel()).mu0 == 0.072  # Table 4-9
    assert appendix_b_bearing(400.0, 0.045, 6.0, "precise", BearingModel()).mu0 == pytest.approx(0.045 * 0.075 / 0.043)


def test_table_b_1_shows_both_mu0_sources():
    """Table B-1: the thesis-mu0 and calibrated-mu0 temperatures side by side; mu0 of each, phi400 flagged."""
    recs = [_record(1.0)]
    ds = run_appendix_b(
        recs,
        BearingModel(),
        phi_mm=[100.0, 400.0],
        mu_n=0.045,
        Tb_s=6.0,
        models=("simplified",),
        compare_model="simplified",
    )
    assert list(ds["mu0_source"].values) == ["thesis", "calibrated"]
    tab = table_b_1(ds, recs, "simplified").query("GM == 'NCC'").set_index("phi_mm")
    assert tab.loc[100.0, "mu0_thesis_mu0"] == 0.072 and not tab.loc[100.0, "mu0_extrapolated_thesis_mu0"]
    assert tab.loc[400.0, "mu0_extrapolated_thesis_mu0"]  # one published point: proportional rule
    cal = tab.loc[100.0, "mu0_calibrated_mu0"]
    assert cal == pytest.approx(appendix_b_bearing(100.0, 0.045, 6.0, "simplified", BearingModel(), "calibrated").mu0)
    # the configured (thesis) runs are the ones of the long-form columns; the other source's T is its own run
    s = ds.sel(record="NCC", phi=100.0, model="simplified")
    assert tab.loc[100.0, "T_1D_C_thesis_mu0"] == float(s["T_max_C"].sel(dims="1D"))
    m = appendix_b_bearing(100.0, 0.045, 6.0, "simplified", BearingModel(), "calibrated")
    r = recs[0].record
    assert tab.loc[100.0, "T_2D_C_calibrated_mu0"] == simulate_sdof(r.acc_c1_g, r.acc_c2_g, r.dt_s, m).attrs["T_max_C"]
    # a higher mu0 for the same mu_n heats the plate more
    assert tab.loc[100.0, "T_1D_C_calibrated_mu0"] > tab.loc[100.0, "T_1D_C_thesis_mu0"]
    # without the comparison run the other source stays empty
    alone = (
        table_b_1(
            run_appendix_b(recs, BearingModel(), phi_mm=[100.0], mu_n=0.045, Tb_s=6.0, models=("simplified",)),
            recs,
            "simplified",
        )
        .query("GM == 'NCC'")
        .iloc[0]
    )
    assert np.isnan(alone.T_1D_C_calibrated_mu0) and alone.T_1D_C_thesis_mu0 > 0


def test_appendix_b_refuses_a_slider_without_published_mu0():
    with pytest.raises(ValueError, match="no published mu0 for a phi 150 mm slider"):
        run_appendix_b([_record(1.0)], BearingModel(), phi_mm=[150.0], mu_n=0.045, Tb_s=6.0, models=("simplified",))


def test_appendix_a_peaks_match_histories():
    recs = [_record(1.0), ThesisRecord("JKB", 1106, "missing", "not in FEMA P695")]
    ds = run_appendix_a(recs, BearingModel(), pgv_mm_s=750.0, models=("simplified",), history_step_s=0.0025)
    s = ds.sel(record="NCC", model="simplified")
    assert float(s["T_max_C"]) == pytest.approx(float(np.nanmax(s["T"].values)))
    assert 0 < float(s["strong_duration_s"]) <= float(s["t95_s"]) + 1.0
    pgv = float(np.abs(velocity_mm_s(recs[0].record.acc_c1_g, 0.01)).max())
    assert float(ds["scale_factor"].sel(record="NCC")) * pgv == pytest.approx(750.0)
    tab = table_a_1(ds, recs)
    assert list(tab.GM[:2]) == ["NCC-C1", "JKB-C1"] and (tab.thesis_T_max_C == WITHHELD).all()
    assert tab.set_index("GM").loc["JKB-C1", "status"] == "missing"
    ncc = tab.set_index("GM").loc["NCC-C1"]
    assert ncc.thesis_strong_duration_s == 5.0  # "about 5 s" for the near-fault records
    assert ncc.strong_duration_gap_s_simplified == pytest.approx(float(s["strong_duration_s"]) - 5.0)
