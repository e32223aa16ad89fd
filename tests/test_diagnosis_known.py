"""Diagnosis on synthetic data with a known answer (library-generated 'measurements', no noise)."""

import math

import numpy as np
import pytest

from dcfpb.bearing.friction import alpha, beta, gamma
from dcfpb.bearing.heat import heat_gain, temperature_rise_exact
from dcfpb.bearing.model import BearingModel
from dcfpb.bearing.protocols import sine_protocol
from dcfpb.bearing.simulate import simulate_orbit
from dcfpb.diagnosis.metrics import cycle_bounds, gap_metrics, loop_energy
from dcfpb.diagnosis.run import diagnose
from dcfpb.testing_format.baseline import baseline_from_dict
from dcfpb.testing_format.effects import CATALOGUE, Settings
from dcfpb.testing_format.laws import scaled_law
from dcfpb.testing_format.measured import MeasuredTest
from dcfpb.testing_format.predict import Predictor, orbit_arrays, travel_since_reversal
from dcfpb.testing_format.sensor import sensor_temperature_rise, step_response

DT = 0.005
PROTOS = [(200.0, 400.0, 60.0), (100.0, 200.0, 40.0), (150.0, 300.0, 80.0)]  # amplitude, v_max, pressure


def synthetic_tests(phi=300.0, extra=lambda t, u: 0.0, sensor=True, **model_kw):
    """Tests 'measured' by the library itself (the truth is the library with model_kw)."""
    out = []
    for k, (a, v, p) in enumerate(PROTOS):
        t, u = sine_protocol(a, 2 * math.pi * a / v, 1.5, DT)
        m = BearingModel(phi_mm=phi, pressure_mpa=p, T0_c=20.0, **model_kw)
        ds = simulate_orbit(u, None, DT, m)
        n_kn = np.full(t.size, m.vertical_load_n / 1e3)
        cov = np.abs(u / 2) <= m.phi_mm * math.sqrt(math.pi) / 4
        t_sens = 20.0 + temperature_rise_exact(ds["q"].values * cov, DT, heat_gain())
        out.append(
            MeasuredTest(
                f"S{k}",
                t,
                u,
                np.zeros_like(u),
                ds["Fx"].values / 1e3 + extra(t, u),
                np.zeros_like(u),
                n_kn,
                phi,
                4500.0,
                20.0,
                "synthetic",
                t_sens if sensor else None,
                order=k,
            )
        )
    return out


def test_scaled_laws_reduce_to_the_thesis_factors():
    law = scaled_law("thesis", 0.5, 0.5, 0.5).as_array()
    from dcfpb.bearing.friction import factor_value

    for s_mpa, v, T in ((40.0, 50.0, 80.0), (80.0, 400.0, 20.0)):
        assert factor_value(law[0], s_mpa) == pytest.approx(1 + 0.5 * (gamma(s_mpa) - 1))
        assert factor_value(law[1], v) == pytest.approx(1 - 0.5 * (1 - alpha(v)))
        assert factor_value(law[2], T) == pytest.approx(beta(T) ** 0.5)
    assert scaled_law("thesis", 1, 1, 1).name == "thesis"


def test_sensor_response_at_the_surface_is_eq_2_18_and_a_slab_fills_up():
    q = np.abs(np.sin(np.arange(300) * 0.05)) * 0.3
    np.testing.assert_allclose(
        sensor_temperature_rise(q, 0.01, 0.0), temperature_rise_exact(q, 0.01, heat_gain()), atol=1e-10
    )
    t = np.array([300.0])  # insulated back face, long times: q t D / (k H) - q H / (6 k)
    assert step_response(5.0, t, 5.0)[0] == pytest.approx(300 * 4.07 / (0.016 * 5) - 5 / (6 * 0.016), rel=1e-6)


