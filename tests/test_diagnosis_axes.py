"""Per-axis "where", adequacy check and data-driven correction on library-made tests with a known answer."""

import math

import numpy as np
import pytest

from dcfpb.bearing.model import BearingModel
from dcfpb.bearing.protocols import sine_protocol
from dcfpb.bearing.simulate import simulate_orbit
from dcfpb.diagnosis.axes import AXES, describe_shape
from dcfpb.diagnosis.run import diagnose
from dcfpb.testing_format.baseline import baseline_from_dict
from dcfpb.testing_format.measured import MeasuredTest

DT = 0.005
PROTOS = [(200.0, 400.0, 3.0), (100.0, 200.0, 2.0), (150.0, 300.0, 2.0), (60.0, 150.0, 2.0)]


def library_tests(factor=None, noise_kN=0.3, seed=3):
    """Library 'measurements' (phi 300, 60 MPa) whose friction force is multiplied by factor(u, v), plus noise."""
    rng = np.random.default_rng(seed)
    out = []
    for k, (a, v, cycles) in enumerate(PROTOS):
        t, u = sine_protocol(a, 2 * math.pi * a / v, cycles, DT)
        m = BearingModel(phi_mm=300.0, pressure_mpa=60.0, T0_c=20.0)
        ds = simulate_orbit(u, None, DT, m)
        n_kn = m.vertical_load_n / 1e3
        fx = ds["Fx"].values / 1e3
        if factor is not None:
            ff = fx - n_kn * u / (2 * 4500.0)
            fx = fx + (factor(u, np.gradient(u, DT)) - 1.0) * ff
        fx = fx + rng.normal(0.0, noise_kN, fx.size)
        out.append(
            MeasuredTest(
                f"S{k}",
                t,
                u,
                np.zeros_like(u),
                fx,
                np.zeros_like(u),
                np.full(t.size, n_kn),
                300.0,
                4500.0,
                20.0,
                "synthetic",
                None,
                order=k,
            )
        )
    return out


BASE = {"mu0": 0.075}
CANDS = ["heat_partition", "initial_temperature", "wear"]


def test_a_friction_patch_on_the_plate_is_found_on_its_axis_and_named_unexplained():
    def patch(u, v):  # +30 % friction where the slider passes 10-40 mm right of the plate centre
        return 1.0 + 0.3 * np.exp(-0.5 * ((u / 2 - 25.0) / 10.0) ** 2)

    res = diagnose(library_tests(patch), baseline_from_dict(BASE), pairs=False, candidates=CANDS)
    first = res["axes"][0]
    assert first["axis"] == "position" and first["significant"]
    assert res["top_effect"] is None
    assert [u["axis"] for u in res["unexplained"]] == ["position"]
    u = res["unexplained"][0]
    assert 0 < u["share_of_gap"] <= 1
    # the shape peaks in the bin holding x = 25 mm and says so in words
    sh = u["shape"]
    k = int(np.nanargmax(sh["mu_excess"]))
    assert sh["lo"][k] <= 25.0 + 10 and sh["hi"][k] >= 25.0 - 10
    assert "slider position" in u["words"]
    assert res["correction"]["shrink_heldout"] >= 0.2


def test_direction_asymmetry_is_explained_by_no_catalogue_effect_and_closed_by_the_correction():
    res = diagnose(
        library_tests(lambda u, v: 1.0 + 0.1 * np.sign(v)), baseline_from_dict(BASE), pairs=False, candidates=CANDS
    )
    assert res["axes"][0]["axis"] == "direction"
    assert res["top_effect"] is None and res["unexplained"][0]["axis"] == "direction"
    sh = res["unexplained"][0]["shape"]
    assert sh["mu_excess"][1] == pytest.approx(0.1, abs=0.02) and sh["mu_excess"][0] == pytest.approx(-0.1, abs=0.02)
    assert res["correction"]["shrink_heldout"] > 0.5


def test_nothing_is_unexplained_when_the_baseline_is_the_truth_up_to_noise():
    res = diagnose(library_tests(None), baseline_from_dict(BASE), pairs=False, candidates=CANDS)
    assert res["top_effect"] is None and res["unexplained"] == []
    assert not any(a["significant"] for a in res["axes"])
    assert set(a["axis"] for a in res["axes"]) == set(AXES)


def test_a_catalogue_effect_that_explains_the_gap_leaves_nothing_unexplained():
    ts = library_tests(None, noise_kN=0.3)
    truth = [
        MeasuredTest(
            t.test_id,
            t.time_s,
            t.ux_mm,
            t.uy_mm,
            t.Fx_kN,
            t.Fy_kN,
            t.N_kN,
            300.0,
            4500.0,
            30.0,
            "synthetic",
            None,
            order=t.order,
        )
        for t in ts
    ]  # recorded T0 10 degC too high
    res = diagnose(truth, baseline_from_dict(BASE), pairs=False, candidates=CANDS)
    assert res["top_effect"] == "initial_temperature"
    assert res["unexplained"] == [] and res["partial_explanation"] is None
    assert res["adequacy"] is None or not res["adequacy"]["survives"]


