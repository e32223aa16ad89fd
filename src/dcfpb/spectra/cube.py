"""The spectra cube: peak responses of every record x mu_n x Tb x dims x model (sections 4.4-4.6).

``compute_spectra`` runs the grid through the batch kernel and returns one
``xarray.Dataset`` (``results/spectra/spectra.nc``):

* ``d_mm(record, mu_n, Tb_s, dims, model)``: max resultant bearing displacement;
* ``a_g(record, mu_n, Tb_s, dims, model)``: max superstructure acceleration |F|/m in g;
* ``T_max_c(...)``: max contact temperature of the run;
* ``d_txy_mm``, ``a_txy_g`` ``(record, mu_n, Tb_s, model)``: the eta_T run (C1 with
  the 2D temperature history, section 3.5.3);
* ``mu0(mu_n, model)`` of the table's ``mu0_source`` (attribute; ``dcfpb.bearing.mu0_source.mu0_for_mu_n``)
  with ``mu0_extrapolated(mu_n)``, ``Rs_mm(Tb_s)``, record metadata (``cls`` = class by our
  classifier, ``thesis_cls`` = class whose thesis table lists the record, M, Rjb, Tp, ...) as coordinates,
  and per class ``n_records`` (classified), ``n_records_thesis_tables``, ``n_thesis_table`` (listed),
  ``thesis_records_missing`` with ``class_note`` (why a class is empty).  The cube holds the records of
  both record sets (``dcfpb.spectra.records``), each simulated once.

Cells a model was not run for (precise outside ``precise_classes``) are NaN, and so are the
cells of a mu_n whose mu0 the source refused (NaN in the mu0 table).
"""

from __future__ import annotations

import logging
import time

import numba
import numpy as np
import xarray as xr

from ..audit.provenance.attributes import required_attr
from ..bearing.law_file import law_record, resolve_law
from ..bearing.model import BearingModel
from ..bearing.mu0_source import mu0_source_of
from ..ground_motions.catalogue import RECORD_FIELDS
from . import batch as B
from .cell_store import CellStore, record_keys, run_batch_stored
from .friction_table import mu0_table
from .grid import SpectraGrid
from .records import ClassRecords, class_names, class_variables, load_pairs

log = logging.getLogger(__name__)

# relative cost per step of the models (measured on the NF65 records; sets job order only)
_COST = {"simplified": 1.0, "precise": 5.0}


def bearing(grid: SpectraGrid, model: str, mu0: float, tb_index: int) -> BearingModel:
    """The DCFP bearing of one grid cell (phi, 60 MPa, Rs of eq 4-2)."""
    spacing = grid.grid_spacing_1d_mm if model == "precise" else None
    return BearingModel(
        phi_mm=grid.phi_mm,
        Rs_mm=float(grid.Rs_mm[tb_index]),
        mu0=float(mu0),
        model=model,
        pressure_mpa=grid.pressure_mpa,
        T0_c=grid.T0_c,
        grid_spacing_mm=spacing,
        grid_extent_mm=grid.grid_extent_mm,
        law=grid.law,
        heat_partition=grid.heat_partition,
    )


def check_mu0_table(mu0: xr.Dataset, grid: SpectraGrid) -> xr.Dataset:
    """``mu0`` if it covers the grid's mu_n and models (ValueError otherwise)."""
    have = [float(v) for v in mu0["mu_n"].values]
    missing = [m for m in grid.mu_n if not any(abs(m - h) < 1e-12 for h in have)]
    models = [m for m in grid.models if m not in [str(x) for x in mu0["model"].values]]
    if missing or models:
        raise ValueError(f"mu0 table does not cover the grid: missing mu_n {missing}, models {models}")
    if float(required_attr(mu0, "phi_mm", "the slider diameter of the mu0 table (mm)")) != grid.phi_mm:
        raise ValueError(f"mu0 table is for phi {mu0.attrs['phi_mm']} mm, the grid for {grid.phi_mm} mm")
    return mu0.sel(model=list(grid.models)).sel(mu_n=list(grid.mu_n), method="nearest")


