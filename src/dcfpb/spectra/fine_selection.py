"""Optimum selection at the thesis's resolution: a fine mu_n grid run for the Table 4-10 cells only.

The thesis's Table 4-10 optima include mu_n 0.05, 0.04, 0.02, which are not on the Table 4-7 grid of
the spectra cube.  ``selection_cube`` *simulates* (no interpolation) every mu_n of
``spectra.selection_mu_n`` plus the thesis's own optimum mu_n, for the Table 4-10 classes and Tb rows
only (``design.table_Tb_s``), with the records of both record sets and both mu0 sources:

1. 1D runs over the whole fine grid (``fine_1d``: what the selection rule of ``selection`` reads: d_1D, a_1D);
2. the fine optima (``fine_optima``): the mu_n the rule picks from the class means of step 1, either record
   set, any Tb row;
3. the 2D and eta_T runs (ratios of Table 4-10) only for a class's records at those mu_n (``fine_2d``); their
   1D runs are those of step 1.

Steps 1 and 3 run record by record, so the pipeline runs them per record chunk (``fine_chunks``); step 2
reads every record of a class.

The result is one dataset with a ``mu0_source`` dimension, each slice shaped like a spectra cube, so
``stats.class_spectra`` reads it.  The selection itself (``fine_optimum``) uses only the
``selection_mu_n`` values; the thesis's cells are there to be read, not to be chosen from.
"""

from __future__ import annotations

import dataclasses
import json
import logging

import numpy as np
import xarray as xr

from ..bearing.law_file import law_record, resolve_law
from ..bearing.mu0_source import MU0_SOURCES
from . import batch as B
from .cell_store import CellStore
from .cube import compute_spectra
from .friction_table import with_mu0_source
from .grid import SpectraGrid
from .records import RECORD_SETS, ClassRecords
from .selection import fine_optimum
from .selection_tally import TALLY, tallies, with_tally, with_totals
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


@dataclasses.dataclass(frozen=True)
class FineRuns:
    """What each step of the fine grid runs with, the same for the whole study and for each of its record chunks.

    grid: ``selection_grid`` of the study's classes; mu0_table: its ``friction_table.mu0_table``, either source;
    classes: the Table 4-10 classes with records (either set), whose thesis cells the grid holds.
    """

    grid: SpectraGrid
    mu0_table: xr.Dataset
    selection_mu_n: tuple
    classes: tuple
    calibration: str = "per_model"
    threads: int = 1
    batch_size: int = 400
    store: CellStore | None = dataclasses.field(default=None, compare=False)

    @property
    def model(self) -> str:
        return self.grid.models[0]

    def table(self, source: str) -> xr.Dataset:
        """The mu0 of the grid's mu_n from ``source``."""
        return with_mu0_source(self.mu0_table.sel(model=[self.model]), source)


