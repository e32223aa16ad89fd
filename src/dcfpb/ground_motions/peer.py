"""User-supplied PEER NGA-West2 records: PEER downloads as delivered, or AT2 files plus a metadata CSV.

Folder ``data/raw/peer/`` (config ``ground_motions.peer_dir``; a single PEER ``.zip`` works too) holds
either PEER NGA-West2 downloads as the on-line tool delivers them (``_SearchResults.csv`` plus the
AT2 files, unpacked or as the ``.zip``; several downloads may sit side by side, see
``dcfpb.ground_motions.peer_download``), or the AT2 files and a hand-written
``metadata.csv`` (``ground_motions.peer_metadata``; used when present), one row per two-component record:

=========== ======================================================================
column      meaning
=========== ======================================================================
RSN         PEER record sequence number (positive integer, unique)
file_c1     AT2 file name of one horizontal component (relative to the folder)
file_c2     AT2 file name of the other horizontal component (not file_c1)
M           moment magnitude (0-10)
mechanism   fault mechanism: strike slip, normal, normal oblique, reverse,
            reverse oblique or thrust (case, '-' and '_' ignored)
Rjb_km      Joyner-Boore distance, km (0-2000)
Vs30_m_s    Vs30, m/s (50-5000)
Tp_s        velocity-pulse period, s (> 0); empty or '-' for a non-pulse record
event       earthquake name, e.g. Kobe_ Japan
station     station name
year        (optional) year of the event (1900-2100; empty or '-' if not known)
Rrup_km     (optional) rupture distance, km (0-2000)
=========== ======================================================================

A value outside its plausible range (``VALUE_BOUNDS``, from ``dcfpb.bearing.bounds``) is refused: it is a
unit or column mistake, never a record.  Records are used as recorded.  A download's ``Scale Factor`` (0.01-100)
is reported in the record's
metadata (``peer_scale_factor``) and applied only with ``apply_scale_factor`` (config
``ground_motions.peer_apply_scale_factor``).  The ingest re-orders the components so that C1 has the larger
PGV, whatever file_c1/file_c2 say.  If the two files differ in DT, the coarser one is
linearly interpolated onto the finer step (noted in the record's ``note``).
Every defect raises GroundMotionInputError naming the CSV line and column or
the AT2 file and line.
"""

from __future__ import annotations

import codecs
import csv
import io
from pathlib import Path

import numpy as np

from dcfpb.bearing.bounds import BoundError, check
from dcfpb.bearing.intensity import resample
from dcfpb.ground_motions.at2 import parse_at2
from dcfpb.ground_motions.errors import GroundMotionInputError
from dcfpb.ground_motions.pairs import RawPair
from dcfpb.ground_motions.peer_download import LABELS, Download, download_rows, find_downloads

MAX_RSN_DIGITS = 18
"""Longest RSN read (the catalogue stores RSNs as 64-bit integers; PEER's have at most 5 digits)."""
YEARS = (1900, 2100)
"""Years an accelerogram can be from (the first strong-motion records are from the 1930s)."""
REQUIRED_COLUMNS = ("RSN", "file_c1", "file_c2", "M", "mechanism", "Rjb_km", "Vs30_m_s", "Tp_s", "event", "station")
OPTIONAL_COLUMNS = ("year", "Rrup_km")
VALUE_BOUNDS = {
    "M": "magnitude",
    "Rjb_km": "distance_km",
    "Rrup_km": "distance_km",
    "Vs30_m_s": "vs30_m_s",
    "scale_factor": "scale_factor",
}
"""Column -> quantity of ``dcfpb.bearing.bounds`` whose plausible range each value must lie in (M 0-10,
Vs30 50-5000 m/s, distances 0-2000 km, PEER's scale factor 0.01-100): a value outside it is refused."""


def normalise_mechanism(text: str) -> str:
    """'Reverse-Oblique' / 'reverse_oblique' -> 'reverse oblique'."""
    return " ".join(str(text).lower().replace("-", " ").replace("_", " ").split())


def metadata_path(peer_dir: str | Path, metadata_csv: str | Path) -> Path:
    """The metadata CSV ``load_peer_pairs`` looks for: ``metadata_csv``, relative to ``peer_dir`` unless absolute."""
    csv_path = Path(metadata_csv)
    return csv_path if csv_path.is_absolute() else Path(peer_dir) / csv_path


def input_files(peer_dir: str | Path, metadata_csv: str | Path) -> list[Path]:
    """What ``load_peer_pairs(peer_dir, metadata_csv, ...)`` reads, found before any record is read: the
    metadata CSV and ``peer_dir`` (a folder stands for every file below it: the AT2 files are read inside it
    only; or the one PEER .zip)."""
    return [metadata_path(peer_dir, metadata_csv), Path(peer_dir)]