def plan_jobs(cr: ClassRecords, grid: SpectraGrid, precise_classes, mu0=None) -> list[tuple]:
    """(record index, class, model name, i_mu, i_tb) of every job, costliest first.

    mu0: {model: mu0 per mu_n}; a mu_n whose mu0 is NaN (refused by its source) gets no job.
    """
    jobs = []
    for i, (_, _, meta, cls, thesis_cls) in enumerate(cr.records()):
        for model in grid.models:
            if model == "precise" and cls not in precise_classes and thesis_cls not in precise_classes:
                continue
            for i_mu in range(len(grid.mu_n)):
                if mu0 is not None and not np.isfinite(mu0[model][i_mu]):
                    continue
                for i_tb in range(len(grid.Tb_s)):
                    jobs.append((i, cls or thesis_cls, model, i_mu, i_tb, _COST[model] * float(meta["duration_s"])))
    jobs.sort(key=lambda j: -j[5])
    return [j[:5] for j in jobs]


def compute_spectra(
    cr: ClassRecords,
    grid: SpectraGrid,
    precise_classes=("NF65",),
    threads: int = 1,
    calibration: str = "per_model",
    runs: int = B.RUN_ALL,
    batch_size: int = 400,
    mu0: xr.Dataset | None = None,
    mu0_source: str = "thesis",
    store: CellStore | None = None,
) -> xr.Dataset:
    """Run the whole grid (simplified for every class, precise for ``precise_classes``) and build the cube.

    mu0: a ``mu0_table`` computed before for this grid (its ``mu0_source`` is used); else one is
    computed here for ``mu0_source`` ("thesis" points or "calibrated" T05, ``mu0_for_mu_n``).
    store: cells computed before are read from it, new ones added (``dcfpb.spectra.cell_store``); None runs all.
    """
    t_start = time.perf_counter()
    table = mu0_table(grid, calibration, mu0_source) if mu0 is None else check_mu0_table(mu0, grid)
    calibration = required_attr(table, "mu0_calibration", "'per_model' or 'simplified'")
    mu0_source = mu0_source_of(table)
    log.info(
        "mu0 (source %s, calibration %s): %s",
        mu0_source,
        calibration,
        {m: [round(float(v), 5) for v in table["mu0"].sel(model=m).values] for m in grid.models},
    )
    pairs = load_pairs(cr)
    packed = B.pack_records([(rec.acc_c1_g, rec.acc_c2_g, rec.dt_s) for _, _, rec in pairs], grid.dt_s)
    mu0 = {m: table["mu0"].sel(model=m).values for m in grid.models}
    jobs = plan_jobs(cr, grid, precise_classes, mu0)
    threads = max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS))
    numba.set_num_threads(threads)
    t_runs = time.perf_counter()
    reused = store.reused if store is not None else 0
    res, steps = _run_jobs(jobs, packed, len(pairs), grid, mu0, runs, batch_size, t_runs, store)
    runtime = time.perf_counter() - t_runs
    n_runs = len(jobs) * bin(runs).count("1")
    n_stored = ((store.reused if store is not None else 0) - reused) * bin(runs).count("1")
    ds = assemble_cube(res, cr, pairs, grid, table, runs)
    ds.attrs.update(
        n_jobs=len(jobs),
        n_runs=n_runs,
        runtime_s=round(runtime, 3),
        total_time_s=round(time.perf_counter() - t_start, 3),
        threads=threads,
        runs_per_s=round(n_runs / runtime, 2) if runtime > 0 else float("nan"),
        steps_per_s=round(steps * bin(runs).count("1") / runtime, 1) if runtime > 0 else float("nan"),
        precise_classes=",".join(c for c in precise_classes if c in cr.members or c in cr.thesis_members),
        mu0_source=mu0_source,
        mu0_calibration=calibration,
        dt_s=grid.dt_s,
        phi_mm=grid.phi_mm,
        pressure_mpa=grid.pressure_mpa,
        T0_c=grid.T0_c,
        grid_spacing_1d_mm=grid.grid_spacing_1d_mm,
        grid_spacing_2d_mm=grid.grid_spacing_2d_mm,
        grid_extent_mm=grid.grid_extent_mm,
        vertical_ratio=grid.vertical_ratio,
        ground_motion_scaling="none",
        heat_partition=grid.heat_partition,
        **law_record(resolve_law(grid.law)),
    )
    log.info(
        "spectra: %d runs (%d of them read from the cell store) in %.1f s on %d thread(s)",
        n_runs,
        n_stored,
        runtime,
        threads,
    )
    return ds


