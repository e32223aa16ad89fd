"""Provenance: stamp/read/verify roundtrips, change detection, atomic writers, CLI exit codes, code_version."""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from dcfpb import provenance as prov
from dcfpb.cli import main as cli_main
from dcfpb.pipeline import code_version, module_closure


@pytest.fixture()
def project(tmp_path, monkeypatch):
    """A tiny project dir (cwd) with two input files."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "a.csv").write_text("x,y\n1,2\n")
    (tmp_path / "data" / "b.txt").write_text("hello\n")
    return tmp_path


def _dataset():
    return xr.Dataset({"d": ("record", np.array([1.0, 2.5, 3.0]), {"units": "mm", "long_name": "displacement"})},
                      coords={"record": [1063, 1503, 169]}, attrs={"title": "test", "history": "2020-01-01T00:00:00Z: made by hand"})


CFG = {"spectra": {"mu_n": [0.045, 0.09], "Tb_s": [3, 6]}, "model": {"phi_mm": 100.0, "model": "simplified"}}
INPUTS = ["data/a.csv", "data/b.txt"]


def test_record_contents(project):
    rec = prov.provenance_record("simulate_spectra", CFG, INPUTS)
    assert rec["rule"] == "simulate_spectra"
    assert rec["dcfpb_version"]
    assert json.loads(rec["config"]) == CFG
    assert rec["config_sha256"] == hashlib.sha256(rec["config"].encode()).hexdigest()
    assert rec["inputs"]["data/a.csv"] == hashlib.sha256(b"x,y\n1,2\n").hexdigest()
    assert set(prov.LIBRARIES) <= set(rec["libraries"]) and rec["libraries"]["numpy"] == np.__version__
    assert rec["created"].endswith("Z")
    assert len(rec["git_commit"]) == 40 or rec["git_commit"] == "unknown"
    # key order of the config does not change its hash
    rec2 = prov.provenance_record("r", {"model": CFG["model"], "spectra": CFG["spectra"]}, [])
    assert rec2["config_sha256"] == rec["config_sha256"]


def test_missing_input_is_an_error(project):
    with pytest.raises(FileNotFoundError):
        prov.provenance_record("r", {}, ["data/nope.csv"])


def test_netcdf_stamp_verify_roundtrip(project):
    ds = prov.stamp_dataset(_dataset(), "simulate_spectra", CFG, INPUTS, action="ran the spectra", output="out/s.nc")
    assert ds.attrs["dcfpb_rule"] == "simulate_spectra"
    history = ds.attrs["history"].splitlines()
    assert history[0].startswith("2020-01-01") and len(history) == 2
    assert history[1].endswith("ran the spectra (dcfpb %s, rule simulate_spectra)" % ds.attrs["dcfpb_version"])
    prov.write_netcdf(ds, "out/s.nc")
    rec = prov.read_provenance("out/s.nc")
    assert rec["rule"] == "simulate_spectra" and json.loads(rec["config"]) == CFG
    assert set(rec["inputs"]) == set(INPUTS)
    assert prov.verify("out/s.nc") == []
    # a second step appends one more history line
    with xr.open_dataset("out/s.nc") as src:
        ds2 = prov.stamp_dataset(src.load(), "plot", {}, ["out/s.nc"], action="plotted")
    assert len(ds2.attrs["history"].splitlines()) == 3
    # data untouched
    with xr.open_dataset("out/s.nc") as back:
        np.testing.assert_array_equal(back["d"].values, [1.0, 2.5, 3.0])
        assert back["d"].attrs["units"] == "mm"


def test_verify_detects_changed_and_missing_input(project):
    prov.write_netcdf(prov.stamp_dataset(_dataset(), "r", CFG, INPUTS, action="x", output="s.nc"), "s.nc")
    Path("data/a.csv").write_text("x,y\n1,3\n")
    assert prov.verify("s.nc") == ["changed: data/a.csv"]
    Path("data/b.txt").unlink()
    assert prov.verify("s.nc") == ["changed: data/a.csv", "missing: data/b.txt"]


def test_verify_after_moving_the_project(project, tmp_path_factory, monkeypatch):
    prov.write_netcdf(prov.stamp_dataset(_dataset(), "r", CFG, INPUTS, action="x", output="results/s.nc"), "results/s.nc")
    moved = tmp_path_factory.mktemp("moved") / "proj"
    shutil.move(str(project), moved)
    monkeypatch.chdir("/")
    assert prov.verify(moved / "results" / "s.nc") == []
    (moved / "data" / "b.txt").write_text("changed\n")
    assert prov.verify(moved / "results" / "s.nc") == ["changed: data/b.txt"]


def test_table_roundtrip(project):
    df = pd.DataFrame({"class": ["NF65", "SD"], "Tb_s": [3.0, 6.0], "mu_n": [0.09, float("nan")]})
    prov.write_table(df, "reports/tables/table_4-10.csv", "write_table_4_10", CFG, INPUTS, title="Table 4-10")
    back = pd.read_csv("reports/tables/table_4-10.csv")
    pd.testing.assert_frame_equal(back, df)
    md = Path("reports/tables/table_4-10.md").read_text()
    assert md.startswith("# Table 4-10") and "| NF65 | 3 | 0.09 |" in md and "| SD | 6 |  |" in md
    assert "created" not in md  # no timestamp: identical reruns give identical files
    side = Path("reports/tables/table_4-10.csv.provenance.json")
    assert json.loads(side.read_text())["rule"] == "write_table_4_10"
    assert prov.read_provenance("reports/tables/table_4-10.md")["rule"] == "write_table_4_10"
    assert prov.verify("reports/tables/table_4-10.csv") == []
    Path("data/b.txt").write_text("other\n")
    assert prov.verify("reports/tables/table_4-10.md") == ["changed: data/b.txt"]


def test_figure_and_text(project):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    prov.save_figure(fig, "reports/figures/fig_4-11.png", "plot_fig_4_11", CFG, INPUTS)
    plt.close(fig)
    assert Path("reports/figures/fig_4-11.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert prov.read_provenance("reports/figures/fig_4-11.png")["rule"] == "plot_fig_4_11"
    prov.write_text("# hi\n", "reports/x.md", "write_x", {}, ["data/a.csv"])
    assert prov.verify("reports/x.md") == []
    prov.stamp_file("data/b.txt", "copy_b", {}, [])
    assert prov.read_provenance("data/b.txt")["rule"] == "copy_b"


def _leftovers(folder):
    return sorted(p.name for p in Path(folder).iterdir())


def test_atomic_netcdf_write_leaves_nothing_on_failure(project, monkeypatch):
    Path("out").mkdir()

    def boom(self, path, *a, **k):
        Path(path).write_bytes(b"CDF\x01half-written")
        raise RuntimeError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(RuntimeError, match="disk full"):
        prov.write_netcdf(_dataset(), "out/s.nc")
    assert _leftovers("out") == []


def test_atomic_write_keeps_the_previous_version_on_failure(project, monkeypatch):
    prov.write_netcdf(_dataset(), "s.nc")
    before = Path("s.nc").read_bytes()

    def boom(self, path, *a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(KeyboardInterrupt):
        prov.write_netcdf(_dataset(), "s.nc")
    assert Path("s.nc").read_bytes() == before
    assert _leftovers(".") == ["data", "s.nc"]


def test_atomic_table_write_leaves_nothing_on_failure(project, monkeypatch):
    class Bad(pd.DataFrame):
        def to_csv(self, *a, **k):
            a[0].write("half,")
            raise OSError("no space left")

    with pytest.raises(OSError):
        prov.write_table(Bad({"a": [1]}), "t/table_1.csv", "r", {}, [])
    assert not Path("t").exists() or _leftovers("t") == []


def _cli(*args):
    return cli_main(["provenance", *map(str, args)])


def test_cli_exit_codes(project, capsys):
    prov.write_netcdf(prov.stamp_dataset(_dataset(), "r", CFG, INPUTS, action="x", output="s.nc"), "s.nc")
    assert _cli("s.nc") == 0
    out = capsys.readouterr().out
    assert "rule:          r" in out and "data/a.csv" in out
    assert _cli("--json", "s.nc") == 0
    assert json.loads(capsys.readouterr().out)["rule"] == "r"
    assert _cli("--verify", "s.nc") == 0
    assert "unchanged" in capsys.readouterr().out
    Path("data/a.csv").write_text("edited\n")
    assert _cli("--verify", "s.nc") == 1
    assert "changed: data/a.csv" in capsys.readouterr().out
    assert _cli("--verify", "--json", "s.nc") == 1
    assert json.loads(capsys.readouterr().out)["problems"] == ["changed: data/a.csv"]
    # bad input: exit 2 with a one-line error naming the argument
    assert _cli("missing.nc") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "FILE" in err
    assert _cli("--verify", "data/b.txt") == 2  # exists but carries no provenance
    Path("broken.nc").write_bytes(b"not netcdf")
    assert _cli("broken.nc") == 2


def test_cli_entry_point(project):
    """The installed `dcfpb` command (subprocess): exit codes reach the shell."""
    prov.write_text("x\n", "r.md", "w", {}, ["data/a.csv"])
    run = lambda *a: subprocess.run([sys.executable, "-m", "dcfpb", "provenance", *a], capture_output=True, text=True)
    assert run("--verify", "r.md").returncode == 0
    Path("data/a.csv").write_text("y\n")
    assert run("--verify", "r.md").returncode == 1
    assert run("nope.md").returncode == 2


# --------------------------------------------------------------------------- code_version
def _fake_package(root: Path, files: dict[str, str]) -> Path:
    pkg = root / "dcfpb"
    for name, text in files.items():
        f = pkg / name
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(text)
    return pkg


def test_code_version_follows_imports(tmp_path, monkeypatch):
    pkg = _fake_package(tmp_path, {
        "__init__.py": "",
        "simulate.py": "from dcfpb.kernels import step\nfrom . import constants\n",
        "kernels.py": "from .friction import mu\nimport numpy\n",
        "friction.py": "from dcfpb.constants import G\n",
        "constants.py": "G = 9.81\n",
        "spectra.py": "import dcfpb.simulate\n",
        "gm/__init__.py": "from dcfpb.gm.stage import run\n",
        "gm/stage.py": "from ..constants import G\n",
        "unrelated.py": "x = 1\n",
    })
    import dcfpb.pipeline as pl

    monkeypatch.setattr(pl, "_package_dir", lambda: pkg)
    files, missing = module_closure("dcfpb.spectra")
    names = sorted(f.relative_to(pkg).as_posix() for f in files)
    assert names == ["__init__.py", "constants.py", "friction.py", "kernels.py", "simulate.py", "spectra.py"]
    assert missing == []
    gm_files, _ = module_closure("dcfpb.gm.stage")
    assert sorted(f.relative_to(pkg).as_posix() for f in gm_files) == [
        "__init__.py", "constants.py", "gm/__init__.py", "gm/stage.py"]

    v_spec, v_gm = code_version("dcfpb.spectra"), code_version("dcfpb.gm.stage")
    (pkg / "friction.py").write_text("from dcfpb.constants import G\nMU = 0.075\n")  # deep dependency
    assert code_version("dcfpb.spectra") != v_spec and code_version("dcfpb.gm.stage") == v_gm
    v_spec = code_version("dcfpb.spectra")
    (pkg / "unrelated.py").write_text("x = 2\n")
    assert code_version("dcfpb.spectra") == v_spec
    (pkg / "constants.py").write_text("G = 9.80665\n")  # shared: both change
    assert code_version("dcfpb.spectra") != v_spec and code_version("dcfpb.gm.stage") != v_gm


def test_code_version_missing_module(tmp_path, monkeypatch):
    pkg = _fake_package(tmp_path, {"__init__.py": ""})
    import dcfpb.pipeline as pl

    monkeypatch.setattr(pl, "_package_dir", lambda: pkg)
    before = code_version("dcfpb.later")
    assert module_closure("dcfpb.later")[1] == ["dcfpb.later"]
    (pkg / "later.py").write_text("y = 1\n")
    assert code_version("dcfpb.later") != before


def test_code_version_real_package():
    v = code_version("dcfpb.provenance")
    assert len(v) == 16 and v == code_version("provenance")