def _downloads(peer_dir: Path, csv_path: Path) -> list[Download]:
    """The PEER downloads at ``peer_dir``; GroundMotionInputError when there are none (and no metadata CSV)."""
    downloads = find_downloads(peer_dir)
    if not downloads:
        raise GroundMotionInputError(
            f"{peer_dir}: no PEER download (_SearchResults.csv with its AT2 files, or "
            f"the .zip) and metadata CSV not found ({csv_path.name}): expected one of "
            f"them (see data/raw/peer/README.md)"
        )
    return downloads


def record_numbers(peer_dir: str | Path, metadata_csv: str | Path, mechanisms: dict[str, str]) -> list[int]:
    """The RSNs ``load_peer_pairs`` would read, from the validated metadata rows alone (no AT2 file is read)."""
    peer_dir = Path(peer_dir)
    csv_path = metadata_path(peer_dir, metadata_csv)
    known = {normalise_mechanism(k) for k in mechanisms}
    if csv_path.is_file() or not peer_dir.exists():
        return [values["RSN"] for _, values in read_metadata_csv(csv_path, known)]
    rows = download_rows(_downloads(peer_dir, csv_path))
    return [_row_values(d.label, line, row, known, labels=LABELS)["RSN"] for d, line, row in rows]


def load_peer_pairs(
    peer_dir: str | Path,
    metadata_csv: str | Path,
    mechanisms: dict[str, str],
    apply_scale_factor: bool = False,
    keep=None,
) -> list[RawPair]:
    """Every record at ``peer_dir``: from ``metadata_csv`` (relative to peer_dir unless absolute) if it
    exists, else from the PEER downloads (``_SearchResults.csv`` + AT2, folders or zips) found there.
    ``keep(rsn)``: read only the records it accepts (a record chunk); every row is validated all the same."""
    peer_dir = Path(peer_dir)
    csv_path = metadata_path(peer_dir, metadata_csv)
    known = {normalise_mechanism(k) for k in mechanisms}
    wanted = (lambda rsn: True) if keep is None else keep
    if csv_path.is_file() or not peer_dir.exists():
        rows = read_metadata_csv(csv_path, known)
        folder = Download(label=str(csv_path), text="", folder=peer_dir)
        return [
            _load_pair(folder.read, folder.where, str(csv_path), line, row, csv_path.name)
            for line, row in rows
            if wanted(row["RSN"])
        ]
    pairs = []
    for d, line, row in download_rows(_downloads(peer_dir, csv_path)):
        values = _row_values(d.label, line, row, known, labels=LABELS)
        if not wanted(values["RSN"]):
            continue
        pair = _load_pair(d.read, d.where, d.label, line, values, d.name, labels=LABELS)
        pair.meta["peer_scale_factor"] = values["scale_factor"]
        if apply_scale_factor and values["scale_factor"] == values["scale_factor"]:
            pair.acc_a_g = pair.acc_a_g * values["scale_factor"]
            pair.acc_b_g = pair.acc_b_g * values["scale_factor"]
            pair.meta["note"] = "; ".join(
                x for x in (pair.meta["note"], f"scaled by PEER's factor {values['scale_factor']:g}") if x
            )
        pairs.append(pair)
    return pairs


MAX_METADATA_BYTES = 16 * 2**20
"""Largest metadata CSV read (a row per record: 16 MB is ~100 000 records)."""


def decode_text(data: bytes, label: str) -> str:
    """Text of a user's CSV file: UTF-8 (a byte-order mark allowed) or UTF-16 with its byte-order mark.

    Another encoding (Latin-1, a Windows or Japanese code page) is refused by name, never guessed: a wrong
    guess would turn a station name into another one in silence.
    """
    if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        encoding, name = "utf-16", "UTF-16"
    else:
        encoding, name = "utf-8-sig", "UTF-8"
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        raise GroundMotionInputError(
            f"{label}: not {name} text (byte 0x{data[exc.start]:02x} at offset {exc.start}): "
            "save it as UTF-8 (Latin-1 and other code pages are not guessed)"
        ) from None