@pytest.mark.parametrize("n, z_mm, plate_mm", [(300, 0.0, None), (1571, 0.7, 50.0), (2357, 4.0, 20.0)])
def test_sensor_rise_with_the_kept_kernel_spectrum_is_the_direct_convolution(n, z_mm, plate_mm):
    # T[i] = sum_{j=1..i} q[j] h[i-j], q[0] unused: the sum written out, and scipy's FFT convolution to the bit
    from scipy.signal import fftconvolve

    dt = 0.004
    q = np.abs(np.sin(np.arange(n) * 0.013)) * 0.4
    h = np.diff(step_response(z_mm, np.arange(n + 1) * dt, plate_mm))
    rise = sensor_temperature_rise(q, dt, z_mm, plate_mm)
    direct = np.array([np.dot(q[1 : i + 1], h[i - 1 :: -1][:i]) for i in range(n)])
    np.testing.assert_allclose(rise, direct, rtol=1e-9, atol=1e-12)
    qq = q.copy()
    qq[0] = 0.0
    assert np.array_equal(rise, fftconvolve(qq, h)[:n])
    assert np.array_equal(sensor_temperature_rise(q, dt, z_mm, plate_mm), rise)  # again, from the kept spectrum


def test_orbit_arrays_is_simulate_orbit_without_the_dataset():
    t, u = sine_protocol(100.0, 1.5, 1.0, DT)
    m = BearingModel(phi_mm=200.0, heat_partition=0.7)
    h = orbit_arrays(u, None, DT, m, mu_factor=np.linspace(1, 1.2, u.size))
    ds = simulate_orbit(u, None, DT, m, mu_factor=np.linspace(1, 1.2, u.size))
    np.testing.assert_array_equal(h[:, 4], ds["Fx"].values)


def test_travel_since_reversal_resets_at_sine_peaks_but_not_on_a_circle():
    t = np.arange(2001) * 0.002
    u = 100 * np.sin(2 * math.pi * t / 2.0)
    s = travel_since_reversal(u, np.zeros_like(u), 0.002)
    assert s[250] == pytest.approx(100.0, rel=1e-3) and s[500] == pytest.approx(100.0, rel=2e-2)
    assert s[260] < 5.0
    c = travel_since_reversal(100 * np.sin(math.pi * t), 100 * np.cos(math.pi * t), 0.002)
    assert np.all(np.diff(c[5:]) > 0)


def _travel_since_reversal_twin(ux, uy, dt):
    """Step-by-step twin of ``travel_since_reversal``: reset to 0 where a moving sample turns > 90 deg."""
    from dcfpb.testing_format.predict import _savgol

    vx, vy = _savgol(ux, dt, 1), _savgol(uy, dt, 1)
    out, s, last = [], 0.0, None
    vmin = 1e-3 * max(max(math.hypot(a, b) for a, b in zip(vx, vy, strict=True)), 1e-9)
    for i in range(len(ux)):
        if math.hypot(vx[i], vy[i]) > vmin:
            if last is not None and vx[i] * last[0] + vy[i] * last[1] < 0.0:
                s = 0.0
            last = (vx[i], vy[i])
        s += math.hypot(ux[i] - ux[i - 1], uy[i] - uy[i - 1]) if i else 0.0
        out.append(s)
    return np.array(out)


@pytest.mark.parametrize("two_d", [False, True])
def test_travel_since_reversal_is_its_step_by_step_twin_on_a_noisy_path(two_d):
    rng = np.random.default_rng(4)
    t = np.arange(3000) * 0.004
    ux = 80 * np.sin(2 * math.pi * t / 3.0) + rng.normal(0, 0.01, t.size)
    uy = 40 * np.cos(2 * math.pi * t / 2.0) + rng.normal(0, 0.01, t.size) if two_d else np.zeros_like(t)
    ux[1000:1200] = ux[1000]  # a hold: no velocity, no reversal
    s = travel_since_reversal(ux, uy, 0.004)
    np.testing.assert_allclose(s, _travel_since_reversal_twin(ux, uy, 0.004), rtol=1e-12, atol=1e-9)
    assert np.sum(np.diff(s) < 0) >= 3  # it did reset


def test_loop_energy_of_a_rigid_plastic_loop():
    t = np.arange(4001) * 0.001
    u = 50 * np.sin(2 * math.pi * t)
    f = 10 * np.sign(np.cos(2 * math.pi * t))
    (i0, i1), *_ = cycle_bounds(u)
    F = np.stack([f, np.zeros_like(f)], axis=1)
    assert loop_energy(F, u, np.zeros_like(u), i0, i1) == pytest.approx(4 * 10 * 50, rel=2e-3)


def test_metrics_vanish_for_a_perfect_prediction():
    tests = synthetic_tests()
    p = Predictor(tests, baseline_from_dict({"mu0": 0.075}))
    m = gap_metrics(p.cases[0], p.predict(0, Settings()))
    assert m["gap"] < 1e-9 and m["mu_zero_error"] < 1e-9 and m["energy_per_cycle_error"] < 1e-9


