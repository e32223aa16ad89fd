"""Every kernel against its independently written pure-Python twin (dcfpb.bearing.reference)."""

import numpy as np
import pytest

from dcfpb.bearing import heat, reference
from dcfpb.bearing.model import BearingModel
from dcfpb.bearing.simulate import resample, simulate_orbit, simulate_sdof

CASES = [
    dict(model="simplified", coupling=True),
    dict(model="simplified", coupling=False),
    dict(model="precise", coupling=True, grid_extent_mm=300.0, grid_spacing_mm=20.0),
    dict(model="constant", mu0=0.043),
    dict(model="simplified", law="kumar2015"),
    dict(model="precise", kinematics="single", grid_extent_mm=400.0, grid_spacing_mm=20.0),
]


@pytest.mark.parametrize("two_d", [False, True])
@pytest.mark.parametrize("kw", CASES, ids=lambda kw: "-".join(f"{v}" for v in kw.values()))
def test_sdof_kernel_matches_twin(kw, two_d, pulse):
    ax, ay, dt = pulse
    n = 500
    ax_r = resample(ax, dt, 0.0025)[:n]
    ay_r = resample(ay, dt, 0.0025)[:n]
    m = BearingModel(phi_mm=200.0, heat_method="exact", **kw)
    ds = simulate_sdof(ax_r, ay_r if two_d else None, 0.0025, m)
    ref = reference.sdof_reference(reference.g_to_mm_s2(ax_r), reference.g_to_mm_s2(ay_r) if two_d else None, m, 0.0025)
    for key in ("ux", "uy", "Fx", "Fy", "T"):
        np.testing.assert_allclose(ds[key].values, ref[key], rtol=1e-9, atol=1e-9 * (1 + np.max(np.abs(ref[key]))))
    np.testing.assert_allclose(ds.mu.values[1:], ref["mu"][1:], rtol=1e-12)


@pytest.mark.parametrize("kw", CASES[:3], ids=["simplified", "uncoupled", "precise"])
def test_orbit_kernel_matches_twin(kw):
    dt = 0.0025
    t = np.arange(400) * dt
    ux = 150 * np.sin(2 * np.pi * t / 0.8)
    uy = 80 * np.cos(2 * np.pi * t / 0.8) - 80
    m = BearingModel(phi_mm=200.0, heat_method="exact", **kw)
    ds = simulate_orbit(ux, uy, dt, m)
    ref = reference.orbit_reference(list(ux), list(uy), m, dt)
    for key in ("Fx", "Fy", "T"):
        np.testing.assert_allclose(ds[key].values, ref[key], rtol=1e-9, atol=1e-6)


def test_fast_heat_matches_exact_inside_the_drivers(pulse):
    ax, ay, dt = pulse
    for model in ("simplified", "precise"):
        kw = dict(model=model, grid_extent_mm=600.0)
        fast = simulate_sdof(ax, ay, dt, BearingModel(**kw))
        exact = simulate_sdof(ax, ay, dt, BearingModel(heat_method="exact", **kw))
        rise = exact["T"].values - 20.0
        assert np.max(np.abs(fast["T"].values - exact["T"].values)) <= 1e-4 * np.max(rise)


def test_heat_twin():
    q = np.abs(np.sin(np.arange(300) * 0.05)) * 0.3
    q[0] = 0
    np.testing.assert_allclose(
        heat.temperature_rise_exact(q, 0.01, heat.heat_gain()), reference.temperature_rise(q, 0.01), rtol=1e-12
    )


def test_orbit_kernel_matches_twin_with_a_temperature_dependent_heat_partition():
    dt = 0.0025
    t = np.arange(400) * dt
    ux = 150 * np.sin(2 * np.pi * t / 0.8)
    kw = dict(phi_mm=200.0, heat_method="exact", heat_partition=0.7)
    m = BearingModel(heat_partition_per_100c=-0.6, **kw)
    ds = simulate_orbit(ux, None, dt, m)
    ref = reference.orbit_reference(list(ux), None, m, dt)
    for key in ("Fx", "T"):
        np.testing.assert_allclose(ds[key].values, ref[key], rtol=1e-9, atol=1e-6)
    # a share falling as the plate heats puts less heat in than the constant share at T0
    const = simulate_orbit(ux, None, dt, BearingModel(**kw))
    assert ds["T"].values[-1] < const["T"].values[-1] - 1.0
    zero = simulate_orbit(ux, None, dt, BearingModel(heat_partition_per_100c=0.0, **kw))
    np.testing.assert_array_equal(zero["T"].values, const["T"].values)
