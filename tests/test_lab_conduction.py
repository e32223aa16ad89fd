"""Virtual-rig conduction (dcfpb.lab.kernels): analytic semi-infinite solution, energy balance, twin."""

import math

import numpy as np
import pytest

from dcfpb.lab import kernels as RK
from dcfpb.lab.reference import rig_reference
from dcfpb.lab.rig import RigConfig, kernel_inputs, z_cells
from dcfpb.testing_format.sensor import step_response

K, D = 0.016, 4.07


def _run_plate(hz, q, dt, steps, nx=3, ny=1, hx=5.0, qmap=None):
    cap, lower, cp, inv = RK.tridiag_factors(hz, K, D, dt)
    T = np.zeros((hz.size, ny, nx))
    out = np.empty_like(T)
    qcell = np.full((ny, nx), q) if qmap is None else qmap
    rx = D * dt / hx**2 if nx > 1 else 0.0
    ry = D * dt / hx**2 if ny > 1 else 0.0
    work, col = np.empty(hz.size), np.empty(hz.size)
    hist = []
    for _ in range(steps):
        RK.plate_step(T, out, qcell, cap, lower, cp, inv, rx, ry, work, col)
        T, out = out, T
        hist.append(T.copy())
    return hist, qcell


def test_thick_plate_matches_semi_infinite_surface_and_depth_at_short_times():
    # uniform flux on a 50 mm plate: for t << H^2/D the plate is a half-space (Carslaw & Jaeger)
    hz = z_cells(50.0, 0.02, 1.25)
    dt, q = 0.002, 0.5
    hist, qcell = _run_plate(hz, q, dt, 2500)
    zc = np.cumsum(hz) - hz / 2
    j = int(np.argmin(np.abs(zc - 2.0)))
    for step in (250, 1000, 2500):
        t = step * dt
        T = hist[step - 1]
        surf = RK.surface_temperature(T, qcell, 0, 1, hz[0], K)
        assert surf == pytest.approx(2 * q * math.sqrt(D * t / math.pi) / K, rel=5e-3)
        assert T[j, 0, 1] == pytest.approx(q * step_response(zc[j], np.array([t]))[0], rel=2e-2)


def test_adiabatic_plate_stores_all_the_heat_and_lateral_conduction_conserves_it():
    hz = z_cells(10.0, 0.05, 1.3)
    dt = 0.01
    qmap = np.zeros((3, 7))
    qmap[1, 3] = 0.8  # one hot column: heat spreads sideways and down, none leaves
    hist, _ = _run_plate(hz, 0.0, dt, 400, nx=7, ny=3, hx=5.0, qmap=qmap)
    T = hist[-1]
    stored = np.sum((K / D) * hz[:, None, None] * T) * 5.0 * 5.0  # J
    assert stored == pytest.approx(0.8 * 25.0 * 400 * dt, rel=1e-10)
    assert T[0, 1, 2] == pytest.approx(T[0, 1, 4], rel=1e-12)  # symmetric spread in x
    assert T[0, 0, 3] == pytest.approx(T[0, 2, 3], rel=1e-12)  # and in y
    assert T[0, 1, 3] > T[0, 1, 2] > T[0, 1, 1] > 0


def test_rig_kernel_matches_its_pure_python_twin_with_every_effect_on():
    t = np.arange(90) * 0.004
    ux = 40 * np.sin(2 * math.pi * t / 0.3)
    uy = 25 * np.sin(2 * math.pi * t / 0.25 + 0.5)
    cfg = RigConfig(
        phi_mm=100,
        breakaway=0.4,
        wear_per_m=-0.05,
        coupling=0.6,
        heat_resolution=0.5,
        heat_partition=0.8,
        sensor_depth_mm=0.7,
        sensor_tau_s=0.05,
        plate_thickness_mm=3,
        hz0_mm=0.3,
        hz_ratio=1.6,
        hx_mm=30,
        dt_s=0.004,
        temperature=0.7,
        velocity=1.3,
        pressure=0.5,
    )
    n_load = np.full(t.size, 60 * math.pi * 100**2 / 4) * (1 + 0.05 * np.sin(t))
    par, law, hz = kernel_inputs(cfg, ux, uy, n_load, 25.0, 1000.0, True)
    hist, _ = RK.rig_kernel(ux, uy, n_load, par, law, hz)
    ref = np.array(rig_reference(list(ux), list(uy), list(n_load), par, law, list(hz)))
    np.testing.assert_allclose(hist[1:], ref[1:], rtol=1e-11, atol=1e-9)


def test_rig_kernel_matches_its_twin_with_the_unmodelled_mechanisms_on():
    t = np.arange(90) * 0.004
    ux = 40 * np.sin(2 * math.pi * t / 0.3)
    uy = 25 * np.sin(2 * math.pi * t / 0.25 + 0.5)
    cfg = RigConfig(
        phi_mm=100,
        patch_mu=0.4,
        patch_x_mm=5.0,
        patch_width_mm=8.0,
        direction_asymmetry=0.2,
        outward_asymmetry=-0.15,
        low_speed_rise=0.8,
        low_speed_v_mm_s=200.0,
        run_in=0.3,
        run_in_mm=50.0,
        plate_thickness_mm=3,
        hz0_mm=0.3,
        hz_ratio=1.6,
        hx_mm=30,
        dt_s=0.004,
    )
    n_load = np.full(t.size, 60 * math.pi * 100**2 / 4)
    par, law, hz = kernel_inputs(cfg, ux, uy, n_load, 25.0, 1000.0, True)
    hist, _ = RK.rig_kernel(ux, uy, n_load, par, law, hz)
    ref = np.array(rig_reference(list(ux), list(uy), list(n_load), par, law, list(hz)))
    np.testing.assert_allclose(hist[1:], ref[1:], rtol=1e-11, atol=1e-9)
    assert np.ptp(hist[1:, RK.C_EXTRA]) > 0.3


@pytest.mark.parametrize("ny, nx", [(1, 9), (5, 7), (4, 1)])
def test_row_wise_plate_step_gives_the_column_wise_temperatures_to_the_last_bit(ny, nx):
    # the rig steps the plate row by row (columns side by side); each column must see the same arithmetic
    hz = z_cells(12.0, 0.05, 1.3)
    dt = 0.004
    cap, lower, cp, inv = RK.tridiag_factors(hz, K, D, dt)
    rng = np.random.default_rng(3)
    T = 20.0 + rng.random((hz.size, ny, nx)) * 30.0
    qcell = rng.random((ny, nx)) * 0.5
    qcell[0, 0] = 0.0
    rx = D * dt / 5.0**2 if nx > 1 else 0.0
    ry = D * dt / 7.0**2 if ny > 1 else 0.0
    a, b = np.empty_like(T), np.empty_like(T)
    RK.plate_step(T, a, qcell, cap, lower, cp, inv, rx, ry, np.empty(hz.size), np.empty(hz.size))
    RK.plate_step_rows(T, b, qcell, cap, lower, cp, inv, rx, ry, np.empty((hz.size, nx)), np.empty((hz.size, nx)))
    assert np.array_equal(a, b)
    assert not np.array_equal(a, T)  # the step did something
