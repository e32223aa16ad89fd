"""Batches of decomposition cases: the Table 3-4 set (section 3.5-3.6) and the database (3.7).

* ``run_record_set``: records x target PGVs (C1 scaled, C2 by the same factor), one
  bearing -> ``value(record, pgv, quantity)``;
* ``run_database``: records as recorded x bearing variants (Table 3-5)
  -> ``value(bis, record, quantity)``.

Work is split one task per record over a process pool of ``workers`` processes
(fork start: the kernels are single-threaded, so ``workers`` = cores used).
"""

from __future__ import annotations

import logging
import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from ..bearing.constants import DT_S
from ..bearing.model import BearingModel
from ..ground_motions import Record, get_catalogue, load_record, scale_to_pgv
from ..ground_motions.catalogue import catalogue_rows
from ..ground_motions.chunks import record_chunk
from ..thesis import read_thesis_table
from .runs import QUANTITIES, QUANTITY_NAMES, decompose, run_views

log = logging.getLogger(__name__)

RECORD_COORDS = {
    # catalogue row key: (units, long_name)
    "event": ("1", "earthquake"),
    "station": ("1", "recording station"),
    "M": ("1", "moment magnitude"),
    "Rjb_km": ("km", "Joyner-Boore distance"),
    "Vs30_m_s": ("m/s", "Vs30"),
    "mechanism": ("1", "fault mechanism (source)"),
    "fault_class": ("1", "fault class SS|N|R (section 3.7.1)"),
    "magnitude_band": ("1", "magnitude band (section 3.7.1)"),
    "distance_class": ("1", "NF|SD|LD from Rjb (section 3.7.1)"),
    "nehrp_class": ("1", "NEHRP site class from Vs30"),
    "class": ("1", "main class NF65|NF70|NF75|SD|LD"),
}


@dataclass
class SetRecord:
    """A record of the studied set: thesis label (e.g. 'NCC') and the loaded record."""

    label: str
    record: Record


def quantity_coords() -> dict:
    names = list(QUANTITY_NAMES)
    return {
        "quantity": ("quantity", names, {"long_name": "result quantity"}),
        "quantity_units": ("quantity", [QUANTITIES[q][0] for q in names], {"long_name": "units of each quantity"}),
        "quantity_long_name": (
            "quantity",
            [QUANTITIES[q][1] for q in names],
            {"long_name": "meaning of each quantity"},
        ),
    }


# --------------------------------------------------------------------------- record selection
def _catalogue_list(catalogues) -> list:
    """None (embedded set), one path, or a sequence of them -> list, search order kept."""
    if catalogues is None or isinstance(catalogues, (str, Path)):
        return [catalogues]
    out = list(catalogues)
    return out or [None]


def _where(catalogues) -> str:
    return ", ".join(str(c) if c is not None else "the embedded FEMA P695 set" for c in _catalogue_list(catalogues))


def load_first(rsn: int, catalogues=None) -> Record:
    """Record ``rsn`` from the first catalogue that holds it (ValueError if none does)."""
    for cat in _catalogue_list(catalogues):
        try:
            return load_record(int(rsn), cat)
        except ValueError:
            continue
    raise ValueError(f"RSN {rsn} not in {_where(catalogues)}")


def resolve_set_records(
    labels: Sequence[str], table_csv: str | Path, catalogues=None
) -> tuple[list[SetRecord], list[dict]]:
    """Records named by thesis abbreviation (``table_csv``, e.g. Table 3-4) or 'RSN<n>'.

    Returns (present records in the given order, unavailable rows with ``label``, ``rsn``,
    ``reason``).  An abbreviation the table does not list raises ValueError (a config error);
    records the catalogues lack are reported, never replaced.
    """
    rows = {(r.get("abv") or "").upper(): r for r in read_thesis_table(Path(table_csv))}
    present, missing = [], []
    for label in labels:
        text = str(label).strip()
        if text.upper().startswith("RSN") and text[3:].isdigit():
            rsn = int(text[3:])
        elif text.upper() in rows:
            row = rows[text.upper()]
            rsn_text = row.get("rsn") or row.get("rsn_guess") or ""
            if row.get("peer_record") == "no" or not rsn_text.isdigit():
                missing.append({"label": text, "rsn": "", "reason": row.get("note") or "no PEER RSN"})
                continue
            rsn = int(rsn_text)
        else:
            raise ValueError(
                f"record {text!r}: not an abbreviation of {table_csv} ({', '.join(sorted(rows))}) nor 'RSN<number>'"
            )
        try:
            present.append(SetRecord(text, load_first(rsn, catalogues)))
        except ValueError as exc:
            missing.append({"label": text, "rsn": rsn, "reason": str(exc)})
    return present, missing


