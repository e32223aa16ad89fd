"""Preliminary design (section 4.7.1) and the `dcfpb design` CLI on a hand-made spectra cube."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr

from dcfpb.cli import main
from dcfpb.design import ASPECT_UPLIFT_TB_S, TS_RATIO, preliminary_design, uplift_tb_min_s
from dcfpb.spectra import batch as B
from dcfpb.spectra.cube import assemble_cube
from dcfpb.spectra.grid import SpectraGrid
from dcfpb.spectra.records import META_KEYS, ClassRecords
from dcfpb.spectra.stats import class_spectra

MU = (0.015, 0.03, 0.045, 0.06)
TB = (3.0, 5.0, 7.0, 9.0)
# class-mean d_1D (mm) and a_1D (g), rows mu_n, columns Tb (2Rs = 2236, 6210, 12172, 20121 mm)
D1 = np.array([[700, 650, 600, 560], [500, 480, 450, 430], [300, 330, 350, 340], [200, 210, 220, 230]], float)
A1 = np.array([[0.30, 0.12, 0.07, 0.05], [0.25, 0.11, 0.08, 0.06], [0.22, 0.12, 0.10, 0.09], [0.26, 0.15, 0.13, 0.12]])


def hand_made_cube() -> xr.Dataset:
    grid = SpectraGrid(mu_n=MU, Tb_s=TB)
    res = np.full((1, len(MU), len(TB), 1, B.N_OUT), np.nan)
    r = res[0, :, :, 0]
    r[..., B.OUT_D1], r[..., B.OUT_A1] = D1, A1
    r[..., B.OUT_D2], r[..., B.OUT_A2] = 1.2 * D1, 1.1 * A1
    r[..., B.OUT_DT], r[..., B.OUT_AT] = D1, A1
    meta = {k: None for k in META_KEYS}
    meta.update(event="e", station="s", source="hand", duration_s=10.0)
    cr = ClassRecords(members={"NF65": [(1, "x", meta)]}, empty={"LD": "no record"})
    mu0 = xr.Dataset(
        {
            "mu0": (("mu_n", "model"), np.array(MU)[:, None] * 1.5),
            "mu_n_check": (("mu_n", "model"), np.array(MU)[:, None]),
        },
        coords={"mu_n": list(MU), "model": ["simplified"]},
    )
    cube = assemble_cube(res, cr, [(1, "NF65", SimpleNamespace(rsn=1))], grid, mu0, B.RUN_ALL)
    return cube.assign_attrs(mu0_source="calibrated", law="thesis")  # as compute_spectra records them


@pytest.fixture(scope="module")
def cs():
    return class_spectra(hand_made_cube(), "simplified")


@pytest.fixture(scope="module")
def cube_nc(tmp_path_factory):
    path = tmp_path_factory.mktemp("design") / "spectra.nc"
    hand_made_cube().to_netcdf(path)
    return path


def test_uplift_limit_uses_only_the_thesis_example():
    assert ASPECT_UPLIFT_TB_S == {2.0: 2.0}
    assert uplift_tb_min_s(2.0)[0] == 2.0
    tb, basis = uplift_tb_min_s(1.2)
    assert tb == 2.0 and "conservative" in basis
    assert uplift_tb_min_s(3.0, tb_min_uplift_s=3.5) == (3.5, "given by the user (read from Fig 4-26)")
    with pytest.raises(ValueError, match="Fig 4-26 is not available"):
        uplift_tb_min_s(3.0)
    with pytest.raises(ValueError, match="positive"):
        uplift_tb_min_s(0.0)


def test_design_known_answer(cs):
    res = preliminary_design(cs, "NF65", d_max_mm=400, ts_s=0.5, aspect=2)
    assert res["step_a"]["Tb_min_resonance_s"] == pytest.approx(TS_RATIO * 0.5)
    assert res["step_a"]["Tb_min_s"] == 2.0
    # Tb 7 and 9: every mu_n with d <= 400 mm breaks mu_n < d/2Rs -> Tb_max = 5 s
    assert res["step_b"]["feasible_Tb_s"] == [3.0, 5.0] and res["step_b"]["Tb_max_s"] == 5.0
    assert res["Tb_range_s"] == [2.0, 5.0]
    per = {c["Tb_s"]: c["mu_n"] for c in res["step_c_per_Tb"]}
    assert per == {3.0: 0.06, 5.0: 0.045}  # Tb 3: (200 mm, 0.26 g) beats (300 mm, 0.22 g) by the utopia rule
    o = res["optimum"]
    assert (o["Tb_s"], o["mu_n"]) == (5.0, 0.045)
    assert o["d_1d_mm"] == 330 and o["a_1d_g"] == pytest.approx(0.12)
    assert o["d2d_d1d"] == pytest.approx(1.2) and o["a2d_a1d"] == pytest.approx(1.1)
    # the bearing to specify: the mu0 the spectra ran mu_n 0.045 with; a cube without mu0_source is calibrated
    assert o["mu0"] == pytest.approx(1.5 * 0.045) and o["mu0_extrapolated"] is False
    assert res["mu0_source"] == "calibrated"


def test_design_lower_limit_and_no_solution(cs):
    res = preliminary_design(cs, "NF65", d_max_mm=400, ts_s=1.6, aspect=2)  # 2.5 Ts = 4 s
    assert [c["Tb_s"] for c in res["step_c_per_Tb"]] == [5.0]
    res = preliminary_design(cs, "NF65", d_max_mm=400, ts_s=2.4, aspect=2)  # 6 s > Tb_max
    assert res["optimum"] is None and "Tb >= Tb_min" in res["reason"] and res["Tb_range_s"] is None
    res = preliminary_design(cs, "NF65", d_max_mm=150, ts_s=0.5, aspect=2)
    assert res["optimum"] is None and res["step_b"]["Tb_max_s"] is None
    with pytest.raises(ValueError, match="no records"):
        preliminary_design(cs, "LD", 400, 0.5, 2)
    with pytest.raises(ValueError, match="not in the spectra"):
        preliminary_design(cs, "XX", 400, 0.5, 2)


def _run(capsys, *argv):
    rc = main(["design", *argv])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_cli_json_and_text(capsys, cube_nc):
    rc, out, err = _run(
        capsys, "--class", "NF65", "--d-max", "400", "--Ts", "0.5", "--aspect", "2", "--spectra", str(cube_nc)
    )
    assert rc == 0
    res = json.loads(out)  # stdout is one JSON object
    assert res["optimum"]["Tb_s"] == 5.0 and res["Tb_range_s"] == [2.0, 5.0]
    assert res["mu0_source"] == "calibrated" and res["optimum"]["mu0"] == pytest.approx(0.0675)
    rc, out, _ = _run(
        capsys, "--class", "NF65", "--d-max", "400", "--Ts", "0.5", "--aspect", "2", "--spectra", str(cube_nc), "--text"
    )
    assert rc == 0 and "optimum: Tb 5 s, mu_n 0.045 (mu0 0.0675)" in out and "mu0 source calibrated" in out
    rc, out, _ = _run(
        capsys, "--class", "NF65", "--d-max", "150", "--Ts", "0.5", "--aspect", "2", "--spectra", str(cube_nc)
    )
    assert rc == 1 and json.loads(out)["optimum"] is None


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--class", "LD"], "no records"),
        (["--class", "XX"], "classes: NF65, LD"),
        (["--aspect", "3"], "Fig 4-26"),
        (["--d-max", "nan"], "--d-max"),
        (["--Ts", "-1"], "ts_s"),
        (["--model", "precise"], "model 'precise' not in the cube"),
        (["--mu0-source", "thesis"], "run with mu0_source calibrated, not thesis"),
        (["--record-set", "thesis_tables"], "NF65 has no records"),  # the cube's records are in no thesis table
    ],
)
def test_cli_errors_are_one_line_exit_2(capsys, cube_nc, args, needle):
    base = {"--class": "NF65", "--d-max": "400", "--Ts": "0.5", "--aspect": "2"}
    base.update(dict(zip(args[::2], args[1::2], strict=False)))
    argv = [x for kv in base.items() for x in kv] + ["--spectra", str(cube_nc)]
    rc, out, err = _run(capsys, *argv)
    assert rc == 2 and out == ""
    assert needle in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("attr", ["mu0_source", "law"])
def test_a_cube_without_an_attribute_its_runs_record_is_refused_by_name(capsys, tmp_path, attr):
    """No guess: a cube that does not say its mu0 source or law names the file and the attribute, exit 2."""
    path = tmp_path / "spectra.nc"
    cube = hand_made_cube()
    del cube.attrs[attr]
    cube.to_netcdf(path)
    rc, out, err = _run(
        capsys, "--class", "NF65", "--d-max", "400", "--Ts", "0.5", "--aspect", "2", "--spectra", str(path)
    )
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert str(path) in err and f"no attribute {attr!r}" in err


def test_cli_rejects_missing_and_foreign_files(capsys, tmp_path):
    rc, out, err = _run(
        capsys,
        "--class",
        "NF65",
        "--d-max",
        "400",
        "--Ts",
        "0.5",
        "--aspect",
        "2",
        "--spectra",
        str(tmp_path / "none.nc"),
    )
    assert rc == 2 and "none.nc: spectra cube not found" in err
    other = tmp_path / "other.nc"
    xr.Dataset({"x": ("t", [1.0, 2.0])}).to_netcdf(other)
    rc, out, err = _run(
        capsys, "--class", "NF65", "--d-max", "400", "--Ts", "0.5", "--aspect", "2", "--spectra", str(other)
    )
    assert rc == 2 and "not a dcfpb spectra cube" in err
    junk = tmp_path / "junk.nc"
    junk.write_text("not netcdf")
    rc, out, err = _run(
        capsys, "--class", "NF65", "--d-max", "400", "--Ts", "0.5", "--aspect", "2", "--spectra", str(junk)
    )
    assert rc == 2 and "junk.nc: cannot read as netCDF" in err


def test_cli_file_that_is_not_netcdf_is_one_line(capsys, tmp_path):
    junk = tmp_path / "junk.nc"
    junk.write_text("not netcdf")
    rc, out, err = _run(
        capsys, "--class", "NF65", "--d-max", "400", "--Ts", "0.5", "--aspect", "2", "--spectra", str(junk)
    )
    assert rc == 2 and out == ""
    assert err.strip().splitlines() == [
        f"dcfpb design: error: {junk}: cannot read as netCDF (NetCDF: Unknown file "
        "format); expected a spectra cube as written by the pipeline "
        "(results/spectra/spectra.nc)"
    ]


def test_the_vertical_limit_and_its_labels_follow_the_grid_ratio():
    """spectra.vertical_limit_ratio changes the upper limit, its long_name and the figure labels (no '0.15')."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    from dcfpb.spectra.plots import plot_spectra_1d

    cube = hand_made_cube()
    cube.attrs["vertical_ratio"] = 0.2
    c = class_spectra(cube, "simplified")
    rs = c["Rs_mm"].values
    np.testing.assert_allclose(c["limit_upper_mm"].values, 0.2 * 2 * rs)
    assert c["limit_upper_mm"].attrs["long_name"] == "0.2 2 Rs (vertical)"
    fig = plot_spectra_1d(c, "NF65", [3.0], [0.015])
    texts = [t.get_text() for a in fig.axes for t in a.get_legend().get_texts()] + [fig._suptitle.get_text()]
    plt.close(fig)
    assert "0.2 x 2Rs" in texts
    assert not any("0.15" in t for t in texts)
