"""LSM formulas, section 3.6 regressions, peak picks and distribution statistics on known data."""

import math

import numpy as np
import pytest
import xarray as xr

from dcfpb.bearing.friction import beta
from dcfpb.bearing.heat import heat_gain, temperature_rise_exact
from dcfpb.decomposition.coefficients import b_coefficient, b_coefficients
from dcfpb.decomposition.peaks import max_after, max_before, peaks_around_dmax
from dcfpb.decomposition.regression import (
    fit_temperature_increase,
    fit_temperature_rise,
    linear_fit,
    lsm_slope,
    mu_ratio_from_temperature,
    pearson_r,
    predicted_mu_ratio,
    r_squared,
    rise_per_pgv,
    temperature_decay_rate,
)
from dcfpb.decomposition.statistics import band_labels, ecdf, group_labels, percentiles
from dcfpb.decomposition.summary import distribution_table
from dcfpb.decomposition.thesis import relative_gap


def test_lsm_slope_through_origin():
    assert lsm_slope([1, 2, 3], [1.3, 2.6, 3.9]) == pytest.approx(1.3)
    assert lsm_slope([1, 2, 3], [1, 2, 4]) == pytest.approx(17 / 14)  # sum xy / sum x^2
    assert lsm_slope([1, np.nan, 3], [1, 5, 3]) == pytest.approx(1.0)  # NaN pairs dropped


def test_linear_fit_hand_computed():
    f = linear_fit([0, 1, 2, 3], [1, 3, 2, 5])
    # Sxy = 5.5, Sxx = 5, Syy = 8.75
    assert f.slope == pytest.approx(1.1) and f.intercept == pytest.approx(1.1)
    assert f.r == pytest.approx(5.5 / math.sqrt(5 * 8.75))
    assert f.r2 == pytest.approx(5.5**2 / (5 * 8.75))  # OLS with intercept: R^2 = R^2
    assert pearson_r([1, 2, 3], [3, 2, 1]) == pytest.approx(-1.0)
    assert r_squared([1, 2, 3], [2, 2, 2]) == pytest.approx(0.0)


def test_eq_3_24_constant_in_si_units():
    # sqrt(D)/(k sqrt(pi)) mu_n P with D = 4.07 mm^2/s, k = 0.016 W/(mm degC), MPa mm/s -> 1e-3 W/mm^2
    expected = math.sqrt(4.07) / (0.016 * math.sqrt(math.pi)) * 0.043 * 60.0 * 1e-3
    assert rise_per_pgv(0.043, 60.0) == pytest.approx(expected)


def test_eq_3_24_fit_recovers_a_known_coefficient():
    pgv = np.array([250, 500, 750, 1000] * 3, dtype=float)
    dT = rise_per_pgv(0.043, 60.0) * 0.78 * pgv
    f = fit_temperature_rise(pgv, dT, 0.043, 60.0)
    assert f.a_s_sqrt_dts == pytest.approx(0.78)
    assert f.r == pytest.approx(1.0) and f.r2 == pytest.approx(1.0)
    np.testing.assert_allclose(f.predict(pgv), dT)


def test_eq_3_24_agrees_with_the_heat_equation_for_constant_flux():
    # eq 3-5 with q = mu_n P v / 2 held for dt_s: dT = sqrt(D)/(k sqrt(pi)) * 2 q sqrt(dt_s)
    # = K v sqrt(dt_s) -> the fitted a_s sqrt(dt_s) is sqrt(dt_s) when the speed is the PGV (a_s = 1)
    dt, n = 0.01, 401
    dur = (n - 1) * dt  # q[0] acts on no interval (temperature_rise_exact convention)
    pgv = np.array([300.0, 600.0, 900.0])
    rises = []
    for v in pgv:
        q = np.full(n, 0.043 * 60.0 * v / 2.0 * 1e-3)
        rises.append(temperature_rise_exact(q, dt, heat_gain())[-1])
    f = fit_temperature_rise(pgv, rises, 0.043, 60.0)
    assert f.a_s_sqrt_dts == pytest.approx(math.sqrt(dur), rel=1e-6)


def test_eq_3_28_fit_recovers_a2_and_c2():
    rng = np.random.default_rng(1)
    dT1 = rng.uniform(20, 200, 40)
    f = fit_temperature_increase(dT1, 1.10 * dT1 + 13.0)
    assert f.a2 == pytest.approx(1.10) and f.c2_c == pytest.approx(13.0)
    assert f.r2 == pytest.approx(1.0)
    noisy = fit_temperature_increase(dT1, 1.10 * dT1 + 13.0 + rng.normal(0, 3, dT1.size))
    assert 0.5 < noisy.r2 < 1 and noisy.r == pytest.approx(math.sqrt(noisy.r2))


def test_eq_3_29_matches_the_temperature_factor_ratio():
    assert temperature_decay_rate() == 0.007
    T1, T2 = 80.0, 130.0
    assert mu_ratio_from_temperature(T2 - T1) == pytest.approx(beta(T2) / beta(T1))
    assert mu_ratio_from_temperature(0.0) == 1.0
    with pytest.raises(ValueError):
        temperature_decay_rate("kumar2015")


def test_eq_3_30_is_eq_3_29_of_eqs_3_24_and_3_28():
    rise = fit_temperature_rise([500.0, 1000.0], np.array([500.0, 1000.0]) * rise_per_pgv(0.043, 60) * 0.8, 0.043, 60)
    inc = fit_temperature_increase([10.0, 100.0], [10.0 * 1.2 + 5, 100.0 * 1.2 + 5])
    pgv = 750.0
    dT1 = rise_per_pgv(0.043, 60) * 0.8 * pgv
    expected = math.exp(-0.007 * (0.2 * dT1 + 5.0))
    assert float(predicted_mu_ratio(pgv, rise, inc)) == pytest.approx(expected)


