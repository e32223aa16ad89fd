"""Bad records and bad bearing tests are refused by name, before any work, and never hang a reader.

One row per defect the readers had (each failed before its fix): a FIFO among the measured tests, a law
file or a record (the read blocked forever; the netCDF one even ignored SIGTERM) is refused as "not a
regular file"; a measured test in the wrong unit (time in ms or minutes, mm labelled m, forces in N,
forces of 1e300) is refused naming the unit mistake through ``dcfpb.bearing.bounds``; so is a record's
metadata (M, Vs30, distances, PEER's scale factor) outside its plausible range, naming the line and the
column; overlapping class bands are refused naming both; a ``_SearchResults.csv`` or a YAML file too
large for what it is is refused before it is read or inflated; AT2 (and CSV) line numbers count LF line
ends only; a record pair that would not fit in memory names its files.  Beside them, the thesis's own
tests (Tables 2-2, 2-3, 3-1/3-2: 30-90 MPa, 14.6-800 mm/s, +-10..440 mm) still read: the ranges are
wide enough for every real test.  All inputs are small and built here; no test runs a fit.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import shutil
import threading
import time
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from dcfpb.audit.safe_yaml import YAMLInputError
from dcfpb.audit.safe_yaml import load as strict_load
from dcfpb.bearing.law_file import LawFileError, read_law_file
from dcfpb.cli import main
from dcfpb.ground_motions.at2 import AT2FormatError, format_at2, parse_at2, read_at2
from dcfpb.ground_motions.config import DEFAULT_CONFIG, band_problem, merge_config
from dcfpb.ground_motions.errors import GroundMotionInputError
from dcfpb.ground_motions.peer import load_peer_pairs, normalise_mechanism, read_metadata_csv
from dcfpb.ground_motions.peer_download import find_downloads
from dcfpb.testing_format.baseline import BaselineError, load_baseline
from dcfpb.testing_format.measured import MeasuredTest, MeasuredTestError, load_tests, write_test

REPO = Path(__file__).resolve().parents[1]
DATA = Path(__file__).parent / "data"
NGA = REPO / "data" / "raw" / "nga_west2"
TABLES = REPO / "src" / "dcfpb" / "data" / "thesis"
MECHANISMS = DEFAULT_CONFIG["mechanism_classes"]
KNOWN = {normalise_mechanism(k) for k in MECHANISMS}
LAW = (
    "dcfpb_law_file: 1\nname: t\nmu0: 0.075\npressure: {form: unity, coeffs: []}\n"
    "velocity: {form: unity, coeffs: []}\ntemperature: {form: unity, coeffs: []}\n"
)


# --------------------------------------------------------------------------- helpers
@contextlib.contextmanager
def unblocked(fifo: Path):
    """Open the write end of ``fifo`` again and again while the block runs: a reader that (wrongly) opens
    it sees end-of-file and fails the test instead of blocking it forever.  A fixed reader never opens it."""
    stop = threading.Event()

    def rescue():
        while not stop.is_set():
            try:
                fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
            except OSError:  # ENXIO: no reader waits
                stop.wait(0.05)
                continue
            os.close(fd)
            stop.wait(0.05)

    thread = threading.Thread(target=rescue, daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()


def sliding_test(n: int = 400, dt: float = 0.02, amplitude: float = 100.0, hz: float = 0.25) -> dict:
    """CSV columns of a plausible 1D sine test: mu 0.06 under 1000 kN, Rs 2000 mm (157 mm/s peak by default)."""
    t = np.arange(n) * dt
    ux = amplitude * np.sin(2 * np.pi * hz * t)
    v = np.gradient(ux, t)
    Fx = 1000.0 * (0.06 * np.tanh(v / 5.0) + ux / 2000.0)
    return {"time": t, "ux": ux, "uy": 0.0 * t, "Fx": Fx, "Fy": 0.0 * t, "N": 1000.0 + 0.0 * t}


def write_csv_test(folder: Path, cols: dict, meta: dict, name: str = "T01") -> Path:
    path = folder / f"{name}.csv"
    pd.DataFrame(cols).to_csv(path, index=False)
    (folder / f"{name}.json").write_text(json.dumps({"test_id": name, "T0_C": 20.0, **meta}))
    return path


def one_line(exc: pytest.ExceptionInfo) -> str:
    message = str(exc.value)
    assert len(message.splitlines()) == 1, message
    return message


# --------------------------------------------------------------------------- (1) FIFOs are never opened
@pytest.mark.parametrize("name", ["T03.csv", "T03.nc"])
def test_a_fifo_in_a_folder_of_measured_tests_is_refused_by_name(tmp_path, name):
    write_csv_test(tmp_path, sliding_test(), {}, "T01")
    (tmp_path / "T03.json").write_text(json.dumps({"test_id": "T03"}))
    os.mkfifo(tmp_path / name)
    start = time.monotonic()
    with unblocked(tmp_path / name), pytest.raises(MeasuredTestError) as exc:
        load_tests([tmp_path])
    assert f"{name}: not a regular file (a FIFO)" in one_line(exc)
    assert time.monotonic() - start < 2.0


def test_a_fifo_sidecar_is_refused_by_name(tmp_path):
    pd.DataFrame(sliding_test()).to_csv(tmp_path / "T01.csv", index=False)
    os.mkfifo(tmp_path / "T01.json")
    with unblocked(tmp_path / "T01.json"), pytest.raises(MeasuredTestError) as exc:
        load_tests([tmp_path / "T01.csv"])
    assert "T01.json: not a regular file" in one_line(exc)


def test_a_fifo_named_on_the_command_line_is_not_a_regular_file_not_a_missing_one(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    os.mkfifo("f.nc")
    with unblocked(tmp_path / "f.nc"):
        rc = main(["fit", "f.nc", "--out", "law.yaml"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1, err
    assert "f.nc: not a regular file" in err[0] and "no such file" not in err[0]
    assert not (tmp_path / "law.yaml").exists()


@pytest.mark.parametrize(
    "read, error",
    [(read_law_file, LawFileError), (strict_load, YAMLInputError), (read_at2, AT2FormatError)],
    ids=["law-file", "strict-yaml", "at2"],
)
def test_a_fifo_given_as_a_law_file_yaml_or_record_is_refused_by_name(tmp_path, read, error):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    with unblocked(fifo), pytest.raises(error) as exc:
        read(fifo)
    assert "pipe.yaml: not a regular file" in one_line(exc)


# --------------------------------------------------------------------------- (2) measured tests in another unit
def _scaled(**factors):
    def make():
        cols = sliding_test()
        for k, f in factors.items():
            cols[k] = cols[k] * f
        return cols

    return make


# (id, columns, sidecar attributes, what the one-line refusal must say)
UNIT_CASES = [
    ("time-in-ms", _scaled(time=1000.0), {}, "'time' sampling step 20 s: outside the plausible range"),
    (
        # 5 kHz sampling: the step in ms (0.2) is a plausible one, the slider's 0.3 mm/s is not
        "time-in-ms-fine-sampling",
        lambda: {**sliding_test(400, 2e-4, 20.0, 2.5), "time": np.arange(400) * 0.2},
        {},
        "peak slider velocity 0.31",
    ),
    ("time-in-minutes", _scaled(time=1 / 60), {}, "(is it the time in minutes or the displacement in micrometres?)"),
    ("mm-labelled-m", sliding_test, {"units": {"ux": "m"}}, "(is it the displacement in micrometres, or in mm"),
    (
        "beyond-the-plate-radius",
        _scaled(ux=0.02),
        {"units": {"ux": "m"}, "Rs_mm": 1500.0},
        "peak displacement 2000 mm is beyond the plate radius Rs_mm 1500 mm",
    ),
    ("forces-times-1e300", _scaled(Fx=1e300, N=1e300), {}, "median vertical load 'N' 1e+303 kN: outside the plausible"),
    (
        "forces-in-N-with-slider",
        _scaled(Fx=1000.0, N=1000.0),
        {"slider_diameter_mm": 200.0},
        "(is it the load in N labelled kN, or the slider diameter in cm?)",
    ),
    (
        "pressure-load-in-MN",
        _scaled(Fx=1e-3, N=1e-3),
        {"slider_diameter_mm": 200.0},
        "(is it the load in MN, or the slider diameter in m?)",
    ),
]


@pytest.mark.parametrize("make, meta, expected", [c[1:] for c in UNIT_CASES], ids=[c[0] for c in UNIT_CASES])
def test_a_measured_test_in_another_unit_is_refused_naming_the_mistake(tmp_path, make, meta, expected):
    path = write_csv_test(tmp_path, make(), meta)
    with pytest.raises(MeasuredTestError) as exc:
        load_tests([path])
    message = one_line(exc)
    assert message.startswith(str(path)) and expected in message, message


def test_time_in_ms_is_refused_by_fit_before_any_work(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for name in ("T01", "T02"):
        write_csv_test(tmp_path, _scaled(time=1000.0)(), {"slider_diameter_mm": 200.0, "Rs_mm": 2000.0}, name)
    rc = main(["fit", "T01.csv", "T02.csv", "--free", "mu0", "--out", "law.yaml"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "T01.csv" in err[0] and "time in ms" in err[0], err
    assert not (tmp_path / "law.yaml").exists()


THESIS_TESTS = [  # (table, test, pressure MPa, amplitude mm, peak velocity mm/s, cycles, slider mm, 2D)
    ("2-2", "T01", 60, 200, 20, 4, 200, False),
    ("2-2", "T07", 60, 200, 800, 4, 400, False),
    ("2-2", "T10", 80, 200, 20, 1, 300, False),
    ("2-3", "T02", 60, 10, 14.646, 20, 300, False),
    ("2-3", "T10", 30, 440, 644.024, 1, 400, False),
    ("2-3", "T11", 90, 440, 644.024, 1, 200, False),
    ("3-1", "O1", 60, 400, 1074, 2, 400, True),
]


@pytest.mark.parametrize("table, test, p, amp, v, cycles, phi, two_d", THESIS_TESTS)
def test_the_thesis_tests_are_within_every_range(tmp_path, table, test, p, amp, v, cycles, phi, two_d):
    """The control: the thesis's real protocols (and an orbit of Table 3-1) at 100 Hz pass every new check."""
    w = v / amp
    t = np.arange(0.0, cycles * 2 * np.pi / w, 0.01)
    ux = amp * np.sin(w * t)
    uy = amp * (1 - np.cos(w * t)) / 2 if two_d else 0 * t
    N = np.full(t.size, p * np.pi * phi**2 / 4 / 1e3)
    Fx = N * (0.06 * np.sign(np.cos(w * t)) + ux / 4500)
    m = MeasuredTest(f"{table}-{test}", t, ux, uy, Fx, 0.6 * Fx if two_d else 0 * t, N, phi, 4500.0, 20.0)
    write_test(m, tmp_path / "t.nc")
    (back,) = load_tests([tmp_path / "t.nc"])
    assert back.n == t.size