def fine_runs(
    grid: SpectraGrid,
    mu0_table: xr.Dataset,
    selection_mu_n,
    classes,
    calibration: str = "per_model",
    threads: int = 1,
    batch_size: int = 400,
    store: CellStore | None = None,
) -> FineRuns:
    """``FineRuns`` of the fine grid ``grid`` (``selection_grid`` of ``classes``); store: see ``compute_spectra``."""
    mus = tuple(round(float(m), 6) for m in selection_mu_n)
    return FineRuns(grid, mu0_table, mus, tuple(sorted(classes)), calibration, int(threads), int(batch_size), store)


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
    The three steps (``fine_1d``, ``fine_optima``, ``fine_2d``) also run apart, per record chunk: the optima are
    class means, so step 2 waits for every chunk's step 1.
    """
    classes = set(cr.members) | set(cr.thesis_members)
    grid = selection_grid(full, selection_mu_n, classes, tb_rows, model)
    runs = fine_runs(grid, mu0_table, selection_mu_n, classes, calibration, threads, batch_size)
    one_d = fine_1d(cr, runs, log, reuse)
    picked = fine_optima(one_d, runs)
    for source, mus in picked.items():
        log.info("mu0 source %s: fine optima at mu_n %s", source, mus)
    return fine_2d(one_d, cr, picked, runs)


def fine_1d(cr: ClassRecords, runs: FineRuns, log: logging.Logger = LOG, reuse: dict | None = None) -> xr.Dataset:
    """Step 1 of ``selection_cube`` for both mu0 sources: the 1D runs over the fine grid of ``cr``'s records,
    the cells a ``reuse`` cube holds copied (with their 2D runs), along ``mu0_source``."""
    slices = []
    for source in MU0_SOURCES:
        table = runs.table(source)
        if not np.isfinite(table["mu0"].sel(model=runs.model).values).any():
            log.warning("mu0 source %s refuses every fine mu_n: no runs", source)
        cube = (reuse or {}).get(source)
        old = reusable(cube, cr, runs.grid, table, runs.model)
        ds = _fine_1d_runs(cr, runs, table, cube, old, log, source)
        log.info("mu0 source %s: %d 1D runs", source, ds.attrs["n_runs"])
        slices.append(with_tally(ds, copied_mu_n=old).expand_dims(mu0_source=[source]))
    return _join_sources(slices, runs)


def fine_optima(one_d: xr.Dataset, runs: FineRuns) -> dict[str, dict[str, set]]:
    """Step 2: {mu0 source: {class: mu_n}} picked by the Table 4-10 selection rule on the 1D runs of every record
    of the classes (``fine_1d`` of all of them, or its record chunks gathered), either record set, any Tb row."""
    return {str(s): _fine_optima(source_slice(one_d, str(s)), runs) for s in one_d["mu0_source"].values}


def fine_2d(one_d: xr.Dataset, cr: ClassRecords, picked: dict[str, dict[str, set]], runs: FineRuns) -> xr.Dataset:
    """Step 3: ``one_d`` (``fine_1d`` of ``cr``'s records) with the 2D and eta_T runs of each class's records at
    the mu_n ``picked`` for it (``fine_optima``); a class without records in ``cr`` runs nothing."""
    mine = set(cr.members) | set(cr.thesis_members)
    slices = []
    for source in MU0_SOURCES:
        ds = source_slice(one_d, source).copy(deep=True)
        tally = dict(tallies(one_d)[source])
        ours = {c: {float(m) for m in v} for c, v in picked.get(source, {}).items() if c in mine}
        ds.attrs.update(n_runs=tally["n_runs"], runtime_s=tally["runtime_s"])
        _run_at_fine_optima(ds, cr, runs, runs.table(source), ours, tally["copied_mu_n"])
        tally.update(n_runs=int(ds.attrs["n_runs"]), runtime_s=float(ds.attrs["runtime_s"]), full_runs_mu_n=ours)
        slices.append(with_tally(ds, **tally).expand_dims(mu0_source=[source]))
    return _join_sources(slices, runs)


def _fine_1d_runs(
    cr: ClassRecords,
    runs: FineRuns,
    table: xr.Dataset,
    cube: xr.Dataset | None,
    old: list,
    log: logging.Logger,
    source: str,
) -> xr.Dataset:
    """Step 1: the 1D runs over the whole fine grid of one mu0 source; the mu_n ``old`` copied from ``cube``."""
    grid, model = runs.grid, runs.model
    new_mu = tuple(m for m in grid.mu_n if m not in old)
    ds = None
    if new_mu:
        sub = dataclasses.replace(grid, mu_n=new_mu)
        ds = compute_spectra(
            cr,
            sub,
            (),
            runs.threads,
            runs.calibration,
            B.RUN_1D,
            runs.batch_size,
            mu0=table.sel(mu_n=list(new_mu)),
            store=runs.store,
        )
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


def _fine_optima(ds: xr.Dataset, runs: FineRuns) -> dict[str, set]:
    """{class: mu_n} picked by the Table 4-10 selection rule on the 1D runs, either record set, any Tb row."""
    picked: dict[str, set] = {}
    for record_set in RECORD_SETS:
        cs = class_spectra(ds, runs.model, record_set=record_set)
        for cls in cs["class_name"].values:
            if int(cs["n_records"].sel(class_name=cls)) == 0:
                continue
            for tb in runs.grid.Tb_s:
                k = fine_optimum(cs, str(cls), tb, runs.selection_mu_n)
                if k is not None:
                    picked.setdefault(str(cls), set()).add(float(cs["mu_n"].values[k]))
    return picked


def _run_at_fine_optima(
    ds: xr.Dataset,
    cr: ClassRecords,
    runs: FineRuns,
    table: xr.Dataset,
    picked: dict[str, set],
    old: list,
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
        sub = dataclasses.replace(runs.grid, mu_n=tuple(sorted(mus)))
        # the 1D runs of these cells are in ds already (step 1): only the 2D and eta_T runs are new
        ds2 = compute_spectra(
            sub_cr,
            sub,
            (),
            runs.threads,
            runs.calibration,
            B.RUN_2D | B.RUN_TXY,
            runs.batch_size,
            mu0=table.sel(mu_n=list(sub.mu_n)),
            store=runs.store,
        )
        where = {"record": ds2["record"].values, "mu_n": list(sub.mu_n)}
        for name in ("d_mm", "a_g", "T_max_c", "off_grid_steps"):
            ds[name].loc[{**where, "dims": 2}] = ds2[name].sel(dims=2).values
        for name in ("d_txy_mm", "a_txy_g"):
            ds[name].loc[where] = ds2[name].values
        ds.attrs["n_runs"] = int(ds.attrs["n_runs"]) + int(ds2.attrs["n_runs"])
        ds.attrs["runtime_s"] = float(ds.attrs["runtime_s"]) + float(ds2.attrs["runtime_s"])


def _join_sources(slices: list, runs: FineRuns) -> xr.Dataset:
    """The mu0 sources' slices as one dataset over ``mu0_source``, with the grid and run counts in its attributes."""
    by_source = {str(d["mu0_source"].values[0]): json.loads(d.attrs[TALLY]) for d in slices}
    keep = {k: slices[0].attrs[k] for k in slices[0].attrs if k not in ("mu0_source", "full_runs_mu_n", TALLY)}
    out = xr.concat(slices, dim="mu0_source", data_vars="minimal", coords="minimal", compat="override")
    out.attrs = {
        **keep,
        "title": "dcfpb fine mu_n selection grid of Table 4-10 (1D everywhere; 2D, eta_T at the fine optima)",
        "selection_mu_n": ",".join(f"{m:g}" for m in sorted(runs.selection_mu_n)),
        "thesis_cells": ";".join(
            f"{c} {t:g} {m:g}" for (c, t), m in thesis_cells(runs.classes, runs.grid.Tb_s).items()
        ),
        TALLY: json.dumps(by_source, sort_keys=True),
    }
    return with_totals(out)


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


def optima_dataset(picked: dict[str, dict[str, set]], runs: FineRuns) -> xr.Dataset:
    """The fine optima (``fine_optima``) as a dataset: ``picked`` (mu0_source, class_name, mu_n) 1 where a class's
    records run in 2D; attribute ``classes``, the classes the grid was made for."""
    sources, classes, mus = list(MU0_SOURCES), list(runs.classes), list(runs.grid.mu_n)
    flag = np.zeros((len(sources), len(classes), len(mus)), dtype=np.int8)
    for i, source in enumerate(sources):
        for cls, chosen in picked.get(source, {}).items():
            for m in chosen:
                flag[i, classes.index(cls), mus.index(float(m))] = 1
    ds = xr.Dataset(
        {
            "picked": (
                ("mu0_source", "class_name", "mu_n"),
                flag,
                {"units": "1", "long_name": "1 where the Table 4-10 rule picks mu_n for the class (a Tb row, a set)"},
            )
        },
        coords={
            "mu0_source": ("mu0_source", sources, {"long_name": "source of the mu0 of each mu_n"}),
            "class_name": ("class_name", classes, {"long_name": "Table 4-10 classes with records"}),
            "mu_n": ("mu_n", mus, {"units": "1", "long_name": "nominal friction coefficient of the fine grid"}),
        },
    )
    ds.attrs.update(
        title="dcfpb fine optima of Table 4-10: the mu_n whose 2D and eta_T runs the fine grid does",
        classes=",".join(classes),
        selection_mu_n=",".join(f"{m:g}" for m in runs.selection_mu_n),
    )
    return ds


def optima_picks(optima: xr.Dataset) -> dict[str, dict[str, set]]:
    """{mu0 source: {class: mu_n}} of an ``optima_dataset``."""
    out: dict[str, dict[str, set]] = {}
    flag = optima["picked"]
    for source in flag["mu0_source"].values:
        for cls in flag["class_name"].values:
            row = flag.sel(mu0_source=source, class_name=cls).values.astype(bool)
            if row.any():
                out.setdefault(str(source), {})[str(cls)] = {float(m) for m in flag["mu_n"].values[row]}
    return out
