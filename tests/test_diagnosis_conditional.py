"""The gain of a catalogue effect once the data-driven axes are accounted for (dcfpb.diagnosis.conditional)."""

from dataclasses import replace

import numpy as np
import pytest

from dcfpb.diagnosis.conditional import gain_interval


def test_a_gain_shared_by_every_test_has_that_gain_as_its_interval():
    gap0 = np.array([1.0, 2.0, 4.0, 3.0])
    after_axis = 0.5 * gap0
    after_both = 0.4 * gap0  # the effect removes a further 10 % of every test's gap
    lo, hi = gain_interval(gap0, after_axis, after_both)
    assert lo == pytest.approx(0.1) and hi == pytest.approx(0.1)


def test_an_effect_that_helps_some_tests_and_harms_others_reaches_zero():
    gap0 = np.ones(6)
    after_axis = np.full(6, 0.5)
    after_both = np.array([0.3, 0.3, 0.3, 0.7, 0.7, 0.7])  # mean gain 0, +-0.2 per test
    lo, hi = gain_interval(gap0, after_axis, after_both)
    assert lo < 0 < hi and lo == pytest.approx(-hi, abs=0.05)


def test_tests_the_effect_does_not_act_on_carry_no_evidence():
    gap0 = np.ones(5)
    after_axis = np.full(5, 0.5)
    after_both = np.array([0.4, 0.4, 0.5, 0.5, 0.5])  # acts on two tests only, on both for the better
    lo, hi = gain_interval(gap0, after_axis, after_both)
    assert lo == pytest.approx(0.1) and hi == pytest.approx(0.1)
    assert all(np.isnan(gain_interval(gap0, after_axis, after_axis)))


@pytest.mark.parametrize("law", ["thesis", "kumar2015"])
def test_log_slope_of_every_factor_is_the_derivative_of_its_log(law):
    from dcfpb.bearing.friction import factor_value, get_law, log_slope

    rows = get_law(law).as_array()
    for row, x in zip(rows, (np.linspace(20, 90, 8), np.linspace(5, 800, 8), np.linspace(-10, 250, 8)), strict=True):
        h = 1e-4 * np.maximum(np.abs(x), 1.0)
        num = (np.log([factor_value(row, v) for v in x + h]) - np.log([factor_value(row, v) for v in x - h])) / (2 * h)
        np.testing.assert_allclose(log_slope(row, x), num, rtol=1e-6, atol=1e-10)
    # eq 2-6: beta = 1.13 exp(-0.007 T) moves the friction by -0.7 % per degC at every temperature
    np.testing.assert_allclose(log_slope(get_law("thesis").as_array()[2], np.array([0.0, 150.0])), -0.007)


def _self_made_tests(factor: float, sensor: bool):
    """Tests 'measured' on the model itself run with friction x factor (its heat and temperature included)."""
    from test_diagnosis_axes import library_tests

    from dcfpb.testing_format.baseline import baseline_from_dict
    from dcfpb.testing_format.measured import MeasuredTest
    from dcfpb.testing_format.predict import Predictor

    dry = library_tests(None, noise_kN=0.0)
    if sensor:
        dry = [replace(t, T_sensor_C=np.full(t.n, 20.0)) for t in dry]
    base = baseline_from_dict({"mu0": 0.075})
    pr = Predictor(dry, base)
    out = []
    for i, (t, c) in enumerate(zip(dry, pr.cases, strict=True)):
        p = pr.predict(i, base.settings(), np.full(c.ux.size, factor))
        fields = dict(Fx_kN=p.F_kN[:, 0].copy())
        if sensor:
            fields["T_sensor_C"] = p.T_sensor_C.copy()
        out.append(replace(t, **fields))
    assert all(isinstance(t, MeasuredTest) for t in out)
    return out, base


@pytest.mark.parametrize("sensor", [True, False])
def test_a_friction_multiplier_run_through_the_model_is_recovered_with_its_heat(sensor):
    # the truth is the model with 25 % more friction everywhere, its extra heat warming the plate and lowering
    # the friction after it (eq 2-6): the uniform correction run through the model closes the whole gap, a
    # linearised one (no Gauss-Newton step) leaves the part that the heat feedback makes nonlinear
    import dcfpb.diagnosis.conditional as cond
    from dcfpb.diagnosis.axes import AxisAnalysis
    from dcfpb.diagnosis.fitting import Evaluator, folds
    from dcfpb.testing_format.predict import Predictor

    tests, base = _self_made_tests(1.25, sensor)
    pr = Predictor(tests, base)
    ev = Evaluator(pr, base.temperature_weight)
    s = base.settings()
    preds = [pr.predict(i, s) for i in range(len(pr))]
    an = AxisAnalysis(pr, preds, [ev.gap(i, s) for i in range(len(pr))], folds(tests, "loo"), base.temperature_weight)
    after = cond.alone_through_model(an, ev, s, [])
    assert an.shrink(after) > 0.995
    steps = cond.GN_MAX_STEPS
    try:
        cond.GN_MAX_STEPS = 0
        linear = cond.alone_through_model(an, ev, s, [])
    finally:
        cond.GN_MAX_STEPS = steps
    assert an.shrink(linear) < an.shrink(after) - 0.05  # 76 % with the sensor, 93 % without (measured)
