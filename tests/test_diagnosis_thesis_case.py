"""Real case: the observables are computed like the validation stage's; calibration hits its target."""

import math

import pytest

from dcfpb.audit.config_schema import schema_path
from dcfpb.audit.provenance import load_config
from dcfpb.bearing.calibration import mu_at_points
from dcfpb.bearing.model import BearingModel
from dcfpb.diagnosis.studies.thesis_case import ThesisCase, case_config, measured_values
from dcfpb.diagnosis.studies.thesis_case_fit import _fit
from dcfpb.testing_format.effects import Settings
from dcfpb.thesis.lab_tests import load_thesis_values


@pytest.fixture(scope="module")
def case():
    cfg = load_config(["config/config.yaml"], schema=schema_path())  # the config the pipeline sees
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
    from dcfpb.diagnosis.studies.thesis_case_fit import adequacy_scalar

    meas = {"a": 1.0, "b": 1.0, "c": 1.0}
    base = {"effect": "(baseline)", "a": 0.7, "b": 0.8, "c": 0.95}
    best = {"effect": "temperature", "a": 1.01, "b": 0.85, "c": 0.97}
    adq = adequacy_scalar(base, best, ["a", "b", "c"], meas)
    keep = {r["value"]: r["survives"] for r in adq["checks"]}
    # b keeps 75 % of its -20 % gap (>= 10 % of the value); c keeps 60 % but only -3 %; a is closed
    assert keep == {"a": False, "b": True, "c": False} and adq["survives"]
    assert not adequacy_scalar(base, {"effect": "x", "a": 1.0, "b": 1.0, "c": 1.0}, ["a", "b", "c"], meas)["survives"]


def test_machine_friction_acts_on_the_measured_force_only_so_it_reuses_the_run(case):
    case.observables(Settings())
    n = case.n_runs
    case.observables(Settings(machine_friction_kN=35.0))
    assert case.n_runs == n


def test_a_fit_reads_its_target_only_and_gets_the_full_set_s_value():
    cfg = load_config(["config/config.yaml"], schema=schema_path())
    fresh = ThesisCase(case_config(cfg, "simplified"))
    s = Settings(temperature=0.8)
    only = fresh.observables(s, ("mu_n_phi400",))
    assert list(only) == ["mu_n_phi400"] and fresh.n_runs == 1  # one T05 run, phi400
    assert only["mu_n_phi400"] == fresh.observables(s)["mu_n_phi400"]


def test_heat_resolution_mixes_the_two_heat_models_without_new_runs(case):
    simple = case.observables(Settings(heat_resolution=0.0))["mu_n_phi400"]
    precise = case.observables(Settings(heat_resolution=1.0))["mu_n_phi400"]
    n = case.n_runs
    mixed = case.observables(Settings(heat_resolution=0.3))["mu_n_phi400"]
    assert case.n_runs == n
    assert mixed == pytest.approx(0.7 * simple + 0.3 * precise, rel=1e-12)
    assert precise != pytest.approx(simple, rel=1e-3)  # the mix is not trivially one model


def test_pair_search_from_another_start_lands_on_the_same_solution(case):
    from dcfpb.diagnosis.studies.thesis_case_fit import _fit_pair

    meas = measured_values()
    pair, targets = ("temperature", "initial_temperature"), ("mu_n_phi400", "ratio_eq_2_16")
    cold, _ = _fit_pair(case, Settings(), pair, targets, meas)
    warm, _ = _fit_pair(case, Settings(), pair, targets, meas, start=(0.3, -40.0))
    assert cold is not None and warm is not None
    assert warm == pytest.approx(cold, rel=1e-5, abs=1e-5)
    obs = case.observables(Settings(temperature=warm[0], T0_offset_c=warm[1]))
    assert obs["mu_n_phi400"] == pytest.approx(meas["mu_n_phi400"], rel=1e-5)
    assert obs["ratio_eq_2_16"] == pytest.approx(meas["ratio_eq_2_16"], rel=1e-5)


def test_rule_entry_point_fills_the_schema_defaults_and_tabulates_every_model_row():
    from dcfpb.diagnosis.studies.thesis_case_report import thesis_case_stage

    cfg = load_config(["config/config.yaml"], schema=schema_path())
    cfg["diagnosis"]["thesis_case"] = {"models": ["simplified"], "pairs": False}  # the other keys: schema defaults
    res, md, table = thesis_case_stage(cfg, None)
    assert list(res["models"]) == ["simplified"]
    assert len(table) == len(res["models"]["simplified"]["rows"]) > 0
    assert set(table["model"]) == {"simplified"}
    assert md.strip()
