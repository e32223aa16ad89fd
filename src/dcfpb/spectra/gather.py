"""The spectra cube gathered from its (isolation period, record chunk) parts (sections 4.4-4.6).

Its own module, so that a change to how parts are put together reruns the gathers, not the cells.
"""

from __future__ import annotations

import json
from collections.abc import Sequence

import xarray as xr

from ..ground_motions.chunks import in_record_order, join_chunks
from .selection_tally import TALLY, summed_tallies, with_totals

_SUMMED = ("n_jobs", "n_runs", "runtime_s", "total_time_s")


def gather_chunks(parts: Sequence[xr.Dataset], index: xr.Dataset, precise_classes: Sequence[str]) -> xr.Dataset:
    """One period's cube from the cubes of its record chunks (``simulate_period`` with ``members``) and the record
    index: the records in the index's order, its class variables, run counts and times summed.

    ValueError unless the chunks hold each record of the index once and agree on everything else.
    """
    if not parts:
        raise ValueError("spectra: no record chunk to gather (the record index has no record)")
    ds = _index_records(parts, index, "spectra chunks")
    attrs = {k: v for k, v in parts[0].attrs.items() if k != "history"}
    present = set(index["cls"].values.tolist()) | set(index["thesis_cls"].values.tolist())
    attrs["precise_classes"] = ",".join(c for c in precise_classes if c in present)
    attrs["empty_classes"] = index.attrs["empty_classes"]
    ds.attrs = _summed(parts, attrs)
    return ds


def gather_cube(parts: Sequence[xr.Dataset], index: xr.Dataset, precise_classes: Sequence[str]) -> xr.Dataset:
    """The cube over every period from its (period, record chunk) cubes: ``gather_chunks`` per period, then
    ``gather_periods``."""
    by_period: dict[float, list[xr.Dataset]] = {}
    for part in parts:
        if part.sizes["Tb_s"] != 1:
            raise ValueError(f"spectra chunk with Tb {part['Tb_s'].values.tolist()}: expected one period per chunk")
        by_period.setdefault(float(part["Tb_s"].values[0]), []).append(part)
    return gather_periods([gather_chunks(p, index, precise_classes) for p in by_period.values()])


def gather_selection(parts: Sequence[xr.Dataset], index: xr.Dataset) -> xr.Dataset:
    """The fine selection grid from its record chunks (``fine_selection.fine_2d`` of each) and its record index
    (``records.selection_index``): the records in the index's order, its class variables, the chunks' tallies
    summed.  ValueError unless the chunks hold each record of the index once and agree on everything else."""
    if not parts:
        raise ValueError("fine selection grid: no record chunk to gather (no record of a Table 4-10 class)")
    # each mu0 source's slice reads as a cube of its own, class variables included (as the grid run at once)
    ds = _index_records(parts, index, "fine selection chunks", along="mu0_source")
    ds.attrs = {k: v for k, v in parts[0].attrs.items() if k != "history"}
    ds.attrs[TALLY] = json.dumps(summed_tallies(parts), sort_keys=True)
    return with_totals(ds)


def gather_periods(parts: Sequence[xr.Dataset]) -> xr.Dataset:
    """The spectra cube over every period from the one-period cubes of ``simulate_period`` (Tb ascending).

    Everything without a Tb dimension (mu0, records, classes) must be the same in every part; run counts and
    times are summed, the rates recomputed from the sums.
    """
    if not parts:
        raise ValueError("spectra: no period to gather (spectra.Tb_s is empty)")
    ds = join_chunks(
        [p.drop_encoding() for p in parts],
        "Tb_s",
        "spectra periods do not fit together (same records, mu_n and mu0 expected)",
    )
    ds = ds.sortby("Tb_s")
    if len(set(ds["Tb_s"].values.tolist())) != ds.sizes["Tb_s"]:
        raise ValueError(f"spectra periods {ds['Tb_s'].values.tolist()}: a period is given twice")
    ds.attrs = _summed(parts, {k: v for k, v in parts[0].attrs.items() if k != "history"})
    return ds


def _index_records(parts: Sequence[xr.Dataset], index: xr.Dataset, what: str, along: str | None = None) -> xr.Dataset:
    """``parts`` joined along record in the order of ``index``, with the index's class variables (broadcast along
    the dimension ``along`` of the parts, if given) in place of the chunks' own counts."""
    # parts read back from netCDF carry their own string widths in their encoding: the first part's width
    # would cut the others' class names when the cube is written, so the joined cube gets its own
    stripped = [p.drop_encoding().drop_vars([v for v in p.variables if "class_name" in p[v].dims]) for p in parts]
    ds = join_chunks(stripped, "record", f"{what} do not fit together (same mu_n, Tb, mu0 expected)")
    ds = _in_index_order(ds, index, what)
    index = index.drop_encoding()
    class_vars = {v: index[v] for v in index.data_vars if "class_name" in index[v].dims}
    if along is not None:
        class_vars = {v: da.expand_dims({along: ds[along].values}) for v, da in class_vars.items()}
    return ds.assign_coords(class_name=index["class_name"]).assign(class_vars)


def _in_index_order(ds: xr.Dataset, index: xr.Dataset, what: str) -> xr.Dataset:
    """``ds`` (chunks joined along record) in the record order of ``index``; ValueError unless it holds each record
    of the index once, with the index's classes."""
    ds = in_record_order(ds, index["record"].values, what, "the record index")
    for coord in ("cls", "thesis_cls"):
        if ds[coord].values.tolist() != index[coord].values.tolist():
            raise ValueError(f"{what}: '{coord}' of the records differs from the record index: rerun them")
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