def _run_jobs(jobs, packed, n_rec, grid: SpectraGrid, mu0: dict, runs: int, batch_size: int, t_runs: float, store):
    """(results (record, mu_n, Tb, model, N_OUT), steps run) of ``jobs`` through the batch kernel, in batches;
    the cells ``store`` holds are read from it."""
    res = np.full((n_rec, len(grid.mu_n), len(grid.Tb_s), len(grid.models), B.N_OUT), np.nan)
    record_key = record_keys(packed) if store is not None else None
    steps = 0
    with numba.parallel_chunksize(1):  # jobs differ 6x in length: hand them out one by one
        for start in range(0, len(jobs), batch_size):
            chunk = jobs[start : start + batch_size]
            models = [bearing(grid, m, mu0[m][i_mu], i_tb) for _, _, m, i_mu, i_tb in chunk]
            models_2d = [
                b.replace(grid_spacing_mm=grid.grid_spacing_2d_mm) if b.model == "precise" else b for b in models
            ]
            job_rec = [j[0] for j in chunk]
            out, ran = run_batch_stored(store, record_key, packed, job_rec, models, grid.dt_s, runs, models_2d)
            for (r, _, m, i_mu, i_tb), row in zip(chunk, out, strict=False):
                res[r, i_mu, i_tb, grid.models.index(m)] = row
            steps += int(packed["rec_len"][np.asarray(job_rec)[ran]].sum())  # the steps the kernel ran
            log.info(
                "spectra: %d/%d jobs done (%.1f s)",
                min(start + batch_size, len(jobs)),
                len(jobs),
                time.perf_counter() - t_runs,
            )
    return res, steps


def _both(res, c1: int, c2: int) -> np.ndarray:
    """The 1D and 2D outputs of the batch results stacked along ``dims``."""
    return np.stack([res[..., c1], res[..., c2]], axis=3)


def _response_variables(res, grid: SpectraGrid, table: xr.Dataset) -> dict:
    """Peak responses of every cell (1D, 2D and the eta_T run of section 3.5.3) and the mu0 they ran with."""
    dims5 = ("record", "mu_n", "Tb_s", "dims", "model")
    dims4 = ("record", "mu_n", "Tb_s", "model")
    data = {
        "d_mm": (
            dims5,
            _both(res, B.OUT_D1, B.OUT_D2),
            {"units": "mm", "long_name": "max resultant bearing displacement d"},
        ),
        "a_g": (
            dims5,
            _both(res, B.OUT_A1, B.OUT_A2),
            {"units": "g", "long_name": "max superstructure acceleration |F|/m"},
        ),
        "T_max_c": (dims5, _both(res, B.OUT_T1, B.OUT_T2), {"units": "degC", "long_name": "max contact temperature"}),
        "off_grid_steps": (
            dims5,
            _both(res, B.OUT_OFF1, B.OUT_OFF2),
            {"units": "1", "long_name": "steps with the slider off the precise monitor grid"},
        ),
        "d_txy_mm": (
            dims4,
            res[..., B.OUT_DT],
            {
                "units": "mm",
                "long_name": "max displacement under C1 with the 2D temperature history (d_Txy, section 3.5.3)",
            },
        ),
        "a_txy_g": (
            dims4,
            res[..., B.OUT_AT],
            {"units": "g", "long_name": "max |F|/m under C1 with the 2D temperature history (a_Txy)"},
        ),
        "mu0": (("mu_n", "model"), table["mu0"].values, dict(table["mu0"].attrs)),
        "mu_n_check": (("mu_n", "model"), table["mu_n_check"].values, dict(table["mu_n_check"].attrs)),
        "mu0_extrapolated": (
            "mu_n",
            (table["mu0_extrapolated"].values if "mu0_extrapolated" in table else np.zeros(len(grid.mu_n), dtype=bool)),
            {"units": "1", "long_name": "mu0 lies outside the thesis's published points (extended / proportional)"},
        ),
    }
    for name in ("mu0_thesis", "mu0_thesis_basis", "mu0_thesis_extrapolated", "mu0_calibrated", "mu0_published"):
        if name in table:  # both sources side by side (Tables 4-7, 4-9, 4-10)
            data[name] = (table[name].dims, table[name].values, dict(table[name].attrs))
    return data


