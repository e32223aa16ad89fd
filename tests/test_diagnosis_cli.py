"""`dcfpb lab` and `dcfpb diagnose` end to end (small EMULATED case), JSON on stdout, one-line errors."""

import json

import pytest

from dcfpb.cli import main


@pytest.fixture(scope="module")
def lab_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("lab")
    rc = main(
        [
            "lab",
            "--table",
            "2-2",
            "--specimen",
            "phi300",
            "--tests",
            "T05,T09",
            "--plant",
            "static_friction=strong",
            "--out",
            str(out),
            "--seed",
            "3",
        ]
    )
    assert rc == 0
    return out


def test_lab_writes_emulated_files_and_truth(lab_dir, capsys):
    truth = json.loads((lab_dir / "truth.json").read_text())
    assert truth["emulated"] and truth["planted"] == {"static_friction": "strong"}
    assert sorted(truth["files"]) == ["phi300_2-2_T05.nc", "phi300_2-2_T09.nc"]


@pytest.mark.integration
def test_diagnose_json_has_the_fixed_keys(lab_dir, tmp_path, capsys):
    base = tmp_path / "base.yaml"
    base.write_text("model: simplified\nmu0: 0.075\n")
    capsys.readouterr()
    rc = main(
        [
            "diagnose",
            str(lab_dir),
            "--baseline",
            str(base),
            "--json",
            "--no-pairs",
            "--candidates",
            "static_friction,wear",
            "--report",
            str(tmp_path / "r.md"),
        ]
    )
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    assert list(out)[:7] == ["gap_before", "regimes", "ranking", "top_effect", "report", "unexplained", "verdict"]
    assert out["top_effect"] == "static_friction" and out["emulated"] and out["verdict"] == "cause"
    assert out["unexplained"] == []  # a catalogue effect explains the planted gap
    assert out["axes"] and all({"axis", "share_of_gap", "p", "significant", "shape"} <= set(a) for a in out["axes"])
    assert {"effect", "params", "gap_after", "shrink_heldout"} <= set(out["ranking"][0])
    assert all({"name", "share"} <= set(r) for r in out["regimes"])
    text = (tmp_path / "r.md").read_text()
    assert text.startswith("# Sim-to-real gap diagnosis - EMULATED data\n\n**Verdict: cause.** `static_friction`")
    assert {"shape", "shapes_tried", "shrink_interval"} <= set(out["ranking"][0])
    assert (tmp_path / "r_residual.png").is_file() and (tmp_path / "r_ranking.png").is_file()
    assert (tmp_path / "r_axes.png").is_file() and "### Along every axis" in text


@pytest.mark.parametrize(
    "args, message",
    [
        (["diagnose", "nowhere.nc", "--baseline", "b.yaml"], "no such file"),
        (["lab", "--table", "2-2", "--plant", "friction=strong", "--out", "x"], "unknown effect"),
        (["lab", "--table", "2-2", "--specimen", "big", "--out", "x"], "expected phi200"),
        (["lab", "--table", "2-2", "--rig", "colour=3", "--out", "x"], "expected FIELD=VALUE"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "b.yaml").write_text("model: simplified\nmu0: 0.075\n")  # the baseline is read first
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]


def test_diagnose_holdout_order_needs_order_and_baseline_errors(lab_dir, tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("mu0: 0.075\neffects: {friction: true}\n")
    assert main(["diagnose", str(lab_dir), "--baseline", str(bad)]) == 2
    assert "unknown effect" in capsys.readouterr().err
    good = tmp_path / "good.yaml"
    good.write_text("mu0: 0.075\n")
    assert main(["diagnose", str(lab_dir), "--baseline", str(good), "--holdout", "sideways"]) == 2
    assert "unknown hold-out rule" in capsys.readouterr().err


def _one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_lab_out_that_is_a_file_is_refused_before_the_run(tmp_path, capsys):
    blocker = tmp_path / "blocker"
    blocker.write_text("keep")
    assert main(["lab", "--table", "2-2", "--specimen", "phi300", "--tests", "T05", "--out", str(blocker)]) == 2
    assert _one_error_line(capsys) == (
        f"dcfpb lab: error: --out {blocker}: exists and is not a directory; expected an output directory"
    )
    assert blocker.read_text() == "keep" and [p.name for p in tmp_path.iterdir()] == ["blocker"]


def test_lab_runs_outside_the_repository(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["lab", "--table", "2-2", "--specimen", "phi300", "--tests", "T05", "--out", "lab"]) == 0
    assert sorted(p.name for p in (tmp_path / "lab").iterdir()) == ["phi300_2-2_T05.nc", "truth.json"]


@pytest.mark.parametrize(
    "report, message",
    [
        ("blocker/r.md", "--report {tmp}/blocker/r.md: {tmp}/blocker is a file, not a directory"),
        ("folder", "--report {tmp}/folder: is a directory; expected the name of a file to write"),
    ],
)
def test_diagnose_report_path_checked_before_the_run(lab_dir, tmp_path, capsys, report, message):
    (tmp_path / "blocker").write_text("")
    (tmp_path / "folder").mkdir()
    base = tmp_path / "base.yaml"
    base.write_text("mu0: 0.075\n")
    capsys.readouterr()
    assert main(["diagnose", str(lab_dir), "--baseline", str(base), "--report", str(tmp_path / report)]) == 2
    assert _one_error_line(capsys) == "dcfpb diagnose: error: " + message.format(tmp=tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["base.yaml", "blocker", "folder"]
    assert list((tmp_path / "folder").iterdir()) == []


def test_diagnose_file_that_is_not_netcdf_is_one_line(tmp_path, capsys):
    junk = tmp_path / "junk.nc"
    junk.write_text("not netcdf")
    (tmp_path / "base.yaml").write_text("mu0: 0.075\n")
    assert (
        main(["diagnose", str(junk), "--baseline", str(tmp_path / "base.yaml"), "--report", str(tmp_path / "r.md")])
        == 2
    )
    assert _one_error_line(capsys) == (
        f"dcfpb diagnose: error: {junk}: cannot be read as netCDF (NetCDF: Unknown "
        "file format); expected a test file in the measured-test format"
    )
    assert not (tmp_path / "r.md").exists()


@pytest.mark.parametrize(
    "cell, message",
    [
        ("abc", "variable 'Fx': line 7: 'abc' is not a number; expected measured horizontal force x in kN"),
        ("nan", "variable 'Fx': line 7 is not finite (nan)"),
    ],
)
def test_diagnose_csv_errors_name_the_line_counted_from_1(tmp_path, capsys, cell, message):
    rows = ["time,ux,uy,Fx,Fy,N", ""] + [f"{0.01 * k:.2f},{k},0,{2 * k},0,1000" for k in range(20)]
    rows[6] = f"0.04,4,0,{cell},0,1000"  # 5th data row, on line 7 of the file (line 2 is blank)
    (tmp_path / "t.csv").write_text("\n".join(rows) + "\n")
    (tmp_path / "t.json").write_text(json.dumps({"test_id": "A"}))
    (tmp_path / "base.yaml").write_text("mu0: 0.075\n")
    assert (
        main(
            [
                "diagnose",
                str(tmp_path / "t.csv"),
                "--baseline",
                str(tmp_path / "base.yaml"),
                "--report",
                str(tmp_path / "r.md"),
            ]
        )
        == 2
    )
    assert _one_error_line(capsys) == f"dcfpb diagnose: error: {tmp_path / 't.csv'}: {message}"
    assert not (tmp_path / "r.md").exists()
