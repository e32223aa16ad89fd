"""Properties of the input readers: whatever a user hands them, they read it right or refuse it by name.

For the PEER AT2 accelerogram, a ``metadata.csv``, a download's ``_SearchResults.csv`` (in a folder or a
zip), a measured bearing test (CSV + JSON sidecar) and the strict YAML of configs and law files, hypothesis
writes valid content in the real format and checks that it reads back within the printed precision; then
it damages valid files (cut, bytes inserted or deleted, lines dropped or doubled, numbers replaced by
text, NaN, infinity, huge values or 5000-digit integers, a byte-order mark, UTF-16, Latin-1) and checks
that the reader either returns finite, plausible values or raises its documented input error, one line
naming the file: never another exception, never a hang.
"""

from __future__ import annotations

import codecs
import csv
import io
import json
import math
import re
import signal
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from hypothesis import HealthCheck, given, reject, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from dcfpb.audit.safe_yaml import YAMLInputError
from dcfpb.audit.safe_yaml import load as strict_load
from dcfpb.bearing.bounds import BOUNDS
from dcfpb.bearing.friction import LAWS, Factor, FrictionLaw
from dcfpb.bearing.law_file import LawFileError, read_law_file, write_law_file
from dcfpb.ground_motions.at2 import AT2FormatError, format_at2, read_at2
from dcfpb.ground_motions.config import DEFAULT_CONFIG
from dcfpb.ground_motions.errors import GroundMotionInputError
from dcfpb.ground_motions.peer import (
    OPTIONAL_COLUMNS,
    REQUIRED_COLUMNS,
    load_peer_pairs,
    normalise_mechanism,
    read_metadata_csv,
)
from dcfpb.testing_format.measured import (
    FORCE_RATIO_RANGE,
    MIN_PEAK_DISPLACEMENT_MM,
    MIN_SAMPLES,
    MeasuredTestError,
    load_tests,
)

REPO = Path(__file__).resolve().parents[1]
DATA = Path(__file__).parent / "data"
MECHANISMS = DEFAULT_CONFIG["mechanism_classes"]
KNOWN_MECHANISMS = {normalise_mechanism(k) for k in MECHANISMS}
SLOW_READ_S = 5.0
"""Longest a reader may take on one of these small files (a hang fails the property, not the run)."""

FAST = {
    "deadline": None,
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
}


# --------------------------------------------------------------------------- the contract
class ReaderHung(BaseException):
    """Raised into a reader that runs past SLOW_READ_S (a BaseException: no ``except Exception`` keeps it)."""


def _hung(signum, frame):
    raise ReaderHung(f"the reader ran for more than {SLOW_READ_S:g} s")


def outcome(read, error: type[Exception], *names):
    """``read()``'s value, or None when it refused: ``error``, one line naming one of ``names``, in time.

    Any other exception propagates and fails the property; so does a read that runs past SLOW_READ_S.
    """
    previous = signal.signal(signal.SIGALRM, _hung)
    signal.setitimer(signal.ITIMER_REAL, SLOW_READ_S)
    try:
        value = read()
    except error as exc:
        message = str(exc)
        assert len(message.splitlines()) == 1, f"refusal is not one line: {message!r}"
        assert any(str(n) in message for n in names), f"refusal does not name the file: {message!r}"
        value = None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    return value


def finite(*values) -> bool:
    return all(np.isfinite(np.asarray(v, dtype=np.float64)).all() for v in values)


def nan_or(value: float, ok) -> bool:
    """True if ``value`` is NaN (not given) or a finite number ``ok`` accepts."""
    return math.isnan(value) or (math.isfinite(value) and ok(value))


def within(value, quantity: str) -> bool:
    lo, hi = BOUNDS[quantity].plausible
    return value is None or (math.isfinite(value) and lo <= value <= hi)


# --------------------------------------------------------------------------- damage
NUMBER = re.compile(rb"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?")
NON_FINITE = [b"nan", b"NaN", b"-nan", b"inf", b"-inf", b"Infinity", b"1e400", b"-1.0e+400"]
ODD_NUMBERS = [
    b"1e-400",
    b"0",
    b"-0",
    b"-1",
    b"4.9e-324",
    b"1.7976931348623157e308",
    b"abc",
    b"",
    b"1_000",
    b"0x1F",
    b"1,5",
    "\u0661\u0662".encode(),  # Arabic-Indic digits
    "\u00b2".encode(),  # superscript two: str.isdigit() but no int()
    b"1e",
    b"--1",
    b"1..2",
    b".",
    b"true",
    b"null",
]
HOSTILE_NUMBERS = st.one_of(
    st.sampled_from(NON_FINITE),
    st.sampled_from(ODD_NUMBERS),
    st.integers(300, 6000).map(lambda n: b"9" * n),  # beyond a float; from 4301 digits beyond int() too
    st.floats(allow_nan=False).map(lambda v: repr(v).encode()),  # negative and huge ones too
    st.binary(max_size=6),
)
"""What replaces a number: classes of damage, each as likely as the others."""
NOISE = [
    b"\x00",
    b",",
    b'"',
    b"'",
    b"\n",
    b"\r",
    b"\r\n",
    b" ",
    b"\t",
    codecs.BOM_UTF8,
    b"\xe9",
    codecs.BOM_UTF16_LE,
    b"\xc3",
    b"-",
    b"#",
    b"=",
]
YAML_NOISE = [
    b"[",
    b"]",
    b"{",
    b"}",
    b":",
    b": ",
    b"- ",
    b"&a ",
    b"*a ",
    b"? ",
    b"!!float ",
    b"!!int ",
    b"!!timestamp ",
    b"!!binary ",
    b"!!python/object:os.system ",
    b"2001-13-45",
    b"0x" + b"f" * 5000,
    b".nan",
    b".inf",
    b"1.0e+400",
    b"[" * 3000 + b"]" * 3000,
    b"<<: ",
]
JSON_NOISE = [b"[", b"]", b"{", b"}", b":", b"NaN", b"Infinity", b"[" * 100_000]


def _splice(draw, data: bytes, new: bytes) -> bytes:
    i = draw(st.integers(0, len(data)))
    j = draw(st.integers(i, min(len(data), i + 16)))
    return data[:i] + new + data[j:]


def edit_number(draw, data: bytes, noise) -> bytes:
    spans = [m.span() for m in NUMBER.finditer(data)]
    if not spans:
        return data
    i, j = spans[draw(st.integers(0, len(spans) - 1))]
    return data[:i] + draw(HOSTILE_NUMBERS) + data[j:]


