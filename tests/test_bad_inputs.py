"""Nothing a user types destroys data, hangs, or becomes a number.

One row per hostile input: the command exits 2 with one line on stderr naming the option or
file, no traceback, and the project folder is byte for byte what it was (no file changed, none
left behind).  The commands run in-process (``dcfpb.cli.main``); only the signal tests start a
process.  Config rows check the pipeline's schema and strict reader directly (what
``snakemake -n`` runs before it builds the DAG); one row runs ``snakemake -n`` itself.
"""

from __future__ import annotations

import copy
import errno
import math
import os
import random
import signal
import socket
import stat
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from folder_state import refused, snapshot

from dcfpb.audit import provenance
from dcfpb.audit.config_errors import config_error_line, non_finite_key
from dcfpb.audit.safe_yaml import YAMLInputError
from dcfpb.audit.safe_yaml import load as strict_load
from dcfpb.bearing import bounds
from dcfpb.cli import main

REPO = Path(__file__).resolve().parents[1]
SCHEMA = REPO / "src" / "dcfpb" / "data" / "config.schema.yaml"

BOMB = "\n".join(
    ["dcfpb_law_file: 1", 'a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    + [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 9)]
    + ["name: *a8"]
)


# --------------------------------------------------------------------------- the project folder
@pytest.fixture
def project(tmp_path, monkeypatch):
    """A user's folder: an accelerogram, a PEER folder, a catalogue, a baseline, a test file, a FIFO."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.txt").write_text("".join(f"{0.1 * ((i % 7) - 3):.3f}\n" for i in range(400)))
    (tmp_path / "P").mkdir()
    (tmp_path / "P" / "metadata.csv").write_text("RSN,Earthquake Name\n1,x\n")
    (tmp_path / "catalogue.nc").write_bytes(b"CDF\x01 a catalogue the user keeps")
    (tmp_path / "baseline.yaml").write_text("model: simplified\nmu0: 0.075\n")
    (tmp_path / "alias_baseline.yaml").write_text("model: &m simplified\nmu0: 0.075\nlaw: *m\n")
    (tmp_path / "T05.nc").write_bytes(b"CDF\x01 a measured test")
    (tmp_path / "bomb.yaml").write_text(BOMB + "\n")
    (tmp_path / "adir").mkdir()
    os.mkfifo(tmp_path / "fifo")
    cfgs = {
        "m_abc.yaml": "ground_motions:\n  filters: {M_min: abc}\n",
        "m_nan.yaml": "ground_motions:\n  filters: {M_min: .nan}\n",
        "band.yaml": "ground_motions:\n  nf_magnitude_bands: {closed: left, bands: {NF65: [10, 0]}}\n",
        "dup.yaml": "ground_motions:\n  filters: {M_min: 6.5}\nground_motions:\n  filters: {M_min: 7.0}\n",
        "typo.yaml": "ground_motions:\n  filtres: {M_min: 6.5}\n",
    }
    for name, text in cfgs.items():
        (tmp_path / name).write_text(text)
    return tmp_path


# (id, argv, text the one stderr line must contain)
CASES = [
    # an output that is an input of the same command
    (
        "simulate-out-is-accel",
        ["simulate", "--accel-x", "x.txt", "--dt-input", "0.01", "--out", "x.txt"],
        "--out x.txt: is the input --accel-x x.txt",
    ),
    (
        "ingest-out-is-metadata",
        ["gm", "ingest", "--source", "peer", "--peer-dir", "P", "--out", "P/metadata.csv"],
        "--out P/metadata.csv: is the input --peer-dir",
    ),
    (
        "diagnose-report-is-baseline",
        ["diagnose", "T05.nc", "--baseline", "baseline.yaml", "--report", "baseline.yaml"],
        "--report baseline.yaml: is the input --baseline baseline.yaml",
    ),
    ("fit-out-is-test", ["fit", "T05.nc", "--out", "T05.nc"], "--out T05.nc: is the input TESTS T05.nc"),
    (
        "availability-md-is-catalogue",
        ["gm", "availability", "--catalogue", "catalogue.nc", "--md", "catalogue.nc", "--csv", "a.csv"],
        "--md catalogue.nc: is the input --catalogue catalogue.nc",
    ),
    (
        "availability-md-is-csv",
        ["gm", "availability", "--catalogue", "catalogue.nc", "--md", "r", "--csv", "r"],
        "--csv r: is also --md r",
    ),
    # an output that is no regular file (a FIFO here; /dev/null is the same check)
    ("simulate-out-fifo", ["simulate", "--record", "1063", "--out", "fifo"], "--out fifo: exists and is not a regular"),
    ("ingest-out-fifo", ["gm", "ingest", "--out", "fifo"], "--out fifo: exists and is not a regular file"),
    ("fit-out-fifo", ["fit", "T05.nc", "--out", "fifo"], "--out fifo: exists and is not a regular file"),
    (
        "diagnose-report-fifo",
        ["diagnose", "T05.nc", "--baseline", "baseline.yaml", "--report", "fifo"],
        "--report fifo: exists and is not a regular file",
    ),
    (
        "availability-md-fifo",
        ["gm", "availability", "--catalogue", "catalogue.nc", "--md", "fifo", "--csv", "a.csv"],
        "--md fifo: exists and is not a regular file",
    ),
    # output names that are no file names
    ("out-empty", ["simulate", "--record", "1063", "--out", ""], "--out: empty file name"),
    ("out-directory", ["simulate", "--record", "1063", "--out", "adir"], "--out adir: is a directory"),
    ("accel-directory", ["simulate", "--accel-x", "adir", "--dt-input", "0.01"], "--accel-x adir: is a directory"),
    # YAML that expands, repeats or is no number
    ("law-alias-bomb", ["simulate", "--record", "1063", "--law", "bomb.yaml"], "bomb.yaml: line 2: anchor &a0"),
    (
        "baseline-alias",
        ["diagnose", "T05.nc", "--baseline", "alias_baseline.yaml", "--report", "r.md"],
        "alias_baseline.yaml: line 1: anchor &m",
    ),
    # gm --config, checked like the pipeline's config
    ("gm-config-not-a-number", ["gm", "list", "--config", "m_abc.yaml"], "filters.M_min: 'abc' is not of type"),
    ("gm-config-nan", ["gm", "list", "--config", "m_nan.yaml"], "m_nan.yaml: line 2: '.nan' is not a finite number"),
    ("gm-config-empty-band", ["gm", "list", "--config", "band.yaml"], "nf_magnitude_bands.bands.NF65: [10, 0]"),
    ("gm-config-duplicate", ["gm", "list", "--config", "dup.yaml"], "line 3: key 'ground_motions' given twice"),
    ("gm-config-typo", ["gm", "list", "--config", "typo.yaml"], "unknown key 'filtres' (did you mean 'filters'?)"),
    ("gm-config-missing", ["gm", "list", "--config", "nope.yaml"], "--config nope.yaml: not found"),
    (
        "catalogue-twice",
        ["gm", "list", "--catalogue", "catalogue.nc", "--catalogue", "./catalogue.nc"],
        "--catalogue ./catalogue.nc: given twice",
    ),
    # the emulated laboratory
    ("lab-wear-negative", ["lab", "--table", "2-2", "--plant", "wear=-5", "--out", "lab"], "--plant wear=-5"),
    ("lab-record-dt", ["lab", "--table", "2-2", "--record-dt", "100", "--out", "lab"], "--record-dt 100 s: outside"),
    ("lab-mu0-zero", ["lab", "--table", "2-2", "--mu0", "0", "--out", "lab"], "--mu0 0: impossible"),
    ("lab-specimen", ["lab", "--table", "2-2", "--specimen", "phi999", "--out", "lab"], "--specimen 'phi999'"),
    ("lab-seed", ["lab", "--table", "2-2", "--seed", "-1", "--out", "lab"], "--seed -1: expected a non-negative"),
    # unit mistakes
    ("pgv-in-m-s", ["simulate", "--record", "1063", "--pgv", "0.75"], "--pgv 0.75 mm/s: outside the plausible"),
    ("pressure-in-kpa", ["simulate", "--record", "1063", "--pressure", "60000"], "--pressure 60000 MPa: outside"),
    ("tb-tiny", ["simulate", "--record", "1063", "--Tb", "0.1"], "--Tb 0.1 s: outside the plausible"),
    ("mu0-above-one", ["simulate", "--record", "1063", "--mu0", "1.5"], "--mu0 1.5: impossible"),
    ("mu-n-percent", ["simulate", "--record", "1063", "--mu-n", "5"], "--mu-n 5: impossible"),
    ("rs-in-m", ["decompose", "--record", "1063", "--pgv", "500", "--Rs", "0.001"], "--Rs 0.001 mm: outside"),
    (
        "slider-wider-than-radius",
        ["simulate", "--record", "1063", "--phi", "900", "--Rs", "800"],
        "--phi 900 mm is not smaller than the plate radius 800 mm (--Rs)",
    ),
    (
        "precise-grid-memory",
        [
            "simulate",
            "--record",
            "1063",
            "--model",
            "precise",
            "--grid-spacing",
            "0.5",
            "--component",
            "both",
            "--allow-implausible",
        ],
        "--grid-spacing 0.5 mm gives 36012001 monitor points",
    ),
]


@pytest.mark.parametrize("argv, expected", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_is_refused_before_anything_is_written(project, capsys, argv, expected):
    refused(capsys, argv, expected, project)


def test_allow_implausible_lets_a_plausibility_refusal_through(project, capsys):
    """The override reaches the next check (here the record-step check), not a crash."""
    assert main(["simulate", "--record", "1063", "--Tb", "0.1", "--dt", "1", "--allow-implausible"]) == 2
    assert "--Tb" not in capsys.readouterr().err


# --------------------------------------------------------------------------- the writers
def test_atomic_target_refuses_a_device(tmp_path):
    with pytest.raises(provenance.OutputPathError, match="not a regular file"):
        with provenance.atomic_target("/dev/null") as tmp:
            Path(tmp).write_text("x")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    with pytest.raises(provenance.OutputPathError, match="not a directory"):
        with provenance.atomic_directory("/dev/null"):
            pass


def test_a_full_disk_is_one_line_and_leaves_nothing(project, capsys, monkeypatch):
    import xarray as xr

    def full(self, path, *args, **kwargs):
        Path(path).write_bytes(b"CDF\x01 half")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", full)
    before = snapshot(project)
    rc = main(["gm", "ingest", "--out", "out/catalogue.nc"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 1 and err == ["dcfpb gm: error: no space left on out writing out/catalogue.nc"]
    assert {k: v for k, v in snapshot(project).items() if k != "out"} == before
    assert list((project / "out").iterdir()) == []


def test_concurrent_writers_of_one_output_do_not_share_a_temp_file(tmp_path):
    target = tmp_path / "table.csv"
    inside = threading.Barrier(2)
    temps, errors = [], []

    def write(text):
        try:
            with provenance.atomic_target(target, "w") as fh:
                temps.append(fh.name)
                inside.wait(timeout=10)  # both writers are inside before either finishes
                fh.write(text * 10000)
        except Exception as exc:  # noqa: BLE001 - collected for the assertion
            errors.append(exc)

    threads = [threading.Thread(target=write, args=(t,)) for t in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == [] and len(set(temps)) == 2
    assert target.read_text() in ("a" * 10000, "b" * 10000)
    assert [p.name for p in tmp_path.iterdir()] == ["table.csv"]


def test_a_killed_writers_temp_file_is_removed_by_the_next_writer(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    host = socket.gethostname().replace(".", "_")
    stale = tmp_path / f".out.nc.{host}-{dead.pid}.abc123.tmp"
    stale.write_bytes(b"half")
    alive = tmp_path / f".out.nc.{host}-{os.getppid()}.def456.tmp"  # a writer still running keeps its file
    alive.write_bytes(b"writing")
    with provenance.atomic_target(tmp_path / "out.nc", "wb") as fh:
        fh.write(b"done")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([alive.name, "out.nc"])


WRITER = textwrap.dedent(
    """
    import sys, time
    from dcfpb.audit.provenance import atomic_target
    with atomic_target(sys.argv[1], "w") as fh:
        fh.write("half")
        fh.flush()
        print("writing", flush=True)
        time.sleep(60)
    """
)


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_while_writing_removes_the_temp_file_and_exits_at_once(tmp_path, sig, code):
    target = tmp_path / "run.nc"
    target.write_text("previous run")
    proc = subprocess.Popen(
        [sys.executable, "-c", WRITER, str(target)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout.readline().strip() == "writing"
        start = time.monotonic()
        proc.send_signal(sig)
        rc = proc.wait(timeout=10)
    finally:
        proc.kill()
    assert rc == code and time.monotonic() - start < 5
    err = proc.stderr.read().strip().splitlines()
    assert len(err) == 1 and "interrupted" in err[0] and "Traceback" not in err[0]
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"] and target.read_text() == "previous run"


@pytest.mark.integration
def test_ctrl_c_during_a_simulation_exits_at_once_and_leaves_nothing(tmp_path):
    """The precise 2D run of RSN 1063 takes seconds after the kernels are ready: Ctrl-C lands inside it."""
    argv = ["simulate", "--record", "1063", "--component", "both", "--model", "precise", "--grid-spacing", "10"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "dcfpb", *argv, "--out", "run.nc"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert "kernels ready" in proc.stderr.readline()
        start = time.monotonic()
        proc.send_signal(signal.SIGINT)
        rc = proc.wait(timeout=20)
    finally:
        proc.kill()
    assert rc == 130 and time.monotonic() - start < 5
    assert proc.stderr.read().strip().splitlines() == ["dcfpb: interrupted (SIGINT)"]
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------- the pipeline config
@pytest.fixture(scope="module")
def pipeline_config():
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text(encoding="utf-8"))
    import jsonschema

    schema = yaml.safe_load(SCHEMA.read_text(encoding="utf-8"))
    jsonschema.validators.extend(jsonschema.Draft202012Validator)(schema).validate(cfg)
    return cfg


CONFIG_CASES = [
    ("model", "mu0", 0, "model.mu0: 0 is less than or equal to the minimum of 0"),
    ("model", "mu0", 5, "model.mu0: 5 is greater than or equal to the maximum of 1"),
    ("model", "bogus", 1, "config key model: unknown key 'bogus'"),
    ("model", "phi_mn", 1, "unknown key 'phi_mn' (did you mean 'phi_mm'?)"),
    ("model", "pressure_mpa", 60000, "model.pressure_mpa: 60000 is greater than the maximum of 150"),
    ("decomposition", "pgv_mm_s", [0.75], "decomposition.pgv_mm_s.0: 0.75 is less than the minimum of 10"),
    ("spectra", "Tb_s", [0.1, 100], "config key spectra.Tb_s."),
    ("spectra", "Tb_s", [0.1, 6], "config key spectra.Tb_s.0: 0.1 is less than the minimum of 1.5"),
    ("report", "titel", "x", "config key report: unknown key 'titel' (did you mean 'title'?)"),
]


@pytest.mark.parametrize("section, key, value, line", CONFIG_CASES, ids=[f"{c[0]}.{c[1]}" for c in CONFIG_CASES])
def test_a_config_with_nonsense_fails_the_schema_naming_the_key(pipeline_config, section, key, value, line):
    cfg = copy.deepcopy(pipeline_config)
    cfg.setdefault(section, {})[key] = value  # a section config.yaml leaves to the schema defaults
    assert line in (config_error_line(cfg, SCHEMA) or "")


@pytest.mark.parametrize(
    "text, message",
    [
        ("model: {T0_c: .nan}\n", "line 1: '.nan' is not a finite number"),
        ("model: {dt_s: .inf}\n", "line 1: '.inf' is not a finite number"),
        (
            "model: {mu0: 0.07}\nmodel: {mu0: 0.08}\n",
            "line 2: key 'model' given twice in one mapping (first on line 1)",
        ),
        ("model: {mu0: 0.07, mu0: 0.08}\n", "line 1: key 'mu0' given twice"),
        ("a: &x [1]\nb: *x\n", "line 1: anchor &x refused"),
        (BOMB, "line 2: anchor &a0 refused"),
    ],
)
def test_the_strict_reader_refuses_what_yaml_would_accept(tmp_path, text, message):
    (tmp_path / "c.yaml").write_text(text)
    start = time.monotonic()
    with pytest.raises(YAMLInputError, match="c.yaml: " + message.replace("(", r"\(").replace(")", r"\)")):
        strict_load(tmp_path / "c.yaml")
    assert time.monotonic() - start < 1


def test_non_finite_numbers_from_overrides_are_found():
    assert non_finite_key({"model": {"T0_c": float("nan")}}) == "model.T0_c"
    assert non_finite_key({"spectra": {"Tb_s": [3.0, float("inf")]}}) == "spectra.Tb_s.1"
    assert non_finite_key({"model": {"T0_c": 20.0}}) is None


def test_the_shipped_configs_pass_the_strict_reader():
    for f in [*(REPO / "config").glob("*.yaml"), *(REPO / "config" / "examples").glob("*.yaml")]:
        strict_load(f)


DRY_RUN_CASES = [
    ("model: {law: LAW}\nfriction: {mu0_source: calibrated}\n", "config model.law: LAW: line 2: anchor &a0 refused"),
    ("model: {mu0: 0.07}\nmodel: {mu0: 0.08}\n", "line 2: key 'model' given twice in one mapping"),
    ("diagnosis: {lab: {plant: {wear: -5}}}\n", "config diagnosis.lab.plant wear=-5: expected weak, medium, strong"),
    ("spectra: {phi_mm: 1500, Tb_s: [3, 6]}\n", "spectra.phi_mm 1500 mm is not smaller than the plate radius"),
]


def _dry_run(override) -> tuple[str, int, float]:
    """(output, exit code, seconds) of a dry run of the test config with ``override`` on top."""
    start = time.monotonic()
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--configfile", "config/test.yaml", str(override)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    return proc.stdout + proc.stderr, proc.returncode, time.monotonic() - start


@pytest.mark.integration
@pytest.mark.parametrize("text, line", DRY_RUN_CASES, ids=["law-alias-bomb", "duplicate-key", "plant", "geometry"])
def test_snakemake_dry_run_stops_with_one_line(tmp_path, text, line):
    """What the schema cannot say is checked before the DAG is built (the alias bomb took 62 s and 3.3 GB)."""
    law = tmp_path / "bomb.yaml"
    law.write_text(BOMB + "\n")
    over = tmp_path / "o.yaml"
    over.write_text(text.replace("LAW", str(law)))
    out, rc, seconds = _dry_run(over)
    assert rc != 0 and seconds < 30
    assert any(line.replace("LAW", str(law)) in row for row in out.splitlines()), out


@pytest.mark.integration
def test_a_peer_folder_that_links_to_itself_does_not_hang_the_dag(tmp_path):
    """The PEER folder is walked without following links to folders: two links to itself made the walk
    exponential (the DAG was never built), and the walk ran even when peer was not a source."""
    peer = tmp_path / "peer"
    peer.mkdir()
    (peer / "l1").symlink_to(peer)
    (peer / "l2").symlink_to(peer)
    for sources in ("[fema_p695]", "[fema_p695, peer]"):
        over = tmp_path / "o.yaml"
        over.write_text(f"ground_motions: {{peer_dir: {peer}, sources: {sources}}}\n")
        out, _, seconds = _dry_run(over)
        assert seconds < 60 and "Traceback" not in out, sources


# --------------------------------------------------------------------------- bounds against the schema
SCHEMA_BOUNDS = {
    "mu": "mu0",
    "slider_mm": "phi_mm",
    "radius_mm": "Rs_mm",
    "period_s": "Tb_s",
    "pressure_mpa": "pressure_mpa",
    "pgv_mm_s": "pgv_mm_s",
    "step_s": "dt_s",
    "grid_spacing_mm": "grid_spacing_mm",
    "initial_temperature_c": "T0_c",
}


@pytest.mark.parametrize("name, quantity", SCHEMA_BOUNDS.items())
def test_schema_limits_are_the_bounds_table(name, quantity):
    d = yaml.safe_load(SCHEMA.read_text(encoding="utf-8"))["$defs"][name]
    b = bounds.BOUNDS[quantity]
    lo = d.get("minimum", d.get("exclusiveMinimum"))
    hi = d.get("maximum", d.get("exclusiveMaximum"))
    assert (lo, hi) in (b.hard, b.plausible), (name, lo, hi, b)
    if (lo, hi) == b.hard:  # hard limits are themselves impossible values
        assert "exclusiveMinimum" in d and "exclusiveMaximum" in d


def test_every_bound_names_a_mistake_and_contains_the_thesis_values():
    thesis = {"phi_mm": 100, "Rs_mm": 4500, "Tb_s": 6, "mu0": 0.319, "mu_n": 0.045, "pressure_mpa": 60, "T0_c": 20,
              "pgv_mm_s": 750, "pga_g": 1.0, "dt_s": 0.0025, "grid_spacing_mm": 25}  # fmt: skip
    # a measured test (Table 2-2 T05 on phi200: 60 MPa, 200 mm at 400 mm/s, 4 cycles of 3.14 s) and a record's metadata
    thesis.update(test_velocity_mm_s=400, test_step_s=0.01, test_duration_s=12.6, test_travel_mm=200,
                  test_load_kN=1885, test_pressure_mpa=60, magnitude=6.9, vs30_m_s=760, distance_km=10,
                  scale_factor=1.0)  # fmt: skip
    for q, b in bounds.BOUNDS.items():
        assert b.hard[0] <= b.plausible[0] < b.plausible[1] <= b.hard[1] and b.high, q
        bounds.check(q, q, thesis[q])


# --------------------------------------------------------------------------- every bounded option
# (command line without the option, option, quantity of dcfpb.bearing.bounds): each option is tried at its
# hard limit, below and above its plausible range, as NaN and as infinity.
BOUNDED_OPTIONS = [
    *[
        (["simulate", "--record", "1063"], flag, q)
        for flag, q in (
            ("--phi", "phi_mm"),
            ("--Rs", "Rs_mm"),
            ("--Tb", "Tb_s"),
            ("--pressure", "pressure_mpa"),
            ("--T0", "T0_c"),
            ("--grid-spacing", "grid_spacing_mm"),
            ("--mu0", "mu0"),
            ("--mu-n", "mu_n"),
            ("--pgv", "pgv_mm_s"),
        )
    ],
    *[
        (
            ["decompose", "--record", "1063", "--pgv", "500"] if flag != "--pgv" else ["decompose", "--record", "1063"],
            flag,
            q,
        )
        for flag, q in (
            ("--pgv", "pgv_mm_s"),
            ("--phi", "phi_mm"),
            ("--Rs", "Rs_mm"),
            ("--mu-n", "mu_n"),
            ("--mu0", "mu0"),
        )
    ],
    (["calibrate", "--phi", "100"], "--mu-n", "mu_n"),
    (["calibrate", "--phi", "100"], "--mu0", "mu0"),
    (["calibrate", "--mu-n", "0.03"], "--phi", "phi_mm"),
    (["fit", "T05.nc", "--out", "law.yaml"], "--phi", "phi_mm"),
    (["fit", "T05.nc", "--out", "law.yaml"], "--Rs", "Rs_mm"),
    *[
        (["lab", "--table", "2-2", "--out", "lab"], flag, q)
        for flag, q in (("--record-dt", "dt_s"), ("--mu0", "mu0"), ("--phi", "phi_mm"))
    ],
]


def _bound_values(quantity: str) -> list[tuple[str, str, str]]:
    """(case name, value, text the refusal must contain) for one quantity."""
    from dcfpb.bearing.bounds import BOUNDS

    b = BOUNDS[quantity]
    lo, hi = b.hard
    plo, phi = b.plausible
    below = plo / 2 if plo > 0 else plo - 10
    above = phi * 2 if phi * 2 < hi else (phi + hi) / 2  # between the plausible range and the hard limit
    out = [
        ("hard-limit", f"{lo:g}", ""),
        ("implausibly-low", f"{below:g}", "--allow-implausible"),  # the refusal says how to override it
        ("implausibly-high", f"{above:g}", "--allow-implausible"),
        ("nan", "nan", ""),
        ("inf", "inf", ""),
    ]
    if math.isfinite(hi):
        out.append(("hard-upper-limit", f"{hi:g}", ""))
    return out


BOUND_CASES = [
    (f"{base[0]}{flag}-{name}", [*base, flag, value], f"{flag} ", must)
    for base, flag, q in BOUNDED_OPTIONS
    for name, value, must in _bound_values(q)
]


@pytest.mark.parametrize("argv, flag, must", [c[1:] for c in BOUND_CASES], ids=[c[0] for c in BOUND_CASES])
def test_every_bounded_option_refuses_impossible_implausible_and_non_finite_values(project, capsys, argv, flag, must):
    before = snapshot(project)
    rc = main(argv)
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1 and flag in lines[0] and must in lines[0], err
    assert "Traceback" not in err and out == ""
    assert snapshot(project) == before


# --------------------------------------------------------------------------- fuzzed record files
def _mutations(text: str, seed: int) -> str:
    """A shipped AT2 file damaged as files get damaged: bytes replaced, lines cut, doubled or dropped."""
    rng = random.Random(seed)
    lines = text.splitlines(keepends=True)
    for _ in range(rng.randint(1, 4)):
        k = rng.randrange(len(lines))
        op = rng.choice(("byte", "cut", "dup", "drop", "swap"))
        if op == "byte" and lines[k]:
            i = rng.randrange(len(lines[k]))
            lines[k] = lines[k][:i] + rng.choice("x,.-e+ \t\x00NaNinf9") + lines[k][i + 1 :]
        elif op == "cut":
            lines[k] = lines[k][: rng.randrange(len(lines[k]) + 1)]
        elif op == "dup":
            lines.insert(k, lines[k])
        elif op == "drop" and len(lines) > 1:
            del lines[k]
        elif op == "swap" and len(lines) > 1:
            j = rng.randrange(len(lines))
            lines[k], lines[j] = lines[j], lines[k]
    return "".join(lines)


@pytest.mark.parametrize("seed", range(40))
def test_a_damaged_record_file_is_read_or_refused_with_its_name_never_a_traceback(seed):
    """Whatever the damage, the AT2 reader returns finite values of the stated count or an AT2FormatError."""
    from dcfpb.ground_motions.at2 import AT2FormatError, parse_at2

    src = sorted((REPO / "data/raw/nga_west2").glob("*.AT2"))[seed % 7]
    text = _mutations(src.read_text(encoding="latin-1"), seed)
    try:
        rec = parse_at2(text, name=src.name)
    except AT2FormatError as exc:
        assert str(exc).startswith(src.name) and "\n" not in str(exc)
    else:
        assert rec.acc_g.ndim == 1 and rec.acc_g.size > 0 and np.isfinite(rec.acc_g).all() and rec.dt_s > 0


# --------------------------------------------------------------------------- implausible measured tests
def _sliding_test(n: int = 400) -> dict:
    """A plausible 1D sine test: 100 mm, 0.25 Hz, mu 0.06 under 1000 kN, Rs 2000 mm (CSV columns)."""
    t = np.arange(n) * 0.02
    ux = 100.0 * np.sin(2 * np.pi * 0.25 * t)
    v = np.gradient(ux, t)
    Fx = 1000.0 * (0.06 * np.tanh(v / 5.0) + ux / 2000.0)
    return {"time": t, "ux": ux, "uy": 0.0 * t, "Fx": Fx, "Fy": 0.0 * t, "N": 1000.0 + 0.0 * t}


MEASURED_CASES = [
    ("forces-in-N", {"Fx": 1000.0}, {}, "are the forces in N labelled kN?"),
    ("load-in-N", {"N": 1000.0}, {}, "is 'N' in N labelled kN?"),
    ("no-motion", {"ux": 0.0}, {}, "no imposed motion"),
    ("displacement-in-m", {"ux": 0.001}, {}, "is the displacement in m?"),
    ("T0-below-absolute-zero", {}, {"T0_C": -300}, "attribute 'T0_C'=-300"),
    ("T0-in-kelvin", {}, {"T0_C": 293.15}, "a temperature in K"),
    ("slider-true", {}, {"slider_diameter_mm": True}, "expected a number, not true/false"),
    ("units-a-string", {}, {"units": "kN"}, "'units' is 'kN'; expected an object"),
    ("units-a-number", {}, {"units": 5}, "'units' is 5; expected an object"),
    ("units-a-list", {}, {"units": ["kN"]}, "'units' is ['kN']; expected an object"),
    ("units-not-text", {}, {"units": {"Fx": 5}}, "expected an object of variable name to unit text"),
]


@pytest.mark.parametrize("command", ["diagnose", "fit"])
@pytest.mark.parametrize("scale, meta, expected", [c[1:] for c in MEASURED_CASES], ids=[c[0] for c in MEASURED_CASES])
def test_an_implausible_measured_test_is_refused_before_any_fit(project, capsys, command, scale, meta, expected):
    import json

    import pandas as pd

    cols = _sliding_test()
    for name, factor in scale.items():
        cols[name] = cols[name] * factor
    pd.DataFrame(cols).to_csv(project / "T01.csv", index=False)
    (project / "T01.json").write_text(json.dumps({"test_id": "T01", "T0_C": 20.0, **meta}))
    argv = {"diagnose": ["diagnose", "T01.csv", "--baseline", "baseline.yaml"], "fit": ["fit", "T01.csv"]}[command]
    before = snapshot(project)
    rc = main([*argv, "--out" if command == "fit" else "--report", "out.file"])
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1 and "T01." in lines[0] and expected in lines[0], err
    assert "Traceback" not in err
    assert snapshot(project) == before


def test_a_latin1_sidecar_is_refused_naming_it(project, capsys):
    import pandas as pd

    pd.DataFrame(_sliding_test()).to_csv(project / "T01.csv", index=False)
    (project / "T01.json").write_bytes('{"test_id": "T01", "specimen": "Sp\xe9c"}'.encode("latin-1"))
    assert main(["fit", "T01.csv", "--out", "law.yaml"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "T01.json: not UTF-8 text" in err[0]


def test_the_plausible_test_itself_is_read():
    """The rows above differ from a test the reader accepts by their one defect only."""
    import json
    import tempfile

    import pandas as pd

    from dcfpb.testing_format.measured import load_tests

    with tempfile.TemporaryDirectory() as d:
        pd.DataFrame(_sliding_test()).to_csv(Path(d) / "T01.csv", index=False)
        (Path(d) / "T01.json").write_text(json.dumps({"test_id": "T01", "T0_C": 20.0}))
        (t,) = load_tests([Path(d) / "T01.csv"])
        assert t.test_id == "T01" and np.max(np.abs(t.ux_mm)) == pytest.approx(100.0, rel=1e-3)


# --------------------------------------------------------------------------- memory budget before allocation
def test_a_record_pair_that_would_not_fit_in_memory_is_refused_before_it_is_resampled(tmp_path, capsys):
    """DT 0.01 s beside 1e-9 s: interpolating the pair onto the finer step would take ~30 GiB."""
    peer = _peer_folder(tmp_path, METADATA.encode("utf-8"))
    b = peer / "SYNTH990001_B.AT2"
    b.write_text(b.read_text().replace("DT= 0.0100 SEC", "DT= 1.0E-09 SEC"))
    rc = main(["gm", "ingest", "--source", "peer", "--peer-dir", str(peer), "--out", str(tmp_path / "c.nc")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1, err
    assert "metadata.csv:2" in err[0] and "RSN 990001" in err[0] and "time steps" in err[0] and "GiB" in err[0]
    assert not (tmp_path / "c.nc").exists()


def test_a_baseline_step_that_would_not_fit_in_memory_is_refused_before_the_prediction(project, capsys):
    """A 600 s test subdivided to dt_max_s 1e-5 s (plausible) needs 6e7 steps a series: refused by name."""
    import json

    import pandas as pd

    for name in ("T01", "T02"):
        pd.DataFrame(_sliding_test(30_000)).to_csv(project / f"{name}.csv", index=False)
        (project / f"{name}.json").write_text(json.dumps({"test_id": name, "T0_C": 20.0, "slider_diameter_mm": 400.0}))
    (project / "fine.yaml").write_text("model: simplified\nmu0: 0.075\nRs: 2000\ndt_max_s: 1.0e-5\n")
    rc = main(["diagnose", "T01.csv", "T02.csv", "--baseline", "fine.yaml", "--report", "r.md"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "time steps" in err[0] and "T01" in err[0], err
    assert not (project / "r.md").exists()


# --------------------------------------------------------------------------- encodings of a user's metadata.csv
def _peer_folder(tmp_path: Path, metadata: bytes) -> Path:
    import shutil

    data = Path(__file__).parent / "data"
    peer = tmp_path / "peer"
    peer.mkdir()
    for f in ("SYNTH990001_A.AT2", "SYNTH990001_B.AT2"):
        shutil.copy(data / f, peer)
    (peer / "metadata.csv").write_bytes(metadata)
    return peer


METADATA = (Path(__file__).parent / "data" / "synthetic_metadata.csv").read_text(encoding="utf-8")


@pytest.mark.parametrize(
    "name, data",
    [
        ("utf-8", METADATA.replace("SYNTHETIC station", "Station Montréal").encode("utf-8")),
        ("utf-8 with BOM", b"\xef\xbb\xbf" + METADATA.encode("utf-8")),
        ("utf-16", METADATA.replace("SYNTHETIC station", "Station Montréal").encode("utf-16")),
    ],
)
def test_a_metadata_csv_in_utf8_or_utf16_is_read(tmp_path, capsys, name, data):
    peer = _peer_folder(tmp_path, data)
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(peer), "--out", str(tmp_path / "c.nc")]) == 0


@pytest.mark.parametrize(
    "name, data, expected",
    [
        (
            "latin-1",
            METADATA.replace("SYNTHETIC station", "Station Montréal").encode("latin-1"),
            "metadata.csv: not UTF-8 text (byte 0xe9",
        ),
        ("an extra cell", METADATA.replace("SYNTHETIC station\n", "SYNTHETIC station,x\n").encode(), "11 cells"),
    ],
)
def test_a_metadata_csv_in_another_encoding_or_shape_is_one_line_exit_2(tmp_path, capsys, name, data, expected):
    peer = _peer_folder(tmp_path, data)
    rc = main(["gm", "ingest", "--source", "peer", "--peer-dir", str(peer), "--out", str(tmp_path / "c.nc")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and expected in err[0] and "Traceback" not in err[0], err
    assert not (tmp_path / "c.nc").exists()