def test_energy_error_of_the_metrics_is_the_loop_energy_of_each_cycle():
    # a prediction that dissipates 30 % more per cycle: |E_pred - E_meas| summed over cycles / sum |E_meas|
    tests = synthetic_tests(sensor=False)
    p = Predictor(tests, baseline_from_dict({"mu0": 0.075}))
    c = p.cases[1]
    pred = p.predict(1, Settings())
    kp = (c.test.N_kN / (2.0 * c.Rs_mm))[:, None] * np.stack([c.test.ux_mm, c.test.uy_mm], axis=1)
    pred.F_kN = kp + 1.3 * (c.F_meas - kp)
    bounds = cycle_bounds(c.test.ux_mm)
    assert len(bounds) >= 1
    e = [
        (loop_energy(pred.F_kN, c.test.ux_mm, c.test.uy_mm, *b), loop_energy(c.F_meas, c.test.ux_mm, c.test.uy_mm, *b))
        for b in bounds
    ]
    expected = sum(abs(a - b) for a, b in e) / sum(abs(b) for _, b in e)
    assert expected == pytest.approx(0.3, rel=1e-4)  # the elastic N d / (2 Rs) part closes over a cycle
    assert gap_metrics(c, pred)["energy_per_cycle_error"] == pytest.approx(expected, rel=1e-12)


def test_the_searches_gap_is_the_reported_gap_and_a_weighted_rms_of_both_channels():
    # Evaluator.gap (what the fits search on) against metrics()["gap"] (what is reported) and eq of the module doc
    from dcfpb.diagnosis.fitting import Evaluator

    tests = synthetic_tests()
    p = Predictor(tests, baseline_from_dict({"mu0": 0.075}))
    ev = Evaluator(p, weight=0.5)
    for s in (Settings(), Settings(heat_partition=0.6), Settings(platen_mass_t=2.0, machine_friction_kN=3.0)):
        for i in range(len(p)):
            g = ev.gap(i, s)  # computed alone first, then from the full metrics
            m = Evaluator(p, weight=0.5).metrics(i, s)
            assert g == m["gap"]
            expected = math.sqrt((m["nrmse_force"] ** 2 + 0.5 * m["nrmse_temperature"] ** 2) / 1.5)
            assert g == pytest.approx(expected, rel=1e-12)
            assert ev.gap(i, s) == g  # memoised
            # the force channel: RMS over the samples of the force-vector residual's length, per F_scale
            c = p.cases[i]
            r = c.F_meas - p.predict(i, s).F_kN
            assert m["nrmse_force"] == float(np.sqrt(np.mean(np.sum(r**2, axis=1)))) / c.F_scale


def test_model_key_follows_the_settings_it_was_asked_of():
    s = Settings(breakaway=0.2)
    k = s.model_key()
    assert s.model_key() == k and s == Settings(breakaway=0.2) and hash(s) == hash(Settings(breakaway=0.2))
    assert s.replace(breakaway=0.3).model_key() != k
    assert s.replace(platen_mass_t=5.0).model_key() == k  # measurement side: the same library run


def test_planted_heat_partition_is_found_with_its_value():
    tests = synthetic_tests(heat_partition=0.6)
    res = diagnose(
        tests,
        baseline_from_dict({"mu0": 0.075}),
        pairs=False,
        candidates=["heat_partition", "initial_temperature", "static_friction"],
    )
    assert res["top_effect"] == "heat_partition" and res["verdict"] == "cause" and not res["partial"]
    # three tests: the axis tests have little or no power, and the verdict says what it rests on
    assert res["few_tests"] and "3 tests: " in res["verdict_sentence"]
    assert "the verdict rests on the held-out shrinkage and its interval" in res["verdict_sentence"]
    no_axis = not any(a["significant"] for a in res["axes"])
    assert ("the axis tests have no power" in res["verdict_sentence"]) == no_axis
    assert res["verdict_sentence"].startswith("`heat_partition` explains the gap")
    top = res["ranking"][0]
    assert top["shrink_interval"][0] > 0.9  # every held-out test is closed: the interval is far from 0
    assert top["params"]["fraction"] == pytest.approx(0.6, abs=3e-3)
    assert top["shrink_heldout"] > 0.95
    # exact polish only for candidates that close at least 5 % of the held-out gap
    assert top["params_polished"] and all(
        not r["params_polished"] for r in res["ranking"] if r["shrink_heldout"] < 0.05
    )
    assert res["gap_before"]["gap"] > 0.05