def edit_insert(draw, data: bytes, noise) -> bytes:
    new = draw(st.sampled_from(NOISE + noise) | HOSTILE_NUMBERS | st.binary(min_size=1, max_size=8))
    i = draw(st.integers(0, len(data)))
    return data[:i] + new + data[i:]


def edit_delete(draw, data: bytes, noise) -> bytes:
    return _splice(draw, data, b"")


def edit_truncate(draw, data: bytes, noise) -> bytes:
    return data[: draw(st.integers(0, len(data)))]


def edit_line(draw, data: bytes, noise) -> bytes:
    lines = data.splitlines(keepends=True)
    if not lines:
        return data
    k = draw(st.integers(0, len(lines) - 1))
    op = draw(st.sampled_from(["drop", "double", "swap", "cut", "repeat", "blank"]))
    if op == "drop":
        del lines[k]
    elif op == "double":
        lines.insert(k, lines[k])
    elif op == "swap":
        j = draw(st.integers(0, len(lines) - 1))
        lines[k], lines[j] = lines[j], lines[k]
    elif op == "cut":
        lines[k] = lines[k][: draw(st.integers(0, len(lines[k])))]
    elif op == "repeat":
        lines[k:k] = [lines[k]] * 200
    else:
        lines.insert(k, b"\n")
    return b"".join(lines)


EDITS = [edit_number, edit_number, edit_insert, edit_insert, edit_delete, edit_truncate, edit_line, edit_line]


def _text(data: bytes) -> str:
    return data.decode("utf-8", errors="replace")


ENCODINGS = {
    "as is": lambda b: b,
    "utf-8 with BOM": lambda b: codecs.BOM_UTF8 + b,
    "utf-16": lambda b: _text(b).encode("utf-16"),
    "utf-16-le without BOM": lambda b: _text(b).encode("utf-16-le"),
    "latin-1": lambda b: _text(b).replace("e", "\u00e9").encode("latin-1", errors="replace"),
    "crlf": lambda b: b.replace(b"\n", b"\r\n"),
    "cr": lambda b: b.replace(b"\n", b"\r"),
}


HOSTILE_CELLS = st.one_of(
    HOSTILE_NUMBERS.map(lambda b: b.decode("utf-8", errors="replace")),
    st.integers(1000, 300_000).map(lambda n: "x" * n),  # csv refuses a cell above 128 KiB
    st.sampled_from([" ", "\x00", "-", "a\nb", '"', "strike slip"]),
    st.text(max_size=8),
)


def edit_csv_cell(draw, data: bytes, noise) -> bytes:
    """One cell of one CSV line replaced (a number by text, NaN, a 5000-digit integer, ...), the line re-quoted."""
    lines = data.split(b"\n")
    k = draw(st.integers(0, len(lines) - 1))
    try:
        cells = next(csv.reader([lines[k].decode("utf-8")]), [])
    except (UnicodeDecodeError, csv.Error):
        return data
    if not cells:
        return data
    cells[draw(st.integers(0, len(cells) - 1))] = draw(HOSTILE_CELLS)
    buf = io.StringIO()
    csv.writer(buf, lineterminator="").writerow(cells)
    lines[k] = buf.getvalue().encode("utf-8")
    return b"\n".join(lines)


YAML_VALUE = re.compile(rb"(?m)(?:(?<=: )|(?<=- ))[^\n#]+")
HOSTILE_SCALARS = (
    st.sampled_from([*YAML_NOISE, b"'unterminated", b'"\\x"', b"{a: 1, a: 2}", b"[1, 2", b"!!set {a}", b"{form: [1]}"])
    | HOSTILE_NUMBERS
)


def edit_yaml_value(draw, data: bytes, noise) -> bytes:
    """The value of one ``key: value`` or ``- value`` line replaced by a hostile scalar."""
    spans = [m.span() for m in YAML_VALUE.finditer(data)]
    if not spans:
        return data
    i, j = spans[draw(st.integers(0, len(spans) - 1))]
    return data[:i] + draw(HOSTILE_SCALARS) + data[j:]


def edit_at2_header(draw, data: bytes, noise) -> bytes:
    """A number of the NPTS / DT line (the fourth) replaced by a hostile one."""
    lines = data.splitlines(keepends=True)
    head = len(b"".join(lines[:3]))
    end = head + len(lines[3]) if len(lines) > 3 else len(data)
    return data[:head] + edit_number(draw, data[head:end], noise) + data[end:]


STRUCTURED = {"csv": edit_csv_cell, "yaml": edit_yaml_value, "at2": edit_at2_header}


@st.composite
def damaged(draw, data: bytes, noise=(), structure: str | None = None) -> bytes:
    """``data`` as files get damaged: 1-4 edits, then perhaps another encoding or other line ends.

    ``structure`` ("csv", "yaml", "at2") adds edits of one cell, value or header number that keep the rest of
    the file intact.
    """
    edits = EDITS + [STRUCTURED[structure]] * len(EDITS) if structure else EDITS
    for _ in range(draw(st.integers(1, 4))):
        data = draw(st.sampled_from(edits))(draw, data, list(noise))
    how = draw(st.sampled_from(["as is"] * 6 + sorted(ENCODINGS)))
    return ENCODINGS[how](data)


# hypothesis text without line breaks (str.splitlines also breaks on \x1c-\x1e, \x85, \u2028, \u2029)
ONE_LINE = st.characters(blacklist_categories=("Cs", "Cc", "Zl", "Zp"))


def one_line_text(min_size=0, max_size=30):
    return st.text(ONE_LINE, min_size=min_size, max_size=max_size)


# --------------------------------------------------------------------------- (1) PEER AT2 accelerograms
DT_HEADERS = {
    # layout -> (line 4 given NPTS and the printed DT, factor of the printed DT to s)
    "nga-west2": (lambda n, dt: f"NPTS= {n:6d}, DT= {dt} SEC", 1.0),
    "nga-west2 padded": (lambda n, dt: f"NPTS=   {n}, DT=   {dt.lstrip('0')} SEC" + " " * 40, 1.0),
    "no comma": (lambda n, dt: f"NPTS=   {n}  DT= {dt} SEC", 1.0),
    "spaces around =": (lambda n, dt: f"NPTS =   {n} , DT =   {dt} SEC ,", 1.0),
    "no unit": (lambda n, dt: f"NPTS={n},DT={dt}", 1.0),
    "msec": (lambda n, dt: f"NPTS= {n}, DT= {dt} MSEC", 1e-3),
    "nga-west1": (lambda n, dt: f"{n}    {dt}    NPTS, DT", 1.0),
}
VALUE_FORMATS = {
    "E15.7": lambda v: f" {v:14.7E}",  # PEER's columns (a sign and a 3-digit exponent need the 16th)
    "E.9 spaced": lambda v: f" {v:.9E}",
    "fortran D": lambda v: f"  {v:.7E}".replace("E", "D"),
    "repr": lambda v: f" {v!r}",
}