def test_b_coefficients():
    x = np.array([1.0, 2.0, 3.0])
    assert b_coefficient(x, 1.3 * x) == pytest.approx(1.3)
    assert b_coefficient([np.nan, 1.0, 2.0], [5.0, 2.0, 4.0]) == pytest.approx(2.0)
    rise = np.linspace(0, 100, 11)
    b = b_coefficients(20 + rise, 20 + 2 * rise, x, x, x, x, T0_c=20.0)
    assert b["bT_rise"] == pytest.approx(2.0)
    assert 1.0 < b["bT"] < 2.0  # the shared T0 pulls the degC version towards 1
    assert b["bv"] == b["bmu"] == 1.0
    with pytest.raises(ValueError):
        b_coefficient([1, 2], [1, 2, 3])


def test_peak_picks_around_the_peak_displacement():
    n = 100
    ux = np.zeros(n)
    ux[60] = -300.0  # peak |d| at step 60
    T = np.full(n, 20.0)
    T[45] = 90.0  # inside the window before the peak
    T[10] = 150.0  # outside it
    mu = np.full(n, 0.03)
    mu[70] = 0.05  # after the peak
    mu[50] = 0.09  # before the peak: not picked
    p = peaks_around_dmax(ux, None, T, mu, 20.0, window_steps=20)
    assert p["step"] == 60 and p["dT_peak_c"] == 70.0 and p["mu_peak"] == 0.05
    p2 = peaks_around_dmax(np.zeros(n), ux, T, mu, 20.0, window_steps=20)  # 2D: |d| from both axes
    assert p2["step"] == 60
    assert max_before([1, 5, 2], 0, 5) == 1 and max_after([1, 5, 2], 2, 5) == 2


def test_percentiles_and_ecdf_on_known_samples():
    np.testing.assert_allclose(percentiles(np.arange(1, 102)), [6, 26, 51, 76, 96])
    np.testing.assert_allclose(percentiles([1.0, 2.0], [50, 75]), [1.5, 1.75])
    assert np.isnan(percentiles([])).all()
    x, F = ecdf([3.0, np.nan, 1.0, 2.0])
    np.testing.assert_array_equal(x, [1, 2, 3])
    np.testing.assert_allclose(F, [1 / 3, 2 / 3, 1])


def test_groups_and_pgv_bands():
    assert band_labels([200, 350, 500, 501, 1000, 1500, 150, np.nan], (200, 500, 1000)) == [
        "200-500",
        "200-500",
        "200-500",
        "500-1000",
        "500-1000",
        ">1000",
        "",
        "",
    ]
    g = group_labels(["a", "b", "a", "", None], [1, 2, 3, 4, 5])
    assert list(g) == ["a", "b"] and list(g["a"]) == [1, 3]


def test_distribution_table_box_values():
    n = 5
    vals = np.zeros((1, n, 2))
    vals[0, :, 0] = [1.0, 1.1, 1.2, 1.3, 1.4]  # etaT
    vals[0, :, 1] = [2.0, 2.0, 3.0, 3.0, 3.0]  # eta0C
    ds = xr.Dataset(
        {"value": (("bis", "record", "quantity"), vals)},
        coords={
            "bis": ["IS-x"],
            "record": np.arange(n),
            "quantity": ["etaT", "eta0C"],
            "fault_class": ("record", ["SS", "SS", "R", "R", "R"]),
            "magnitude_band": ("record", ["6.5-7.0"] * n),
            "distance_class": ("record", ["NF"] * 4 + ["SD"]),
            "nehrp_class": ("record", ["C"] * n),
            "pgv_c1_unscaled_mm_s": ("record", [300, 600, 900, 1200, 150.0]),
        },
    )
    t = distribution_table(ds, pgv_edges=(200.0, 500.0, 1000.0))  # the thesis's Fig 3-39 bands
    row = t[(t.grouping == "fault_class") & (t.group == "R") & (t.quantity == "etaT")].iloc[0]
    assert row.n == 3 and row.p50 == pytest.approx(1.3) and row.p75 == pytest.approx(1.35)
    ld = t[(t.grouping == "distance_class") & (t.group == "LD") & (t.quantity == "etaT")].iloc[0]
    assert ld.n == 0 and np.isnan(ld.p75)  # empty class reported, not dropped
    pgv = t[(t.grouping == "pgv_band") & (t.quantity == "etaT")]
    assert dict(zip(pgv.group, pgv.n, strict=False)) == {"200-500": 1, "500-1000": 2, ">1000": 1}  # 150 mm/s in no band
    allrow = t[(t.grouping == "all") & (t.quantity == "eta0C")].iloc[0]
    assert allrow.p5 == pytest.approx(2.0) and allrow.p95 == pytest.approx(3.0)


def test_relative_gap():
    assert relative_gap(1.2, 1.0) == pytest.approx(0.2)
    assert math.isnan(relative_gap(1.2, float("nan")))


def test_b_coefficient_of_long_histories_is_the_least_squares_slope():
    # long enough for a threaded BLAS to split the sum; the slope must not depend on it
    rng = np.random.default_rng(3)
    x = rng.normal(size=40_000)
    y = 0.8 * x + 0.01 * rng.normal(size=x.size)
    expected = float(np.linalg.lstsq(x[:, None], y, rcond=None)[0][0])
    assert b_coefficient(x, y) == pytest.approx(expected, rel=1e-12)
    assert b_coefficient(x, y) == b_coefficient(x.copy(), y.copy())
