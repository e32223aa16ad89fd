"""Optimum selection at the thesis's resolution: a fine mu_n grid run for the Table 4-10 cells only.

The thesis's Table 4-10 optima include mu_n 0.05, 0.04, 0.02, which are not on the Table 4-7 grid of
the spectra cube.  ``selection_cube`` *simulates* (no interpolation) every mu_n of
``spectra.selection_mu_n`` plus the thesis's own optimum mu_n, for the Table 4-10 classes and Tb rows
only (``design.table_Tb_s``), with the records of both record sets and both mu0 sources:

1. 1D runs over the whole fine grid (what the selection rule of ``selection`` reads: d_1D, a_1D);
2. the 2D and eta_T runs (ratios of Table 4-10) only for a class's records at the mu_n one of its fine
   optima picked (either record set, any Tb row); their 1D runs are those of step 1.

The result is one dataset with a ``mu0_source`` dimension, each slice shaped like a spectra cube, so
``stats.class_spectra`` reads it.  The selection itself (``fine_optimum``) uses only the
``selection_mu_n`` values; the thesis's cells are there to be read, not to be chosen from.
"""

from __future__ import annotations

import dataclasses
import logging

import numpy as np
import xarray as xr

from ..bearing.calibration import MU0_SOURCES
from ..bearing.law_file import law_record, resolve_law
from . import batch as B
from .cube import compute_spectra
from .friction_table import with_mu0_source
from .grid import SpectraGrid
from .records import RECORD_SETS, ClassRecords
from .selection import fine_optimum
from .stats import class_spectra
from .tables import THESIS_TABLE_4_10

LOG = logging.getLogger(__name__)


def thesis_cells(classes, tb_rows) -> dict[tuple[str, float], float]:
    """(class, Tb) -> the thesis's optimum mu_n of Table 4-10, for the rows it fills."""
    out = {}
    for cls in classes:
        for tb in tb_rows:
            row = THESIS_TABLE_4_10.get(cls, {}).get(int(tb)) if float(tb).is_integer() else None
            if row is not None:
                out[(cls, float(tb))] = float(row[0])
    return out


def selection_grid(full: SpectraGrid, selection_mu_n, classes, tb_rows, model: str) -> SpectraGrid:
    """The fine grid: selection_mu_n and the thesis's optimum mu_n x the Table 4-10 Tb rows, one model."""
    mus = {round(float(m), 6) for m in selection_mu_n} | set(thesis_cells(classes, tb_rows).values())
    return dataclasses.replace(full, mu_n=tuple(sorted(mus)), Tb_s=tuple(float(t) for t in tb_rows), models=(model,))


def selection_cube(
    cr: ClassRecords,
    full: SpectraGrid,
    mu0_table: xr.Dataset,
    selection_mu_n,
    tb_rows,
    model: str = "simplified",
    calibration: str = "per_model",
    threads: int = 1,
    batch_size: int = 400,
    log: logging.Logger = LOG,
    reuse: dict | None = None,
) -> xr.Dataset:
    """The fine-grid runs of both mu0 sources, concatenated along ``mu0_source`` (see module doc).

    mu0_table: ``friction_table.mu0_table`` of the fine grid (``selection_grid``), either source.
    reuse: {mu0_source: spectra cube} already run (the Table 4-7 cube, the other-mu0 cube): a fine cell
    whose mu_n, Tb, model, records and mu0 such a cube holds is copied from it, not run again.
    """
    classes = sorted(set(cr.members) | set(cr.thesis_members))
    grid = selection_grid(full, selection_mu_n, classes, tb_rows, model)
    slices = []
    for source in MU0_SOURCES:
        table = with_mu0_source(mu0_table.sel(model=[model]), source)
        ok = np.isfinite(table["mu0"].sel(model=model).values)
        if not ok.any():
            log.warning("mu0 source %s refuses every fine mu_n: no runs", source)
        cube = (reuse or {}).get(source)
        old = reusable(cube, cr, grid, table, model)
        ds = _fine_1d_runs(cr, grid, table, cube, old, model, calibration, threads, batch_size, log, source)
        picked = _fine_optima(ds, grid, model, selection_mu_n)
        log.info("mu0 source %s: %d 1D runs; fine optima at mu_n %s", source, ds.attrs["n_runs"], picked)
        _run_at_fine_optima(ds, cr, grid, table, picked, old, calibration, threads, batch_size)
        ds.attrs["full_runs_mu_n"] = ", ".join(
            f"{c} {' '.join(f'{m:g}' for m in sorted(v))}" for c, v in sorted(picked.items())
        )
        slices.append(ds.expand_dims(mu0_source=[source]))
    return _join_sources(slices, selection_mu_n, classes, tb_rows)


