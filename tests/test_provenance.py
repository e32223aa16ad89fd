"""Provenance: stamp/read/verify roundtrips, change detection, atomic writers, CLI exit codes, code_version."""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from dcfpb.audit import provenance as prov
from dcfpb.audit.code_hash import code_version, module_closure
from dcfpb.cli import main as cli_main


@pytest.fixture()
def project(tmp_path, monkeypatch):
    """A tiny project dir (cwd) with two input files."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "a.csv").write_text("x,y\n1,2\n")
    (tmp_path / "data" / "b.txt").write_text("hello\n")
    return tmp_path


def _dataset():
    return xr.Dataset(
        {"d": ("record", np.array([1.0, 2.5, 3.0]), {"units": "mm", "long_name": "displacement"})},
        coords={"record": ("record", [1063, 1503, 169], {"units": "1", "long_name": "RSN"})},
        attrs={"title": "test", "history": "2020-01-01T00:00:00Z: made by hand"},
    )


def test_a_numeric_variable_without_units_or_long_name_is_refused_naming_it(project):
    ds = _dataset()
    ds["n"] = ("record", np.array([1, 2, 3]), {"long_name": "count"})
    ds["flag"] = ("record", np.array([True, False, True]))
    ds["label"] = ("record", np.array(["a", "b", "c"]))  # text needs neither
    ds = ds.assign_coords(t=("record", [0.0, 1.0, 2.0], {"units": "s"}))
    with pytest.raises(prov.VariableMetadataError) as err:
        prov.stamp_dataset(ds, "r", CFG, INPUTS, action="x")
    msg = str(err.value)
    assert msg.startswith("rule r: ")
    assert "n (units)" in msg and "flag (units, long_name)" in msg and "t (long_name)" in msg
    assert "label" not in msg and "d (" not in msg and "record (" not in msg
    ds["n"].attrs["units"] = "1"
    ds["flag"].attrs.update(units="1", long_name="flag")
    ds["t"].attrs["long_name"] = "time"
    assert prov.missing_variable_metadata(prov.stamp_dataset(ds, "r", CFG, INPUTS, action="x")) == []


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
    assert history[1].endswith("ran the spectra (dcfpb {}, rule simulate_spectra)".format(ds.attrs["dcfpb_version"]))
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
    prov.write_netcdf(
        prov.stamp_dataset(_dataset(), "r", CFG, INPUTS, action="x", output="results/s.nc"), "results/s.nc"
    )
    moved = tmp_path_factory.mktemp("moved") / "proj"
    shutil.move(str(project), moved)
    monkeypatch.chdir("/")
    assert prov.verify(moved / "results" / "s.nc") == []
    (moved / "data" / "b.txt").write_text("changed\n")
    assert prov.verify(moved / "results" / "s.nc") == ["changed: data/b.txt"]


def test_a_copied_project_is_verified_on_its_own_files_never_the_original(project, tmp_path_factory, monkeypatch):
    """An input deleted in the copy is missing there, though the original project still has it."""
    prov.write_netcdf(
        prov.stamp_dataset(_dataset(), "r", CFG, INPUTS, action="x", output="results/s.nc"), "results/s.nc"
    )
    copy = tmp_path_factory.mktemp("copied") / "proj"
    shutil.copytree(project, copy)
    (copy / "data" / "b.txt").unlink()
    monkeypatch.chdir(project)  # the original, with every input, is the current directory and the workdir
    assert prov.verify(copy / "results" / "s.nc") == ["missing: data/b.txt"]
    assert prov.verify(project / "results" / "s.nc") == []


def test_table_roundtrip(project):
    df = pd.DataFrame({"class": ["NF65", "SD"], "Tb_s": [3.0, 6.0], "mu_n": [0.09, float("nan")]})
    prov.write_table(df, "reports/tables/table_4-10.csv", "write_table_4_10", CFG, INPUTS, title="Table 4-10")
    back = pd.read_csv("reports/tables/table_4-10.csv")
    pd.testing.assert_frame_equal(back, df)
    md = Path("reports/tables/table_4-10.md").read_text()
    assert md.startswith("# Table 4-10") and "| NF65 | 3.0 | 0.09 |" in md and "| SD | 6.0 |  |" in md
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
    def bad(self, *a, **k):
        a[0].write("half,")
        raise OSError("no space left")

    monkeypatch.setattr(pd.DataFrame, "to_csv", bad)
    with pytest.raises(OSError):
        prov.write_table(pd.DataFrame({"a": [1]}), "t/table_1.csv", "r", {}, [])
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


@pytest.mark.integration
def test_cli_entry_point(project):
    """The installed `dcfpb` command (subprocess): exit codes reach the shell."""
    prov.write_text("x\n", "r.md", "w", {}, ["data/a.csv"])

    def run(*a):
        return subprocess.run([sys.executable, "-m", "dcfpb", "provenance", *a], capture_output=True, text=True)

    assert run("--verify", "r.md").returncode == 0
    Path("data/a.csv").write_text("y\n")
    assert run("--verify", "r.md").returncode == 1
    assert run("nope.md").returncode == 2


# --------------------------------------------------------------------------- the output itself
def _stamped_nc(path, inputs=INPUTS, data=(1.0, 2.5, 3.0), cfg=CFG):
    ds = _dataset()
    ds["d"].values[:] = data
    prov.write_netcdf(prov.stamp_dataset(ds, "r", cfg, inputs, action="x", output=path), path)
    return path


def test_hand_edited_csv_fails(project):
    df = pd.DataFrame({"class": ["NF65", "SD"], "Tb_s": [3.0, 6.0]})
    rec = prov.write_table(df, "reports/tables/t.csv", "write_t", CFG, INPUTS, title="T")
    assert rec["output_sha256"] == prov.sha256_file("reports/tables/t.csv")
    assert rec["markdown_sha256"] == prov.sha256_file("reports/tables/t.md")  # whole file, footer included
    assert json.loads(Path("reports/tables/t.csv.provenance.json").read_text())["output_sha256"] == rec["output_sha256"]
    csv = Path("reports/tables/t.csv")
    csv.write_text(csv.read_text().replace("6.0", "7.0"))
    assert prov.verify("reports/tables/t.csv") == ["output edited: reports/tables/t.csv"]
    assert prov.verify("reports/tables/t.md") == ["output edited: reports/tables/t.csv"]
    md = Path("reports/tables/t.md")
    md.write_text(md.read_text().replace("<!-- dcfpb", "<!-- edited dcfpb"))
    assert prov.verify("reports/tables/t.md") == [
        "output edited: reports/tables/t.csv",
        "output edited: reports/tables/t.md",
    ]


def test_hand_edited_figure_and_text_fail(project):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, _ = plt.subplots()
    prov.save_figure(fig, "f.png", "plot", CFG, INPUTS)
    plt.close(fig)
    prov.write_text("# report\n", "r.md", "w", {}, INPUTS)
    assert prov.verify("f.png") == [] and prov.verify("r.md") == []
    with open("f.png", "ab") as fh:
        fh.write(b"\0")
    Path("r.md").write_text("# report, improved\n")
    assert prov.verify("f.png") == ["output edited: f.png"]
    assert prov.verify("r.md") == ["output edited: r.md"]


def test_hand_edited_netcdf_data_variable_fails(project):
    import netCDF4

    _stamped_nc("s.nc")
    assert len(prov.read_provenance("s.nc")["output_sha256"]) == 64
    with netCDF4.Dataset("s.nc", "a") as nc:
        nc["d"][1] = 2.6
    assert prov.verify("s.nc") == ["output edited: s.nc"]
    _stamped_nc("u.nc")
    with netCDF4.Dataset("u.nc", "a") as nc:
        nc["d"].setncattr("units", "m")  # a variable attribute is content too
    assert prov.verify("u.nc") == ["output edited: u.nc"]


def test_netcdf_provenance_attributes_are_not_content(project):
    import netCDF4

    _stamped_nc("s.nc")
    digest = prov.netcdf_content_sha256("s.nc")
    with netCDF4.Dataset("s.nc", "a") as nc:  # e.g. an NCO tool appending to history
        nc.setncattr("history", nc.getncattr("history") + "\n2030-01-01T00:00:00Z: ncatted")
        nc.setncattr("dcfpb_created", "2030-01-01T00:00:00Z")
    assert prov.netcdf_content_sha256("s.nc") == digest
    assert prov.verify("s.nc") == []
    # same content in another layout (compressed copy): same digest
    with xr.open_dataset("s.nc") as ds:
        ds.load().to_netcdf("z.nc", encoding={"d": {"zlib": True, "complevel": 9}})
    with netCDF4.Dataset("z.nc", "a") as nc:
        nc["d"].delncattr("_FillValue") if "_FillValue" in nc["d"].ncattrs() else None
    with netCDF4.Dataset("s.nc", "a") as nc:
        nc["d"].delncattr("_FillValue") if "_FillValue" in nc["d"].ncattrs() else None
    assert prov.netcdf_content_sha256("z.nc") == prov.netcdf_content_sha256("s.nc")
    # a global attribute that is not provenance is content
    with netCDF4.Dataset("s.nc", "a") as nc:
        nc.setncattr("title", "retitled")
    assert prov.netcdf_content_sha256("s.nc") != digest


def test_write_netcdf_with_a_stage_writer(project):
    calls = []

    def writer(ds, tmp):
        calls.append(tmp)
        ds.to_netcdf(tmp, engine="netcdf4")

    ds = prov.stamp_dataset(_dataset(), "r", CFG, INPUTS, action="x")
    prov.write_netcdf(ds, "out/c.nc", writer=writer)
    assert len(calls) == 1 and Path(calls[0]).parent == Path("out").resolve() and not Path(calls[0]).exists()
    rec = prov.read_provenance("out/c.nc")
    assert rec["output"] == "out/c.nc" and rec["output_sha256"] == prov.netcdf_content_sha256("out/c.nc")
    assert prov.verify("out/c.nc") == []


def test_record_without_output_hash_says_so(project):
    prov.write_text("x\n", "r.md", "w", {}, INPUTS)
    side = prov.sidecar_path("r.md")
    rec = json.loads(side.read_text())
    del rec["output_sha256"]
    side.write_text(json.dumps(rec))
    assert prov.verify("r.md") == ["record predates output hashing: r.md"]


def test_empty_sidecar_fails(project, capsys):
    prov.write_text("x\n", "r.md", "w", {}, INPUTS)
    prov.sidecar_path("r.md").write_text("{}")
    problems = prov.verify("r.md")
    assert len(problems) == 1 and problems[0].startswith("incomplete record: r.md (lacks rule")
    assert _cli("--verify", "r.md") == 1
    assert "incomplete record: r.md" in capsys.readouterr().out
    prov.sidecar_path("r.md").write_text(json.dumps({"rule": "w", "inputs": {}}))
    assert prov.verify("r.md") == ["incomplete record: r.md (lacks created, config, config_sha256)"]
    prov.sidecar_path("r.md").write_text("[]")  # not a record at all: bad input
    assert _cli("--verify", "r.md") == 2
    assert capsys.readouterr().err.count("\n") == 1


# --------------------------------------------------------------------------- the upstream chain
def test_upstream_change_two_levels_up_names_the_chain(project, capsys):
    _stamped_nc("results/a.nc", inputs=["data/a.csv"])
    _stamped_nc("results/b.nc", inputs=["results/a.nc"])
    prov.write_table(pd.DataFrame({"x": [1]}), "reports/c.csv", "write_c", CFG, ["results/b.nc", "data/b.txt"])
    res = prov.verify_report("reports/c.csv")
    assert res.problems == [] and res.records == 3
    # the raw input of a.nc changed: c.csv's inputs are untouched, the chain is not
    Path("data/a.csv").write_text("x,y\n1,3\n")
    assert prov.verify("reports/c.csv") == ["upstream changed: data/a.csv <- results/a.nc <- results/b.nc"]
    assert _cli("--verify", "reports/c.csv") == 1
    assert "upstream changed: data/a.csv <- results/a.nc <- results/b.nc" in capsys.readouterr().out
    # a.nc regenerated from the new raw file: b.nc is now stale
    _stamped_nc("results/a.nc", inputs=["data/a.csv"], data=(1.0, 2.5, 3.5))
    assert prov.verify("reports/c.csv") == ["upstream changed: results/a.nc <- results/b.nc"]
    # a.nc edited by hand
    import netCDF4

    with netCDF4.Dataset("results/a.nc", "a") as nc:
        nc["d"][0] = 0.0
    assert prov.verify("reports/c.csv") == [
        "upstream changed: results/a.nc <- results/b.nc",
        "upstream output edited: results/a.nc <- results/b.nc",
    ]


def test_upstream_through_a_directory_input_and_cycles(project):
    Path("lab").mkdir()
    _stamped_nc("lab/t1.nc", inputs=["data/a.csv"])
    prov.write_text("report\n", "report.md", "w", {}, ["lab"])
    assert prov.verify("report.md") == []
    Path("data/a.csv").write_text("x,y\n1,3\n")
    assert prov.verify("report.md") == ["upstream changed: data/a.csv <- lab/t1.nc"]
    # two records naming each other: each file is verified once, the chain is not followed round
    prov.write_text("p\n", "p.md", "w", {}, ["data/b.txt"])
    prov.write_text("q\n", "q.md", "w", {}, ["p.md"])
    prov.write_text("p, second version\n", "p.md", "w", {}, ["q.md"])
    assert prov.verify("p.md") == ["upstream changed: p.md <- q.md"]


# --------------------------------------------------------------------------- config
CONFIG_YAML = """\
model: {phi_mm: 100.0, model: simplified}
spectra:
  mu_n: [0.045, 0.09]
  Tb_s: [3, 6]
