"""Frictional heating (eq 2-18): analytic solutions and fast-vs-exact agreement."""

import math

import numpy as np
import pytest

from dcfpb.bearing import heat

C = heat.heat_gain()
D, K = 4.07, 0.016


def _analytic_constant(q, t):
    return 2.0 * q * np.sqrt(D * t) / (K * math.sqrt(math.pi))


@pytest.mark.parametrize("method", ["fast", "exact"])
def test_constant_flux_exact_solution(method):
    dt = 0.01
    n = 3001 if method == "exact" else 30001  # 30 s exact, 300 s fast
    q = np.full(n, 0.4)
    t = np.arange(n) * dt
    if method == "exact":
        got = heat.temperature_rise_exact(q, dt, C)
    else:
        s, w = heat.soe_kernel(dt, t[-1])
        got = heat.temperature_rise_fast(q, dt, C, s, w)
    ref = _analytic_constant(0.4, t[1:])
    assert np.max(np.abs(got[1:] - ref) / ref) < 1e-5


def test_flux_switched_off_decays_as_known():
    dt, t_on = 0.005, 5.0
    n = int(60 / dt) + 1
    t = np.arange(n) * dt
    q = np.where(t <= t_on + 1e-12, 0.5, 0.0)
    q[0] = 0.0
    s, w = heat.soe_kernel(dt, t[-1])
    got = heat.temperature_rise_fast(q, dt, C, s, w)
    ref = _analytic_constant(0.5, t) - np.where(t > t_on, _analytic_constant(0.5, np.clip(t - t_on, 0, None)), 0.0)
    late = t > t_on + 1.0
    assert np.max(np.abs(got[late] - ref[late])) / ref.max() < 1e-5
    assert np.all(np.diff(got[late]) < 0)  # cooling after the flux stops


def test_fast_matches_exact_on_300s_history():
    dt = 0.01
    n = int(300 / dt) + 1
    t = np.arange(n) * dt
    rng = np.random.default_rng(3)
    # intermittent flux like a slider passing a monitor point
    q = np.where(np.sin(2 * np.pi * t / 3.7) > 0.2, 0.8 * np.abs(np.sin(2 * np.pi * t / 1.3)), 0.0)
    q *= 1 + 0.2 * rng.standard_normal(n)
    s, w = heat.soe_kernel(dt, t[-1])
    fast = heat.temperature_rise_fast(q, dt, C, s, w)
    exact = heat.temperature_rise_exact(q, dt, C)
    assert np.max(np.abs(fast - exact)) / np.max(np.abs(exact)) <= 1e-4


def test_soe_kernel_rejects_bad_steps():
    with pytest.raises(ValueError):
        heat.soe_kernel(0.0, 10.0)


def test_contact_square_has_the_slider_area():
    side = heat.contact_side_mm(400.0)
    assert side**2 == pytest.approx(math.pi * 200.0**2)


def test_soe_step_returns_the_decayed_history_and_zeroes_states_below_the_floor():
    from dcfpb.bearing import kernels

    decay = np.array([0.5, 1e-60, 0.5, 0.25])
    gain = np.array([0.1, 0.2, 0.3, 0.4])
    V = np.array([[0.0, 0.0, 0.0, 0.0], [1.0, 1e-200, 1e-300, 2.0]])
    hist = kernels.soe_advance(V, 1, 0.0, decay, gain)
    assert hist == 1.0  # 0.5 + 1e-260 + 5e-301 + 0.5: the tiny states do not show in the sum
    assert V[1].tolist() == [0.5, 0.0, 0.0, 0.5]  # 1e-260 and 5e-301 are below SOE_FLOOR: zero, never subnormal
    assert V[0].tolist() == [0.0] * 4  # other points untouched
    hist = kernels.soe_advance(V, 1, 2.0, decay, gain)  # one step of flux q = 2 adds q * gain
    assert hist == 0.25 + 0.125
    assert V[1].tolist() == [0.25 + 0.2, 0.4, 0.6, 0.125 + 0.8]


def test_four_points_at_once_are_four_single_points_bit_for_bit():
    from dcfpb.bearing import kernels

    rng = np.random.default_rng(3)
    K = 37
    decay, gain = rng.uniform(0.2, 1.0, K), rng.uniform(0.0, 0.3, K)
    V = rng.uniform(0.0, 2.0, (9, K))
    V[5, ::4] = 1e-255  # below SOE_FLOOR after one decay
    one, four = V.copy(), V.copy()
    points = (7, 2, 5, 0)
    expected = [kernels.soe_advance(one, p, 0.37, decay, gain) for p in points]
    got = kernels.soe_advance4(four, *points, 0.37, decay, gain)
    assert list(got) == expected
    assert np.array_equal(one, four)


def _heat_step_one_at_a_time(i, dx, dy, q, V, last, qh, s, decay, gain, par):
    """The precise model's mean temperature with every covered point taken alone (eq 2-19 note 4)."""
    from dcfpb.bearing import kernels as k

    half = par[k.P_HALF]
    sx, sy = par[k.P_SLIDER_FRAC] * dx, par[k.P_SLIDER_FRAC] * dy
    nx, ny = int(par[k.P_NX]), int(par[k.P_NY])
    ix0, ix1 = k.covered_range(sx, par[k.P_X0], par[k.P_HX], nx, half)
    iy0, iy1 = k.covered_range(sy, par[k.P_Y0], par[k.P_HY], ny, half)
    r2 = half * half * (1.0 + 1e-12)
    tsum, cnt = 0.0, 0
    for iy in range(iy0, iy1 + 1):
        ey = par[k.P_Y0] + iy * par[k.P_HY] - sy
        for ix in range(ix0, ix1 + 1):
            ex = par[k.P_X0] + ix * par[k.P_HX] - sx
            if ex * ex + ey * ey <= r2:
                tsum += k.point_temperature(iy * nx + ix, i, q, V, last, qh, s, decay, gain, par)
                cnt += 1
    return tsum / cnt if cnt else math.nan


@pytest.mark.parametrize("two_d", [True, False])
def test_precise_heat_step_equals_the_points_taken_one_at_a_time(two_d):
    """Same temperatures and plate state bit for bit along a wandering slider path (points leave and re-enter)."""
    from dcfpb.bearing import kernels
    from dcfpb.bearing.model import BearingModel
    from dcfpb.bearing.simulate import _soe

    m = BearingModel(model="precise", phi_mm=100.0, grid_spacing_mm=10.0, grid_extent_mm=300.0)
    par = m.kernel_params(0.0025, two_d)
    n = 400
    s, w = _soe(0.0025, n)
    decay, gain = heat.soe_tables(s, w, 0.0025)
    states = [kernels._alloc_heat(par, n, s.size) for _ in range(2)]
    t = np.arange(n) * 0.0025
    path_x = 180.0 * np.sin(2 * np.pi * t / 0.37)
    path_y = 120.0 * np.sin(2 * np.pi * t / 0.23) if two_d else 0.0 * t
    flux = np.where(np.sin(2 * np.pi * t / 0.11) > -0.3, 0.5, 0.0)
    seen = 0
    for i in range(1, n):
        a = kernels.heat_step(i, path_x[i], path_y[i], flux[i], *states[0], s, decay, gain, par)
        b = _heat_step_one_at_a_time(i, path_x[i], path_y[i], flux[i], *states[1], s, decay, gain, par)
        assert a == b or (math.isnan(a) and math.isnan(b)), i
        seen += not math.isnan(a)
    assert seen > n // 2
    for x, y in zip(states[0], states[1], strict=True):
        assert np.array_equal(x, y)
