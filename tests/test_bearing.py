"""Bearing mechanics and the SDOF driver: pendulum, sliding force, coupling, energy, convergence."""

import math

import numpy as np
import pytest

from dcfpb.bearing.constants import G_MM_S2
from dcfpb.bearing.model import BearingModel, period_from_radius, radius_from_period
from dcfpb.bearing.simulate import simulate_orbit, simulate_sdof


def test_period_radius_roundtrip_and_table_4_8():
    for tb, rs_thesis in zip((3, 4, 5, 6, 7, 8, 9), (1117, 1986, 3103, 4468, 6082, 7943, 10054), strict=False):
        rs = radius_from_period(tb)
        assert period_from_radius(rs) == pytest.approx(tb)
        # Table 4-8 was computed with g = 9.8 m/s^2; we use 9.80665 -> 0.07 % apart
        assert rs == pytest.approx(rs_thesis, rel=1.5e-3)


def test_pendulum_stiffness_section_2_5_1():
    # phi400 at 60 MPa, Rs 4500 mm: k_ra = 0.838 kN/mm in the thesis
    assert BearingModel().pendulum_stiffness_n_mm == pytest.approx(838.0, rel=1e-3)


@pytest.mark.parametrize("kinematics, radius_per_surface", [("double", 2.0), ("single", 1.0)])
def test_frictionless_free_vibration_period(kinematics, radius_per_surface):
    m = BearingModel(mu0=0.0, model="constant", Rs_mm=4500.0, kinematics=kinematics)
    dt = 0.0025
    ag = np.zeros(int(40 / dt))
    ag[:40] = 0.2  # 0.1 s push, then free vibration
    ds = simulate_sdof(ag, None, dt, m, dt_s=dt)
    u = ds.ux.values[100:]
    crossings = np.flatnonzero((u[:-1] < 0) & (u[1:] >= 0))
    # linear interpolation of the up-crossings
    tc = (crossings + (-u[crossings]) / (u[crossings + 1] - u[crossings])) * dt
    period = np.mean(np.diff(tc))
    assert period == pytest.approx(2 * math.pi * math.sqrt(radius_per_surface * 4500.0 / G_MM_S2), rel=5e-3)
    assert period == pytest.approx(m.Tb_s, rel=5e-3)


def test_constant_mu_steady_sliding_force():
    m = BearingModel(mu0=0.05, model="constant")
    dt = 0.0025
    t = np.arange(0, 4, dt)
    u = 100.0 * np.sin(2 * np.pi * t / 4.0)  # slow: one cycle
    ds = simulate_orbit(u, None, dt, m)
    n_load = m.vertical_load_n
    v = np.diff(u, prepend=u[0])  # backward difference, as the driver
    sliding = ds.sliding.values > 0.5
    expected = n_load * u / (2 * m.Rs_mm) + np.sign(v) * 0.05 * n_load
    assert sliding.mean() > 0.95
    assert np.allclose(ds.Fx.values[sliding], expected[sliding], rtol=0, atol=1e-6 * n_load)


def test_circular_orbit_coupling():
    dt = 0.0025
    t = np.arange(0, 8, dt)
    r = 200.0
    ux, uy = r * np.sin(2 * np.pi * t / 4), r * np.cos(2 * np.pi * t / 4) - r
    mu = 0.05
    for coupling in (True, False):
        m = BearingModel(mu0=mu, model="constant", coupling=coupling)
        ds = simulate_orbit(ux, uy, dt, m)
        ff = np.hypot(ds.Ffx.values, ds.Ffy.values)[int(1.0 / dt) :] / m.vertical_load_n
        if coupling:
            assert np.max(ff) <= mu * (1 + 1e-9)
            assert np.min(ff) == pytest.approx(mu, rel=1e-6)
        else:
            assert 1.35 * mu < np.max(ff) <= math.sqrt(2) * mu * (1 + 1e-9)


def test_energy_balance_strong_record(rinaldi):
    ax, ay, dt = rinaldi
    for ay_ in (None, ay):
        ds = simulate_sdof(ax, ay_, dt, BearingModel())
        balance = ds.E_dissipated + ds.E_kinetic + ds.E_pendulum + ds.E_elastic
        e_in = ds.E_input.values
        assert np.max(np.abs(e_in - balance.values)) <= 0.01 * np.max(np.abs(e_in))