@st.composite
def at2_files(draw):
    """(file text, title, event line, printed values, DT in s) of a valid AT2 file."""
    n = draw(st.integers(1, 300))
    acc = draw(hnp.arrays(np.float64, n, elements=st.floats(-5, 5, allow_nan=False, allow_infinity=False)))
    layout = draw(st.sampled_from(sorted(DT_HEADERS)))
    header, factor = DT_HEADERS[layout]
    dt_printed = draw(st.sampled_from(["%.4f", "%.5f", "%.6E", "%r"])) % (draw(st.floats(1e-3, 0.05)) / factor)
    fmt = VALUE_FORMATS[draw(st.sampled_from(sorted(VALUE_FORMATS)))]
    per_line = draw(st.integers(1, 8))
    title, event = draw(one_line_text()), draw(one_line_text())
    tokens = [fmt(float(v)) for v in acc]
    rows = [title, event, "ACCELERATION TIME SERIES IN UNITS OF G", header(n, dt_printed)]
    rows += ["".join(tokens[i : i + per_line]) for i in range(0, n, per_line)]
    end = draw(st.sampled_from(["\n", "\r\n"]))
    text = end.join(rows) + end + draw(st.sampled_from(["", end, end * 3]))
    printed = np.array([float(t.replace("D", "E")) for t in tokens])
    return text, title, event, printed, float(dt_printed) * factor


@settings(max_examples=60, **FAST)
@given(at2_files())
def test_an_at2_file_reads_back_as_written(case):
    text, title, event, printed, dt_s = case
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "RSN1_X.AT2"
        path.write_bytes(text.encode("utf-8"))
        rec = read_at2(path)
    assert rec.npts == printed.size and np.array_equal(rec.acc_g, printed)
    assert rec.dt_s == dt_s
    assert rec.title == title.strip() and rec.event_line == event.strip()


@settings(max_examples=30, **FAST)
@given(hnp.arrays(np.float64, st.integers(1, 200), elements=st.floats(-5, 5)), st.floats(1e-3, 0.05))
def test_the_at2_writer_and_reader_agree_to_the_printed_precision(acc, dt_s):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "x.AT2"
        path.write_text(format_at2(acc, dt_s, "title", "event, 1/1/2000, station, 0"), encoding="utf-8")
        rec = read_at2(path)
    np.testing.assert_allclose(rec.acc_g, acc, rtol=5e-8, atol=5e-8 * np.abs(acc).max())
    assert rec.dt_s == float(f"{dt_s:.4f}") and rec.npts == acc.size


AT2_SEEDS = [
    (DATA / "SYNTH990001_A.AT2").read_bytes(),
    (REPO / "data/raw/nga_west2/RSN1044_NORTHR_NWH090.AT2").read_bytes(),
    (REPO / "data/raw/nga_west2/RSN1106_KOBE_KJM000.AT2").read_bytes(),  # 'NPTS =   7500 , DT =' header
]


@settings(max_examples=150, **FAST)
@given(st.sampled_from(AT2_SEEDS).flatmap(lambda seed: damaged(seed, structure="at2")))
def test_a_damaged_at2_file_is_read_or_refused_by_name(data):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "RSN1_X.AT2"
        path.write_bytes(data)
        rec = outcome(lambda: read_at2(path), AT2FormatError, path)
    if rec is not None:
        assert rec.acc_g.ndim == 1 and rec.npts > 0 and finite(rec.acc_g)
        assert math.isfinite(rec.dt_s) and rec.dt_s > 0


# --------------------------------------------------------------------------- (2) metadata.csv
def _number_text(draw, value: float) -> str:
    return draw(st.sampled_from(["{!r}", "{:.3f}", "{:.6E}", " {!r} ", "+{!r}"])).format(value)


NAME = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"), min_size=1, max_size=20)
NAME = NAME.filter(lambda s: s.strip())


@st.composite
def mechanism_spellings(draw) -> str:
    words = draw(st.sampled_from(sorted(MECHANISMS))).split()
    words = [draw(st.sampled_from([w, w.upper(), w.title()])) for w in words]
    return draw(st.sampled_from([" ", "-", "_"])).join(words)


@st.composite
def metadata_files(draw):
    """(bytes of a valid metadata.csv, the rows as written: {column: cell text})."""
    rsns = draw(st.lists(st.integers(1, 10**15), min_size=1, max_size=5, unique=True))
    optional = draw(st.lists(st.sampled_from(OPTIONAL_COLUMNS), unique=True))
    columns = draw(st.permutations([*REQUIRED_COLUMNS, *optional, *draw(st.sampled_from([[], ["notes"]]))]))
    rows = []
    for rsn in rsns:
        name = draw(NAME)
        tp = draw(st.none() | st.floats(0.1, 20))
        row = {
            "RSN": draw(st.sampled_from(["{}", " {} ", "{:03d}"])).format(rsn),
            "file_c1": name + "_1",
            "file_c2": name + "_2",
            "M": _number_text(draw, draw(st.floats(3, 9.5))),
            "mechanism": draw(mechanism_spellings()),
            "Rjb_km": _number_text(draw, draw(st.floats(0, 500))),
            "Vs30_m_s": _number_text(draw, draw(st.floats(50, 3000))),
            "Tp_s": draw(st.sampled_from(["", "-"])) if tp is None else _number_text(draw, tp),
            "event": draw(NAME),
            "station": draw(NAME),
            "year": draw(st.sampled_from(["", "-"]) | st.integers(1930, 2030).map(str)),
            "Rrup_km": draw(st.just("") | st.floats(0, 500).map(repr)),
            "notes": draw(NAME),
        }
        rows.append(row)
    cells = [[row[c] for c in columns] for row in rows]
    # csv.writer leaves a cell with a lone "\r" unquoted when the line ends are "\n"
    lone_cr = any("\r" in cell for row in cells for cell in row)
    quoting = csv.QUOTE_ALL if lone_cr else draw(st.sampled_from([csv.QUOTE_MINIMAL, csv.QUOTE_ALL]))
    buf = io.StringIO(newline="")
    writer = csv.writer(buf, lineterminator=draw(st.sampled_from(["\n", "\r\n"])), quoting=quoting)
    writer.writerow(columns)
    writer.writerows(cells)
    encoding = draw(st.sampled_from(["utf-8", "utf-8-sig", "utf-16"]))
    return buf.getvalue().encode(encoding), [{c: row[c] for c in columns} for row in rows]


