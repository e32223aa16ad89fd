"""Real case: the observables are computed like the validation stage's; calibration hits its target."""

import math

import pytest

from dcfpb.calibration import mu_at_points
from dcfpb.diagnosis.studies.thesis_case import ThesisCase, _fit, case_config, measured_values
from dcfpb.model import BearingModel
from dcfpb.provenance import CONFIG_SCHEMA, load_config
from dcfpb.testing_format.effects import Settings
from dcfpb.thesis.lab_tests import load_thesis_values


@pytest.fixture(scope="module")
def case():
    cfg = load_config(["config/config.yaml"], schema=CONFIG_SCHEMA)  # the config the pipeline sees
    return ThesisCase(case_config(cfg, "simplified"))


def test_measured_values_come_from_the_csv():
    v = load_thesis_values()
    m = measured_values()
    assert m["mu_n_phi400"] == float(v["mu_n_spec_m"]["value"])
    assert m["ratio_eq_2_16"] == float(v["ratio_mu50a_mu400d"]["value"])


def test_mu_n_observable_equals_the_t05_calibration_points(case):
    obs = case.observables(Settings())
    T0 = case.T0[("T05", "phi400")]
    pts = mu_at_points(BearingModel(phi_mm=400.0, mu0=case.cc.mu0_m, T0_c=T0, Rs_mm=case.cc.Rs_mm), ("e", "f"))
    assert obs["mu_n_phi400"] == pytest.approx(0.5 * (pts["e"] + pts["f"]), rel=1e-12)


def test_heat_partition_calibration_reaches_its_target_and_machine_friction_scales_with_1_over_N(case):
    h = _fit(case, Settings(), "heat_partition", "mu_n_phi400", 0.043)
    assert 0 < h < 1
    assert case.observables(Settings(heat_partition=h))["mu_n_phi400"] == pytest.approx(0.043, rel=1e-5)
    base = case.observables(Settings())
    fm = case.observables(Settings(machine_friction_kN=20.0))
    n200, n400 = 60 * math.pi * 100**2 / 1e3, 60 * math.pi * 200**2 / 1e3
    assert fm["mu_n_phi200"] - base["mu_n_phi200"] == pytest.approx(20.0 / n200, rel=1e-9)
    assert fm["mu_n_phi400"] - base["mu_n_phi400"] == pytest.approx(20.0 / n400, rel=1e-9)


def test_scalar_adequacy_flags_a_value_whose_gap_survives_the_best_effect():
    from dcfpb.diagnosis.studies.thesis_case import adequacy_scalar

    meas = {"a": 1.0, "b": 1.0, "c": 1.0}
    base = {"effect": "(baseline)", "a": 0.7, "b": 0.8, "c": 0.95}
    best = {"effect": "temperature", "a": 1.01, "b": 0.85, "c": 0.97}
    adq = adequacy_scalar(base, best, ["a", "b", "c"], meas)
    keep = {r["value"]: r["survives"] for r in adq["checks"]}
    # b keeps 75 % of its -20 % gap (>= 10 % of the value); c keeps 60 % but only -3 %; a is closed
    assert keep == {"a": False, "b": True, "c": False} and adq["survives"]
    assert not adequacy_scalar(base, {"effect": "x", "a": 1.0, "b": 1.0, "c": 1.0}, ["a", "b", "c"], meas)["survives"]