# --------------------------------------------------------------------------- (3) a record's metadata
METADATA = (DATA / "synthetic_metadata.csv").read_text(encoding="utf-8")
# header: RSN,file_c1,file_c2,M,mechanism,Rjb_km,Vs30_m_s,Tp_s,event,station; the row: ...,7.0,strike slip,5.0,400,,...
METADATA_CASES = [
    ("M-negative", (",7.0,", ",-3,"), "column 'M' -3: outside the plausible range 0 to 10"),
    ("M-1e308", (",7.0,", ",1e308,"), "column 'M' 1e+308: outside the plausible range 0 to 10 (is it a seismic"),
    ("Vs30-1e308", (",400,", ",1e308,"), "column 'Vs30_m_s' 1e+308 m/s: outside the plausible range 50 to 5000"),
    ("Vs30-in-km-s", (",400,", ",0.4,"), "column 'Vs30_m_s' 0.4 m/s: outside the plausible range 50 to 5000"),
    ("Rjb-in-m", (",5.0,", ",5000,"), "column 'Rjb_km' 5000 km: outside the plausible range 0 to 2000 km"),
    ("Rjb-beyond-the-earth", (",5.0,", ",1e308,"), "column 'Rjb_km' 1e+308 km: impossible"),
]


@pytest.mark.parametrize("edit, expected", [c[1:] for c in METADATA_CASES], ids=[c[0] for c in METADATA_CASES])
def test_a_metadata_value_outside_its_range_is_refused_naming_line_and_column(tmp_path, edit, expected):
    path = tmp_path / "metadata.csv"
    path.write_text(METADATA.replace(*edit, 1), encoding="utf-8")
    with pytest.raises(GroundMotionInputError) as exc:
        read_metadata_csv(path, KNOWN)
    assert f"{path}:2: {expected}" in one_line(exc)