def _cube_coords(cr: ClassRecords, pairs, grid: SpectraGrid, classes: list) -> dict:
    """The grid axes (record, mu_n, Tb, dims, model), Rs of eq 4-2, the classes and the records' metadata."""
    rsns = [rsn for rsn, _, _ in pairs]
    records = {r[0]: r for r in cr.records()}
    meta = {rsn: r[2] for rsn, r in records.items()}
    coords = {
        "record": (
            "record",
            np.array(rsns, dtype=np.int64),
            {"units": "1", "long_name": "PEER record sequence number (RSN)"},
        ),
        "mu_n": ("mu_n", np.asarray(grid.mu_n), {"units": "1", "long_name": "nominal friction coefficient (eq 4-1)"}),
        "Tb_s": ("Tb_s", np.asarray(grid.Tb_s), {"units": "s", "long_name": "isolation period (eq 4-2)"}),
        "dims": ("dims", np.array([1, 2]), {"units": "1", "long_name": "1: C1 alone, 2: pair (C1, C2)"}),
        "model": ("model", list(grid.models), {"long_name": "friction/heat model"}),
        "Rs_mm": ("Tb_s", grid.Rs_mm, {"units": "mm", "long_name": "plate radius, eq 4-2"}),
        "cls": (
            "record",
            [c for _, c, _ in pairs],
            {"long_name": "ground-motion class by our classifier (stage ground_motions; '' = in no class run)"},
        ),
        "thesis_cls": (
            "record",
            [records[r][4] if r in records else "" for r in rsns],
            {"long_name": "class whose thesis table (Tables 4-2..4-6) lists the record ('' = none)"},
        ),
        "class_name": ("class_name", classes, {"long_name": "ground-motion classes requested"}),
    }
    record_fields = {  # name -> (units, long_name), as in the ground-motion catalogue
        **{k: RECORD_FIELDS[k] for k in ("M", "Rjb_km", "Tp_s", "pulse", "duration_s")},
        "pgv_c1_mm_s": ("mm/s", "PGV of component 1 as recorded"),
        "pgv_c2_mm_s": ("mm/s", "PGV of component 2 as recorded"),
        "pgd_c1_mm": ("mm", "PGD of component 1 as recorded"),
    }
    for key in ("event", "station", "source"):
        coords[key] = ("record", [str(meta[r][key]) for r in rsns])
    for key, (u, long_name) in record_fields.items():
        coords[key] = (
            "record",
            np.array([np.nan if meta[r][key] is None else float(meta[r][key]) for r in rsns]),
            {"units": u, "long_name": long_name},
        )
    return coords


def assemble_cube(res, cr: ClassRecords, pairs, grid: SpectraGrid, table: xr.Dataset, runs: int) -> xr.Dataset:
    """The cube from batch results ``res`` (record, mu_n, Tb, model, N_OUT); ``pairs``: [(rsn, class, record)]."""
    classes = class_names(cr)
    data = _response_variables(res, grid, table)
    coords = _cube_coords(cr, pairs, grid, classes)
    data.update(class_variables(cr, classes))
    ds = xr.Dataset(data, coords=coords)
    ds.attrs["title"] = "dcfpb response spectra over mu_n x Tb (thesis chapter 4)"
    ds.attrs["runs"] = ",".join(n for b, n in ((B.RUN_1D, "1D"), (B.RUN_2D, "2D"), (B.RUN_TXY, "eta_T")) if runs & b)
    ds.attrs["empty_classes"] = ",".join(cr.empty)
    ds.attrs["vertical_ratio"] = grid.vertical_ratio  # the Dd/(2Rs) limit of the class spectra and the design
    return ds