def _expected_number(text: str) -> float:
    return math.nan if text.strip() in ("", "-") else float(text)


@settings(max_examples=60, **FAST)
@given(metadata_files())
def test_a_metadata_csv_reads_back_as_written(case):
    data, written = case
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "metadata.csv"
        path.write_bytes(data)
        rows = read_metadata_csv(path, KNOWN_MECHANISMS)
    assert len(rows) == len(written)
    lines = [line for line, _ in rows]
    assert lines == sorted(set(lines)) and lines[0] >= 2
    for (_, got), row in zip(rows, written, strict=True):
        assert got["RSN"] == int(row["RSN"])
        for col in ("file_c1", "file_c2", "mechanism", "event", "station"):
            assert got[col] == row[col].strip(), col
        for col in ("M", "Rjb_km", "Vs30_m_s", "Tp_s", "Rrup_km"):
            want = _expected_number(row.get(col, ""))
            assert got[col] == want or (math.isnan(want) and math.isnan(got[col])), col
        year = row.get("year", "")
        assert got["year"] == (-1 if year in ("", "-") else int(year))


METADATA_SEED = (
    b"RSN,file_c1,file_c2,M,mechanism,Rjb_km,Vs30_m_s,Tp_s,event,station,year,Rrup_km\n"
    b'1063,RSN1063_NORTHR_RRS228.AT2,RSN1063_NORTHR_RRS318.AT2,6.69,Reverse,0.0,282.25,1.225,"Northridge-01",'
    b'"Rinaldi Receiving Sta",1994,6.5\n'
    b'1111,RSN1111_KOBE_NIS000.AT2,RSN1111_KOBE_NIS090.AT2,6.9,strike_slip,7.08,609.0,-,"Kobe, Japan",'
    b"Nishi-Akashi,1995,7.08\n"
    b"990001,SYNTH990001_A.AT2,SYNTH990001_B.AT2,7.0,strike slip,5.0,400,,SYNTHETIC event,SYNTHETIC station,,\n"
)
METADATA_SEEDS = [(DATA / "synthetic_metadata.csv").read_bytes(), METADATA_SEED]


def assert_plausible_metadata(values: dict) -> None:
    assert isinstance(values["RSN"], int) and 0 < values["RSN"] < 2**63
    assert math.isfinite(values["M"])
    assert math.isfinite(values["Rjb_km"]) and values["Rjb_km"] >= 0
    assert math.isfinite(values["Vs30_m_s"]) and values["Vs30_m_s"] > 0
    assert nan_or(values["Tp_s"], lambda v: v > 0)
    assert nan_or(values["Rrup_km"], lambda v: v >= 0)
    assert nan_or(values["scale_factor"], lambda v: v > 0)
    assert values["year"] == -1 or 1900 <= values["year"] <= 2100
    assert all(values[c] for c in ("file_c1", "file_c2", "event", "station"))
    assert values["file_c1"] != values["file_c2"]
    assert normalise_mechanism(values["mechanism"]) in KNOWN_MECHANISMS


@settings(max_examples=150, **FAST)
@given(st.sampled_from(METADATA_SEEDS).flatmap(lambda seed: damaged(seed, structure="csv")))
def test_a_damaged_metadata_csv_is_read_or_refused_by_name(data):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "metadata.csv"
        path.write_bytes(data)
        rows = outcome(lambda: read_metadata_csv(path, KNOWN_MECHANISMS), GroundMotionInputError, path)
    if rows is not None:
        assert rows and len({v["RSN"] for _, v in rows}) == len(rows)
        for _, values in rows:
            assert_plausible_metadata(values)


# --------------------------------------------------------------------------- (3) _SearchResults.csv
PEER_HEADER = [
    "Result ID",
    "Spectral Ordinate",
    "Record Sequence Number",
    "Mean Squared Error",
    "Scale Factor",
    "Tp-Pulse Period (sec)",
    "5-75% Duration (sec)",
    "5-95% Duration (sec)",
    "Arias Intensity (m/sec)",
    "Earthquake Name",
    "Year",
    "Station Name",
    "Magnitude",
    "Mechanism",
    "Rjb (km)",
    "Rrup (km)",
    "Vs30 (m/sec)",
    "Lowest Useable Frequency (Hz)",
    "Initial-search Scale Factor",
    "Horizontal-1 Acc. Filename",
    "Horizontal-2 Acc. Filename",
    "Vertical Acc. Filename",
]
# PEER's names: no double quote of their own (PEER doubles the quotes around them), no line break
PEER_NAME = st.text(st.characters(blacklist_categories=("Cs", "Cc", "Zl", "Zp"), blacklist_characters='"'), max_size=20)
PEER_NAME = PEER_NAME.filter(lambda s: s.strip())


def search_results(rows: list[dict]) -> str:
    """PEER's report: criteria, the metadata section (``rows``: PEER column -> cell text), notes, spectra."""
    table = [", ".join(PEER_HEADER) + ",,,,"]
    table += [",".join(row.get(c, "") for c in PEER_HEADER) + ",,,," for row in rows]
    return (
        "\n".join(
            [
                " PEER Ground Motion Database, Time Series Search Report -- NGA-West2 -- 2026-12-01,,,,",
                ",,,,",
                " -- Summary of PEER Ground Motion Database Search Criteria --,,,,",
                "Magnitude Min:,6.5,,,,",
                "Rjb Max (km):,60,,,,",
                ",,,,",
                " -- Summary of Metadata of Selected Records --,,,,",
                *table,
                ",,,,",
                " These records were obtained from the NGA-West2 On-Line Ground-Motion Database Tool,,,,",
                ",,,,",
                " -- Scaled Spectra used in Search & Scaling --,,,,",
                "Period (sec),Target pSa (g),Arithmetic Mean pSa (g),,",
                "0.01,0.74,0.66,,",
            ]
        )
        + "\n"
    )


