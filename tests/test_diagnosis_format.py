"""Measured-test format and baseline config: round trips and clear errors naming file and field."""

import json

import numpy as np
import pytest
import xarray as xr

from dcfpb.testing_format.baseline import BaselineError, baseline_from_dict, load_baseline
from dcfpb.testing_format.measured import MeasuredTest, MeasuredTestError, load_tests, to_dataset, write_test


def _test(test_id="T1", n=50, order=None):
    t = np.arange(n) * 0.01
    u = 10 * np.sin(t)
    return MeasuredTest(
        test_id=test_id,
        time_s=t,
        ux_mm=u,
        uy_mm=np.zeros(n),
        Fx_kN=2 * u,
        Fy_kN=np.zeros(n),
        N_kN=np.full(n, 1000.0),
        slider_diameter_mm=200.0,
        Rs_mm=4500.0,
        T0_C=21.0,
        specimen="phi200",
        T_sensor_C=20 + t,
        order=order,
        mu0=0.07,
        attrs={"emulated": 1},
    )


def test_netcdf_round_trip(tmp_path):
    write_test(_test(order=3), tmp_path / "a.nc")
    (t,) = load_tests([tmp_path / "a.nc"])
    assert t.test_id == "T1" and t.order == 3 and t.emulated and not t.is_2d
    np.testing.assert_allclose(t.Fx_kN, 2 * t.ux_mm)
    assert t.slider_diameter_mm == 200.0 and t.T0_C == 21.0 and t.mu0 == 0.07


def test_directory_is_sorted_by_order_and_duplicates_are_rejected(tmp_path):
    write_test(_test("B", order=2), tmp_path / "b.nc")
    write_test(_test("A", order=5), tmp_path / "a.nc")
    assert [t.test_id for t in load_tests([tmp_path])] == ["B", "A"]
    write_test(_test("A"), tmp_path / "c.nc")
    with pytest.raises(MeasuredTestError, match="test_id 'A' also in"):
        load_tests([tmp_path])


def test_csv_with_json_sidecar_and_unit_conversion(tmp_path):
    t = _test()
    import pandas as pd

    pd.DataFrame(
        {"time": t.time_s, "ux": t.ux_mm / 1000, "uy": 0.0, "Fx": t.Fx_kN * 1000, "Fy": 0.0, "N": t.N_kN}
    ).to_csv(tmp_path / "x.csv", index=False)
    (tmp_path / "x.json").write_text(json.dumps({"test_id": "X", "units": {"ux": "m", "Fx": "N"}}))
    (r,) = load_tests([tmp_path / "x.csv"])
    np.testing.assert_allclose(r.ux_mm, t.ux_mm)
    np.testing.assert_allclose(r.Fx_kN, t.Fx_kN)
    assert r.T_sensor_C is None and r.slider_diameter_mm is None


def test_one_file_with_a_test_dimension_and_nan_padding(tmp_path):
    a, b = to_dataset(_test("A", 40)), to_dataset(_test("B", 30))
    ds = xr.concat([a.assign_coords(time=np.arange(40)), b.assign_coords(time=np.arange(30))], dim="test", join="outer")
    ds = ds.drop_vars("time")
    for name, src in (("time", (a, b)),):
        arr = np.full((2, 40), np.nan)
        arr[0] = src[0]["time"].values
        arr[1, :30] = src[1]["time"].values
        ds[name] = (("test", "time"), arr, {"units": "s"})
    ds["test_id"] = ("test", ["A", "B"])
    ds.attrs = {"specimen": "phi200"}
    ds.to_netcdf(tmp_path / "multi.nc")
    tests = load_tests([tmp_path / "multi.nc"])
    assert [t.n for t in tests] == [40, 30] and {t.test_id for t in tests} == {"A", "B"}


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda ds: ds.drop_vars("Fx"), "variable 'Fx' missing"),
        (lambda ds: ds.assign(Fx=ds.Fx.assign_attrs(units="lbf")), "units 'lbf'; expected 'kN'"),
        (lambda ds: ds.assign_coords(time=ds.time.values**1.5), "uniformly sampled"),
        (lambda ds: ds.assign(N=ds.N * 0), "positive vertical load"),
        (lambda ds: ds.assign(ux=ds.ux.where(ds.time < 0.2)), "sample 20 is not finite"),
    ],
)
def test_bad_files_get_one_clear_message(tmp_path, change, message):
    ds = change(to_dataset(_test()))
    ds.to_netcdf(tmp_path / "bad.nc")
    with pytest.raises(MeasuredTestError, match=message) as exc:
        load_tests([tmp_path / "bad.nc"])
    assert "bad.nc" in str(exc.value)


def test_missing_attribute_and_missing_sidecar(tmp_path):
    ds = to_dataset(_test())
    del ds.attrs["test_id"]
    ds.to_netcdf(tmp_path / "noid.nc")
    with pytest.raises(MeasuredTestError, match="attribute 'test_id' missing"):
        load_tests([tmp_path / "noid.nc"])
    (tmp_path / "lonely.csv").write_text("time,ux\n0,0\n")
    with pytest.raises(MeasuredTestError, match="JSON sidecar"):
        load_tests([tmp_path / "lonely.csv"])
    with pytest.raises(MeasuredTestError, match="no such file"):
        load_tests([tmp_path / "nothing.nc"])


def test_baseline_defaults_and_candidates():
    b = baseline_from_dict({"mu0": 0.075})
    assert b.model == "simplified"
    assert b.candidates() == [
        "heat_resolution",
        "heat_partition",
        "static_friction",
        "wear",
        "rig_inertia_friction",
        "sensor_lag",
        "initial_temperature",
    ]
    assert baseline_from_dict({"model": "precise"}).effects["heat_resolution"]
    s = baseline_from_dict({"effects": {"temperature": False, "coupling": False}}).settings()
    assert s.temperature == 0.0 and s.coupling == 0.0 and s.velocity == 1.0


@pytest.mark.parametrize(
    "cfg, message",
    [
        ({"mu": 0.07}, "unknown key"),
        ({"effects": {"friction": True}}, "unknown effect"),
        ({"mu0": 0.07, "mu_n": 0.04}, "not both"),
        ({"model": "exact"}, "expected simplified, precise or constant"),
        ({"model": "constant", "effects": {"temperature": True}}, "impossible with model: constant"),
        ({"mu0": -1}, "positive"),
    ],
)
def test_bad_baselines(cfg, message):
    with pytest.raises(BaselineError, match=message):
        baseline_from_dict(cfg)


def test_baseline_yaml_errors_name_the_file(tmp_path):
    p = tmp_path / "b.yaml"
    p.write_text("model: [unclosed\n")
    with pytest.raises(BaselineError, match="b.yaml: not valid YAML"):
        load_baseline(p)
    with pytest.raises(BaselineError, match="not found"):
        load_baseline(tmp_path / "none.yaml")
