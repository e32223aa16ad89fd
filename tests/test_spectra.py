"""Spectra stage: grid and limits, batch kernel vs serial runs, cube, class means, selection rule."""

from __future__ import annotations

import numpy as np
import pytest

from dcfpb.bearing.model import BearingModel, period_from_radius, radius_from_period
from dcfpb.spectra import batch as B
from dcfpb.spectra.grid import SpectraGrid, displacement_limits_mm, radius_from_period_thesis, within_limits
from dcfpb.spectra.selection import pareto_mask, select_optimum, utopia_scores

DT = 0.0025


def pulse_pair(n=600, dt=0.01, amp_g=0.35, period_s=1.2, seed=0):
    """Short synthetic two-component record: a one-sine acceleration pulse plus a little noise."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    win = (t < period_s).astype(float)
    c1 = amp_g * np.sin(2 * np.pi * t / period_s) * win + 0.02 * rng.standard_normal(n)
    c2 = 0.6 * amp_g * np.sin(2 * np.pi * t / (0.8 * period_s) + 0.7) * (
        t < 0.8 * period_s
    ) + 0.02 * rng.standard_normal(n)
    return c1, c2, dt


# --------------------------------------------------------------------------- grid and limits
def test_table_4_8_radii_follow_eq_4_2_with_the_thesis_g():
    printed = {3: 1117, 4: 1986, 5: 3103, 6: 4468, 7: 6082, 8: 7943, 9: 10054}
    for tb, rs in printed.items():
        assert abs(radius_from_period_thesis(tb) - rs) < 0.75  # printed values are rounded to 1 mm
        assert period_from_radius(radius_from_period(tb)) == pytest.approx(tb, rel=1e-12)
    # the library's standard g gives 0.07 % larger radii than the printed table
    assert radius_from_period(6) / radius_from_period_thesis(6) == pytest.approx(9806.65 / 9800.0)


def test_limits_are_strict_and_scale_with_2rs():
    rs = 4000.0
    lo, hi = displacement_limits_mm(0.05, rs)
    assert lo == pytest.approx(400.0) and hi == pytest.approx(1200.0)
    d = np.array([400.0, 400.001, 1199.999, 1200.0, np.nan, -1.0])
    assert within_limits(d, 0.05, rs).tolist() == [False, True, True, False, False, False]
    # broadcasting over a (mu_n, Tb) grid
    g = SpectraGrid(mu_n=(0.03, 0.06), Tb_s=(3, 6))
    lo, hi = g.limits_mm()
    assert lo.shape == (2, 2) and hi.shape == (2,)
    assert lo[1, 0] == pytest.approx(0.06 * 2 * radius_from_period(3))


@pytest.mark.parametrize(
    "bad",
    [
        dict(mu_n=()),
        dict(mu_n=(0.03, -0.01)),
        dict(Tb_s=(3, 3)),
        dict(models=("exact",)),
        dict(vertical_ratio=1.5),
        dict(phi_mm=0),
    ],
)
def test_grid_rejects_bad_values(bad):
    with pytest.raises(ValueError, match="SpectraGrid"):
        SpectraGrid(**bad)


def test_grid_sorts_values():
    g = SpectraGrid(mu_n=(0.09, 0.03), Tb_s=(6, 3))
    assert g.mu_n == (0.03, 0.09) and g.Tb_s == (3.0, 6.0)


# --------------------------------------------------------------------------- batch kernel
def _models(n_jobs, precise_every=3):
    out = []
    for j in range(n_jobs):
        kind = "precise" if j % precise_every == 2 else "simplified"
        out.append(
            BearingModel(
                phi_mm=100,
                Rs_mm=radius_from_period(3 + j % 4),
                mu0=0.03 + 0.04 * (j % 3),
                model=kind,
                grid_spacing_mm=25.0 if kind == "precise" else None,
                grid_extent_mm=600.0,
            )
        )
    return out


def test_batch_kernel_equals_serial_simulate_sdof_exactly():
    records = [pulse_pair(seed=0), pulse_pair(n=450, dt=0.005, amp_g=0.5, period_s=0.9, seed=1)]
    models = _models(6)
    models_2d = [m.replace(grid_spacing_mm=50.0) if m.model == "precise" else m for m in models]
    job_rec = [0, 1, 1, 0, 1, 0]
    packed = B.pack_records(records, DT)
    got = B.run_batch(packed, job_rec, models, DT, B.RUN_ALL, models_2d)
    ref = B.batch_reference(records, job_rec, models, DT, B.RUN_ALL, models_2d)
    assert np.array_equal(got, ref, equal_nan=True)
    assert np.all(np.isfinite(got[:, [B.OUT_D1, B.OUT_A1, B.OUT_D2, B.OUT_A2, B.OUT_DT, B.OUT_AT]]))
    assert got[:, B.OUT_D1].max() > 10.0  # the records make the bearings slide


def test_batch_kernel_skips_runs_not_requested():
    records = [pulse_pair()]
    packed = B.pack_records(records, DT)
    out = B.run_batch(packed, [0], _models(1), DT, B.RUN_1D)
    assert np.isfinite(out[0, B.OUT_D1]) and np.isnan(out[0, B.OUT_D2]) and np.isnan(out[0, B.OUT_DT])
    with pytest.raises(ValueError, match="needs the 2D run"):
        B.run_batch(packed, [0], _models(1), DT, B.RUN_1D | B.RUN_TXY)
    # 2D and eta_T without the 1D run: the same two runs as in a full job
    both = B.run_batch(packed, [0], _models(1), DT, B.RUN_2D | B.RUN_TXY)
    full = B.batch_reference(records, [0], _models(1), DT, B.RUN_ALL)
    assert np.isnan(both[0, [B.OUT_D1, B.OUT_A1, B.OUT_T1, B.OUT_OFF1]]).all()
    keep = [B.OUT_D2, B.OUT_A2, B.OUT_T2, B.OUT_OFF2, B.OUT_DT, B.OUT_AT, B.OUT_TT, B.OUT_OFFT]
    assert np.array_equal(both[0, keep], full[0, keep])
    with pytest.raises(ValueError, match="out of range"):
        B.run_batch(packed, [1], _models(1), DT)


def test_batch_physics_zero_record_symmetry_and_zero_second_component():
    c1, c2, dt = pulse_pair()
    zero = np.zeros_like(c1)
    records = [(zero, zero, dt), (c1, zero, dt), (-c1, zero, dt)]
    m = BearingModel(phi_mm=100, Rs_mm=radius_from_period(4), mu0=0.05)
    out = B.run_batch(B.pack_records(records, DT), [0, 1, 2], [m, m, m], DT)
    assert out[0, B.OUT_D1] == 0.0 and out[0, B.OUT_A1] == 0.0 and out[0, B.OUT_T1] == 20.0
    # a symmetric bearing: reversing the ground motion reverses the response
    assert out[1, B.OUT_D1] == pytest.approx(out[2, B.OUT_D1], rel=1e-12)
    assert out[1, B.OUT_A1] == pytest.approx(out[2, B.OUT_A1], rel=1e-12)
    # with C2 = 0 the pair run is the 1D run, and the 2D temperature is the 1D temperature
    for col2, col1 in ((B.OUT_D2, B.OUT_D1), (B.OUT_A2, B.OUT_A1), (B.OUT_DT, B.OUT_D1), (B.OUT_AT, B.OUT_A1)):
        assert out[1, col2] == pytest.approx(out[1, col1], rel=1e-12)


def test_eta_t_run_is_the_1d_run_when_temperature_does_not_enter_mu():
    rec = pulse_pair()
    m = BearingModel(phi_mm=100, Rs_mm=radius_from_period(3), mu0=0.06, temperature_dep=False)
    out = B.run_batch(B.pack_records([rec], DT), [0], [m], DT)
    assert out[0, B.OUT_DT] == out[0, B.OUT_D1] and out[0, B.OUT_AT] == out[0, B.OUT_A1]
    assert out[0, B.OUT_D2] != out[0, B.OUT_D1]  # the second component does change the 2D run


def test_peak_acceleration_of_a_sliding_bearing_is_at_least_mu():
    # a_max = max |F|/(m g) >= mu at any sliding step (F = N d/2Rs + Ff, |Ff| = mu N while sliding)
    rec = pulse_pair(amp_g=0.6)
    m = BearingModel(phi_mm=100, Rs_mm=radius_from_period(5), mu0=0.05, model="constant")
    out = B.run_batch(B.pack_records([rec], DT), [0], [m], DT)
    d, a = out[0, B.OUT_D1], out[0, B.OUT_A1]
    assert a >= 0.05 - 1e-9
    assert a <= 0.05 + d / (2 * m.Rs_mm) + 1e-6  # and never above mu + d/(2Rs)


# --------------------------------------------------------------------------- selection rule
def synthetic_spectrum():
    """d falls with mu_n, a has its minimum at mu_n index 2; limits cut the two largest mu_n."""
    mu = np.array([0.015, 0.03, 0.045, 0.06, 0.075, 0.09])
    d = np.array([600.0, 500.0, 420.0, 360.0, 100.0, 50.0])
    a = np.array([0.30, 0.22, 0.18, 0.20, 0.26, 0.33])
    return mu, d, a


def test_selection_known_optimum_on_a_synthetic_spectrum():
    mu, d, a = synthetic_spectrum()
    rs = 2000.0  # 2Rs = 4000: lower limits 60..360 mm, upper 600 mm
    ok = within_limits(d, mu, rs)
    assert ok.tolist() == [False, True, True, True, False, False]
    # candidates 1..3: d* = 360, a* = 0.18; scores: (0.389, 0.222), (0.167, 0), (0, 0.111)
    scores = utopia_scores(d, a, ok)
    assert scores[2] == pytest.approx(420 / 360 - 1)
    assert scores[3] == pytest.approx(0.2 / 0.18 - 1)
    assert select_optimum(d, a, ok) == 3
    assert pareto_mask(d, a, ok).tolist() == [False, False, True, True, False, False]
    # never an inadmissible cell, even if it dominates
    assert select_optimum(d, a, ok & (np.arange(6) != 3)) == 2


def test_selection_is_unit_free_and_returns_none_without_candidates():
    mu, d, a = synthetic_spectrum()
    ok = within_limits(d, mu, 2000.0)
    assert select_optimum(d * 1000.0, a / 9.81, ok) == select_optimum(d, a, ok)
    assert select_optimum(d, a, np.zeros(6, bool)) is None
    # a single candidate is its own optimum
    only = np.zeros(6, bool)
    only[4] = True
    assert select_optimum(d, a, only) == 4


def test_selection_picks_a_pareto_cell_on_random_spectra():
    rng = np.random.default_rng(3)
    for _ in range(50):
        d = rng.uniform(50, 800, (5, 4))
        a = rng.uniform(0.03, 0.4, (5, 4))
        ok = rng.random((5, 4)) < 0.6
        k = select_optimum(d, a, ok)
        if not ok.any():
            assert k is None
            continue
        assert ok.ravel()[k] and pareto_mask(d, a, ok).ravel()[k]
