"""Virtual rig (dcfpb.lab.rig): null rig vs the design model, each planted effect's own physics, labels."""

import math

import numpy as np
import pytest

from dcfpb.bearing.model import BearingModel
from dcfpb.bearing.protocols import sine_protocol
from dcfpb.bearing.simulate import simulate_orbit
from dcfpb.lab import RigConfig, run_rig
from dcfpb.lab import kernels as RK

QUIET = dict(force_noise_kN=0.0, temperature_noise_c=0.0, displacement_noise_mm=0.0, load_noise_frac=0.0)


def _t05(cycles=2, dt=0.002):
    return sine_protocol(200.0, 2 * math.pi * 200 / 400, cycles, dt)


def test_null_rig_reproduces_the_simplified_model_on_t05():
    # nothing planted: finite-volume plate (thick, short test) vs the semi-infinite point model
    t, u = _t05(2)
    test, truth = run_rig(
        t, u, None, RigConfig(phi_mm=300, **QUIET), T0_recorded_c=20.0, record_dt_s=0.004, return_truth=True
    )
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
    cfg = RigConfig(
        phi_mm=200, breakaway=0.5, breakaway_travel_mm=8.0, temperature=0.0, velocity=0.0, pressure=0.0, **QUIET
    )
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
    surf = run_rig(t, u, None, RigConfig(phi_mm=300, T0_offset_c=7.0, **QUIET), T0_recorded_c=20.0, record_dt_s=0.004)
    deep = run_rig(
        t,
        u,
        None,
        RigConfig(phi_mm=300, sensor_depth_mm=10.0, T0_offset_c=7.0, **QUIET),
        T0_recorded_c=20.0,
        record_dt_s=0.004,
    )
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