def test_residual_platen_inertia_and_machine_friction_are_recovered():
    def extra(t, u):
        v = np.gradient(u, DT)
        a = np.gradient(v, DT)
        return 8.0 * a * 1e-3 + 5.0 * v / np.sqrt(v**2 + 4.0)

    tests = synthetic_tests(extra=extra)
    res = diagnose(tests, baseline_from_dict({"mu0": 0.075}), pairs=False, candidates=["rig_inertia_friction", "wear"])
    assert res["top_effect"] == "rig_inertia_friction"
    p = res["ranking"][0]["params"]
    assert p["platen_mass_t"] == pytest.approx(8.0, rel=0.05) and p["machine_friction_kN"] == pytest.approx(
        5.0, rel=0.05
    )


def test_no_claim_when_the_baseline_is_the_truth():
    res = diagnose(
        synthetic_tests(),
        baseline_from_dict({"mu0": 0.075}),
        pairs=False,
        candidates=["heat_partition", "wear", "sensor_lag"],
    )
    assert res["top_effect"] is None and res["verdict"] == "none"
    assert res["verdict_sentence"].startswith("No catalogue effect explains the gap")
    assert res["gap_before"]["gap"] < 1e-9
    assert set(CATALOGUE) >= {r["effect"] for r in res["ranking"]}


def test_two_planted_effects_call_for_the_pair():
    def extra(t, u):
        v = np.gradient(u, DT)
        return 20.0 * np.gradient(v, DT) * 1e-3 + 12.0 * v / np.sqrt(v**2 + 4.0)

    tests = synthetic_tests(extra=extra, heat_partition=0.7, sensor=False)
    res = diagnose(
        tests, baseline_from_dict({"mu0": 0.075}), candidates=["heat_partition", "rig_inertia_friction", "wear"]
    )
    assert res["ranking"][0]["shrink_heldout"] < 0.9
    combo = res["combination"]
    assert set(combo["effects"]) == {"heat_partition", "rig_inertia_friction"} and combo["needed"]
    assert combo["shrink_heldout"] > 0.95
    assert combo["params"]["heat_partition.fraction"] == pytest.approx(0.7, abs=0.03)


WEAR_PROTOS = [
    (200.0, 400.0, 60.0),
    (100.0, 200.0, 40.0),
    (150.0, 300.0, 80.0),
    (120.0, 240.0, 60.0),
    (180.0, 360.0, 50.0),
]


def wear_tests(per_m, stepwise):
    """Five library tests of one specimen whose mu drifts by per_m with its travel: with the travel through each
    test (continuous) or with the travel before it only (stepwise: constant within a test)."""
    out, before_mm = [], 0.0
    for k, (a, v, p) in enumerate(WEAR_PROTOS):
        t, u = sine_protocol(a, 2 * math.pi * a / v, 1.5, DT)
        travel = before_mm + np.concatenate([[0.0], np.cumsum(np.abs(np.diff(u)))])
        factor = 1.0 + per_m * 1e-3 * (np.full(u.size, before_mm) if stepwise else travel)
        m = BearingModel(phi_mm=300.0, pressure_mpa=p, T0_c=20.0)
        ds = simulate_orbit(u, None, DT, m, mu_factor=factor)
        n_kn = np.full(t.size, m.vertical_load_n / 1e3)
        out.append(
            MeasuredTest(
                f"W{k}", t, u, np.zeros_like(u), ds["Fx"].values / 1e3, np.zeros_like(u), n_kn, 300.0, 4500.0, 20.0,
                "synthetic", None, order=k,
            )
        )  # fmt: skip
        before_mm = travel[-1]
    return out


WEAR_CANDS = ["wear", "initial_temperature", "heat_partition"]


