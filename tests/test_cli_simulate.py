"""`dcfpb simulate`: one JSON object on stdout, one-line errors with exit code 2."""
import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr


def run(*args):
    p = subprocess.run([sys.executable, "-m", "dcfpb", "simulate", *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture()
def accel_files(tmp_path, pulse):
    ax, ay, _ = pulse
    fx, fy = tmp_path / "ax.txt", tmp_path / "ay.txt"
    np.savetxt(fx, ax)
    np.savetxt(fy, ay)
    return fx, fy


def test_json_on_stdout_and_netcdf(tmp_path, accel_files):
    fx, fy = accel_files
    out = tmp_path / "run.nc"
    rc, stdout, _ = run("--accel-x", str(fx), "--accel-y", str(fy), "--dt-input", "0.01", "--out", str(out))
    assert rc == 0
    res = json.loads(stdout)
    for key in ("d_max_mm", "a_max_g", "T_max_C", "n_steps", "runtime_s"):
        assert key in res
    ds = xr.open_dataset(out)
    assert float(np.hypot(ds.ux, ds.uy).max()) == pytest.approx(res["d_max_mm"])
    assert ds.ux.attrs["units"] == "mm" and ds["T"].attrs["units"] == "degC"


def test_tb_and_mu_n_options(accel_files):
    fx, _ = accel_files
    rc, stdout, _ = run("--accel-x", str(fx), "--dt-input", "0.01", "--Tb", "6", "--mu-n", "0.043", "--phi", "100")
    assert rc == 0
    res = json.loads(stdout)
    assert res["Tb_s"] == pytest.approx(6.0)
    assert res["mu0"] > 0.043  # heating lowers mu below mu0 on the T05 protocol


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--dt", "0"], "--dt"),
        (["--phi", "-400"], "--phi"),
        (["--Rs", "0"], "--Rs"),
        (["--mu0", "-0.1"], "--mu0"),
        (["--dt-input", "-0.01"], "--dt-input"),
    ],
)
def test_bad_numbers_exit_2(accel_files, extra, message):
    fx, _ = accel_files
    args = ["--accel-x", str(fx), "--dt-input", "0.01"]
    # later flags override earlier ones in argparse
    rc, stdout, stderr = run(*args, *extra)
    assert rc == 2 and stdout == ""
    assert message in stderr and len(stderr.strip().splitlines()) == 1


def test_missing_and_nan_files(tmp_path):
    rc, _, err = run("--accel-x", str(tmp_path / "none.txt"), "--dt-input", "0.01")
    assert rc == 2 and "not found" in err
    bad = tmp_path / "nan.txt"
    bad.write_text("0.1\nnan\n0.2\n")
    rc, _, err = run("--accel-x", str(bad), "--dt-input", "0.01")
    assert rc == 2 and "line 2" in err


def test_help_documents_every_flag():
    p = subprocess.run([sys.executable, "-m", "dcfpb", "simulate", "--help"], capture_output=True, text=True)
    for flag in ("--accel-x", "--accel-y", "--dt-input", "--phi", "--Rs", "--Tb", "--mu0", "--mu-n", "--model",
                 "--no-temperature", "--no-velocity", "--no-pressure", "--no-coupling", "--pressure", "--T0",
                 "--dt", "--out", "--record"):
        assert flag in p.stdout