def test_an_optional_rupture_distance_is_bounded_too(tmp_path):
    path = tmp_path / "metadata.csv"
    lines = METADATA.splitlines()
    path.write_text(f"{lines[0]},Rrup_km\n{lines[1]},1e308\n", encoding="utf-8")
    with pytest.raises(GroundMotionInputError) as exc:
        read_metadata_csv(path, KNOWN)
    assert f"{path}:2: column 'Rrup_km' 1e+308 km: impossible" in one_line(exc)


HEADER = (
    "Result ID, Spectral Ordinate, Record Sequence Number, Mean Squared Error, Scale Factor, "
    "Tp-Pulse Period (sec), Earthquake Name, Year, Station Name, Magnitude, Mechanism, Rjb (km), Rrup (km), "
    "Vs30 (m/sec), Horizontal-1 Acc. Filename, Horizontal-2 Acc. Filename, Vertical Acc. Filename"
)


def search_results(scale: str = "1.4457", h1: str = "RSN990001_000.AT2", mech: str = "strike slip") -> str:
    row = f'1, SRSS,990001,0.2,{scale}, -," ""Event""",1992," ""Station""",7.28, {mech},5,5,379, {h1}, B.AT2, V.AT2'
    return (
        "\n".join(
            [
                " PEER Ground Motion Database, Time Series Search Report -- NGA-West2,,,,",
                ",,,,",
                " -- Summary of Metadata of Selected Records --,,,,",
                HEADER,
                row,
                ",,,,",
            ]
        )
        + "\n"
    )