report: {title: Study}
"""


@pytest.fixture()
def configured(project, monkeypatch):
    """The project with config/config.yaml, as the pipeline announces it to the writers (its sections are
    checked against a schema of their own: the package's would want a whole study config)."""
    import yaml

    _tiny_schema(project, monkeypatch)
    (project / "config").mkdir()
    (project / "config" / "config.yaml").write_text(CONFIG_YAML)
    monkeypatch.setenv(prov.CONFIG_SOURCE_ENV, "")
    prov.export_config_source([project / "config" / "config.yaml"])
    cfg = yaml.safe_load(CONFIG_YAML)
    return {s: cfg[s] for s in ("spectra", "model")}


TINY_SCHEMA = (
    '$schema: "https://json-schema.org/draft/2020-12/schema"\n'
    "type: object\nproperties:\n  design:\n    type: object\n    default: {}\n"
    "    properties: {tb_s: {type: number, default: 4.0}}\n"
)


def _tiny_schema(project, monkeypatch):
    import dcfpb.audit.config_schema

    path = project / "schema.yaml"
    path.write_text(TINY_SCHEMA)
    monkeypatch.setattr(dcfpb.audit.config_schema, "schema_path", lambda: path)


def _edit_config(old, new, name="config/config.yaml"):
    f = Path(name)
    assert old in f.read_text()
    f.write_text(f.read_text().replace(old, new))


def test_config_subset_changed_in_the_config_file_fails(configured):
    rec = prov.write_table(pd.DataFrame({"x": [1]}), "t.csv", "r", configured, INPUTS)
    assert rec["config_files"] == ["config/config.yaml"] and rec["config_sections"] == ["model", "spectra"]
    assert prov.verify("t.csv") == []
    _edit_config("title: Study", "title: Other")  # a section the rule did not use
    assert prov.verify("t.csv") == []
    _edit_config("mu_n: [0.045, 0.09]", "mu_n: [0.045, 0.12]")
    assert prov.verify("t.csv") == ["config changed: spectra.mu_n (config/config.yaml)"]
    _edit_config("model: {phi_mm: 100.0, model: simplified}\n", "")
    assert prov.verify("t.csv") == [
        "config changed: model (no such section in config/config.yaml)",
        "config changed: spectra.mu_n (config/config.yaml)",
    ]
    Path("config/config.yaml").unlink()
    assert prov.verify("t.csv") == ["config missing: config/config.yaml"]


def test_config_change_upstream_and_explicit_config(configured, capsys):
    _stamped_nc("a.nc", cfg=configured)
    prov.write_text("x\n", "r.md", "w", {"report": {"title": "Study"}}, ["a.nc"])
    assert prov.verify("r.md") == []
    Path("config/other.yaml").write_text(CONFIG_YAML.replace("Tb_s: [3, 6]", "Tb_s: [3, 5]"))
    assert prov.verify("r.md", config_files=["config/other.yaml"]) == [
        "upstream config changed: spectra.Tb_s (config/other.yaml) <- a.nc"
    ]
    assert _cli("--verify", "--config", "config/other.yaml", "r.md") == 1
    assert "upstream config changed: spectra.Tb_s" in capsys.readouterr().out
    assert _cli("--verify", "--config", "config/nope.yaml", "r.md") == 2
    assert "--config config/nope.yaml" in capsys.readouterr().err


def test_config_files_merge_in_order_with_schema_defaults(project, monkeypatch):
    (project / "config").mkdir()
    (project / "config" / "config.yaml").write_text(CONFIG_YAML)
    (project / "config" / "test.yaml").write_text("spectra: {mu_n: [0.05]}\n")
    _tiny_schema(project, monkeypatch)  # the package's schema (dcfpb.audit.config_schema.schema_path), here a tiny one
    monkeypatch.setenv(prov.CONFIG_SOURCE_ENV, "")
    prov.export_config_source(["config/config.yaml", "config/test.yaml"])
    subset = {"spectra": {"mu_n": [0.05], "Tb_s": [3, 6]}, "design": {"tb_s": 4.0}}
    rec = prov.provenance_record("r", subset, [])
    assert rec["config_sections"] == ["design", "spectra"]
    prov.write_text("x\n", "x.md", "r", subset, [])
    assert prov.verify("x.md") == []
    _edit_config("mu_n: [0.05]", "mu_n: [0.06]", "config/test.yaml")
    assert prov.verify("x.md") == ["config changed: spectra.mu_n (config/config.yaml, config/test.yaml)"]


def test_records_compare_with_the_config_the_pipeline_resolved(project, monkeypatch):
    """Inside the pipeline a job compares its sections with the config Snakemake resolved (exported once),
    and finds what loading the files again finds."""
    import dcfpb.audit.config_schema

    (project / "config").mkdir()
    (project / "config" / "config.yaml").write_text(CONFIG_YAML)
    (project / "config" / "test.yaml").write_text("spectra: {mu_n: [0.05]}\n")
    _tiny_schema(project, monkeypatch)
    files = ["config/config.yaml", "config/test.yaml"]
    subset = {"spectra": {"mu_n": [0.05], "Tb_s": [3, 6]}, "design": {"tb_s": 4.0}}
    monkeypatch.setenv(prov.CONFIG_SOURCE_ENV, "")
    prov.export_config_source(files)
    loaded = prov.provenance_record("r", subset, [])["config_sections"]
    resolved = prov.load_config(files, {}, dcfpb.audit.config_schema.schema_path())
    prov.export_config_source(files, {}, resolved)
    assert prov.provenance_record("r", subset, [])["config_sections"] == loaded == ["design", "spectra"]
    # the exported config is the one compared with: a section it holds otherwise is not claimed
    prov.export_config_source(files, {}, {**resolved, "design": {"tb_s": 5.0}})
    assert prov.provenance_record("r", subset, [])["config_sections"] == ["spectra"]
    monkeypatch.setenv(prov.CONFIG_SOURCE_ENV, '{"files": [], "resolved": [1]}')
    with pytest.raises(ValueError, match="not a mapping of sections"):
        prov.provenance_record("r", subset, [])


def test_subset_that_is_no_config_slice_is_not_compared(configured):
    baseline = {"model": "simplified", "mu0": 0.075}  # e.g. a diagnosis baseline
    prov.write_text("x\n", "r.md", "w", baseline, [])
    assert prov.read_provenance("r.md")["config_sections"] == []
    res = prov.verify_report("r.md")
    assert res.problems == [] and any("config not compared" in n for n in res.notes)


# --------------------------------------------------------------------------- kernel hash
def test_kernel_hash_in_every_new_record(project, capsys):
    from dcfpb.audit.numba_cache import kernel_hash

    rec = prov.provenance_record("r", {}, [])
    assert rec["kernel_hash"] == kernel_hash() and len(rec["kernel_hash"]) == 16
    int(rec["kernel_hash"], 16)
    _stamped_nc("s.nc")
    assert prov.read_provenance("s.nc")["kernel_hash"] == kernel_hash()
    assert _cli("s.nc") == 0
    assert f"kernel hash:   {kernel_hash()}" in capsys.readouterr().out
    prov.write_text("x\n", "r.md", "w", {}, [])
    side = prov.sidecar_path("r.md")
    side.write_text(json.dumps({**json.loads(side.read_text()), "kernel_hash": "0" * 16}))
    res = prov.verify_report("r.md")
    assert res.problems == [] and any(n.startswith("kernel code differs from the current tree") for n in res.notes)
    assert _cli("--verify", "r.md") == 0
    assert "note: kernel code differs from the current tree" in capsys.readouterr().out


# --------------------------------------------------------------------------- atomic writers, more
def test_atomic_figure_and_text_writes_leave_nothing_on_failure(project):
    class Figure:
        def savefig(self, path, **kwargs):
            Path(path).write_bytes(b"\x89PNG half")
            raise OSError("no space left")

    Path("out").mkdir()
    with pytest.raises(OSError):
        prov.save_figure(Figure(), "out/f.png", "plot", {}, [])
    with pytest.raises(RuntimeError):
        with prov.atomic_target("out/r.md", "w") as fh:
            fh.write("# half a report")
            raise RuntimeError("killed")
    assert _leftovers("out") == []


def test_atomic_netcdf_writer_failure_leaves_nothing(project):
    def writer(ds, tmp):
        Path(tmp).write_bytes(b"CDF\x01half")
        raise MemoryError

    Path("out").mkdir()
    with pytest.raises(MemoryError):
        prov.write_netcdf(prov.stamp_dataset(_dataset(), "r", {}, [], action="x"), "out/s.nc", writer=writer)
    assert _leftovers("out") == []


def test_atomic_directory(project):
    with prov.atomic_directory("results/lab") as tmp:
        (tmp / "a.nc").write_text("a")
        assert not Path("results/lab").exists()
    assert _leftovers("results/lab") == ["a.nc"] and _leftovers("results") == ["lab"]
    with pytest.raises(RuntimeError):
        with prov.atomic_directory("results/lab") as tmp:
            (tmp / "b.nc").write_text("half")
            raise RuntimeError("killed")
    assert _leftovers("results/lab") == ["a.nc"] and _leftovers("results") == ["lab"]
    with prov.atomic_directory("results/lab") as tmp:  # replaces the old folder as a whole
        (tmp / "c.nc").write_text("c")
    assert _leftovers("results/lab") == ["c.nc"] and _leftovers("results") == ["lab"]


# --------------------------------------------------------------------------- code_version
def _fake_package(root: Path, files: dict[str, str]) -> Path:
    pkg = root / "dcfpb"
    for name, text in files.items():
        f = pkg / name
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(text)
    return pkg


def test_code_version_follows_imports(tmp_path, monkeypatch):
    pkg = _fake_package(
        tmp_path,
        {
            "__init__.py": "",
            "simulate.py": "from dcfpb.kernels import step\nfrom . import constants\n",
            "kernels.py": "from .friction import mu\nimport numpy\n",
            "friction.py": "from dcfpb.constants import G\n",
            "constants.py": "G = 9.81\n",
            "spectra.py": "import dcfpb.simulate\n",
            "gm/__init__.py": "from dcfpb.gm.stage import run\n",
            "gm/stage.py": "from ..constants import G\n",
            "unrelated.py": "x = 1\n",
        },
    )
    import dcfpb.audit.code_hash as pl

    monkeypatch.setattr(pl, "_package_dir", lambda: pkg)
    files, missing = module_closure("dcfpb.spectra")
    names = sorted(f.relative_to(pkg).as_posix() for f in files)
    assert names == ["__init__.py", "constants.py", "friction.py", "kernels.py", "simulate.py", "spectra.py"]
    assert missing == []
    gm_files, _ = module_closure("dcfpb.gm.stage")
    assert sorted(f.relative_to(pkg).as_posix() for f in gm_files) == [
        "__init__.py",
        "constants.py",
        "gm/__init__.py",
        "gm/stage.py",
    ]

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
    import dcfpb.audit.code_hash as pl

    monkeypatch.setattr(pl, "_package_dir", lambda: pkg)
    before = code_version("dcfpb.later")
    assert module_closure("dcfpb.later")[1] == ["dcfpb.later"]
    (pkg / "later.py").write_text("y = 1\n")
    assert code_version("dcfpb.later") != before


def test_code_version_real_package():
    v = code_version("dcfpb.audit.provenance")
    assert len(v) == 16 and v == code_version("audit.provenance")


def test_a_section_recorded_with_some_of_its_keys_is_verified_on_those_keys(configured):
    # a rule that leaves out keys it does not read (the plot lines of a section) records the keys it read
    subset = {"spectra": {"mu_n": configured["spectra"]["mu_n"]}}
    rec = prov.write_table(pd.DataFrame({"x": [1]}), "t.csv", "r", subset, INPUTS)
    assert rec["config_sections"] == ["spectra"]
    assert prov.verify("t.csv") == []
    _edit_config("Tb_s: [3, 6]", "Tb_s: [3, 5]")  # a key the rule did not read
    assert prov.verify("t.csv") == []
    _edit_config("mu_n: [0.045, 0.09]", "mu_n: [0.045, 0.12]")
    assert prov.verify("t.csv") == ["config changed: spectra.mu_n (config/config.yaml)"]
