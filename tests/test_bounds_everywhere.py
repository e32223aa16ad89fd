"""One bounds table (dcfpb.bearing.bounds) at every entry point, with its own mu0 and mu_n ranges.

Every input value the thesis publishes lies in its plausible range; a value in another unit is refused
by the option, the YAML key, the law file and the measured-test attribute alike, naming where it came
from.
"""

from __future__ import annotations

import csv
import json
import math
import re
from importlib import resources

import numpy as np
import pytest
import yaml

from dcfpb.bearing import bounds
from dcfpb.cli import main


def _rows(name):
    with resources.files("dcfpb.data.thesis").joinpath(name).open(encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _published_inputs():
    """(where, quantity, value) of the thesis's inputs that the bounds table covers."""
    out = []
    for r in _rows("thesis_mu0.csv"):  # Table 4-9's mu0 row and the T05 calibration point
        out += [
            (f"thesis_mu0.csv phi {r['phi_mm']}", "mu0", float(r["mu0"])),
            (f"thesis_mu0.csv phi {r['phi_mm']}", "mu_n", float(r["mu_n"])),
            (f"thesis_mu0.csv phi {r['phi_mm']}", "phi_mm", float(r["phi_mm"])),
        ]
    spec = {r["id"]: r for r in _rows("specimen.csv")}
    for key, q in (("phi_mm", "phi_mm"), ("Rs_mm", "Rs_mm"), ("mu0", "mu0"), ("mu_n", "mu_n")):
        out.append((f"specimen.csv {key}", q, float(spec[key]["value"])))
    for r in (r for r in _rows("table_4-10.csv") if r["mu_n"]):  # two LD rows are printed empty
        out += [
            (f"Table 4-10 {r['class']}", "mu_n", float(r["mu_n"])),
            (f"Table 4-10 {r['class']}", "Tb_s", float(r["Tb_s"])),
        ]
    for r in _rows("thesis_table_2-2.csv"):
        out.append((f"Table 2-2 {r['test']}", "pressure_mpa", float(r["pressure_mpa"])))
        if r["T0_phi200_c"]:
            out.append((f"Table 2-2 {r['test']}", "T0_c", float(r["T0_phi200_c"])))
    return out


def test_every_published_thesis_input_lies_in_its_plausible_range():
    values = _published_inputs()
    assert len(values) > 40 and {q for _, q, _ in values} >= {"mu0", "mu_n", "phi_mm", "Rs_mm", "Tb_s", "T0_c"}
    for where, q, v in values:
        bounds.check(where, q, v)  # no --allow-implausible
    # the largest mu0 the thesis uses (Table 4-9, mu_n 0.105) would be refused as a mu_n
    top = max(v for _, q, v in values if q == "mu0")
    assert top == pytest.approx(0.319)
    with pytest.raises(bounds.BoundError):
        bounds.check("mu_n", "mu_n", top)


def test_mu0_and_mu_n_keep_the_factor_of_ten_of_a_unit_slip_out():
    for q in ("mu0", "mu_n"):
        for wrong in (7.5, 0.00075):  # 7.5 % written as 7.5; 0.075 % written as 0.00075
            with pytest.raises(bounds.BoundError):
                bounds.check(q, q, wrong)


def test_the_largest_thesis_mu0_runs_through_simulate_without_the_override(capsys):
    rc = main(["simulate", "--record", "1063", "--mu0", "0.319"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    res = json.loads(out)
    assert res["mu0"] == 0.319 and res["mu0_source"] == "given"


@pytest.mark.parametrize(
    "key, value, words",
    [
        ("mu0", 0.75, "percentage"),
        ("mu_n", 0.43, "percentage"),
        ("phi", 0.4, "in cm or m"),
        ("Rs", 4.5, "in m or cm"),
        ("dt_max_s", 1e-9, "minutes"),
    ],
)
def test_a_baseline_in_another_unit_is_refused_naming_the_key(key, value, words):
    from dcfpb.testing_format.baseline import BaselineError, baseline_from_dict

    cfg = {"model": "simplified", key: value}
    if key not in ("mu0", "mu_n"):
        cfg["mu0"] = 0.075
    with pytest.raises(BaselineError) as exc:
        baseline_from_dict(cfg, "baseline.yaml")
    msg = str(exc.value)
    assert msg.startswith(f"baseline.yaml: {key} ") and "plausible range" in msg and words in msg


def test_a_law_file_with_an_implausible_mu0_is_refused(tmp_path):
    from dcfpb.bearing.friction import LAWS
    from dcfpb.bearing.law_file import LawFileError, read_law_file, write_law_file

    good = write_law_file(tmp_path / "law.yaml", LAWS["thesis"], mu0=0.319)
    assert read_law_file(good).mu0 == 0.319
    doc = yaml.safe_load(good.read_text(encoding="utf-8"))
    doc["mu0"] = 0.9
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(doc), encoding="utf-8")
    with pytest.raises(LawFileError, match=r"bad\.yaml: mu0 0\.9: outside the plausible range"):
        read_law_file(bad)


def test_no_law_file_is_written_with_a_value_that_is_not_finite(tmp_path):
    """A fit whose statistics overflowed (forces x 1e300) writes no law file with `.nan` in it."""
    from dcfpb.bearing.friction import LAWS
    from dcfpb.bearing.law_file import LawFileError, write_law_file

    path = tmp_path / "law.yaml"
    with pytest.raises(LawFileError, match=r"law\.yaml: fit\.nrmse\.T05 is not a finite number"):
        write_law_file(path, LAWS["thesis"], mu0=0.075, fit={"nrmse": {"T05": float("nan")}})
    assert not path.exists()


@pytest.mark.parametrize("item", ["mu0=0.9", "Rs_mm=4.5", "phi_mm=0.4"])
def test_rig_fields_that_are_bounded_quantities_are_refused_like_options(tmp_path, capsys, item):
    rc = main(["lab", "--table", "2-2", "--tests", "T05,T09", "--out", str(tmp_path / "lab"), "--rig", item])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and f"--rig {item.split('=')[0]}" in err[0] and "--allow-implausible" in err[0]
    assert not (tmp_path / "lab").exists()


@pytest.mark.parametrize("flag, value", [("--T0", "293.15"), ("--Rs", "4.5")])
def test_calibrate_refuses_a_temperature_in_kelvin_and_a_radius_in_metres(capsys, flag, value):
    rc = main(["calibrate", "--phi", "100", "--mu-n", "0.03", flag, value])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and flag in err[0] and "plausible range" in err[0]


@pytest.mark.parametrize("attr, value", [("Rs_mm", 4.5), ("slider_diameter_mm", 0.4), ("mu0", 0.9)])
def test_measured_test_attributes_in_another_unit_are_refused(tmp_path, attr, value):
    import xarray as xr

    from dcfpb.testing_format.measured import MeasuredTestError, load_tests

    t = np.arange(0, 4, 0.01)
    u = 100 * np.sin(2 * np.pi * t / 2)
    N = np.full(t.size, 1885.0)
    F = N * (0.06 * np.sign(np.cos(2 * np.pi * t / 2)) + u / 9000)
    attrs = {"test_id": "T1", "slider_diameter_mm": 200.0, "Rs_mm": 4500.0, "T0_C": 20.0, attr: value}
    ds = xr.Dataset(
        {k: ("time", v) for k, v in {"ux": u, "uy": 0 * u, "Fx": F, "Fy": 0 * F, "N": N}.items()},
        coords={"time": t},
        attrs=attrs,
    )
    ds.to_netcdf(tmp_path / "T1.nc")
    with pytest.raises(MeasuredTestError, match=rf"T1\.nc.*{attr}.*plausible range"):
        load_tests([tmp_path])


def test_a_config_with_the_initial_temperature_in_kelvin_is_refused():
    from dcfpb.audit.config_schema import fill_defaults

    model = {"phi_mm": 400, "Rs_mm": 4500, "mu0": 0.075, "pressure_mpa": 60, "T0_c": 20, "dt_s": 0.005}
    fill_defaults("model", {**model, "model": "simplified"})
    with pytest.raises(ValueError, match=r"config model\.T0_c: 293\.15 is greater than the maximum of 100"):
        fill_defaults("model", {**model, "model": "simplified", "T0_c": 293.15})


@pytest.mark.parametrize(
    "extra, words",
    [
        (["--tests", ""], "--tests ''"),
        (["--tests", " , "], "--tests"),
        (["--plant", "wear=weak", "--plant", "wear=strong"], "--plant wear given twice"),
    ],
)
def test_lab_refuses_an_empty_test_list_and_a_repeated_plant(tmp_path, capsys, extra, words):
    rc = main(["lab", "--table", "2-2", "--out", str(tmp_path / "lab"), *extra])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and words in err[0]
    assert not (tmp_path / "lab").exists()


def test_a_result_that_is_not_finite_is_refused_not_printed(capsys):
    from dcfpb.cli import UserError, emit_json

    emit_json({"d_max_mm": 1.5, "runs": [1, 2.0]})
    assert json.loads(capsys.readouterr().out) == {"d_max_mm": 1.5, "runs": [1, 2.0]}
    for bad, key in (({"d_max_mm": math.nan}, "d_max_mm"), ({"a": {"peaks": [1.0, math.inf]}}, "a.peaks.1")):
        with pytest.raises(UserError, match=rf"result {re.escape(key)} is (nan|inf): not a finite number"):
            emit_json(bad)
    assert capsys.readouterr().out == ""


def test_simulate_refuses_a_run_that_overflows_instead_of_printing_nan(capsys):
    rc = main(["simulate", "--record", "1063", "--pgv", "1e308", "--allow-implausible"])
    out, err = capsys.readouterr()
    assert rc == 2 and out == "" and "not a finite number" in err.strip().splitlines()[-1]