def _fine_1d_runs(
    cr: ClassRecords,
    grid: SpectraGrid,
    table: xr.Dataset,
    cube: xr.Dataset | None,
    old: list,
    model: str,
    calibration: str,
    threads: int,
    batch_size: int,
    log: logging.Logger,
    source: str,
) -> xr.Dataset:
    """Step 1: the 1D runs over the whole fine grid of one mu0 source; the mu_n ``old`` copied from ``cube``."""
    new_mu = tuple(m for m in grid.mu_n if m not in old)
    ds = None
    if new_mu:
        sub = dataclasses.replace(grid, mu_n=new_mu)
        ds = compute_spectra(cr, sub, (), threads, calibration, B.RUN_1D, batch_size, mu0=table.sel(mu_n=list(new_mu)))
    if old:
        kept = cube.sel(record=cr.rsns(), mu_n=old, Tb_s=list(grid.Tb_s), model=[model])
        kept = kept.drop_vars([v for v in kept.data_vars if "mu_n" not in kept[v].dims])
        log.info("mu0 source %s: mu_n %s copied from the spectra cube (same bearings, same records)", source, old)
        ds = kept if ds is None else _join(ds, kept)
    ds.attrs.setdefault("n_runs", 0)
    ds.attrs.setdefault("runtime_s", 0.0)
    if not new_mu:
        ds.attrs.update(n_runs=0, runtime_s=0.0)
    return ds


def _fine_optima(ds: xr.Dataset, grid: SpectraGrid, model: str, selection_mu_n) -> dict[str, set]:
    """{class: mu_n} picked by the Table 4-10 selection rule on the 1D runs, either record set, any Tb row."""
    picked: dict[str, set] = {}
    for record_set in RECORD_SETS:
        cs = class_spectra(ds, model, record_set=record_set)
        for cls in cs["class_name"].values:
            if int(cs["n_records"].sel(class_name=cls)) == 0:
                continue
            for tb in grid.Tb_s:
                k = fine_optimum(cs, str(cls), tb, selection_mu_n)
                if k is not None:
                    picked.setdefault(str(cls), set()).add(float(cs["mu_n"].values[k]))
    return picked


def _run_at_fine_optima(
    ds: xr.Dataset,
    cr: ClassRecords,
    grid: SpectraGrid,
    table: xr.Dataset,
    picked: dict[str, set],
    old: list,
    calibration: str,
    threads: int,
    batch_size: int,
) -> None:
    """Step 2: the 2D and eta_T runs (Table 4-10 ratios) of a class's records at its fine optima, into ``ds``."""
    for cls, mus in picked.items():
        mus = {m for m in mus if m not in old}  # copied cells hold every run already
        if not mus:
            continue
        sub_cr = ClassRecords(
            members={cls: cr.members.get(cls, [])} if cr.members.get(cls) else {},
            thesis_members={cls: cr.thesis_members.get(cls, [])} if cr.thesis_members.get(cls) else {},
        )
        sub = dataclasses.replace(grid, mu_n=tuple(sorted(mus)))
        # the 1D runs of these cells are in ds already (step 1): only the 2D and eta_T runs are new
        ds2 = compute_spectra(
            sub_cr,
            sub,
            (),
            threads,
            calibration,
            B.RUN_2D | B.RUN_TXY,
            batch_size,
            mu0=table.sel(mu_n=list(sub.mu_n)),
        )
        where = {"record": ds2["record"].values, "mu_n": list(sub.mu_n)}
        for name in ("d_mm", "a_g", "T_max_c", "off_grid_steps"):
            ds[name].loc[{**where, "dims": 2}] = ds2[name].sel(dims=2).values
        for name in ("d_txy_mm", "a_txy_g"):
            ds[name].loc[where] = ds2[name].values
        ds.attrs["n_runs"] = int(ds.attrs["n_runs"]) + int(ds2.attrs["n_runs"])
        ds.attrs["runtime_s"] = float(ds.attrs["runtime_s"]) + float(ds2.attrs["runtime_s"])


