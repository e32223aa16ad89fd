"""The spectra cube one isolation period at a time, and the cube gathered from its periods (sections 4.4-4.6).

Cells of different periods share no state: each period is one job (``simulate_period``), adding a period
runs only its cells, and ``gather_periods`` gives the cube the whole grid run at once would give.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Mapping, Sequence

import xarray as xr

from .config import grid_from_config, spectra_options
from .cube import compute_spectra
from .records import class_records

LOG = logging.getLogger(__name__)


def simulate_period(
    cfg: Mapping,
    catalogues: Sequence[str],
    mu0: xr.Dataset,
    tb_s: float,
    threads: int = 1,
    log: logging.Logger = LOG,
    models: Sequence[str] | None = None,
) -> xr.Dataset:
    """The spectra cube of one isolation period ``tb_s`` (s): every record x mu_n x dims x model of the grid.

    The cells of a period share no state with another period's, so the cube over ``spectra.Tb_s`` is these
    cubes gathered (``gather_periods``); adding a period runs only its own.  mu0: the ``mu0_table`` of the
    grid's mu_n, from either source; models: a subset of ``spectra.models`` (None: all of them).
    """
    opt = spectra_options(cfg)
    grid = grid_from_config(cfg, Tb_s=(float(tb_s),))
    if models is not None:
        grid = dataclasses.replace(grid, models=tuple(m for m in grid.models if m in models) or grid.models[:1])
    cr = class_records(list(catalogues), opt["classes"], cfg.get("ingest"), opt["records_per_class"])
    for cls, members in cr.members.items():
        log.info("%s: %d records (%s)", cls, len(members), ", ".join(str(r) for r, _, _ in members))
    for cls, why in cr.empty.items():
        log.warning("%s: EMPTY, %s", cls, why)
    return compute_spectra(
        cr,
        grid,
        opt["precise_classes"],
        threads=threads,
        calibration=opt["mu0_calibration"],
        batch_size=int(opt["batch_size"]),
        mu0=mu0.sel(model=list(grid.models)),
    )


_SUMMED = ("n_jobs", "n_runs", "runtime_s", "total_time_s")


def gather_periods(parts: Sequence[xr.Dataset]) -> xr.Dataset:
    """The spectra cube over every period from the one-period cubes of ``simulate_period`` (Tb ascending).

    Everything without a Tb dimension (mu0, records, classes) must be the same in every part; run counts and
    times are summed, the rates recomputed from the sums.
    """
    if not parts:
        raise ValueError("spectra: no period to gather (spectra.Tb_s is empty)")
    try:
        ds = xr.concat(
            list(parts),
            dim="Tb_s",
            data_vars="minimal",
            coords="minimal",
            compat="equals",
            join="exact",
            combine_attrs="override",
        )
    except ValueError as exc:
        raise ValueError(f"spectra periods do not fit together (same records, mu_n and mu0 expected): {exc}") from None
    ds = ds.sortby("Tb_s")
    if len(set(ds["Tb_s"].values.tolist())) != ds.sizes["Tb_s"]:
        raise ValueError(f"spectra periods {ds['Tb_s'].values.tolist()}: a period is given twice")
    attrs = {k: v for k, v in parts[0].attrs.items() if k != "history"}
    for key in _SUMMED:
        attrs[key] = (
            round(sum(float(p.attrs[key]) for p in parts), 3)
            if key.endswith("_s")
            else sum(int(p.attrs[key]) for p in parts)
        )
    runtime = attrs["runtime_s"]
    attrs["runs_per_s"] = round(attrs["n_runs"] / runtime, 2) if runtime > 0 else float("nan")
    steps = sum(float(p.attrs["steps_per_s"]) * float(p.attrs["runtime_s"]) for p in parts if p.attrs["runtime_s"] > 0)
    attrs["steps_per_s"] = round(steps / runtime, 1) if runtime > 0 else float("nan")
    ds.attrs = attrs
    return ds