def test_rig_kernel_matches_its_twin_with_the_held_out_mechanisms_on():
    from dcfpb.lab.reference import rig_reference
    from dcfpb.lab.rig import kernel_inputs

    t = np.arange(90) * 0.004
    ux = 40 * np.sin(2 * math.pi * t / 0.3)
    uy = 25 * np.sin(2 * math.pi * t / 0.25 + 0.5)
    # threshold near the start temperature so the softening varies within the short run
    cfg = RigConfig(
        phi_mm=100,
        hot_softening=0.3,
        hot_softening_c=26.0,
        hot_softening_width_c=2.0,
        cycle_hardening=0.2,
        cycle_hardening_reversals=2.0,
        waviness=0.16,
        waviness_mm=20.0,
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
    assert np.ptp(hist[1:, RK.C_EXTRA]) > 0.2
    for name, value in (
        ("hot_softening", 0.3),
        ("cycle_hardening", 0.2),
        ("waviness", 0.16),
        ("edge_rise", 0.4),
        ("cold_start", 0.3),
        ("long_test_rise", 0.2),
        ("edge_band", 0.4),
        ("one_way_rise", 0.4),
    ):
        par1, _, _ = kernel_inputs(
            RigConfig(
                phi_mm=100, plate_thickness_mm=3, hz0_mm=0.3, hz_ratio=1.6, hx_mm=30, dt_s=0.004, **{name: value}
            ),
            ux,
            uy,
            n_load,
            25.0,
            1000.0,
            True,
        )
        h1, _ = RK.rig_kernel(ux, uy, n_load, par1, law, hz)
        r1 = np.array(rig_reference(list(ux), list(uy), list(n_load), par1, law, list(hz)))
        np.testing.assert_allclose(h1[1:], r1[1:], rtol=1e-11, atol=1e-9)


def test_hot_softening_is_one_when_cool_and_drops_when_hot():
    from dcfpb.lab.unmodelled import unmodelled_config

    t, u = _t05(1)  # the friction surface heats from 20 degC past 110 degC within the cycle
    base = RigConfig(phi_mm=200, temperature=0.0, velocity=0.0, pressure=0.0, **QUIET)
    _, truth = run_rig(
        t,
        u,
        None,
        unmodelled_config(base, "hot_softening", "strong"),
        T0_recorded_c=20.0,
        record_dt_s=0.002,
        return_truth=True,
    )
    tf, f = truth["T_friction_C"][1:], truth["unmodelled"][1:]
    np.testing.assert_allclose(f, 1 - 0.3 / (1 + np.exp(-(tf - 110) / 8)), rtol=1e-12)
    cool, hot = tf < 80.0, tf > 135.0
    assert cool.sum() > 100 and hot.sum() > 10
    assert f[cool].min() > 1 - 0.3 / (1 + math.exp(30 / 8)) > 0.99
    assert f[tf < 40.0].min() > 1 - 1e-4
    assert f[hot].max() < 1 - 0.3 / (1 + math.exp(-25 / 8)) < 0.72


def test_cycle_hardening_is_one_before_the_first_reversal_and_grows_with_the_reversals():
    from dcfpb.lab.unmodelled import unmodelled_config

    t, u = _t05(2)
    period = 2 * math.pi * 200 / 400
    base = RigConfig(phi_mm=200, temperature=0.0, velocity=0.0, pressure=0.0, **QUIET)
    _, truth = run_rig(
        t, u, None, unmodelled_config(base, "cycle_hardening", "strong"), record_dt_s=0.002, return_truth=True
    )
    f = truth["unmodelled"]
    before = t < 0.25 * period - 0.01
    assert np.all(f[before] == 1.0)
    # reversals at (2k + 1) T / 4: four in two cycles
    for k in range(4):
        after = (t > (2 * k + 1) * period / 4 + 0.01) & (t < (2 * k + 3) * period / 4 - 0.01)
        np.testing.assert_allclose(f[after], 1 + 0.2 * (1 - math.exp(-(k + 1) / 6)), rtol=1e-12)
    assert np.all(np.diff(f) >= 0)


def test_waviness_follows_the_slider_position_and_averages_out_over_a_wavelength():
    from dcfpb.lab.unmodelled import unmodelled_config

    dt = 0.002
    t = np.arange(1201) * dt
    u = 100.0 * t  # constant 100 mm/s: the slider (x = u/2) crosses exactly one 60 mm wavelength
    base = RigConfig(phi_mm=200, temperature=0.0, velocity=0.0, pressure=0.0, **QUIET)
    _, truth = run_rig(t, u, None, unmodelled_config(base, "waviness", "strong"), record_dt_s=dt, return_truth=True)
    f = truth["unmodelled"][1:]
    np.testing.assert_allclose(f, 1 + 0.16 * np.sin(2 * math.pi * (u[1:] / 2) / 60.0), rtol=1e-12)
    assert f.max() == pytest.approx(1.16, rel=1e-4) and f.min() == pytest.approx(0.84, rel=1e-4)
    assert np.mean(f) == pytest.approx(1.0, abs=1e-3)


def test_imitating_mechanisms_follow_their_definitions():
    from dcfpb.lab.unmodelled import unmodelled_config

    t, u = _t05(2)  # 200 mm amplitude: the slider reaches x = 100 mm, the test travels 1.6 m
    base = RigConfig(phi_mm=200, temperature=0.0, velocity=0.0, pressure=0.0, **QUIET)
    for name, expected in (
        ("edge_rise", lambda tr, x, s: 1 + 0.4 * (np.abs(x) / 100.0) ** 4),
        ("cold_start", lambda tr, x, s: 1 + 0.3 * np.exp(-np.maximum(tr["T_friction_C"][1:] - 20.0, 0) / 15.0)),
        ("long_test_rise", lambda tr, x, s: 1 + 0.2 * np.maximum(s - 1000.0, 0.0) / 1000.0),
        ("edge_band", lambda tr, x, s: 1 + 0.4 / (1 + np.exp(-(np.abs(x) - 70.0) / 5.0))),
        ("one_way_rise", lambda tr, x, s: 1 + 0.4 * (np.diff(u) > 0)),
    ):
        _, truth = run_rig(
            t,
            u,
            None,
            unmodelled_config(base, name, "strong"),
            T0_recorded_c=20.0,
            record_dt_s=0.002,
            return_truth=True,
        )
        f = truth["unmodelled"][1:]
        x = 0.5 * u[1:]  # the slider moves half the bearing displacement on each plate
        s = np.cumsum(np.abs(np.diff(u)))  # travel in the test at the end of each step
        np.testing.assert_allclose(f, expected(truth, x, s), rtol=1e-9, atol=1e-12, err_msg=name)
        assert f.min() >= 1.0 - 1e-12 and f.max() > 1.05, name  # each one raises friction, on part of the test
        assert np.mean(np.isclose(f, 1.0, atol=1e-3)) > 0.1, name  # ... and leaves the rest of it alone


def test_held_out_mechanisms_are_validated_and_grouped():
    from dcfpb.diagnosis.axes import AXES
    from dcfpb.lab.unmodelled import HELD_OUT, UNMODELLED, group_of, true_axis

    assert set(HELD_OUT) <= set(UNMODELLED) and all(true_axis(m) in AXES for m in UNMODELLED)
    assert [group_of(m) for m in UNMODELLED].count("held-out") == 3
    assert group_of("plate_patch") == "in-sample"
    for bad in (
        dict(hot_softening=1.0),
        dict(hot_softening=-0.1),
        dict(cycle_hardening=-1.0),
        dict(waviness=1.0),
        dict(waviness_mm=0.0),
        dict(cycle_hardening_reversals=0.0),
        dict(hot_softening_width_c=0.0),
        dict(hot_softening_c=-300.0),
        dict(edge_rise=-0.1),
        dict(edge_mm=0.0),
        dict(cold_start_c=0.0),
        dict(long_test_mm=-1.0),
        dict(edge_band_mm=-1.0),
        dict(edge_band_width_mm=0.0),
        dict(one_way_rise=-0.2),
    ):
        with pytest.raises(ValueError):
            RigConfig(**bad)


def test_rig_kernel_matches_its_twin_with_the_shape_variants_on():
    from dcfpb.lab.reference import rig_reference
    from dcfpb.lab.rig import kernel_inputs
    from dcfpb.lab.variants import SHAPE_VARIANTS, variant_config

    t = np.arange(90) * 0.004
    ux = 40 * np.sin(2 * math.pi * t / 0.3)
    uy = 25 * np.sin(2 * math.pi * t / 0.25 + 0.5)
    n_load = np.full(t.size, 60 * math.pi * 100**2 / 4)
    small = dict(phi_mm=100, plate_thickness_mm=3, hz0_mm=0.3, hz_ratio=1.6, hx_mm=30, dt_s=0.004)
    for name in SHAPE_VARIANTS:
        cfg = variant_config(RigConfig(**small), name, "strong")
        par, law, hz = kernel_inputs(cfg, ux, uy, n_load, 25.0, 3000.0, True)
        hist, _ = RK.rig_kernel(ux, uy, n_load, par, law, hz)
        ref = np.array(rig_reference(list(ux), list(uy), list(n_load), par, law, list(hz)))
        np.testing.assert_allclose(hist[1:], ref[1:], rtol=1e-11, atol=1e-9)


def test_stepwise_wear_is_constant_within_a_test_at_the_travel_before_it():
    from dcfpb.lab.variants import variant_config

    t, u = _t05(1)
    cfg = variant_config(RigConfig(phi_mm=200, **QUIET), "wear_stepwise", "medium")
    _, truth = run_rig(t, u, None, cfg, s0_mm=5000.0, return_truth=True)
    # the rig's saturating law at 5 m: 1 + r L (1 - exp(-5 / L)), L = 20 m
    expected = 1 - 0.02 * 20 * (1 - math.exp(-5 / 20))
    np.testing.assert_allclose(truth["wear"][1:], expected, rtol=1e-12)
