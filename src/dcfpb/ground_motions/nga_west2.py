"""Shipped PEER NGA-West2 records of the thesis (``data/raw/nga_west2/``, ingest source ``nga_west2``).

The folder (config ``ground_motions.nga_west2_dir``) holds both horizontal AT2 components of the thesis
records the FEMA P695 set lacks (Tables 2-4, 3-4, 4-2..4-6) and ``SOURCES.csv``, one row per
file: ``rsn, component_file, repo, path, commit, npts, dt, header_event_station_line`` (where
each file came from and its NPTS / DT).  No PEER ``_SearchResults.csv`` comes with them, so the
record metadata are those the thesis prints in ``src/dcfpb/data/thesis/thesis_table_*.csv``
(``ground_motions.thesis_tables_dir``): M, mechanism, Rjb, Vs30 and Tp from Tables 4-2..4-6 (empty
``tp_s`` = no pulse, as printed '-'), else event, station and Rjb of Tables 2-4 / 3-4.  A value
the thesis does not print stays empty (NaN / ''): such a record gets no class (RSN 1549, TC1,
has no magnitude in the thesis) but serves the chapter 2-3 stages, which pick records by RSN.

Every file is checked before any catalogue is written: the values must match the file's own NPTS
header (a truncated file is refused) and the NPTS / DT of ``SOURCES.csv``.  Header variants read:
``NPTS=  4096, DT=``, ``NPTS=   4096  DT=`` (no comma), ``NPTS =   7500 , DT =`` and CRLF line ends.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from dcfpb.bearing.bounds import BoundError
from dcfpb.bearing.intensity import resample
from dcfpb.ground_motions.at2 import parse_at2
from dcfpb.ground_motions.errors import GroundMotionInputError
from dcfpb.ground_motions.pairs import RawPair
from dcfpb.thesis import read_thesis_table

SOURCES_CSV = "SOURCES.csv"
SOURCES_COLUMNS = ("rsn", "component_file", "repo", "path", "commit", "npts", "dt")
CLASS_TABLES = ("4-2", "4-3", "4-4", "4-5", "4-6")
"""Thesis tables with the full record metadata (M, mechanism, Rjb, Vs30, Tp), one per class."""
NAME_TABLES = ("3-4", "2-4")
"""Thesis tables that name a record by abbreviation (chapters 2-3): event, station and (3-4) Rjb."""


def project_dir(configured: str | Path) -> Path:
    """``configured`` as given when it exists or is absolute, else the project's folder beside the package."""
    d = Path(configured)
    if d.exists() or d.is_absolute():
        return d
    return Path(__file__).resolve().parents[3] / d


def read_sources(folder: str | Path) -> dict[int, list[dict]]:
    """Rows of ``SOURCES.csv`` per RSN (two components each), validated; GroundMotionInputError names the line."""
    path = Path(folder) / SOURCES_CSV
    if not path.is_file():
        raise GroundMotionInputError(
            f"{path}: not found: expected the list of the shipped AT2 files ({','.join(SOURCES_COLUMNS)})"
        )
    out: dict[int, list[dict]] = {}
    with open(path, newline="", encoding="utf-8-sig") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in SOURCES_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise GroundMotionInputError(f"{path}:1: missing column(s) {', '.join(missing)}")
        for row in reader:
            line = reader.line_num
            row = {k: (v or "").strip() for k, v in row.items() if k}
            try:
                rsn, npts, dt = int(row["rsn"]), int(row["npts"]), float(row["dt"])
            except ValueError:
                raise GroundMotionInputError(
                    f"{path}:{line}: expected integer rsn and npts and a number dt, got "
                    f"{row['rsn']!r}, {row['npts']!r}, {row['dt']!r}"
                ) from None
            out.setdefault(rsn, []).append({**row, "rsn": rsn, "npts": npts, "dt": dt, "line": line})
    for rsn, comps in out.items():
        if len(comps) != 2:
            raise GroundMotionInputError(
                f"{path}:{comps[0]['line']}: RSN {rsn} has {len(comps)} component files: expected 2 horizontals"
            )
    return out


def thesis_table_path(tables_dir: str | Path, table: str) -> Path:
    """The file ``thesis_table_<table>.csv`` in ``tables_dir`` that ``thesis_metadata`` reads."""
    return Path(tables_dir) / f"thesis_table_{table}.csv"


def input_files(folder: str | Path, tables_dir: str | Path, rsns=None) -> list[Path]:
    """Every file ``load_nga_west2_pairs(folder, tables_dir, rsns)`` reads, found before any record is read.

    ``SOURCES.csv``, each AT2 file it lists (it may name a file outside the folder; only those of
    ``rsns`` when given) and the thesis tables of the metadata; GroundMotionInputError for a
    SOURCES.csv that cannot be read or an RSN it does not list.
    """
    folder = project_dir(folder)
    tables_dir = project_dir(tables_dir)
    files = [folder / SOURCES_CSV]
    if files[0].is_file():
        sources = read_sources(folder)
        files += [folder / c["component_file"] for rsn in _selected(sources, folder, rsns) for c in sources[rsn]]
    files += [thesis_table_path(tables_dir, t) for t in (*CLASS_TABLES, *NAME_TABLES)]
    return files


