"""`dcfpb fit` and law files: a bearing's law from emulated tests whose truth is known.

The rig (``dcfpb lab``) is a different program from the fitted model (finite-volume plate
conduction, sensor, noise), so recovery checks the identification, not a round trip.  The
stated uncertainty (jackknife SE over tests) measures the scatter between tests; a bias common
to all tests (the simplified heating model against the rig's plate) is not in it, so recovery
is asserted within max(3 SE, 1 % of the value) and that floor is reported in the README.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from dcfpb.bearing.friction import THESIS, mu
from dcfpb.bearing.law_file import LawFileError, law_mapping, read_law_file, resolve_law, write_law_file
from dcfpb.cli import main
from dcfpb.identify.law_fit import fit_law
from dcfpb.lab.generate import plant_config, run_protocols
from dcfpb.lab.protocols import bench_protocols
from dcfpb.lab.rig import RigConfig
from dcfpb.testing_format.laws import scaled_law

MU0 = 0.075


def _tests(plant: dict, seed: int):
    cfg = plant_config(RigConfig(phi_mm=300.0, mu0=MU0), plant)
    return run_protocols(bench_protocols(), cfg, "phi300", seed=seed)


@pytest.fixture(scope="module")
def null_fit():
    return fit_law(_tests({}, seed=11))


@pytest.fixture(scope="module")
def velocity_fit():
    return fit_law(_tests({"velocity": 0.5}, seed=12))


def _within(res, name, truth):
    u = res.uncertainty[name]
    tol = max(3.0 * u["se"], 0.01 * abs(truth))
    assert abs(u["value"] - truth) <= tol, (name, u, truth)


def test_null_bearing_is_recovered_as_the_thesis_law(null_fit):
    c = {"pressure.c1": -0.19, "velocity.c0": 0.55, "velocity.c1": 0.019, "temperature.c1": 0.007}
    assert set(null_fit.free) == {"mu0", *c}
    _within(null_fit, "mu0", MU0)
    for name, truth in c.items():
        _within(null_fit, name, truth)
    # nothing to gain over the thesis law when the bearing is the thesis law
    assert null_fit.heldout_nrmse < 0.02 and null_fit.heldout_nrmse_base < 0.02


def test_planted_velocity_dependency_is_recovered_and_generalises(velocity_fit):
    truth = scaled_law("thesis", velocity=0.5).velocity.coeffs
    _within(velocity_fit, "velocity.c0", truth[0])
    _within(velocity_fit, "velocity.c1", truth[1])
    _within(velocity_fit, "mu0", MU0)
    # held-out tests: the fitted law closes most of the gap the thesis law leaves
    assert velocity_fit.heldout_nrmse < 0.25 * velocity_fit.heldout_nrmse_base
    for v in velocity_fit.heldout_per_test.values():
        assert v < 0.02


def test_fitted_mu_matches_the_rig_law_over_the_tested_range(velocity_fit):
    rig = scaled_law("thesis", velocity=0.5)
    s, v, t = np.meshgrid([40.0, 60.0, 80.0], [5.0, 50.0, 400.0], [20.0, 100.0, 150.0])
    fitted = mu(velocity_fit.mu0, s, v, t, velocity_fit.law)
    true = mu(MU0, s, v, t, rig)
    assert np.max(np.abs(fitted / true - 1.0)) < 0.02


@pytest.mark.integration
def test_single_pressure_tests_keep_the_pressure_factor_and_say_so():
    tests = [t for t in _tests({}, seed=3) if "MPa" not in t.test_id]
    res = fit_law(tests)
    assert not any(n.startswith("pressure") for n in res.free)
    assert any("pressure factor kept" in w for w in res.warnings)


@pytest.mark.integration
def test_a_scale_coefficient_beside_mu0_is_reported_as_not_separable():
    res = fit_law(_tests({}, seed=4)[:4], free=["mu0", "temperature.c0"])
    assert any("mu0 and temperature.c0" in w and "cannot be separated" in w for w in res.warnings), res.warnings


@pytest.mark.integration
def test_heat_partition_needs_a_sensor_temperature():
    tests = _tests({}, seed=5)[:3]
    for t in tests:
        t.T_sensor_C = None
    with pytest.raises(ValueError, match="sensor temperature"):
        fit_law(tests, free=["mu0", "heat_partition"])


def test_law_file_round_trip_and_digest(tmp_path, velocity_fit):
    path = write_law_file(tmp_path / "b.yaml", velocity_fit.law, mu0=velocity_fit.mu0, fit={"note": "x"})
    lf = read_law_file(path)
    assert lf.law.as_array().tolist() == velocity_fit.law.as_array().tolist()
    assert lf.mu0 == pytest.approx(velocity_fit.mu0) and lf.heat_partition is None
    assert len(lf.sha256) == 64 and lf.law.digest == lf.sha256
    assert resolve_law(str(path)).as_array().tolist() == lf.law.as_array().tolist()
    assert resolve_law("thesis") is THESIS


@pytest.mark.parametrize(
    "change, message",
    [
        ({"velocity": {"form": "one_minus_exp", "coeffs": [1.5, 0.02]}}, "velocity factor is"),
        ({"temperature": {"form": "wiggle", "coeffs": [1.0]}}, "temperature.form"),
        ({"mu0": 1.5}, "mu0"),
        ({"dcfpb_law_file": 7}, "dcfpb_law_file"),
        ({"colour": "red"}, "unknown key"),
    ],
)
def test_impossible_law_files_are_refused(tmp_path, change, message):
    import yaml

    doc = {**law_mapping(THESIS, mu0=0.07), **change}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(LawFileError, match=message):
        read_law_file(path)


@pytest.mark.integration
def test_cli_fit_json_and_law_file_used_by_simulate(tmp_path, capsys):
    from dcfpb.lab.generate import write_lab

    cfg = plant_config(RigConfig(phi_mm=300.0, mu0=MU0), {"velocity": 0.5})
    tests = run_protocols(bench_protocols(), cfg, "phi300", seed=2)
    write_lab(tests, tmp_path / "lab", cfg, {"velocity": 0.5})
    out = tmp_path / "law" / "mine.yaml"
    assert main(["fit", str(tmp_path / "lab"), "--out", str(out), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert {"mu0", "law", "heldout_nrmse", "uncertainty", "warnings"} <= set(res)
    assert out.is_file() and math.isfinite(res["heldout_nrmse"])
    capsys.readouterr()
    args = ["simulate", "--record", "182", "--component", "C1", "--phi", "100", "--Tb", "6"]
    assert main(args + ["--law", str(out)]) == 0
    sim = json.loads(capsys.readouterr().out)
    assert sim["mu0_source"] == "law file" and sim["mu0"] == pytest.approx(res["mu0"])
    assert sim["law"] == "mine" and len(sim["law_sha256"]) == 64
    # the thesis's mu0 points are not this bearing's
    assert main(args + ["--law", str(out), "--mu-n", "0.05"]) == 2
    assert "belong to the thesis law" in capsys.readouterr().err


def test_cli_fit_bad_input_exits_2(tmp_path, capsys):
    assert main(["fit", str(tmp_path / "none.nc"), "--out", str(tmp_path / "x.yaml")]) == 2
    assert main(["fit", str(tmp_path), "--out", str(tmp_path / "x.yaml"), "--free", "velocity.c9"]) == 2
    assert not (tmp_path / "x.yaml").exists()


def test_a_fitted_law_in_the_diagnosis_baseline_leaves_nothing_to_explain(tmp_path, velocity_fit):
    """Tests of a bearing diagnosed against its own fitted law: no catalogue effect is claimed."""
    from dcfpb.diagnosis.run import diagnose
    from dcfpb.testing_format.baseline import load_baseline

    write_law_file(tmp_path / "law.yaml", velocity_fit.law, mu0=velocity_fit.mu0)
    (tmp_path / "baseline.yaml").write_text("model: simplified\nlaw: law.yaml\n")  # relative to the baseline file
    baseline = load_baseline(tmp_path / "baseline.yaml")
    assert baseline.mu0 == pytest.approx(velocity_fit.mu0) and baseline.describe()["law_sha256"]
    tests = _tests({"velocity": 0.5}, seed=21)
    result = diagnose(tests, baseline, pairs=False)
    assert result["top_effect"] is None, result["top_effect"]


def test_design_refuses_a_cube_of_another_law(tmp_path, velocity_fit):
    from dcfpb.cli import UserError
    from dcfpb.cli.design import check_cube_law

    path = write_law_file(tmp_path / "law.yaml", velocity_fit.law, mu0=velocity_fit.mu0)
    sha = read_law_file(path).sha256
    check_cube_law("cube.nc", {"law": "fitted", "law_sha256": sha}, str(path))
    check_cube_law("cube.nc", {"law": "thesis"}, "thesis")
    with pytest.raises(UserError, match="rebuild them"):
        check_cube_law("cube.nc", {"law": "thesis"}, str(path))
    with pytest.raises(UserError, match="not 'thesis'"):
        check_cube_law("cube.nc", {"law": "fitted", "law_sha256": sha}, "thesis")


def test_calibrate_and_decompose_take_the_law_file(tmp_path, capsys, velocity_fit):
    path = str(write_law_file(tmp_path / "law.yaml", velocity_fit.law, mu0=velocity_fit.mu0))
    assert main(["calibrate", "--phi", "300", "--mu-n", "0.05", "--json"]) == 0
    thesis = json.loads(capsys.readouterr().out)
    assert main(["calibrate", "--phi", "300", "--mu-n", "0.05", "--json", "--law", path]) == 0
    fitted = json.loads(capsys.readouterr().out)
    # another law needs another mu0 for the same mu_n on T05 (the heating history differs)
    assert fitted["mu_n"] == thesis["mu_n"] and abs(fitted["mu0"] / thesis["mu0"] - 1) > 0.005
    assert main(["decompose", "--record", "1063", "--pgv", "500", "--law", path, "--json"]) == 0
    dec = json.loads(capsys.readouterr().out)
    assert dec["mu0_source"] == "law file" and dec["law_sha256"] == read_law_file(path).sha256
    assert main(["calibrate", "--phi", "300", "--mu-n", "0.05", "--law", str(tmp_path / "none.yaml")]) == 2


def test_a_law_fitted_with_one_heat_model_is_refused_with_the_other(tmp_path, capsys, velocity_fit):
    """The temperature factor acts on the model's contact temperature: a simplified-model law is not a
    precise-model law (the fitted decay differs by tens of per cent between them)."""
    path = str(write_law_file(tmp_path / "law.yaml", velocity_fit.law, mu0=velocity_fit.mu0, model="simplified"))
    assert read_law_file(path).model == "simplified"
    args = ["simulate", "--record", "182", "--component", "C1", "--phi", "100", "--Tb", "6", "--law", path]
    assert main(args + ["--model", "precise"]) == 2
    assert "fitted with the simplified heat model" in capsys.readouterr().err
    assert main(args + ["--model", "simplified"]) == 0


@pytest.mark.integration
def test_a_direction_no_test_determines_shows_in_the_stated_uncertainty():
    """mu0 and the c0 of beta trade one for one: the jackknife cannot see it, the local SE must."""
    res = fit_law(_tests({}, seed=4)[:4], free=["mu0", "temperature.c0"])
    u = res.uncertainty["temperature.c0"]
    assert u["se_local"] > 0.1 * abs(u["value"]) > u["se"]