@st.composite
def peer_downloads(draw):
    """A PEER download: (files {name: bytes}, the records as written)."""
    files, records = {}, []
    for i, rsn in enumerate(draw(st.lists(st.integers(1, 10**6), min_size=1, max_size=3, unique=True)), start=1):
        n = draw(st.integers(2, 40))
        dt = draw(st.sampled_from([0.005, 0.01, 0.02]))
        comps = [draw(hnp.arrays(np.float64, n, elements=st.floats(-2, 2))) for _ in range(2)]
        names = [f"RSN{rsn}_X_{c}.AT2" for c in ("000", "090", "UP")]
        for name, acc in zip(names, comps, strict=False):  # the vertical component is listed, not downloaded
            files[name] = format_at2(acc, dt, "PEER NGA STRONG MOTION DATABASE RECORD", "x, 1/1/2000, y, 0").encode()
        tp = draw(st.none() | st.floats(0.1, 20))
        rec = {
            "rsn": rsn,
            "dt": dt,
            "acc": [np.array([float(f"{v:.7E}") for v in a]) for a in comps],
            "event": draw(PEER_NAME),
            "station": draw(PEER_NAME),
            "M": draw(st.floats(3, 9.5)),
            "mechanism": draw(mechanism_spellings()),
            "Rjb": draw(st.floats(0, 300)),
            "Rrup": draw(st.floats(0, 300)),
            "Vs30": draw(st.floats(50, 3000)),
            "Tp": math.nan if tp is None else tp,
            "year": draw(st.integers(1930, 2030)),
            "scale": draw(st.floats(0.1, 10)),
        }
        records.append(rec)
        rec["row"] = {
            "Result ID": str(i),
            "Spectral Ordinate": " SRSS",
            "Record Sequence Number": f" {rsn}",
            "Mean Squared Error": "0.2",
            "Scale Factor": f" {rec['scale']!r}",
            "Tp-Pulse Period (sec)": " -" if tp is None else f" {tp!r}",
            "Earthquake Name": f'" ""{rec["event"]}"""',
            "Year": str(rec["year"]),
            "Station Name": f'" ""{rec["station"]}"""',
            "Magnitude": repr(rec["M"]),
            "Mechanism": f" {rec['mechanism']}",
            "Rjb (km)": repr(rec["Rjb"]),
            "Rrup (km)": repr(rec["Rrup"]),
            "Vs30 (m/sec)": repr(rec["Vs30"]),
            "Horizontal-1 Acc. Filename": f" {names[0]}",
            "Horizontal-2 Acc. Filename": f" {names[1]} ",
            "Vertical Acc. Filename": f" {names[2]}  ",
        }
    files["_SearchResults.csv"] = search_results([r["row"] for r in records]).encode()
    return files, records


def write_download(root: Path, files: dict[str, bytes], how: str) -> Path:
    """The download below ``root``: unpacked in a folder, or as PEER's zip (stored, its files in a folder
    inside; or deflated, its files at the top)."""
    folder = root / "PEERNGARecords_Unscaled"
    if how == "folder":
        folder.mkdir(parents=True)
        for name, data in files.items():
            (folder / name).write_bytes(data)
        return root
    archive = root / "PEERNGARecords_Unscaled.zip"
    method = zipfile.ZIP_STORED if how == "stored zip" else zipfile.ZIP_DEFLATED
    with zipfile.ZipFile(archive, "w", compression=method) as zf:
        for name, data in files.items():
            zf.writestr(name if how == "deflated zip" else f"{folder.name}/{name}", data)
    return archive


def assert_plausible_pair(pair) -> None:
    assert 0 < pair.rsn < 2**63
    assert pair.acc_a_g.ndim == pair.acc_b_g.ndim == 1 and pair.acc_a_g.size == pair.acc_b_g.size > 0
    assert finite(pair.acc_a_g, pair.acc_b_g) and math.isfinite(pair.dt_s) and pair.dt_s > 0
    m = pair.meta
    assert_plausible_metadata(
        {**m, "RSN": pair.rsn, "file_c1": pair.name_a, "file_c2": pair.name_b, "scale_factor": m["peer_scale_factor"]}
    )


@settings(max_examples=40, **FAST)
@given(peer_downloads(), st.sampled_from(["folder", "stored zip", "deflated zip"]), st.booleans())
def test_a_peer_download_reads_back_as_written(download, how, scaled):
    files, records = download
    with tempfile.TemporaryDirectory() as d:
        where = write_download(Path(d), files, how)
        pairs = load_peer_pairs(where, "metadata.csv", MECHANISMS, apply_scale_factor=scaled)
    assert [p.rsn for p in pairs] == [r["rsn"] for r in records]
    for pair, rec in zip(pairs, records, strict=True):
        factor = rec["scale"] if scaled else 1.0
        assert pair.dt_s == rec["dt"]
        np.testing.assert_allclose(pair.acc_a_g, rec["acc"][0] * factor, rtol=1e-15, atol=0)
        np.testing.assert_allclose(pair.acc_b_g, rec["acc"][1] * factor, rtol=1e-15, atol=0)
        m = pair.meta
        assert (m["event"], m["station"]) == (rec["event"].strip(), rec["station"].strip())
        assert (m["M"], m["Rjb_km"], m["Rrup_km"], m["Vs30_m_s"]) == (rec["M"], rec["Rjb"], rec["Rrup"], rec["Vs30"])
        assert m["mechanism"] == rec["mechanism"] and m["year"] == rec["year"]
        assert m["Tp_s"] == rec["Tp"] or (math.isnan(rec["Tp"]) and math.isnan(m["Tp_s"]) and m["pulse"] == 0)
        assert m["peer_scale_factor"] == rec["scale"]


def _seed_download() -> dict[str, bytes]:
    files, rows = {}, []
    for i, rsn in enumerate((990001, 990002), start=1):
        names = [f"RSN{rsn}_SYNTH_000.AT2", f"RSN{rsn}_SYNTH_090.AT2"]
        files[names[0]] = (DATA / "SYNTH990001_A.AT2").read_bytes()
        files[names[1]] = (DATA / "SYNTH990001_B.AT2").read_bytes()
        rows.append(
            {
                "Result ID": str(i),
                "Record Sequence Number": str(rsn),
                "Scale Factor": "1.4457",
                "Tp-Pulse Period (sec)": " -" if i == 1 else " 2.5",
                "Earthquake Name": '" ""Synthetic_ Event"""',
                "Year": "1992",
                "Station Name": '" ""Station, A"""',
                "Magnitude": "7.28",
                "Mechanism": " strike slip" if i == 1 else " Reverse Oblique",
                "Rjb (km)": "5.0",
                "Rrup (km)": "5.0",
                "Vs30 (m/sec)": "379.32",
                "Horizontal-1 Acc. Filename": f" {names[0]}",
                "Horizontal-2 Acc. Filename": f" {names[1]} ",
                "Vertical Acc. Filename": f" RSN{rsn}_SYNTH-UP.AT2  ",
            }
        )
    files["_SearchResults.csv"] = search_results(rows).encode()
    return files