def _join_sources(slices: list, selection_mu_n, classes, tb_rows) -> xr.Dataset:
    """The mu0 sources' slices as one dataset over ``mu0_source``, with the grid and run counts in its attributes."""
    keep = {k: slices[0].attrs[k] for k in slices[0].attrs if k not in ("mu0_source", "full_runs_mu_n")}
    out = xr.concat(slices, dim="mu0_source", data_vars="minimal", coords="minimal", compat="override")
    out.attrs = {
        **keep,
        "title": "dcfpb fine mu_n selection grid of Table 4-10 (1D everywhere; 2D, eta_T at the fine optima)",
        "selection_mu_n": ",".join(f"{m:g}" for m in sorted(float(v) for v in selection_mu_n)),
        "thesis_cells": ";".join(f"{c} {t:g} {m:g}" for (c, t), m in thesis_cells(classes, tb_rows).items()),
        "full_runs_mu_n": ";".join(
            f"{s}: {d.attrs['full_runs_mu_n']}" for s, d in zip(MU0_SOURCES, slices, strict=True)
        ),
        "n_runs": int(sum(int(d.attrs["n_runs"]) for d in slices)),
        "runtime_s": float(sum(float(d.attrs["runtime_s"]) for d in slices)),
    }
    return out


def reusable(cube: xr.Dataset | None, cr: ClassRecords, grid: SpectraGrid, table: xr.Dataset, model: str) -> list:
    """mu_n of ``grid`` whose cells ``cube`` already holds: same Tb rows, model, records, dt, phi, law and mu0."""
    if cube is None or model not in [str(m) for m in cube["model"].values]:
        return []
    same = all(
        np.isclose(float(cube.attrs.get(k, np.nan)), float(getattr(grid, k)))
        for k in ("dt_s", "phi_mm", "pressure_mpa", "T0_c", "heat_partition")
    )
    rec = law_record(resolve_law(grid.law))
    if not same or any(str(cube.attrs.get(k, "")) != str(v) for k, v in rec.items()):
        return []
    if not set(cr.rsns()) <= set(int(r) for r in cube["record"].values):
        return []
    if not set(grid.Tb_s) <= set(float(t) for t in cube["Tb_s"].values):
        return []
    out = []
    for m in grid.mu_n:
        hit = np.flatnonzero(np.isclose(cube["mu_n"].values, m, rtol=0, atol=1e-9))
        if hit.size and np.isclose(
            float(cube["mu0"].sel(model=model).values[hit[0]]),
            float(table["mu0"].sel(model=model, mu_n=m)),
            rtol=1e-9,
        ):
            out.append(float(cube["mu_n"].values[hit[0]]))
    return out


def _join(ds: xr.Dataset, kept: xr.Dataset) -> xr.Dataset:
    """``ds`` (run) and ``kept`` (copied cells) as one dataset over their mu_n, in mu_n order."""
    kept = kept.assign_coords(mu_n=kept["mu_n"].values)
    parts = [ds[[v for v in ds.data_vars if "mu_n" in ds[v].dims]], kept[list(kept.data_vars)]]
    shared = [v for v in parts[0].data_vars if v in parts[1].data_vars]
    joined = xr.concat([p[shared] for p in parts], dim="mu_n", coords="minimal", compat="override").sortby("mu_n")
    rest = ds[[v for v in ds.data_vars if "mu_n" not in ds[v].dims]]
    out = xr.merge([joined, rest], compat="override", combine_attrs="override")
    out.attrs = dict(ds.attrs)
    return out


def source_slice(fine: xr.Dataset, source: str) -> xr.Dataset:
    """The fine grid of one mu0 source as a spectra-cube-like dataset (attribute mu0_source set)."""
    ds = fine.sel(mu0_source=source, drop=True)
    ds.attrs = {**fine.attrs, "mu0_source": source}
    return ds
