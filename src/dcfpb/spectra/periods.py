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
from .records import chunk_members, class_records, members_records

LOG = logging.getLogger(__name__)


def simulate_period(
    cfg: Mapping,
    catalogues: Sequence[str],
    mu0: xr.Dataset,
    tb_s: float,
    threads: int = 1,
    log: logging.Logger = LOG,
    models: Sequence[str] | None = None,
    members: Sequence[tuple[int, str, str]] | None = None,
) -> xr.Dataset:
    """The spectra cube of one isolation period ``tb_s`` (s): every record x mu_n x dims x model of the grid.

    The cells of a period share no state with another period's, so the cube over ``spectra.Tb_s`` is these
    cubes gathered (``gather_periods``); adding a period runs only its own.  mu0: the ``mu0_table`` of the
    grid's mu_n, from either source; models: a subset of ``spectra.models`` (None: all of them).
    members: run only these records ((RSN, class, thesis-table class) of one chunk of the record index,
    ``chunk_members``); its class variables are then the chunk's, and ``gather_chunks`` replaces them.
    """
    opt = spectra_options(cfg)
    grid = grid_from_config(cfg, Tb_s=(float(tb_s),))
    if models is not None:
        grid = dataclasses.replace(grid, models=tuple(m for m in grid.models if m in models) or grid.models[:1])
    if members is None:
        cr = class_records(list(catalogues), opt["classes"], cfg.get("ingest"), opt["records_per_class"])
        for cls, why in cr.empty.items():
            log.warning("%s: EMPTY, %s", cls, why)
    else:
        cr = members_records(list(catalogues), members)
    for cls, mine in cr.members.items():
        log.info("%s: %d records (%s)", cls, len(mine), ", ".join(str(r) for r, _, _ in mine))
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


def gather_chunks(parts: Sequence[xr.Dataset], index: xr.Dataset, precise_classes: Sequence[str]) -> xr.Dataset:
    """One period's cube from the cubes of its record chunks (``simulate_period`` with ``members``) and the record
    index: the records in the index's order, its class variables, run counts and times summed.

    ValueError unless the chunks hold each record of the index once and agree on everything else.
    """
    if not parts:
        raise ValueError("spectra: no record chunk to gather (the record index has no record)")
    stripped = [p.drop_vars([v for v in p.variables if "class_name" in p[v].dims]) for p in parts]
    try:
        ds = xr.concat(
            stripped,
            dim="record",
            data_vars="minimal",
            coords="minimal",
            compat="equals",
            join="exact",
            combine_attrs="override",
        )
    except ValueError as exc:
        raise ValueError(f"spectra chunks do not fit together (same mu_n, Tb, mu0 expected): {exc}") from None
    have, want = ds["record"].values.tolist(), index["record"].values.tolist()
    if sorted(have) != sorted(want):
        raise ValueError(
            f"spectra chunks hold RSN {sorted(set(have) ^ set(want))} that the record index does not (or the other "
            "way round), or a record twice: rerun the chunks"
        )
    ds = ds.sel(record=want)
    for coord in ("cls", "thesis_cls"):
        if ds[coord].values.tolist() != index[coord].values.tolist():
            raise ValueError(f"spectra chunks: '{coord}' of the records differs from the record index: rerun them")
    class_vars = [v for v in index.data_vars if "class_name" in index[v].dims]
    ds = ds.assign_coords(class_name=index["class_name"]).assign({v: index[v] for v in class_vars})
    attrs = {k: v for k, v in parts[0].attrs.items() if k != "history"}
    present = set(index["cls"].values.tolist()) | set(index["thesis_cls"].values.tolist())
    attrs["precise_classes"] = ",".join(c for c in precise_classes if c in present)
    attrs["empty_classes"] = index.attrs["empty_classes"]
    ds.attrs = _summed(parts, attrs)
    return ds


def chunk_cube_members(index: xr.Dataset, chunk: int) -> list[tuple[int, str, str]]:
    """The members of ``chunk`` (``chunk_members``), ValueError naming the chunk when it has none."""
    members = chunk_members(index, chunk)
    if not members:
        raise ValueError(f"spectra record chunk {chunk}: no record of the index falls in it")
    return members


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
    ds.attrs = _summed(parts, {k: v for k, v in parts[0].attrs.items() if k != "history"})
    return ds


def _summed(parts: Sequence[xr.Dataset], attrs: dict) -> dict:
    """``attrs`` with the run counts and times of ``parts`` summed and the rates recomputed from the sums."""
    attrs = dict(attrs)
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
    return attrs