@pytest.mark.parametrize("scale", ["1e308", "1e-5"])
def test_a_download_scale_factor_outside_its_range_is_refused_before_any_record_is_read(tmp_path, scale):
    (tmp_path / "_SearchResults.csv").write_text(search_results(scale))  # no AT2 file: none is needed to refuse
    with pytest.raises(GroundMotionInputError) as exc:
        load_peer_pairs(tmp_path, "metadata.csv", MECHANISMS, apply_scale_factor=True)
    message = one_line(exc)
    assert "_SearchResults.csv:5: column 'Scale Factor'" in message and "plausible range 0.01 to 100" in message


def test_an_at2_file_name_with_a_nul_byte_is_refused_by_name(tmp_path):
    """Found by the hypothesis property of tests/test_reader_properties.py: os.stat raised ValueError."""
    (tmp_path / "_SearchResults.csv").write_text(search_results(h1="\x00A.AT2"))
    with pytest.raises(GroundMotionInputError) as exc:
        load_peer_pairs(tmp_path, "metadata.csv", MECHANISMS)
    assert "holds a NUL byte" in one_line(exc)


# --------------------------------------------------------------------------- (4) overlapping class bands
def test_overlapping_magnitude_bands_are_refused_naming_both():
    cfg = {"nf_magnitude_bands": {"closed": "left", "bands": {"NF65": [6.5, 7.2], "NF70": [7.0, 7.5]}}}
    problem = band_problem(cfg)
    assert problem is not None and "NF65 [6.5, 7.2]" in problem and "NF70 [7.0, 7.5]" in problem, problem
    assert "overlap" in problem
    assert band_problem(merge_config(None)) is None  # the defaults only touch: [6.5, 7.0), [7.0, 7.5)


def test_overlapping_open_bands_are_refused_by_the_ingest_before_any_record(tmp_path):
    from dcfpb.ground_motions.stage import build_source

    cfg = {
        "distance_classes": {"closed": "right", "bands": {"NF": [None, 10.0], "SD": [None, 30.0]}},
        "peer_dir": str(tmp_path / "none"),
    }
    with pytest.raises(GroundMotionInputError) as exc:
        build_source(cfg, "peer")
    assert "NF [null, 10.0] and SD [null, 30.0] overlap" in one_line(exc)


