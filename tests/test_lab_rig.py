"""Virtual rig (dcfpb.lab.rig): null rig vs the design model, each planted effect's own physics, labels."""
import math

import numpy as np
import pytest

from dcfpb.lab import RigConfig, run_rig
from dcfpb.lab import kernels as RK
from dcfpb.model import BearingModel
from dcfpb.protocols import sine_protocol
from dcfpb.simulate import simulate_orbit

QUIET = dict(force_noise_kN=0.0, temperature_noise_c=0.0, displacement_noise_mm=0.0, load_noise_frac=0.0)


def _t05(cycles=2, dt=0.002):
    return sine_protocol(200.0, 2 * math.pi * 200 / 400, cycles, dt)


def test_null_rig_reproduces_the_simplified_model_on_t05():
    # nothing planted: finite-volume plate (thick, short test) vs the semi-infinite point model
    t, u = _t05(2)
    test, truth = run_rig(t, u, None, RigConfig(phi_mm=300, **QUIET), T0_recorded_c=20.0, record_dt_s=0.004,
                          return_truth=True)
    ds = simulate_orbit(test.ux_mm, None, test.dt_s, BearingModel(phi_mm=300, T0_c=20.0))
    period = 2 * math.pi * 200 / 400
    idx = [int(round(k * period / 2 / test.dt_s)) for k in (1, 2, 3)]
    np.testing.assert_allclose(truth["mu"][idx], ds["mu"].values[idx], rtol=5e-3)
    np.testing.assert_allclose(truth["T_centre_C"][idx], ds["T"].values[idx], rtol=1e-2)
    r = test.Fx_kN - ds["Fx"].values / 1e3
    assert np.sqrt(np.mean(r**2)) < 0.005 * np.sqrt(np.mean(test.Fx_kN**2))


def test_files_are_labelled_emulated_and_1d_has_zero_y():
    t, u = _t05(1)
    test = run_rig(t, u, None, RigConfig(phi_mm=200), record_dt_s=0.004, test_id="X1", specimen="phi200")
    assert test.emulated and "EMULATED" in test.attrs["source"] and "EMULATED" in test.attrs["title"]
    assert np.all(test.uy_mm == 0) and np.all(test.Fy_kN == 0)
    assert test.dt_s == pytest.approx(0.004)


def test_residual_platen_inertia_and_machine_friction_are_added_to_the_recorded_force():
    t, u = _t05(1)
    cfg = RigConfig(phi_mm=200, platen_mass_t=10.0, machine_friction_kN=3.0, **QUIET)
    test, truth = run_rig(t, u, None, cfg, record_dt_s=0.002, return_truth=True)
    w = 2 * math.pi / (2 * math.pi * 200 / 400)
    a = -200 * w**2 * np.sin(w * test.time_s)
    v = 200 * w * np.cos(w * test.time_s)
    expected = 10.0 * a * 1e-3 + 3.0 * v / np.sqrt(v**2 + 10.0**2)
    inner = slice(5, -5)  # one-sided differences at the ends
    np.testing.assert_allclose((test.Fx_kN - truth["Fb_kN"][:, 0])[inner], expected[inner], atol=0.05)


def test_breakaway_peak_after_a_stick_decays_with_slip_travel():
    t, u = _t05(1)
    cfg = RigConfig(phi_mm=200, breakaway=0.5, breakaway_travel_mm=8.0, temperature=0.0, velocity=0.0,
                    pressure=0.0, **QUIET)
    _, truth = run_rig(t, u, None, cfg, record_dt_s=0.002, return_truth=True)
    brk = truth["breakaway"]
    assert brk.max() == pytest.approx(1.5, rel=1e-6)
    # after the first reversal, |u| < 100 mm means >= 100 mm of slip since the stick: exp(-100/8) left
    mid = (np.abs(u) < 100) & (t > 0.25 * 2 * math.pi * 200 / 400)
    assert brk[np.argmin(np.abs(t - 0.5 * 2 * math.pi * 200 / 400 / 2)) + 3] > 1.3  # fresh peak after the reversal
    assert np.all(brk[mid] < 1.0 + 0.5 * math.exp(-90 / 8.0))


def test_wear_drifts_mu_with_accumulated_travel():
    t, u = _t05(1)
    cfg = RigConfig(phi_mm=200, wear_per_m=-0.02, wear_scale_m=1e6, temperature=0.0, **QUIET)
    _, truth = run_rig(t, u, None, cfg, s0_mm=10000.0, record_dt_s=0.002, return_truth=True)
    # 10 m before the test + 0.8 m in it: factor 1 - 0.02 S (S in m), linear for a huge saturation travel
    assert truth["wear"][1] == pytest.approx(1 - 0.02 * 10.0, rel=1e-4)
    assert truth["wear"][-1] == pytest.approx(1 - 0.02 * 10.8, rel=1e-3)