def thesis_metadata(tables_dir: str | Path) -> dict[int, dict]:
    """Record metadata printed by the thesis, per RSN (Tables 4-2..4-6 first, then 3-4 and 2-4)."""
    tables_dir = Path(tables_dir)
    meta: dict[int, dict] = {}
    for table in CLASS_TABLES:
        for row in read_thesis_table(thesis_table_path(tables_dir, table), error=GroundMotionInputError):
            if not row.get("rsn", "").isdigit():
                continue
            meta.setdefault(
                int(row["rsn"]),
                {
                    "event": row["earthquake"],
                    "station": row["station"],
                    "M": _num(row.get("M")),
                    "mechanism": row.get("mechanism", ""),
                    "Rjb_km": _num(row.get("rjb_km")),
                    "Vs30_m_s": _num(row.get("vs30_m_s")),
                    "Tp_s": _num(row.get("tp_s")),
                    "pulse": 1 if row.get("tp_s") else 0,
                    "source_pgv_max_mm_s": 1000.0 * _num(row.get("pgv_c1_m_s")),
                    "source_pga_max_g": _num(row.get("pga_c1_m_s2")) / 9.80665,
                    "source_set": f"thesis Table {table}",
                },
            )
    for table in NAME_TABLES:
        for row in read_thesis_table(thesis_table_path(tables_dir, table), error=GroundMotionInputError):
            rsn = row.get("rsn") or row.get("rsn_guess") or ""
            if not rsn.isdigit() or int(rsn) in meta:
                continue
            meta[int(rsn)] = {
                "event": row["earthquake"],
                "station": row["station"],
                "Rjb_km": _num(row.get("rjb_km")),
                "source_set": f"thesis Table {table} ({row.get('abv', '')})",
            }
    return meta


def _num(text) -> float:
    try:
        return float(text) if text not in (None, "", "-") else float("nan")
    except ValueError:
        return float("nan")


def _selected(sources: dict[int, list[dict]], folder: Path, rsns=None) -> list[int]:
    """The RSNs of ``sources`` to read, ascending: all of them, or ``rsns`` (each must be listed)."""
    if rsns is None:
        return sorted(sources)
    unknown = sorted(set(map(int, rsns)) - set(sources))
    if unknown:
        raise GroundMotionInputError(
            f"{folder / SOURCES_CSV}: RSN {', '.join(map(str, unknown))} not listed: expected one of {sorted(sources)}"
        )
    return sorted(set(map(int, rsns)))


def load_nga_west2_pairs(folder: str | Path, tables_dir: str | Path, rsns=None) -> list[RawPair]:
    """Every record of ``SOURCES.csv`` in ``folder`` (or those of ``rsns``) with the thesis's metadata, in RSN
    order.

    Raises GroundMotionInputError (one line naming the file) for a file that is missing, malformed,
    truncated (fewer values than its NPTS header) or disagrees with SOURCES.csv on NPTS / DT, and for
    an RSN the thesis tables do not list.
    """
    folder = project_dir(folder)
    sources = read_sources(folder)
    meta = thesis_metadata(project_dir(tables_dir))
    pairs = []
    for rsn in _selected(sources, folder, rsns):
        if rsn not in meta:
            raise GroundMotionInputError(
                f"{folder / SOURCES_CSV}:{sources[rsn][0]['line']}: RSN {rsn} is in no thesis table "
                f"(dcfpb/data/thesis/thesis_table_*.csv): expected a thesis record, whose metadata the thesis prints"
            )
        comps = [_read_component(folder, c) for c in sources[rsn]]
        a, b = comps
        dt = min(a.dt_s, b.dt_s)
        note = "metadata from the thesis tables; components as recorded"
        if not np.isclose(a.dt_s, b.dt_s, rtol=1e-6):
            note += f"; components had DT {a.dt_s} s and {b.dt_s} s, interpolated linearly to {dt} s"
        m = {
            "source": "nga_west2",
            "note": note,
            "pulse": -1,
            **meta[rsn],
        }
        try:
            acc_a, acc_b = resample(a.acc_g, a.dt_s, dt), resample(b.acc_g, b.dt_s, dt)
        except BoundError as exc:  # e.g. DT 0.02 s beside 1e-9 s: the pair would not fit in memory
            raise GroundMotionInputError(
                f"{folder / SOURCES_CSV}:{sources[rsn][0]['line']}: RSN {rsn} ({a.path}, {b.path}): {exc}"
            ) from None
        pairs.append(
            RawPair(
                rsn=rsn,
                acc_a_g=acc_a,
                acc_b_g=acc_b,
                dt_s=dt,
                name_a=sources[rsn][0]["component_file"],
                name_b=sources[rsn][1]["component_file"],
                meta=m,
            )
        )
    return pairs


def _read_component(folder: Path, src: dict):
    path = folder / src["component_file"]
    if path.exists() and not path.is_file():  # a FIFO would block the read forever
        raise GroundMotionInputError(
            f"{path}: AT2 file listed in {SOURCES_CSV} (line {src['line']}) is not a regular file"
        )
    if not path.is_file():
        raise GroundMotionInputError(f"{path}: AT2 file listed in {SOURCES_CSV} (line {src['line']}) not found")
    rec = parse_at2(path.read_text(encoding="utf-8", errors="replace"), str(path))
    if rec.npts != src["npts"] or not np.isclose(rec.dt_s, src["dt"], rtol=1e-6):
        raise GroundMotionInputError(
            f"{path}: {rec.npts} values at DT {rec.dt_s:g} s, but {SOURCES_CSV} line {src['line']} says "
            f"NPTS {src['npts']}, DT {src['dt']:g} s: expected the file as listed"
        )
    return rec