def thesis_table_records(csv_path: str | Path, catalogues=None) -> tuple[list[SetRecord], list[dict]]:
    """Every record of a thesis table CSV (e.g. ``src/dcfpb/data/thesis/thesis_table_3-4.csv``) the catalogues hold."""
    labels = [r.get("abv") for r in read_thesis_table(Path(csv_path)) if r.get("abv")]
    return resolve_set_records(labels, csv_path, catalogues)


def database_records(
    catalogues=None,
    rsns: Sequence[int] | None = None,
    passing_only: bool = True,
    chunk: tuple[int, int] | None = None,
) -> list[Record]:
    """Every catalogue record that passes the section 3.7.1 filters (M >= 6.5, PGV-C1 >= 200 mm/s).

    Several catalogues are merged, the first one winning for a repeated RSN.  ``rsns``
    restricts the selection (RSNs in no catalogue raise ValueError); ``chunk`` (k, n) keeps the records of
    record chunk k of n (``record_chunk``), which need be the only ones the catalogues hold.
    """
    return [load_record(rsn, cat) for rsn, cat in database_rows(catalogues, rsns, passing_only, chunk)]


def database_rows(
    catalogues=None,
    rsns: Sequence[int] | None = None,
    passing_only: bool = True,
    chunk: tuple[int, int] | None = None,
) -> list[tuple[int, object]]:
    """(RSN, catalogue) of the records ``database_records`` loads, in its order, without loading them."""
    seen: dict[int, tuple[dict, object]] = {}
    for cat in _catalogue_list(catalogues):
        for r in catalogue_rows(get_catalogue(cat)):
            seen.setdefault(int(r["rsn"]), (r, cat))
    mine = (lambda rsn: True) if chunk is None else (lambda rsn: record_chunk(rsn, chunk[1]) == chunk[0])
    if rsns is not None:
        wanted = [int(x) for x in dict.fromkeys(rsns) if mine(int(x))]
        unknown = set(wanted) - set(seen)
        if unknown:
            raise ValueError(f"database records {sorted(unknown)} are not in {_where(catalogues)}")
        keep = wanted
    else:
        keep = [rsn for rsn in seen if mine(rsn)]
    return [(rsn, seen[rsn][1]) for rsn in keep if not passing_only or seen[rsn][0]["passes_filters"]]


# --------------------------------------------------------------------------- bearing variants
def bis_label(model: BearingModel) -> str:
    """'IS-mu0-Tr-phi' of section 3.7.5, e.g. 'IS-0.075-6-400' (Tr rounded to 0.1 s)."""
    return f"IS-{model.mu0:g}-{round(model.Tb_s, 1):g}-{model.phi_mm:g}"


def bis_variants(
    base: BearingModel, mu0: Sequence[float] = (), Rs_mm: Sequence[float] = (), phi_mm: Sequence[float] = ()
) -> dict[str, BearingModel]:
    """The base bearing and its one-at-a-time variants of Table 3-5, keyed by ``bis_label``."""
    models = [base]
    models += [base.replace(mu0=float(v)) for v in mu0]
    models += [base.replace(Rs_mm=float(v)) for v in Rs_mm]
    models += [base.replace(phi_mm=float(v)) for v in phi_mm]
    out: dict[str, BearingModel] = {}
    for m in models:
        out.setdefault(bis_label(m), m)
    return out


# --------------------------------------------------------------------------- workers
def _set_task(args):
    rec, pgvs, model, dt_s, window = args
    rows = []
    for pgv in pgvs:
        factor, c1, c2 = scale_to_pgv(rec, pgv)
        res = decompose(c1, c2, rec.dt_s, model, dt_s, window)
        res.values.update(
            scale_factor=factor, pgv_c1_mm_s=factor * rec.pgv_c1_mm_s, pgv_c2_mm_s=factor * rec.pgv_c2_mm_s
        )
        rows.append([res.values[q] for q in QUANTITY_NAMES])
    return rows


