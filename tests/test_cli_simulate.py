"""`dcfpb simulate`: one JSON object on stdout, one-line errors with exit code 2."""

import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr


def run(*args):
    """``python -m dcfpb simulate ARGS`` in a fresh interpreter, as a user calls it."""
    p = subprocess.run([sys.executable, "-m", "dcfpb", "simulate", *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def run_here(capsys, *args):
    """The same command through ``dcfpb.cli.main`` in this interpreter: for refusals, which happen
    before any run (the entry point itself is checked by the fresh-interpreter tests)."""
    from dcfpb.cli import main

    capsys.readouterr()
    try:
        rc = main(["simulate", *args])
    except SystemExit as exc:  # argparse's own refusals
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.fixture()
def accel_files(tmp_path, pulse):
    ax, ay, _ = pulse
    fx, fy = tmp_path / "ax.txt", tmp_path / "ay.txt"
    np.savetxt(fx, ax)
    np.savetxt(fy, ay)
    return fx, fy


@pytest.mark.integration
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


@pytest.mark.integration
def test_tb_and_mu_n_options(accel_files):
    fx, _ = accel_files
    rc, stdout, _ = run("--accel-x", str(fx), "--dt-input", "0.01", "--Tb", "6", "--mu-n", "0.043", "--phi", "100")
    assert rc == 0
    res = json.loads(stdout)
    assert res["Tb_s"] == pytest.approx(6.0)
    assert res["mu0"] > 0.043  # heating lowers mu below mu0 on the T05 protocol


@pytest.mark.integration
def test_mu_n_takes_mu0_from_the_thesis_points_by_default():
    """Table 4-9 prints mu0 0.23 for mu_n 0.09 on the phi100 bearing; --mu0-source calibrated runs our T05 value."""
    base = ("--record", "182", "--component", "C1", "--phi", "100", "--Tb", "6", "--mu-n", "0.09")
    rc, stdout, _ = run(*base)
    assert rc == 0
    res = json.loads(stdout)
    assert (res["mu0_source"], res["mu0"], res["mu0_extrapolated"], res["mu_n"]) == ("thesis", 0.23, False, 0.09)
    rc, stdout, _ = run(*base, "--mu0-source", "calibrated")
    cal = json.loads(stdout)
    assert rc == 0 and cal["mu0_source"] == "calibrated" and cal["mu0"] > 0.3  # our model needs more mu0
    assert cal["d_max_mm"] < res["d_max_mm"]
    rc, stdout, _ = run(*base[:-1], "0.12")  # above Table 4-9's last point: extended and flagged
    assert rc == 0 and json.loads(stdout)["mu0_extrapolated"] is True
    rc, stdout, stderr = run("--record", "182", "--phi", "150", "--mu-n", "0.09")
    assert rc == 2 and stdout == "" and "no published mu0 for a phi 150 mm slider" in stderr
    assert len(stderr.strip().splitlines()) == 1
    rc, stdout, stderr = run("--record", "182", "--mu0", "0.1", "--mu0-source", "thesis")
    assert rc == 2 and "--mu0-source applies to --mu-n only" in stderr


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
def test_bad_numbers_exit_2(capsys, accel_files, extra, message):
    fx, _ = accel_files
    args = ["--accel-x", str(fx), "--dt-input", "0.01"]
    # later flags override earlier ones in argparse
    rc, stdout, stderr = run_here(capsys, *args, *extra)
    assert rc == 2 and stdout == ""
    assert message in stderr and len(stderr.strip().splitlines()) == 1


def test_missing_and_nan_files(capsys, tmp_path):
    rc, _, err = run_here(capsys, "--accel-x", str(tmp_path / "none.txt"), "--dt-input", "0.01")
    assert rc == 2 and "not found" in err
    bad = tmp_path / "nan.txt"
    bad.write_text("0.1\nnan\n0.2\n")
    rc, _, err = run_here(capsys, "--accel-x", str(bad), "--dt-input", "0.01")
    assert rc == 2 and "line 2" in err


@pytest.mark.integration
def test_help_documents_every_flag():
    p = subprocess.run([sys.executable, "-m", "dcfpb", "simulate", "--help"], capture_output=True, text=True)
    for flag in (
        "--accel-x",
        "--accel-y",
        "--dt-input",
        "--phi",
        "--Rs",
        "--Tb",
        "--mu0",
        "--mu-n",
        "--mu0-source",
        "--model",
        "--no-temperature",
        "--no-velocity",
        "--no-pressure",
        "--no-coupling",
        "--pressure",
        "--T0",
        "--dt",
        "--out",
        "--record",
        "--allow-implausible",
    ):
        assert flag in p.stdout


def _refused(capsys, tmp_path, *args, message):
    """Run with --out; assert exit 2, one line naming ``message``, no run, nothing written."""
    out = tmp_path / "out" / "run.nc"
    rc, stdout, stderr = run_here(capsys, *args, "--out", str(out))
    assert rc == 2 and stdout == ""
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--T0", "-300"], "--T0 must be a temperature above absolute zero (-273.15 degC), got -300"),
        (["--mu0", "0"], "--mu0 must be a positive number, got 0"),
        (["--mu-n", "0"], "--mu-n must be a positive number, got 0"),
        (
            ["--mu-n", "0.043", "--mu0-source", "calibrated", "--T0", "-270", "--allow-implausible"],
            "--mu-n 0.043 (--mu0-source calibrated): no mu0 between 0.0215 and 0.086 reproduces mu_n=0.043",
        ),
        (["--mu-n", "0.043", "--phi", "250"], "--mu-n 0.043 (--mu0-source thesis): no published mu0 for a phi 250 mm"),
        (["--dt", "100"], "--dt 100 s gives 1 analysis step(s) over the 7.99 s of --accel-x"),
        (["--dt", "0.02"], "--dt 0.02 s is coarser than the 0.01 s step of --accel-x"),
        (["--dt-input", "1000", "--allow-implausible"], "expected at most 4000000 steps"),
        (["--pgv", "500"], "--pgv applies to --record only, not to --accel-x files"),
        (["--component", "C2"], "--component applies to --record only"),
        (["--catalogue", "x.nc", "--pgv", "500"], "--pgv, --catalogue apply to --record only"),
    ],
)
def test_bad_options_refused_before_the_run(capsys, tmp_path, accel_files, extra, message):
    fx, _ = accel_files
    _refused(capsys, tmp_path, "--accel-x", str(fx), "--dt-input", "0.01", *extra, message=message)