def test_halving_dt_changes_peak_less_than_1_percent(rinaldi):
    ax, ay, dt = rinaldi
    m = BearingModel()
    d1 = simulate_sdof(ax, ay, dt, m, dt_s=0.0025).attrs["d_max_mm"]
    d2 = simulate_sdof(ax, ay, dt, m, dt_s=0.00125).attrs["d_max_mm"]
    assert abs(d1 - d2) / d2 < 0.01


def test_sign_symmetry_and_2d_reduces_to_1d(pulse):
    ax, ay, dt = pulse
    m = BearingModel()
    d_pos = simulate_sdof(ax, None, dt, m)
    d_neg = simulate_sdof(-ax, None, dt, m)
    np.testing.assert_allclose(d_neg.ux.values, -d_pos.ux.values, rtol=0, atol=1e-9)
    d_2d = simulate_sdof(ax, np.zeros_like(ax), dt, m)
    np.testing.assert_allclose(d_2d.ux.values, d_pos.ux.values, rtol=0, atol=1e-9)
    assert np.all(d_2d.uy.values == 0.0)


def test_swapping_axes_swaps_response(pulse):
    ax, ay, dt = pulse
    m = BearingModel(model="precise", grid_extent_mm=600.0)
    a = simulate_sdof(ax, ay, dt, m)
    b = simulate_sdof(ay, ax, dt, m)
    np.testing.assert_allclose(a.ux.values, b.uy.values, atol=1e-8)
    np.testing.assert_allclose(a.T.values, b.T.values, atol=1e-8)


def test_override_hooks_reproduce_own_run(pulse):
    ax, ay, dt = pulse
    m = BearingModel()
    own = simulate_sdof(ax, ay, dt, m)
    same_v = simulate_sdof(ax, ay, dt, m, v_override_mm_s=own.speed.values)
    same_t = simulate_sdof(ax, ay, dt, m, T_override_c=own["T"].values)
    for other in (same_v, same_t):
        np.testing.assert_array_equal(other.ux.values, own.ux.values)
        np.testing.assert_array_equal(other.mu.values, own.mu.values)


def test_temperature_lowers_friction_raises_displacement(rinaldi):
    ax, _, dt = rinaldi
    full = simulate_sdof(ax, None, dt, BearingModel())
    no_t = simulate_sdof(ax, None, dt, BearingModel(temperature_dep=False))
    assert full.attrs["T_max_C"] > 40.0
    assert full.attrs["d_max_mm"] > no_t.attrs["d_max_mm"]


def test_precise_is_cooler_than_centre_point(pulse):
    # the patch average includes freshly covered (cool) points: section 3.3.2, Fig 3-20
    ax, ay, dt = pulse
    simp = simulate_sdof(ax, ay, dt, BearingModel())
    prec = simulate_sdof(ax, ay, dt, BearingModel(model="precise", grid_extent_mm=600.0))
    assert prec.attrs["T_max_C"] < simp.attrs["T_max_C"]


def test_bad_model_parameters_are_named():
    with pytest.raises(ValueError, match="phi_mm"):
        BearingModel(phi_mm=0)
    with pytest.raises(ValueError, match="mu0"):
        BearingModel(mu0=-0.1)
    with pytest.raises(ValueError, match="model"):
        BearingModel(model="fancy")


def test_nan_input_rejected(pulse):
    ax, _, dt = pulse
    bad = ax.copy()
    bad[5] = np.nan
    with pytest.raises(ValueError, match="ag_x_g: value 5"):
        simulate_sdof(bad, None, dt, BearingModel())


def test_response_does_not_depend_on_axis_orientation(pulse):
    # heating uses the distance to the slider centre (eq 3-6), so rotating the record rotates the response
    ax, ay, dt = pulse
    m = BearingModel()
    base = simulate_sdof(ax, ay, dt, m)
    c, s = math.cos(0.6), math.sin(0.6)
    rot = simulate_sdof(c * ax - s * ay, s * ax + c * ay, dt, m)
    np.testing.assert_allclose(rot["T"].values, base["T"].values, atol=1e-6)
    np.testing.assert_allclose(rot.ux.values, c * base.ux.values - s * base.uy.values, atol=1e-6)
    diag = simulate_sdof(ax / math.sqrt(2), ax / math.sqrt(2), dt, m)
    line = simulate_sdof(ax, None, dt, m)
    assert diag.attrs["d_max_mm"] == pytest.approx(line.attrs["d_max_mm"], rel=1e-9)