def test_stepwise_wear_is_named_wear_in_its_stepwise_shape():
    res = diagnose(wear_tests(-0.04, True), baseline_from_dict({"mu0": 0.075}), pairs=False, candidates=WEAR_CANDS)
    top = res["ranking"][0]
    assert res["top_effect"] == "wear" and res["verdict"] in ("cause", "partial")
    assert not res["few_tests"]
    # the shape is chosen by held-out shrinkage on the same folds: the planted one closes more
    assert set(top["shapes_tried"]) == {"continuous", "stepwise"}
    assert top["shapes_tried"]["stepwise"] > top["shapes_tried"]["continuous"]
    assert res["shape"] == "stepwise" and top["shape_chosen"]
    assert top["params"]["per_m"] == pytest.approx(-0.04, rel=0.05)


def test_continuous_wear_is_the_cause_in_the_catalogue_shape():
    res = diagnose(wear_tests(-0.04, False), baseline_from_dict({"mu0": 0.075}), pairs=False, candidates=WEAR_CANDS)
    assert res["verdict"] == "cause" and res["top_effect"] == "wear" and res["shape"] == "continuous"
    assert res["unexplained"] == [] and res["partial_explanation"] is None


def test_bootstrap_interval_of_the_held_out_shrinkage():
    from dcfpb.diagnosis.fitting import shrink_interval

    # every held-out test shrinks by half: the interval is that one value
    lo, hi = shrink_interval([1.0, 2.0, 3.0, 4.0], [0.5, 1.0, 1.5, 2.0])
    assert lo == pytest.approx(0.5) and hi == pytest.approx(0.5)
    # one large gap closed, three small ones made worse: 1 - 3.6 / 13 = 72 % overall, but resamples without
    # the large test shrink by -100 %, so the interval reaches below 0
    before, after = [10.0, 1.0, 1.0, 1.0], [0.6, 1.0, 1.0, 1.0]
    after[1:] = [2.0, 2.0, 2.0]
    lo, hi = shrink_interval(before, after)
    assert lo < 0 < hi
    # tests the candidate does not act on (gap unchanged) carry no evidence: two tests closed by half and four
    # untouched ones give the interval of the two alone, not one that reaches 0
    lo, hi = shrink_interval([1.0, 2.0, 1.0, 1.0, 1.0, 1.0], [0.5, 1.0, 1.0, 1.0, 1.0, 1.0])
    assert lo == pytest.approx(0.5) and hi == pytest.approx(0.5)


def test_no_effect_is_named_on_a_shrink_the_held_out_tests_cannot_tell_from_zero():
    from dcfpb.diagnosis.verdict import claim_check, decide

    best = {"effect": "wear", "shrink_heldout": 0.5, "shrink_interval": [-0.2, 0.8]}
    verdict, why = decide(best, None, [], {"partial_explanation": None}, 0.2)
    assert verdict == "none" and "not told apart from zero" in why and "-20% to 80%" in why
    ok = {**best, "shrink_interval": [0.1, 0.8]}
    assert claim_check(ok, 0.2) == (True, "")
    assert decide({**best, "shrink_heldout": 0.1}, None, [], {"partial_explanation": None}, 0.2)[0] == "none"
    partial = {"partial_explanation": {"why": "a uniform friction offset survives it"}}
    assert decide(ok, ok, [], partial, 0.2) == ("partial", "a uniform friction offset survives it")
    # past the claim check but adding nothing once the leading axis is accounted for: not named
    cond = {
        "effect": "wear",
        "axes": ["position"],
        "shrink_alone": 0.5,
        "shrink_axes_alone": 0.76,
        "shrink_with_axes": 0.74,
        "gain": -0.02,
        "gain_interval": [-0.05, 0.01],
    }
    verdict, why = decide(ok, None, [cond], {"partial_explanation": None}, 0.2)
    assert verdict == "none" and "50%" in why and "76%" in why and "74%" in why and "slider position" in why


def test_a_heat_partition_falling_with_temperature_is_found_in_that_shape():
    tests = synthetic_tests(heat_partition=0.7, heat_partition_per_100c=-0.6)
    cands = ["heat_partition", "initial_temperature", "sensor_lag"]
    res = diagnose(tests, baseline_from_dict({"mu0": 0.075}), pairs=False, candidates=cands)
    top = res["ranking"][0]
    assert res["verdict"] == "cause" and res["top_effect"] == "heat_partition" and res["shape"] == "temperature"
    assert top["shapes_tried"]["temperature"] > top["shapes_tried"]["constant"] + 0.05
    assert top["params"]["fraction"] == pytest.approx(0.7, abs=0.01)
    assert top["params"]["per_100C"] == pytest.approx(-0.6, abs=0.02)