def test_heat_partition_scales_the_temperature_rise_linearly_without_temperature_feedback():
    t, u = _t05(1)
    rise = []
    for h in (1.0, 0.5):
        cfg = RigConfig(phi_mm=300, heat_partition=h, temperature=0.0, **QUIET)
        _, truth = run_rig(t, u, None, cfg, T0_recorded_c=20.0, record_dt_s=0.004, return_truth=True)
        rise.append(truth["T_centre_C"] - 20.0)
    np.testing.assert_allclose(rise[1], 0.5 * rise[0], rtol=1e-9, atol=1e-12)


def test_thermocouple_behind_the_surface_reads_later_and_lower_and_starts_at_the_true_t0():
    t, u = _t05(2)
    surf = run_rig(t, u, None, RigConfig(phi_mm=300, T0_offset_c=7.0, **QUIET), T0_recorded_c=20.0,
                   record_dt_s=0.004)
    deep = run_rig(t, u, None, RigConfig(phi_mm=300, sensor_depth_mm=10.0, T0_offset_c=7.0, **QUIET),
                   T0_recorded_c=20.0, record_dt_s=0.004)
    assert surf.T_sensor_C[0] == pytest.approx(27.0) and surf.T0_C == 20.0
    assert deep.T_sensor_C.max() < 0.5 * surf.T_sensor_C.max()
    assert np.argmax(np.diff(deep.T_sensor_C) > 0.01) > np.argmax(np.diff(surf.T_sensor_C) > 0.01)


def test_coupling_weight_blends_circle_and_square_yield_surfaces():
    # friction of a 2D orbit under the per-axis surface exceeds the circle's (|Ff| up to sqrt(2) mu N)
    dt = 0.004
    tt = np.arange(int(3.0 / dt) + 1) * dt
    x, y = 100 * np.sin(2 * math.pi * tt / 3.0), 100 * (1 - np.cos(2 * math.pi * tt / 3.0))
    f = {}
    for w in (0.0, 1.0):
        cfg = RigConfig(phi_mm=200, coupling=w, temperature=0.0, velocity=0.0, pressure=0.0, **QUIET)
        _, truth = run_rig(tt, x, y, cfg, record_dt_s=dt, return_truth=True)
        kp = 60 * math.pi * 100**2 / (2 * 4500) / 1e3
        ff = truth["Fb_kN"] - kp * np.stack([x, y], axis=1)
        f[w] = np.hypot(ff[:, 0], ff[:, 1])[200:]
    mu_n = 0.075 * 60 * math.pi * 100**2 / 1e3
    assert f[1.0].max() == pytest.approx(mu_n, rel=1e-3)
    assert f[0.0].max() > 1.3 * mu_n


def test_unmodelled_mechanisms_act_where_they_are_defined():
    from dcfpb.lab.unmodelled import UNMODELLED, unmodelled_config

    t, u = _t05(1)
    dt = 0.002
    v = np.gradient(u, dt)
    base = RigConfig(phi_mm=200, temperature=0.0, velocity=0.0, pressure=0.0, **QUIET)
    f = {}
    for name in UNMODELLED:
        _, truth = run_rig(t, u, None, unmodelled_config(base, name, "strong"), record_dt_s=dt, return_truth=True)
        f[name] = truth["unmodelled"]
    moving = np.abs(v) > 50
    moving[0] = False  # the first row is the initial state
    x = u / 2  # slider position on the plate
    near = moving & (np.abs(x - 20.0) < 3.0)
    far = moving & (np.abs(x - 20.0) > 60.0)
    assert f["plate_patch"][near].min() > 1.45 and f["plate_patch"][far].max() < 1.01
    np.testing.assert_allclose(f["direction_asymmetry"][moving], 1 + 0.2 * np.sign(v[moving]), atol=1e-9)
    out = moving & (np.abs(u) > 5)
    np.testing.assert_allclose(f["outward_asymmetry"][out], 1 + 0.2 * np.sign(u * v)[out], atol=1e-9)
    assert f["low_speed_rise"][moving].max() < 1 + 1.2 * math.exp(-50 / 15) + 1e-9
    assert f["run_in"][1] == pytest.approx(1.5, rel=1e-3) and f["run_in"][-1] < 1 + 0.5 * math.exp(-700 / 1500)
