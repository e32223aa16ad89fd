"""Pipeline entry points of the ground-motion stage (one per workflow step).

``cfg`` is the whole pipeline config (its ``ground_motions:`` part is used) or the ``ingest``
dict itself; missing keys take the ground_motions defaults of the pipeline schema (``merge_config``).
Every output is written to a temp file and renamed, so a failed step leaves no file.
All input errors raise :class:`GroundMotionInputError` before anything is written.
"""

from __future__ import annotations

import os
from pathlib import Path

import xarray as xr

from dcfpb.ground_motions import fema, nga_west2, peer
from dcfpb.ground_motions.availability import availability_rows, to_csv, to_markdown
from dcfpb.ground_motions.catalogue import (
    build_catalogue,
    catalogue_rows,
    open_catalogue,
    write_catalogue,
)
from dcfpb.ground_motions.chunks import record_chunk
from dcfpb.ground_motions.config import band_problem, merge_config
from dcfpb.ground_motions.errors import GroundMotionInputError
from dcfpb.ground_motions.fema import fema_version, load_fema_pairs
from dcfpb.ground_motions.nga_west2 import load_nga_west2_pairs
from dcfpb.ground_motions.peer import load_peer_pairs

SOURCES = ("fema_p695", "nga_west2", "peer")


def build_source(cfg: dict, source: str = "fema_p695", rsns=None, chunk: tuple[int, int] | None = None) -> xr.Dataset:
    """Catalogue dataset of one source: ``fema_p695`` (embedded), ``nga_west2`` (the shipped thesis records,
    ground_motions.nga_west2_dir, metadata from the thesis tables) or ``peer`` (the user's downloads,
    ground_motions.peer_dir).
    rsns: only these records (``nga_west2``: one catalogue per record, so an edited record reruns its own jobs).
    chunk: (c, n), only the records of record chunk c of n (``peer``: ``ground_motions.peer_chunks`` jobs).

    GroundMotionInputError before any record is read for bands that are empty or overlap (``band_problem``)."""
    cfg = merge_config(cfg)
    problem = band_problem(cfg)
    if problem is not None:
        raise GroundMotionInputError(f"config {problem}")
    if rsns is not None and source != "nga_west2":
        raise GroundMotionInputError(f"ground-motion source {source!r}: records are read per source, not per RSN")
    if chunk is not None and source != "peer":
        raise GroundMotionInputError(f"ground-motion source {source!r}: records are read per source, not per chunk")
    if source == "fema_p695":
        pairs = load_fema_pairs(cfg["fema_sets"])
        attrs = {
            "source": source,
            "source_package": f"fema-p695 {fema_version()}",
            "source_sets": ",".join(cfg["fema_sets"]),
            "source_variable": "RecordedAcceleration (unscaled)",
        }
    elif source == "nga_west2":
        pairs = load_nga_west2_pairs(cfg["nga_west2_dir"], cfg["thesis_tables_dir"], rsns)
        attrs = {
            "source": source,
            "source_dir": str(cfg["nga_west2_dir"]),
            "source_metadata": "thesis tables " + str(cfg["thesis_tables_dir"]) + "/thesis_table_*.csv",
            "source_variable": "PEER NGA-West2 AT2 acceleration (unscaled)",
        }
    elif source == "peer":
        scaled = bool(cfg["peer_apply_scale_factor"])
        keep = None if chunk is None else (lambda rsn: record_chunk(rsn, chunk[1]) == chunk[0])
        pairs = load_peer_pairs(cfg["peer_dir"], cfg["peer_metadata"], cfg["mechanism_classes"], scaled, keep)
        attrs = {
            "source": source,
            "source_dir": str(cfg["peer_dir"]),
            "source_metadata": str(cfg["peer_metadata"]),
            "source_variable": "PEER NGA-West2 AT2 acceleration "
            + ("(scaled by PEER's Scale Factor)" if scaled else "(unscaled)"),
        }
    else:
        raise GroundMotionInputError(f"ground-motion source {source!r}: expected one of {list(SOURCES)}")
    return build_catalogue(pairs, cfg, attrs)


def source_inputs(cfg: dict, source: str = "fema_p695", rsns=None) -> list[tuple[str, Path]]:
    """(label, path) of every file ``build_source(cfg, source)`` reads, as its reader finds them, before
    any record is read (a folder stands for every file below it); label ``source <name>``.

    What an output must not be: ``run_ingest`` (and ``dcfpb gm ingest``) refuse an output that is,
    or links to, one of them.  GroundMotionInputError for an unknown source or a file list that
    cannot be read.
    """
    cfg = merge_config(cfg)
    if source == "fema_p695":
        files = fema.input_files(cfg["fema_sets"])
    elif source == "nga_west2":
        files = nga_west2.input_files(cfg["nga_west2_dir"], cfg["thesis_tables_dir"], rsns)
    elif source == "peer":
        files = peer.input_files(cfg["peer_dir"], cfg["peer_metadata"])
    else:
        raise GroundMotionInputError(f"ground-motion source {source!r}: expected one of {list(SOURCES)}")
    return [(f"source {source}", Path(f)) for f in files]


def check_not_an_input(out: str | os.PathLike, cfg: dict, source: str, label: str = "output") -> None:
    """OutputPathError (``dcfpb.audit.provenance``) if ``out`` is, or links to, a file ``source`` reads."""
    from dcfpb.audit.provenance import check_distinct

    check_distinct([(label, out)], source_inputs(cfg, source))


def run_ingest(cfg: dict, out_nc: str, source: str = "fema_p695") -> dict[str, int]:
    """Build the catalogue of ``source`` and write it to ``out_nc`` (netCDF); returns counts per class.

    An ``out_nc`` that is one of the source's own files (``source_inputs``) is refused before any
    record is read.
    """
    check_not_an_input(out_nc, cfg, source)
    ds = build_source(cfg, source)
    write_catalogue(ds, out_nc)
    return class_counts(catalogue_rows(ds))


def run_availability(cfg: dict, catalogue_nc: str | list[str], out_md: str, out_csv: str) -> list[dict]:
    """Write the availability report (markdown + CSV) for one or more catalogues; returns the CSV rows."""
    cfg = merge_config(cfg)
    paths = [catalogue_nc] if isinstance(catalogue_nc, (str, os.PathLike)) else list(catalogue_nc)
    records = [r for p in paths for r in catalogue_rows(open_catalogue(p))]
    rows = availability_rows(records, cfg["thesis_tables_dir"], cfg)
    md = to_markdown(rows, records, [str(p) for p in paths], cfg)
    write_text_atomic(out_csv, to_csv(rows))
    write_text_atomic(out_md, md)
    return rows


def class_counts(records: list[dict]) -> dict[str, int]:
    """Number of records per main class ('none' = no class)."""
    out: dict[str, int] = {}
    for r in records:
        key = r["class"] or "none"
        out[key] = out.get(key, 0) + 1
    return out


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write text to path atomically (``dcfpb.audit.provenance.atomic_target``: temp file + rename)."""
    from dcfpb.audit.provenance import atomic_target

    with atomic_target(path) as tmp:
        Path(tmp).write_text(text, encoding="utf-8", newline="")