def test_overlapping_bands_in_a_config_are_one_line_at_the_cli(tmp_path, capsys):
    cfg = tmp_path / "c.yaml"
    bands = "{closed: left, bands: {NF65: [6.5, 7.2], NF70: [7.0, 7.5]}}"
    cfg.write_text(f"ground_motions:\n  nf_magnitude_bands: {bands}\n")
    rc = main(["gm", "ingest", "--config", str(cfg), "--out", str(tmp_path / "c.nc")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "NF65" in err[0] and "NF70" in err[0] and "overlap" in err[0], err
    assert not (tmp_path / "c.nc").exists()


# --------------------------------------------------------------------------- (5) an oversize _SearchResults.csv
def test_a_zip_whose_search_results_inflate_beyond_the_limit_is_refused_before_inflating(tmp_path):
    archive = tmp_path / "PEER.zip"
    with zipfile.ZipFile(archive, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
        zf.writestr("_SearchResults.csv", search_results() + ",,,,\n" * (17 * 2**20 // 5))
    assert archive.stat().st_size < 2**20
    with pytest.raises(GroundMotionInputError) as exc:
        find_downloads(archive)
    message = one_line(exc)
    assert "PEER.zip:_SearchResults.csv unpacks to 17 MB, above 16 MB" in message, message


def test_an_oversize_search_results_file_on_disk_is_refused_before_reading(tmp_path):
    with open(tmp_path / "_SearchResults.csv", "wb") as fh:
        fh.truncate(17 * 2**20)  # sparse: nothing written
    with pytest.raises(GroundMotionInputError) as exc:
        find_downloads(tmp_path)
    assert "_SearchResults.csv: 17 MB, above 16 MB" in one_line(exc)


# --------------------------------------------------------------------------- (6) an oversize YAML file
def _padded(text: str) -> str:
    """A valid YAML ``text`` with 1.5 MB of comments: fast to scan, and read as the file without them."""
    return text + "".join(f"# padding {i:080d}\n" for i in range(16_000))


@pytest.mark.parametrize(
    "name, text, read, error",
    [
        ("law.yaml", LAW, read_law_file, LawFileError),
        ("baseline.yaml", "model: simplified\nmu0: 0.075\n", load_baseline, BaselineError),
        ("config.yaml", "ground_motions:\n  filters: {M_min: 6.5}\n", strict_load, YAMLInputError),
    ],
    ids=["law-file", "baseline", "config"],
)
def test_a_yaml_file_above_the_size_limit_is_refused_before_parsing(tmp_path, name, text, read, error):
    path = tmp_path / name
    path.write_text(_padded(text))
    start = time.monotonic()
    with pytest.raises(error) as exc:
        read(path)
    message = one_line(exc)
    assert message.startswith(str(path)) and "MiB" in message and "above the 1 MiB" in message, message
    assert time.monotonic() - start < 0.5


# --------------------------------------------------------------------------- (7) line numbers count LF only
@pytest.mark.parametrize("breaker", ["\f", "\v", "\x1c", "\x85", "\u2028"])
def test_at2_line_numbers_are_not_shifted_by_a_form_feed_or_another_unicode_break(breaker):
    lines = format_at2(np.linspace(-0.1, 0.1, 20), 0.01, "TITLE", "EVENT, 1/1/2000, STATION, 0").split("\n")
    lines[0] += breaker  # file line 1 (4 header lines, then 4 lines of 5 values)
    lines[5] = lines[5].replace(" ", breaker + " ", 1)  # file line 6: between two values
    lines[6] = lines[6].replace("E", "X", 1)  # file line 7: a bad value
    with pytest.raises(AT2FormatError) as exc:
        parse_at2("\n".join(lines), "x.AT2")
    assert one_line(exc).startswith("x.AT2:7: non-numeric value")


def test_search_results_line_numbers_are_not_shifted_by_a_form_feed(tmp_path):
    text = search_results(mech="bogus").replace("Time Series Search Report", "Time Series\fSearch Report")
    (tmp_path / "_SearchResults.csv").write_text(text)
    with pytest.raises(GroundMotionInputError) as exc:
        load_peer_pairs(tmp_path, "metadata.csv", MECHANISMS)
    assert "_SearchResults.csv:5: column 'Mechanism': unknown fault mechanism 'bogus'" in one_line(exc)


def test_measured_csv_line_numbers_are_not_shifted_by_a_vertical_tab(tmp_path):
    buf = io.StringIO()
    pd.DataFrame(sliding_test(20, 0.05)).to_csv(buf, index=False)
    lines = buf.getvalue().splitlines(keepends=True)
    lines[3] = lines[3].replace(",", ",\v", 1)  # file line 4: whitespace in a cell, still a number
    lines[7] = lines[7].replace(",", ",abc", 1)  # file line 8: 'time' fine, 'ux' not a number
    (tmp_path / "T01.csv").write_text("".join(lines))
    (tmp_path / "T01.json").write_text(json.dumps({"test_id": "T01"}))
    with pytest.raises(MeasuredTestError) as exc:
        load_tests([tmp_path / "T01.csv"])
    assert "variable 'ux': line 8:" in one_line(exc)


# --------------------------------------------------------------------------- (8) a pair too large names its files
def test_an_nga_west2_pair_that_would_not_fit_in_memory_names_its_files(tmp_path):
    folder = tmp_path / "nga"
    folder.mkdir()
    with open(NGA / "SOURCES.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r["rsn"] == "1044"]
    for r in rows:
        shutil.copy(NGA / r["component_file"], folder)
    fine = folder / rows[1]["component_file"]
    fine.write_text(fine.read_text().replace("DT=   .0200 SEC", "DT= 1.0E-09 SEC", 1))
    rows[1]["dt"] = "1e-09"
    with open(folder / "SOURCES.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with pytest.raises(GroundMotionInputError) as exc:
        from dcfpb.ground_motions.nga_west2 import load_nga_west2_pairs

        load_nga_west2_pairs(folder, TABLES)
    message = one_line(exc)
    assert "SOURCES.csv:2: RSN 1044" in message and rows[0]["component_file"] in message, message
    assert rows[1]["component_file"] in message and "GiB" in message