def test_shape_words_name_the_high_range():
    shape = {
        "axis": "speed",
        "label": "|v|",
        "unit": "mm/s",
        "mu_excess": [0.3, 0.05, 0.0, 0.01],
        "weight": [0.1, 0.3, 0.3, 0.3],
        "lo": [0, 20, 100, 200],
        "hi": [20, 100, 200, 400],
    }
    where, words = describe_shape(shape)
    assert where == "|v| is between 0 and 20 mm/s" and "+30.0%" in words


def sensed_tests(excess, noise_kN=0.3, noise_C=0.2, seed=4):
    """Library 'measurements' with a thermocouple at the plate centre whose friction is 1 + excess(case) times the
    baseline's: the force gets the extra friction force, the sensor the rise of the extra frictional heat."""
    from dcfpb.diagnosis.axes import friction_force
    from dcfpb.testing_format.predict import Predictor
    from dcfpb.testing_format.sensor import sensor_temperature_rise

    rng = np.random.default_rng(seed)
    dry = [
        MeasuredTest(
            t.test_id,
            t.time_s,
            t.ux_mm,
            t.uy_mm,
            t.Fx_kN,
            t.Fy_kN,
            t.N_kN,
            300.0,
            4500.0,
            20.0,
            "synthetic",
            np.full(t.n, 20.0),
            order=t.order,
        )
        for t in library_tests(None, noise_kN=0.0)
    ]
    base = baseline_from_dict(BASE)
    pr = Predictor(dry, base)
    out = []
    for i, (t, c) in enumerate(zip(dry, pr.cases, strict=False)):
        p = pr.predict(i, base.settings())
        e = excess(c)
        fx = p.F_kN[:, 0] + e * friction_force(c, p)[:, 0] + rng.normal(0.0, noise_kN, t.n)
        rise = sensor_temperature_rise(p.q_centre_W_mm2 * (1.0 + e), c.dt_m, 0.0)
        out.append(
            MeasuredTest(
                t.test_id,
                t.time_s,
                t.ux_mm,
                t.uy_mm,
                fx,
                t.Fy_kN,
                t.N_kN,
                300.0,
                4500.0,
                20.0,
                "synthetic",
                20.0 + rise + rng.normal(0.0, noise_C, t.n),
                order=t.order,
            )
        )
    return out


def test_the_correction_scales_the_frictional_heat_too_and_closes_a_uniform_excess_on_both_channels():
    # 15 % more friction everywhere: more force and, through the heat flux, a higher thermocouple reading
    res = diagnose(sensed_tests(lambda c: 0.15), baseline_from_dict(BASE), pairs=False, candidates=CANDS)
    corr = res["correction"]
    assert corr is not None
    # a force-only multiplier could close at most the force half of the gap (about 30 % of it here)
    assert corr["shrink_heldout"] > 0.7
    # a uniform excess is no catalogue effect: at most a partial explanation, the offset reported as unexplained
    assert res["verdict"] in ("none", "partial") and res["unexplained"]
    assert (res["top_effect"] is None) == (res["verdict"] == "none")


def test_a_run_in_at_the_start_of_every_test_is_not_named_as_breakaway_or_wear():
    # friction 40 % higher at the start of every test, decaying over 0.3 m of travel (run-in of the surfaces)
    def run_in(c):
        return 0.4 * np.exp(-(c.travel_total_mm[c.idx] - c.travel_before_mm) / 300.0)

    res = diagnose(
        sensed_tests(run_in),
        baseline_from_dict(BASE),
        pairs=False,
        candidates=["static_friction", "wear", "initial_temperature", "heat_partition"],
    )
    assert res["ranking"][0]["shrink_heldout"] >= 0.2  # a catalogue effect closes part of the gap alone ...
    assert res["verdict"] == "none" and res["top_effect"] is None  # ... but adds nothing to the axis: not named
    assert res["axes"][0]["axis"] == "travel_test" and res["axes"][0]["significant"]
    lead = res["conditional"][0]
    assert lead["effect"] == res["ranking"][0]["effect"] and lead["axes"][0] == "travel_test"
    assert lead["gain"] <= 0 or lead["gain_interval"][0] <= 0
    assert res["unexplained"][0]["axis"] == "travel_test"
    assert res["correction"]["shrink_heldout"] > res["ranking"][0]["shrink_heldout"]
    assert res["verdict_sentence"].startswith("No catalogue effect explains the gap")