SEED_DOWNLOAD = _seed_download()


@settings(max_examples=100, **FAST)
@given(damaged(SEED_DOWNLOAD["_SearchResults.csv"], structure="csv"))
def test_a_damaged_search_results_csv_is_read_or_refused_by_name(data):
    with tempfile.TemporaryDirectory() as d:
        root = write_download(Path(d), {**SEED_DOWNLOAD, "_SearchResults.csv": data}, "folder")
        pairs = outcome(lambda: load_peer_pairs(root, "metadata.csv", MECHANISMS), GroundMotionInputError, root)
    for pair in pairs or []:
        assert_plausible_pair(pair)


def _zip_bytes(how: str) -> bytes:
    with tempfile.TemporaryDirectory() as d:
        return write_download(Path(d), SEED_DOWNLOAD, how).read_bytes()


ZIP_SEEDS = [_zip_bytes("stored zip"), _zip_bytes("deflated zip")]


@settings(max_examples=100, **FAST)
@given(st.sampled_from(ZIP_SEEDS).flatmap(damaged))
def test_a_damaged_peer_zip_is_read_or_refused_by_name(data):
    with tempfile.TemporaryDirectory() as d:
        archive = Path(d) / "PEERNGARecords_Unscaled.zip"
        archive.write_bytes(data)
        pairs = outcome(lambda: load_peer_pairs(archive, "metadata.csv", MECHANISMS), GroundMotionInputError, archive)
    for pair in pairs or []:
        assert_plausible_pair(pair)


# --------------------------------------------------------------------------- (4) measured test CSV + JSON sidecar
UNITS = {  # variable -> {unit: factor to the format's unit}
    "time": {"s": 1.0, "seconds": 1.0},
    "ux": {"mm": 1.0, "m": 1000.0},
    "uy": {"mm": 1.0, "m": 1000.0},
    "Fx": {"kN": 1.0, "kn": 1.0, "N": 1e-3},
    "Fy": {"kN": 1.0, "kn": 1.0, "N": 1e-3},
    "N": {"kN": 1.0, "N": 1e-3},
    "T_sensor": {"degC": 1.0, "\u00b0C": 1.0, "C": 1.0, "celsius": 1.0},
}


def _floats(n: int, lo: float, hi: float):
    # nothing near the subnormals: a value written in m or N (divided by 1000) would lose digits in the writing
    return hnp.arrays(np.float64, n, elements=st.floats(lo, hi).map(lambda v: v if abs(v) > 1e-300 else 0.0))


@st.composite
def measured_tests(draw):
    """(CSV columns as written, sidecar, the series in mm/kN/degC/s, the attributes)."""
    n = draw(st.integers(MIN_SAMPLES, 120))
    dt = draw(st.floats(2e-3, BOUNDS["test_step_s"].plausible[1]))  # a test lasts at least 0.01 s
    t = draw(st.floats(-1e3, 1e3)) + dt * np.arange(n)
    # a slider moves at most ~2000 mm/s (steps of at most 20 mm: +-2700 mm at most, within test_travel_mm);
    # the first ~20 ms at 2 mm/s, so that it moves at least test_velocity_mm_s's 1 mm/s
    step = min(2000.0 * dt, 20.0)
    k = int(min(n - 1, max(1, round(0.02 / dt))))
    dux = draw(_floats(n - 1, -1, 1)) * step
    dux[:k] = 2.0 * dt
    u0 = draw(st.sampled_from([-1.0, 1.0])) * draw(st.floats(MIN_PEAK_DISPLACEMENT_MM, 300))
    ux = u0 + np.concatenate([[0.0], np.cumsum(dux)])
    two_d = draw(st.booleans())
    uy = np.concatenate([[0.0], np.cumsum(draw(_floats(n - 1, -1, 1)) * step)]) if two_d else np.zeros(n)
    N = draw(_floats(n, 50, 20000))
    ratio = draw(_floats(n, -1.5, 1.5))
    if np.max(np.abs(ratio)) < 2 * FORCE_RATIO_RANGE[0]:
        ratio[0] = 0.1
    Fx = ratio * np.median(N)
    Fy = draw(_floats(n, -0.5, 0.5)) * np.median(N) if two_d else np.zeros(n)
    series = {"time": t, "ux": ux, "uy": uy, "Fx": Fx, "Fy": Fy, "N": N}
    if draw(st.booleans()):
        series["T_sensor"] = draw(_floats(n, -20, 300))
    units = {k: draw(st.sampled_from(sorted(UNITS[k]))) for k in series if draw(st.booleans())}
    columns = {k: v / UNITS[k][units[k]] if k in units else v for k, v in series.items()}
    if draw(st.booleans()):
        columns["note"] = np.full(n, "free text")
    attrs = {"test_id": draw(st.text(min_size=1, max_size=12))}
    # the slider's area takes the median load at a contact pressure within test_pressure_mpa; the travel
    # stays within the plate radius
    p_lo, p_hi = BOUNDS["test_pressure_mpa"].plausible
    phi = [math.sqrt(4e3 * float(np.median(N)) / (math.pi * p)) for p in (p_hi, p_lo)]
    peak = float(max(np.max(np.abs(ux)), np.max(np.abs(uy))))
    optional = {
        "T0_C": st.floats(-50, 100),
        "slider_diameter_mm": st.floats(max(20, phi[0] * 1.001), min(2000, phi[1] * 0.999)),
        "Rs_mm": st.floats(max(300, peak), 60000),
        "mu0": st.floats(0.005, 0.6),
        "order": st.integers(-1000, 1000),
        "specimen": st.text(max_size=12),
        "sensor_depth_mm": st.floats(0, 100),
        "emulated": st.sampled_from([0, 1, True, False]),
        "operator": st.text(max_size=12),
    }
    for key, strategy in optional.items():
        if draw(st.booleans()):
            attrs[key] = draw(strategy)
    order = draw(st.permutations(sorted(columns)))
    sidecar = {**attrs, **({"units": units} if units or draw(st.booleans()) else {})}
    return {k: columns[k] for k in order}, sidecar, series, attrs