def test_record_options_refused_with_files_and_dt_input_with_record(capsys, tmp_path):
    _refused(
        capsys,
        tmp_path,
        "--record",
        "723",
        "--dt-input",
        "0.01",
        message="--dt-input applies to --accel-x files only; a --record carries its own time step",
    )
    _refused(
        capsys,
        tmp_path,
        "--record",
        "723",
        "--pgv",
        "1e9",
        message="--pgv 1e+09 mm/s is above 5000 mm/s (recorded ground motions stay below about 3000 mm/s)",
    )


def test_components_of_different_length_refused(capsys, tmp_path, accel_files, pulse):
    fx, _ = accel_files
    short = tmp_path / "short.txt"
    np.savetxt(short, pulse[1][:500])
    _refused(
        capsys,
        tmp_path,
        "--accel-x",
        str(fx),
        "--accel-y",
        str(short),
        "--dt-input",
        "0.01",
        message=f"--accel-y {short}: 500 values, but --accel-x {fx} has 800; expected the same number",
    )


@pytest.mark.integration
def test_implausible_pga_refused_unless_allowed(capsys, tmp_path, pulse):
    big = tmp_path / "mm_s2.txt"
    np.savetxt(big, pulse[0] * 9806.65)  # mm/s^2 instead of g
    _refused(capsys, tmp_path, "--accel-x", str(big), "--dt-input", "0.01", message=f"--accel-x {big}: PGA 4")
    rc, stdout, stderr = run("--accel-x", str(big), "--dt-input", "0.01", "--allow-implausible")
    assert "above 5 g" not in stderr
    assert rc == 0 and json.loads(stdout)["n_steps"] == 3197


@pytest.mark.integration
def test_implausible_record_step_refused_unless_allowed(capsys, tmp_path, accel_files):
    fx, _ = accel_files
    # 800 samples at 1000 s: a record of 9 days, almost surely a unit error (ms or samples per s)
    _refused(
        capsys,
        tmp_path,
        "--accel-x",
        str(fx),
        "--dt-input",
        "1000",
        message="--dt-input 1000 s is coarser than 0.05 s (accelerograms are sampled at 0.005-0.02 s)",
    )
    rc, _, stderr = run("--accel-x", str(fx), "--dt-input", "0.06", "--dt", "0.005", "--allow-implausible")
    assert rc == 0 and "coarser than 0.05 s" not in stderr


@pytest.mark.parametrize(
    "text, message",
    [
        ("0.1\n0.2\nabc\n0.3\n", "line 3: 'abc' is not a number; expected one acceleration in g per line"),
        ("# acceleration, g\n0.1\n\n0.2\nx1\n", "line 5: 'x1' is not a number"),
        (
            "0.1 0.2 0.3\n0.1 0.2 0.3\n",
            "line 1 has 3 values; expected one acceleration in g per line (a single column)",
        ),
        ("0.1\n", "found 1 value(s); expected at least 2, one per line"),
    ],
)
def test_malformed_acceleration_file_names_the_line(capsys, tmp_path, text, message):
    bad = tmp_path / "acc.txt"
    bad.write_text(text)
    _refused(capsys, tmp_path, "--accel-x", str(bad), "--dt-input", "0.01", message=f"--accel-x {bad}: {message}")


@pytest.mark.integration
def test_out_path_checked_before_the_run(tmp_path, accel_files):
    fx, _ = accel_files
    folder = tmp_path / "folder"
    folder.mkdir()
    rc, stdout, stderr = run("--accel-x", str(fx), "--dt-input", "0.01", "--out", str(folder))
    assert rc == 2 and stdout == "" and "kernels ready" not in stderr
    assert f"--out {folder}: is a directory; expected the name of a file to write" in stderr
    assert not (tmp_path / "folder.part").exists() and list(folder.iterdir()) == []
    blocker = tmp_path / "blocker"
    blocker.write_text("")
    rc, _, stderr = run("--accel-x", str(fx), "--dt-input", "0.01", "--out", str(blocker / "run.nc"))
    assert rc == 2 and f"{blocker} is a file, not a directory" in stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ax.txt", "ay.txt", "blocker", "folder"]


@pytest.mark.integration
def test_out_into_a_missing_folder_creates_it(tmp_path, accel_files):
    fx, _ = accel_files
    out = tmp_path / "new" / "run.nc"
    rc, stdout, _ = run("--accel-x", str(fx), "--dt-input", "0.01", "--out", str(out))
    assert rc == 0 and json.loads(stdout)["out"] == str(out)
    assert [p.name for p in out.parent.iterdir()] == ["run.nc"]