def _database_task(args):
    rec, models, dt_s, window = args
    rows = []
    for model in models:
        res = decompose(rec.acc_c1_g, rec.acc_c2_g, rec.dt_s, model, dt_s, window)
        res.values.update(scale_factor=1.0, pgv_c1_mm_s=rec.pgv_c1_mm_s, pgv_c2_mm_s=rec.pgv_c2_mm_s)
        rows.append([res.values[q] for q in QUANTITY_NAMES])
    return rows


def _load_kernel() -> None:
    ag = np.zeros(8)
    ag[2] = 0.3
    run_views(ag, ag, DT_S, BearingModel(), DT_S)


def _map(fn: Callable, tasks: list, workers: int, progress: Callable[[int, int], None] | None):
    out = []
    if workers <= 1 or len(tasks) <= 1:
        for i, t in enumerate(tasks):
            out.append(fn(t))
            if progress:
                progress(i + 1, len(tasks))
        return out
    _load_kernel()  # once here, so the forked workers inherit it instead of each reading numba's cache
    # fork: a spawned child would re-run the calling script (Snakemake scripts have no __main__ guard)
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=ctx) as pool:
        for i, res in enumerate(pool.map(fn, tasks)):
            out.append(res)
            if progress:
                progress(i + 1, len(tasks))
    return out


def _record_coord_values(records: Sequence[Record]) -> dict:
    coords = {}
    for key, (units, long) in RECORD_COORDS.items():
        vals = [r.metadata.get(key) for r in records]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals if v is not None):
            arr = np.array([np.nan if v is None else float(v) for v in vals])
        else:
            arr = np.array(["" if v is None else str(v) for v in vals], dtype=object)
        coords[key] = ("record", arr, {"units": units, "long_name": long})
    coords["pgv_c1_unscaled_mm_s"] = (
        "record",
        np.array([r.pgv_c1_mm_s for r in records]),
        {"units": "mm/s", "long_name": "PGV of C1 as recorded"},
    )
    coords["pgv_c2_unscaled_mm_s"] = (
        "record",
        np.array([r.pgv_c2_mm_s for r in records]),
        {"units": "mm/s", "long_name": "PGV of C2 as recorded"},
    )
    return coords


def _model_attrs(model: BearingModel, prefix: str = "model_") -> dict:
    return {f"{prefix}{k}": (int(v) if isinstance(v, bool) else v) for k, v in model.describe().items()}


# --------------------------------------------------------------------------- batches
def run_record_set(
    records: Sequence[SetRecord],
    pgv_mm_s: Sequence[float],
    model: BearingModel,
    dt_s: float = DT_S,
    peak_window_tb: float = 0.5,
    workers: int = 1,
    unavailable: Sequence[dict] = (),
    progress=None,
) -> xr.Dataset:
    """``value(record, pgv, quantity)`` for every record scaled to every C1 PGV (mm/s)."""
    if not records:
        raise ValueError("run_record_set: no record to run (none of the requested records is available)")
    pgvs = [float(p) for p in pgv_mm_s]
    if not pgvs or any(not p > 0 for p in pgvs):
        raise ValueError(f"run_record_set: target PGVs must be positive mm/s values, got {list(pgv_mm_s)}")
    tasks = [(r.record, pgvs, model, dt_s, peak_window_tb) for r in records]
    rows = _map(_set_task, tasks, workers, progress)
    value = np.array(rows)  # record x pgv x quantity
    recs = [r.record for r in records]
    coords = {
        "record": (
            "record",
            np.array([r.rsn for r in recs]),
            {"units": "1", "long_name": "PEER record sequence number RSN"},
        ),
        "label": ("record", np.array([r.label for r in records], dtype=object), {"long_name": "thesis abbreviation"}),
        "pgv": ("pgv", np.array(pgvs), {"units": "mm/s", "long_name": "target PGV of C1"}),
        **quantity_coords(),
        **_record_coord_values(recs),
    }
    ds = xr.Dataset(
        {
            "value": (
                ("record", "pgv", "quantity"),
                value,
                {"units": "various (quantity_units)", "long_name": "decomposition result (units: quantity_units)"},
            )
        },
        coords=coords,
    )
    ds.attrs.update(
        _model_attrs(model),
        dt_s=dt_s,
        peak_window_Tb=peak_window_tb,
        unavailable_records="; ".join(
            f"{u['label']} ({u['rsn']}): {u['reason']}" if u["rsn"] != "" else f"{u['label']}: {u['reason']}"
            for u in unavailable
        ),
        n_unavailable=len(unavailable),
        unavailable_labels=",".join(str(u["label"]) for u in unavailable),
        unavailable_rsns=",".join(str(u["rsn"]) for u in unavailable),
    )
    return ds