def write_csv_test(folder: Path, columns: dict, sidecar_text: str | bytes, sidecar_name: str = "T05.json") -> Path:
    csv_path = folder / "T05.csv"
    pd.DataFrame(columns).to_csv(csv_path, index=False)
    data = sidecar_text.encode("utf-8") if isinstance(sidecar_text, str) else sidecar_text
    (folder / sidecar_name).write_bytes(data)
    return csv_path


@settings(max_examples=60, **FAST)
@given(measured_tests(), st.sampled_from(["T05.json", "T05.csv.json"]), st.booleans())
def test_a_measured_test_reads_back_as_written(case, sidecar_name, ascii_only):
    columns, sidecar, series, attrs = case
    with tempfile.TemporaryDirectory() as d:
        path = write_csv_test(Path(d), columns, json.dumps(sidecar, ensure_ascii=ascii_only), sidecar_name)
        (test,) = load_tests([path])
    close = {"rtol": 1e-14, "atol": 0}
    np.testing.assert_allclose(test.time_s, series["time"] - series["time"][0], rtol=1e-12, atol=1e-9)
    for name, got in (("ux", test.ux_mm), ("uy", test.uy_mm), ("Fx", test.Fx_kN), ("Fy", test.Fy_kN)):
        np.testing.assert_allclose(got, series[name], **close)
    np.testing.assert_allclose(test.N_kN, series["N"], **close)
    if "T_sensor" in series:
        np.testing.assert_allclose(test.T_sensor_C, series["T_sensor"], **close)
    else:
        assert test.T_sensor_C is None
    assert test.test_id == attrs["test_id"] and test.n == series["time"].size
    for key in ("T0_C", "slider_diameter_mm", "Rs_mm", "mu0", "order", "sensor_depth_mm"):
        assert getattr(test, key) == attrs.get(key), key
    assert test.specimen == attrs.get("specimen", "")
    assert test.emulated == bool(attrs.get("emulated", 0))
    assert test.attrs.get("operator") == attrs.get("operator")
    assert test.is_2d == bool(np.any(series["uy"] != 0) or np.any(series["Fy"] != 0))


def _seed_test() -> tuple[bytes, dict]:
    t = np.arange(60) * 0.05
    ux = 100.0 * np.sin(2 * np.pi * 0.25 * t)
    Fx = 1000.0 * (0.06 * np.tanh(np.gradient(ux, t) / 5.0) + ux / 2000.0)
    cols = {"time": t, "ux": ux, "uy": 0 * t, "Fx": Fx, "Fy": 0 * t, "N": 1000.0 + 0 * t, "T_sensor": 20 + t}
    sidecar = {
        "test_id": "T05",
        "specimen": "Sp1",
        "T0_C": 20.0,
        "slider_diameter_mm": 400.0,
        "Rs_mm": 2000,
        "mu0": 0.075,
        "order": 5,
        "sensor_depth_mm": 2.5,
        "emulated": 0,
        "units": {"ux": "mm", "Fx": "kN", "N": "kN", "T_sensor": "degC"},
    }
    return pd.DataFrame(cols).to_csv(index=False).encode(), sidecar


SEED_CSV, SEED_SIDECAR = _seed_test()
HOSTILE_JSON = [
    "NaN",
    "Infinity",
    "-Infinity",
    "1e400",
    "-1e400",
    "1" + "0" * 400,
    "9" * 5000,
    "true",
    "null",
    '"abc"',
    '""',
    "[]",
    "{}",
    "[1]",
    "-1",
    "0",
    "1e-400",
    '{"ux": 5}',
    "[" * 100_000 + "]" * 100_000,
]


@st.composite
def damaged_sidecars(draw) -> bytes:
    """The seed sidecar with one value replaced by a hostile JSON value, or its bytes damaged."""
    if draw(st.booleans()):
        key = draw(st.sampled_from([*SEED_SIDECAR, "emulated", "units.ux", "units.T_sensor"]))
        doc = json.loads(json.dumps(SEED_SIDECAR))
        if key.startswith("units."):
            doc["units"][key[6:]] = "@HOSTILE@"
        else:
            doc[key] = "@HOSTILE@"
        return json.dumps(doc).replace('"@HOSTILE@"', draw(st.sampled_from(HOSTILE_JSON))).encode()
    return draw(damaged(json.dumps(SEED_SIDECAR).encode(), JSON_NOISE))


def assert_plausible_test(test) -> None:
    series = [test.time_s, test.ux_mm, test.uy_mm, test.Fx_kN, test.Fy_kN, test.N_kN]
    if test.T_sensor_C is not None:
        series.append(test.T_sensor_C)
    assert all(s.ndim == 1 and s.size == test.n for s in series) and test.n >= MIN_SAMPLES
    assert finite(*series)
    assert test.time_s[0] == 0 and np.all(np.diff(test.time_s) > 0) and math.isfinite(test.dt_s)
    assert np.all(test.N_kN > 0)
    assert max(np.abs(test.ux_mm).max(), np.abs(test.uy_mm).max()) >= MIN_PEAK_DISPLACEMENT_MM
    ratio = max(np.abs(test.Fx_kN).max(), np.abs(test.Fy_kN).max()) / np.median(test.N_kN)
    assert FORCE_RATIO_RANGE[0] <= ratio <= FORCE_RATIO_RANGE[1]
    assert within(test.T0_C, "T0_c") and within(test.mu0, "mu0")
    assert within(test.slider_diameter_mm, "phi_mm") and within(test.Rs_mm, "Rs_mm")
    peak = max(np.abs(test.ux_mm).max(), np.abs(test.uy_mm).max())
    assert within(peak, "test_travel_mm") and (test.Rs_mm is None or peak <= test.Rs_mm)
    assert within(test.dt_s, "test_step_s") and within(float(test.time_s[-1]), "test_duration_s")
    assert within(float(np.median(test.N_kN)), "test_load_kN")
    assert test.sensor_depth_mm is None or (math.isfinite(test.sensor_depth_mm) and test.sensor_depth_mm >= 0)
    assert test.order is None or isinstance(test.order, int)
    assert isinstance(test.test_id, str) and isinstance(test.label(), str)
    assert isinstance(test.emulated, bool) and isinstance(test.is_2d, bool)
    assert no_non_finite(test.attrs)


