"""Frictional heating (eq 2-18): analytic solutions and fast-vs-exact agreement."""

import math

import numpy as np
import pytest

from dcfpb import heat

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
    from dcfpb import kernels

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