def read_metadata_csv(csv_path: Path, mechanisms: set[str]) -> list[tuple[int, dict]]:
    """Validated rows ``(line_number, values)`` of the metadata CSV."""
    if not csv_path.is_file():
        raise GroundMotionInputError(
            f"{csv_path}: metadata CSV not found: expected a file with columns "
            f"{','.join(REQUIRED_COLUMNS)} (see data/raw/peer/README.md)"
        )
    size = csv_path.stat().st_size
    if size > MAX_METADATA_BYTES:
        raise GroundMotionInputError(
            f"{csv_path}: {size / 2**20:.0f} MB, above {MAX_METADATA_BYTES // 2**20} MB: not a metadata CSV of records"
        )
    with io.StringIO(decode_text(csv_path.read_bytes(), str(csv_path)), newline="") as fh:
        reader = csv.DictReader(fh)
        try:
            fieldnames = reader.fieldnames
        except csv.Error as exc:
            raise GroundMotionInputError(
                f"{csv_path}:1: not a CSV header ({exc}): expected {','.join(REQUIRED_COLUMNS)}"
            ) from None
        header = [h.strip() for h in (fieldnames or [])]
        missing = [c for c in REQUIRED_COLUMNS if c not in header]
        if missing:
            raise GroundMotionInputError(
                f"{csv_path}:1: missing column(s) {', '.join(missing)}: expected header "
                f"{','.join(REQUIRED_COLUMNS)}[,{','.join(OPTIONAL_COLUMNS)}]"
            )
        rows, seen = [], {}
        for row in _csv_rows(reader, csv_path):
            line = reader.line_num
            if None in row:  # DictReader puts cells beyond the header under None
                raise GroundMotionInputError(
                    f"{csv_path}:{line}: {len(header) + len(row[None])} cells, the header has {len(header)}: "
                    "expected one cell per column (quote a name that holds a comma)"
                )
            row = {(k or "").strip(): (v or "").strip() for k, v in row.items()}
            values = _row_values(csv_path, line, row, mechanisms)
            if values["RSN"] in seen:
                raise GroundMotionInputError(
                    f"{csv_path}:{line}: column 'RSN': duplicate RSN {values['RSN']} "
                    f"(first on line {seen[values['RSN']]}): expected unique RSNs"
                )
            seen[values["RSN"]] = line
            rows.append((line, values))
    if not rows:
        raise GroundMotionInputError(f"{csv_path}: no records: expected at least one data row after the header")
    return rows


def _csv_rows(reader, label):
    """The rows of a ``csv`` reader; GroundMotionInputError naming ``label`` and the line on a malformed one."""
    while True:
        try:
            row = next(reader)
        except StopIteration:
            return
        except csv.Error as exc:  # e.g. a cell above csv.field_size_limit() (128 KiB): no name is that long
            raise GroundMotionInputError(
                f"{label}:{reader.line_num}: not a CSV row ({exc}): expected one record per line"
            ) from None
        yield row


def _check_text_fields(csv_path: Path | str, line: int, row: dict, mechanisms: set[str], name) -> str:
    """The row's RSN text once RSN, mechanism, both AT2 file names, event and station are checked."""
    rsn_text = row["RSN"]
    # ASCII digits only ('²' is a digit to str.isdigit, not to int), few enough for the catalogue's int64
    if not (rsn_text.isascii() and rsn_text.isdigit()) or len(rsn_text) > MAX_RSN_DIGITS or int(rsn_text) <= 0:
        raise GroundMotionInputError(
            f"{csv_path}:{line}: column '{name('RSN')}': expected a positive integer, got {rsn_text!r}"
        )
    mech = normalise_mechanism(row["mechanism"])
    if mech not in mechanisms:
        raise GroundMotionInputError(
            f"{csv_path}:{line}: column '{name('mechanism')}': unknown fault mechanism "
            f"{row['mechanism']!r}: expected one of {sorted(mechanisms)}"
        )
    for col in ("file_c1", "file_c2", "event", "station"):
        if not row[col]:
            raise GroundMotionInputError(f"{csv_path}:{line}: column '{name(col)}': expected a non-empty value")
    if row["file_c1"] == row["file_c2"]:
        raise GroundMotionInputError(
            f"{csv_path}:{line}: column '{name('file_c2')}': same AT2 file as "
            f"{name('file_c1')} ({row['file_c1']!r}): expected the other horizontal component"
        )
    return rsn_text