def no_non_finite(value) -> bool:
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, dict):
        return all(no_non_finite(v) for v in value.values())
    if isinstance(value, list | tuple):
        return all(no_non_finite(v) for v in value)
    return True


@settings(max_examples=150, **FAST)
@given(st.sampled_from(["csv", "json", "time"]), st.data())
def test_a_damaged_measured_test_is_read_or_refused_by_name(which, data):
    csv_bytes, sidecar = SEED_CSV, json.dumps(SEED_SIDECAR).encode()
    if which == "csv":
        csv_bytes = data.draw(damaged(SEED_CSV, structure="csv"), label="csv")
    elif which == "json":
        sidecar = data.draw(damaged_sidecars(), label="sidecar")
    else:  # uniformly spaced sample times from t0 to t1, anywhere in the range of floats
        t0, t1 = sorted(data.draw(st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=2, max_size=2)))
        columns = pd.read_csv(io.BytesIO(SEED_CSV))
        half = (t1 / 2 - t0 / 2) * (np.arange(len(columns)) / (len(columns) - 1))  # t1 - t0 may exceed any float
        columns["time"] = t0 + half + half
        csv_bytes = columns.to_csv(index=False).encode()
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "T05.csv"
        path.write_bytes(csv_bytes)
        (Path(d) / "T05.json").write_bytes(sidecar)
        tests = outcome(lambda: load_tests([path]), MeasuredTestError, path, path.with_suffix(".json"))
    for test in tests or []:
        assert_plausible_test(test)


# --------------------------------------------------------------------------- (5) strict YAML and law files
class _NoAliases(yaml.SafeDumper):
    def ignore_aliases(self, data):
        return True


# PyYAML's emitter writes NEL, LS and PS unescaped with allow_unicode, and YAML reads them as line breaks
YAML_TEXT = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x85\u2028\u2029"), max_size=12)
YAML_SCALARS = (
    st.none()
    | st.booleans()
    | st.integers(-(2**63), 2**63)
    | st.floats(allow_nan=False, allow_infinity=False)
    | YAML_TEXT
)
YAML_VALUES = st.recursive(
    YAML_SCALARS,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(YAML_TEXT | st.integers(), inner, max_size=4),
    max_leaves=25,
)


@settings(max_examples=80, **FAST)
@given(YAML_VALUES, st.sampled_from([None, True, False]), st.booleans())
def test_a_yaml_file_reads_back_as_written(doc, flow, unicode):
    text = yaml.dump(doc, Dumper=_NoAliases, default_flow_style=flow, allow_unicode=unicode, sort_keys=False)
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "config.yaml"
        path.write_text(text, encoding="utf-8")
        assert strict_load(path) == doc


def _thesis_like_law(draw) -> FrictionLaw:
    thesis = LAWS["thesis"]
    factors = {}
    for key in ("pressure", "velocity", "temperature"):
        f = getattr(thesis, key)
        if draw(st.booleans()):
            factors[key] = Factor("unity", (), "")
        else:
            coeffs = tuple(c * draw(st.floats(0.9, 1.1)) for c in f.coeffs)
            factors[key] = Factor(f.form, coeffs, "")
    return FrictionLaw(name=draw(one_line_text(1, 12).filter(str.strip)), **factors)


@st.composite
def law_files(draw):
    law = _thesis_like_law(draw)
    mu0 = draw(st.none() | st.floats(0.005, 0.6))
    hp = draw(st.none() | st.floats(0.01, 1.0))
    model = draw(st.sampled_from([None, "simplified", "precise"]))
    return law, mu0, hp, model


@settings(max_examples=40, **FAST)
@given(law_files())
def test_a_law_file_reads_back_as_written(case):
    law, mu0, hp, model = case
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "law.yaml"
        try:
            write_law_file(path, law, mu0=mu0, heat_partition=hp, model=model, header="fitted\nby hand")
        except LawFileError:
            reject()  # a factor outside the range the writer accepts
        lf = read_law_file(path)
    for key in ("pressure", "velocity", "temperature"):
        assert getattr(lf.law, key).form == getattr(law, key).form
        assert getattr(lf.law, key).coeffs == getattr(law, key).coeffs
    assert (lf.law.name, lf.mu0, lf.heat_partition, lf.model) == (law.name, mu0, hp, model)
    assert lf.law.digest == lf.sha256


def _law_seed() -> bytes:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "law.yaml"
        write_law_file(path, LAWS["thesis"], mu0=0.075, heat_partition=0.9, model="simplified", header="seed")
        return path.read_bytes()


YAML_SEEDS = [
    (REPO / "config" / "test.yaml").read_bytes(),
    (REPO / "config" / "examples" / "emulated_bearing.yaml").read_bytes(),
    b"model: simplified\nmu0: 0.075\nRs: 2000\ndt_max_s: 0.01\neffects: {heat_resolution: false}\n",
    _law_seed(),
]


def _walk(value, depth: int = 0) -> None:
    """Every float in a loaded YAML value is finite; the nesting is bounded."""
    assert depth < 200
    if isinstance(value, float):
        assert math.isfinite(value)
    elif isinstance(value, dict):
        for k, v in value.items():
            _walk(k, depth + 1)
            _walk(v, depth + 1)
    elif isinstance(value, list | tuple | set):
        for v in value:
            _walk(v, depth + 1)


@settings(max_examples=150, **FAST)
@given(st.sampled_from(YAML_SEEDS).flatmap(lambda seed: damaged(seed, YAML_NOISE, "yaml")))
def test_a_damaged_yaml_file_is_read_or_refused_by_name(data):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "config.yaml"
        path.write_bytes(data)
        doc = outcome(lambda: strict_load(path), YAMLInputError, path)
    _walk(doc)
    repr(doc)  # what the reader returns can be printed in a message (Python prints no int of 4300+ digits)


@settings(max_examples=100, **FAST)
@given(damaged(YAML_SEEDS[-1], YAML_NOISE, "yaml"))
def test_a_damaged_law_file_is_read_or_refused_by_name(data):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "law.yaml"
        path.write_bytes(data)
        lf = outcome(lambda: read_law_file(path), LawFileError, path)
    if lf is not None:
        for key in ("pressure", "velocity", "temperature"):
            assert finite(getattr(lf.law, key).coeffs)
        assert within(lf.mu0, "mu0")
        assert lf.heat_partition is None or 0 < lf.heat_partition <= 1
        assert lf.model in (None, "simplified", "precise")
