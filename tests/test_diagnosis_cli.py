"""`dcfpb lab` and `dcfpb diagnose` end to end (small EMULATED case), JSON on stdout, one-line errors."""
import json

import pytest

from dcfpb.cli import main


@pytest.fixture(scope="module")
def lab_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("lab")
    rc = main(["lab", "--table", "2-2", "--specimen", "phi300", "--tests", "T05,T09", "--plant",
               "static_friction=strong", "--out", str(out), "--seed", "3"])
    assert rc == 0
    return out


def test_lab_writes_emulated_files_and_truth(lab_dir, capsys):
    truth = json.loads((lab_dir / "truth.json").read_text())
    assert truth["emulated"] and truth["planted"] == {"static_friction": "strong"}
    assert sorted(truth["files"]) == ["phi300_2-2_T05.nc", "phi300_2-2_T09.nc"]


def test_diagnose_json_has_the_fixed_keys(lab_dir, tmp_path, capsys):
    base = tmp_path / "base.yaml"
    base.write_text("model: simplified\nmu0: 0.075\n")
    capsys.readouterr()
    rc = main(["diagnose", str(lab_dir), "--baseline", str(base), "--json", "--no-pairs",
               "--candidates", "static_friction,wear", "--report", str(tmp_path / "r.md")])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    assert list(out)[:5] == ["gap_before", "regimes", "ranking", "top_effect", "report"]
    assert out["top_effect"] == "static_friction" and out["emulated"]
    assert {"effect", "params", "gap_after", "shrink_heldout"} <= set(out["ranking"][0])
    assert all({"name", "share"} <= set(r) for r in out["regimes"])
    text = (tmp_path / "r.md").read_text()
    assert text.startswith("# Sim-to-real gap diagnosis - EMULATED data")
    assert (tmp_path / "r_residual.png").is_file() and (tmp_path / "r_ranking.png").is_file()


@pytest.mark.parametrize("args, message", [
    (["diagnose", "nowhere.nc", "--baseline", "b.yaml"], "no such file"),
    (["lab", "--table", "2-2", "--plant", "friction=strong", "--out", "x"], "unknown effect"),
    (["lab", "--table", "2-2", "--specimen", "big", "--out", "x"], "expected phi200"),
    (["lab", "--table", "2-2", "--rig", "colour=3", "--out", "x"], "expected FIELD=VALUE"),
])
def test_bad_input_is_one_line_exit_2(args, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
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