def _row_values(
    csv_path: Path | str, line: int, row: dict, mechanisms: set[str], labels: dict[str, str] | None = None
) -> dict:
    """Validated values of one record row; ``labels`` names the columns as the user's file does."""
    labels = labels or {}

    def name(col: str) -> str:
        return labels.get(col, col)

    def num(col: str, what: str, blank_ok: bool = False, minimum: float | None = None, strict: bool = False) -> float:
        text = row.get(col, "")
        if blank_ok and text in ("", "-"):
            return float("nan")
        try:
            val = float(text)
        except ValueError:
            raise GroundMotionInputError(
                f"{csv_path}:{line}: column '{name(col)}': expected {what}, got {text!r}"
            ) from None
        if not np.isfinite(val):
            raise GroundMotionInputError(
                f"{csv_path}:{line}: column '{name(col)}': expected a finite {what}, got {text!r}"
            )
        if minimum is not None and (val <= minimum if strict else val < minimum):
            raise GroundMotionInputError(f"{csv_path}:{line}: column '{name(col)}': expected {what}, got {text!r}")
        return val

    rsn_text = _check_text_fields(csv_path, line, row, mechanisms, name)
    year = num("year", "a year (integer)", blank_ok=True) if "year" in row else float("nan")
    if year == year and not (year == int(year) and YEARS[0] <= year <= YEARS[1]):
        raise GroundMotionInputError(
            f"{csv_path}:{line}: column '{name('year')}': expected a year (integer) from {YEARS[0]} to "
            f"{YEARS[1]}, or empty / '-' if not known, got {row['year']!r}"
        )
    values = {
        "RSN": int(rsn_text),
        "file_c1": row["file_c1"],
        "file_c2": row["file_c2"],
        "M": num("M", "a moment magnitude (number)"),
        "mechanism": row["mechanism"],
        "Rjb_km": num("Rjb_km", "a Joyner-Boore distance in km (number >= 0)", minimum=0.0),
        "Vs30_m_s": num("Vs30_m_s", "Vs30 in m/s (number > 0)", minimum=0.0, strict=True),
        "Tp_s": num(
            "Tp_s",
            "a pulse period in s (number > 0, or empty / '-' for no pulse)",
            blank_ok=True,
            minimum=0.0,
            strict=True,
        ),
        "event": row["event"],
        "station": row["station"],
        "year": -1 if year != year else int(year),
        "Rrup_km": (
            num("Rrup_km", "a rupture distance in km (number >= 0)", blank_ok=True, minimum=0.0)
            if "Rrup_km" in row
            else float("nan")
        ),
        "scale_factor": (
            num("scale_factor", "a positive number", blank_ok=True, minimum=0.0, strict=True)
            if "scale_factor" in row
            else float("nan")
        ),
    }
    for col, quantity in VALUE_BOUNDS.items():
        value = values[col]
        if value != value:  # NaN: not given (an optional column, '-' or empty)
            continue
        try:  # a metadata file has no --allow-implausible: M 1e308 or Vs30 in cm/s is a mistake, not a record
            check(f"{csv_path}:{line}: column '{name(col)}'", quantity, value, override=None)
        except BoundError as exc:
            raise GroundMotionInputError(str(exc)) from None
    return values


def _load_pair(
    read, where: str, label: str, line: int, row: dict, source_set: str, labels: dict[str, str] | None = None
) -> RawPair:
    """The two horizontal components of one row; ``read(name)`` returns an AT2 file's text."""
    comps = []
    for col in ("file_c1", "file_c2"):
        try:
            text = read(row[col])
        except FileNotFoundError:
            raise GroundMotionInputError(
                f"{label}:{line}: column '{(labels or {}).get(col, col)}': AT2 file {row[col]!r} not found in {where}"
            ) from None
        comps.append(parse_at2(text, f"{where}/{row[col]}"))
    a, b = comps
    note = ""
    dt = min(a.dt_s, b.dt_s)
    if not np.isclose(a.dt_s, b.dt_s, rtol=1e-6):
        note = f"components had DT {a.dt_s} s and {b.dt_s} s; interpolated linearly to {dt} s"
    try:
        acc_a = resample(a.acc_g, a.dt_s, dt)
        acc_b = resample(b.acc_g, b.dt_s, dt)
    except BoundError as exc:  # e.g. DT 0.02 s beside 1e-9 s: the pair would not fit in memory
        raise GroundMotionInputError(
            f"{label}:{line}: RSN {row['RSN']} ({row['file_c1']}, {row['file_c2']}): {exc}"
        ) from None
    meta = {k: row[k] for k in ("event", "station", "M", "mechanism", "Rjb_km", "Rrup_km", "Vs30_m_s", "Tp_s", "year")}
    meta.update(source="peer", source_set=source_set, note=note, pulse=0 if row["Tp_s"] != row["Tp_s"] else 1)
    return RawPair(
        rsn=row["RSN"], acc_a_g=acc_a, acc_b_g=acc_b, dt_s=dt, name_a=row["file_c1"], name_b=row["file_c2"], meta=meta
    )