def run_database(
    records: Sequence[Record],
    models: dict[str, BearingModel],
    dt_s: float = DT_S,
    peak_window_tb: float = 0.5,
    workers: int = 1,
    progress=None,
) -> xr.Dataset:
    """``value(bis, record, quantity)``: every record as recorded under every bearing variant."""
    if not records:
        raise ValueError("run_database: no record passes the selection")
    if not models:
        raise ValueError("run_database: no bearing variant given")
    labels = list(models)
    tasks = [(r, [models[k] for k in labels], dt_s, peak_window_tb) for r in records]
    rows = _map(_database_task, tasks, workers, progress)
    value = np.transpose(np.array(rows), (1, 0, 2))  # bis x record x quantity
    ms = [models[k] for k in labels]
    coords = {
        "bis": ("bis", np.array(labels, dtype=object), {"long_name": "bearing IS-mu0-Tr-phi (section 3.7.5)"}),
        "bis_mu0": (
            "bis",
            np.array([m.mu0 for m in ms]),
            {"units": "1", "long_name": "reference friction coefficient mu0"},
        ),
        "bis_Rs_mm": ("bis", np.array([m.Rs_mm for m in ms]), {"units": "mm", "long_name": "plate radius Rs"}),
        "bis_Tr_s": ("bis", np.array([m.Tb_s for m in ms]), {"units": "s", "long_name": "isolation period (eq 4-2)"}),
        "bis_phi_mm": ("bis", np.array([m.phi_mm for m in ms]), {"units": "mm", "long_name": "slider diameter"}),
        "record": (
            "record",
            np.array([r.rsn for r in records]),
            {"units": "1", "long_name": "PEER record sequence number RSN"},
        ),
        **quantity_coords(),
        **_record_coord_values(records),
    }
    ds = xr.Dataset(
        {
            "value": (
                ("bis", "record", "quantity"),
                value,
                {"units": "various (quantity_units)", "long_name": "decomposition result (units: quantity_units)"},
            )
        },
        coords=coords,
    )
    base = ms[0]
    ds.attrs.update(
        _model_attrs(base, "base_model_"),
        dt_s=dt_s,
        peak_window_Tb=peak_window_tb,
        base_bis=labels[0],
        n_records=len(records),
        note="records as recorded (unscaled); section 3.7.1 filters M >= 6.5, PGV-C1 >= 200 mm/s",
    )
    return ds


def case_histories(
    record: Record, pgv_mm_s: float, model: BearingModel, dt_s: float = DT_S, peak_window_tb: float = 0.5
) -> xr.Dataset:
    """Histories of the four runs of one case (Figs 3-25, 3-29): variables ``<var>_<run>``."""
    factor, c1, c2 = scale_to_pgv(record, pgv_mm_s)
    res = decompose(c1, c2, record.dt_s, model, dt_s, peak_window_tb, keep_runs=True)
    res.values.update(
        scale_factor=factor, pgv_c1_mm_s=factor * record.pgv_c1_mm_s, pgv_c2_mm_s=factor * record.pgv_c2_mm_s
    )
    data = {}
    for run, ds in res.runs.items():
        for var in ("ux", "uy", "speed", "T", "mu", "E_input"):
            da = ds[var]
            data[f"{var}_{run}"] = ("time", da.values, {**da.attrs, "run": run})
    out = xr.Dataset(data, coords={"time": res.runs["1D"]["time"]})
    out.attrs.update({f"result_{k}": v for k, v in res.values.items()})
    out.attrs.update(
        _model_attrs(model),
        rsn=record.rsn,
        target_pgv_mm_s=float(pgv_mm_s),
        dt_s=dt_s,
        peak_window_Tb=peak_window_tb,
        event=str(record.metadata.get("event", "")),
        station=str(record.metadata.get("station", "")),
    )
    return out


def values_table(ds: xr.Dataset):
    """The ``value`` array as a long pandas DataFrame (one row per case, one column per quantity)."""
    da = ds["value"]
    df = da.to_pandas() if da.ndim == 2 else da.to_dataframe().value.unstack("quantity")
    return df
