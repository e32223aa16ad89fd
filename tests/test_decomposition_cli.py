"""`dcfpb decompose`: JSON on stdout, one-line errors with exit code 2."""

import json
import subprocess
import sys

import pytest

KEYS = ("d1D_mm", "dVxy_mm", "dTxy_mm", "d2D_mm", "etaV", "etaT", "eta0C", "bT", "bv", "bmu")


def run(*args):
    """``python -m dcfpb decompose ARGS`` in a fresh interpreter, as a user calls it."""
    p = subprocess.run([sys.executable, "-m", "dcfpb", "decompose", *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def run_here(capsys, *args):
    """The same command through ``dcfpb.cli.main`` in this interpreter: for refusals, which happen
    before any run (the entry point itself is checked by the fresh-interpreter tests)."""
    from dcfpb.cli import main

    capsys.readouterr()
    try:
        rc = main(["decompose", *args])
    except SystemExit as exc:  # argparse's own refusals
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.integration
def test_json_output_of_one_record():
    rc, out, _ = run("--record", "723", "--pgv", "500", "--json")  # 22 s near-field pulse record
    assert rc == 0
    res = json.loads(out)
    for k in KEYS:
        assert k in res
    assert res["etaV"] == pytest.approx(res["dVxy_mm"] / res["d1D_mm"])
    assert res["etaT"] * res["eta0C"] == pytest.approx(res["d2D_mm"] / res["d1D_mm"])
    assert res["pgv_mm_s"] == 500.0 and res["Rs_mm"] == 4500.0
    assert res["mu0"] == 0.075 and res["mu0_source"] == "default"


@pytest.mark.integration
def test_mu_n_of_spec_m_gives_the_thesis_mu0():
    """Section 2.4.4: mu_n 0.043 <-> mu0 0.075 for the phi400 slider; the same runs as --mu0 0.075."""
    rc, out, _ = run("--record", "723", "--pgv", "500", "--mu-n", "0.043", "--json")
    res = json.loads(out)
    assert rc == 0 and (res["mu0"], res["mu0_source"], res["mu0_basis"]) == (0.075, "thesis", "published")
    _, ref, _ = run("--record", "723", "--pgv", "500", "--mu0", "0.075", "--json")
    assert res["d2D_mm"] == json.loads(ref)["d2D_mm"]


@pytest.mark.parametrize(
    "args, text",
    [
        (("--record", "1106", "--pgv", "500"), "unknown RSN 1106"),
        (("--record", "723", "--pgv", "0"), "--pgv must be a positive number"),
        (("--record", "723", "--pgv", "500", "--mu0", "-0.1"), "--mu0 must be a positive number"),
        (("--record", "723", "--pgv", "500", "--mu0", "0"), "--mu0 must be a positive number, got 0"),
        (
            ("--record", "723", "--pgv", "1e9"),
            "--pgv 1e+09 mm/s is above 5000 mm/s (recorded ground motions stay below about 3000 mm/s)",
        ),
        (
            ("--record", "723", "--pgv", "500", "--dt", "50"),
            "--dt 50 s gives 1 analysis step(s) over the 22.3 s of --record 723; expected at least 10",
        ),
        (
            ("--record", "723", "--pgv", "500", "--dt", "0.05"),
            "--dt 0.05 s is coarser than the 0.01 s step of --record 723",
        ),
        (("--record", "723", "--pgv", "500", "--mu0-source", "thesis"), "--mu0-source applies to --mu-n only"),
        (("--record", "723", "--pgv", "500", "--mu-n", "0.04", "--phi", "250"), "no published mu0 for a phi 250 mm"),
    ],
)
def test_bad_input_is_one_line_with_exit_code_2(capsys, args, text):
    rc, out, err = run_here(capsys, *args)
    assert rc == 2 and out == ""
    assert text in err and len(err.strip().splitlines()) == 1
    assert "four runs" not in err  # refused before any analysis


@pytest.mark.integration
def test_help_names_the_plausibility_override():
    p = subprocess.run([sys.executable, "-m", "dcfpb", "decompose", "--help"], capture_output=True, text=True)
    assert "--allow-implausible" in p.stdout and "5000 mm/s" in p.stdout
