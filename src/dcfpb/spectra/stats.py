"""Class-mean spectra from the cube (the curves of Figs 4-4/4-5, 4-11..4-25).

The thesis plots the mean over the records of a class (section 4.4).  Ratios
(d_2D/d_1D, a_2D/a_1D, eta_T = d_Txy/d_1D, a_Txy/a_1D) are the mean of the
per-record ratios, which is how one record with a tiny d_1D can dominate a
mean ratio (RSN 180 in section 4.4).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..bearing.mu0_source import mu0_source_of
from .grid import displacement_limits_mm

VARIABLES = {
    # name: (units, long_name)
    "d_1d_mm": ("mm", "mean d_1D"),
    "a_1d_g": ("g", "mean a_1D"),
    "d_2d_mm": ("mm", "mean d_2D"),
    "a_2d_g": ("g", "mean a_2D"),
    "d_txy_mm": ("mm", "mean d_Txy"),
    "a_txy_g": ("g", "mean a_Txy"),
    "d2d_d1d": ("1", "mean of d_2D / d_1D"),
    "a2d_a1d": ("1", "mean of a_2D / a_1D"),
    "dtxy_d1d": ("1", "mean of d_Txy / d_1D (eta_T, eq 3-18)"),
    "atxy_a1d": ("1", "mean of a_Txy / a_1D"),
}


def record_values(cube: xr.Dataset, model: str = "simplified") -> xr.Dataset:
    """Per-record values and ratios of one model, dims (record, mu_n, Tb_s)."""
    c = cube.sel(model=model)
    d1, d2 = c["d_mm"].sel(dims=1, drop=True), c["d_mm"].sel(dims=2, drop=True)
    a1, a2 = c["a_g"].sel(dims=1, drop=True), c["a_g"].sel(dims=2, drop=True)
    out = xr.Dataset(
        {
            "d_1d_mm": d1,
            "a_1d_g": a1,
            "d_2d_mm": d2,
            "a_2d_g": a2,
            "d_txy_mm": c["d_txy_mm"],
            "a_txy_g": c["a_txy_g"],
            "d2d_d1d": d2 / d1,
            "a2d_a1d": a2 / a1,
            "dtxy_d1d": c["d_txy_mm"] / d1,
            "atxy_a1d": c["a_txy_g"] / a1,
        }
    )
    return out.drop_vars([v for v in out.coords if v not in ("record", "mu_n", "Tb_s", "cls", "Rs_mm")])


RECORD_SET_COORD = {"classified": "cls", "thesis_tables": "thesis_cls"}
"""Cube coordinate that names each record's class in a record set (``dcfpb.spectra.records.RECORD_SETS``)."""


def set_classes(cube: xr.Dataset, record_set: str = "classified") -> np.ndarray:
    """Class of every cube record in ``record_set`` ('' = none); ValueError if the cube lacks that set."""
    if record_set not in RECORD_SET_COORD:
        raise ValueError(f"record set {record_set!r}: expected one of {', '.join(RECORD_SET_COORD)}")
    coord = RECORD_SET_COORD[record_set]
    if coord not in cube.coords and coord not in cube.variables:
        raise ValueError(f"the spectra cube has no record set {record_set!r} (no '{coord}' coordinate)")
    return np.asarray(cube[coord].values).astype(str)


def _class_means(per: xr.Dataset, classes: list) -> xr.Dataset:
    """The mean over each class's records of every value and per-record ratio (all NaN for an empty class)."""
    means = []
    for cls in classes:
        mine = per.where(per["cls"] == cls, drop=True)
        if mine.sizes.get("record", 0) == 0:
            empty = xr.full_like(per.isel(record=0, drop=True), np.nan)
            means.append(empty.drop_vars("cls", errors="ignore"))
        else:
            means.append(mine.mean("record", skipna=False).drop_vars("cls", errors="ignore"))
    out = xr.concat(means, dim=xr.DataArray(classes, dims="class_name", name="class_name"))
    for name, (units, long) in VARIABLES.items():
        out[name].attrs = {"units": units, "long_name": long}
    return out


def _add_thesis_table_counts(out: xr.Dataset, cube: xr.Dataset, members: np.ndarray, classes: list) -> None:
    """Per class: records averaged, how many of them its thesis table (Tables 4-2..4-6) lists, those not averaged."""
    n = [int((members == c).sum()) for c in classes]
    out["n_records"] = ("class_name", np.array(n), {"units": "1", "long_name": "records averaged"})
    th = set_classes(cube, "thesis_tables") if "thesis_cls" in cube.coords else np.array([""] * len(members))
    rsns = cube["record"].values
    listed = {c: [] for c in classes}
    if "thesis_records_missing" in cube:  # RSNs of each thesis table absent from every catalogue
        for c in classes:
            if c in cube["class_name"].values:
                listed[c] = [int(x) for x in str(cube["thesis_records_missing"].sel(class_name=c).values).split()]
    n_th, n_listed, missing = [], [], []
    for c in classes:
        averaged = set(rsns[members == c])
        table = set(rsns[th == c]) | set(listed[c])
        n_th.append(len(averaged & table))
        known = "n_thesis_table" in cube and c in cube["class_name"].values
        n_listed.append(int(cube["n_thesis_table"].sel(class_name=c)) if known else len(table))
        missing.append(" ".join(str(r) for r in sorted(table - averaged)))
    out["n_thesis_records"] = (
        "class_name",
        np.array(n_th),
        {"units": "1", "long_name": "records averaged that the class's thesis table (Tables 4-2..4-6) lists"},
    )
    out["n_thesis_table"] = (
        "class_name",
        np.array(n_listed),
        {"units": "1", "long_name": "records the class's thesis table lists"},
    )
    out["thesis_records_missing"] = (
        "class_name",
        np.array(missing, dtype=object),
        {
            "long_name": "RSNs of the class's thesis table not averaged (missing from the catalogues or, "
            "record set classified, put in another class)"
        },
    )


def _add_mu0(out: xr.Dataset, cube: xr.Dataset, model: str) -> None:
    """The cube's mu0 of each mu_n (and whether it is extrapolated), where the cube has them."""
    if "mu0" in cube:
        out["mu0"] = ("mu_n", cube["mu0"].sel(model=model).values, dict(cube["mu0"].attrs))
    if "mu0_extrapolated" in cube:
        out["mu0_extrapolated"] = (
            "mu_n",
            cube["mu0_extrapolated"].values.astype(bool),
            dict(cube["mu0_extrapolated"].attrs),
        )


def class_spectra(
    cube: xr.Dataset, model: str = "simplified", classes=None, record_set: str = "classified"
) -> xr.Dataset:
    """Class means, dims (class_name, mu_n, Tb_s), plus the section 4.3 limits and n_records.

    record_set: ``classified`` (the records our classifier puts in each class) or ``thesis_tables``
    (the present records of each class's thesis table, Tables 4-2..4-6).  ``n_records`` counts the
    records averaged, ``n_thesis_records`` how many of them the thesis table lists (of
    ``n_thesis_table``), ``thesis_records_missing`` names the absent ones.  A class with no records
    (or not run with ``model``) is all NaN.
    """
    members = set_classes(cube, record_set)
    per = record_values(cube, model)
    per = per.assign_coords(cls=("record", members))
    classes = list(classes if classes is not None else cube["class_name"].values)
    out = _class_means(per, classes)
    _add_thesis_table_counts(out, cube, members, classes)
    ran = [bool(np.isfinite(out["d_1d_mm"].sel(class_name=c)).any()) for c in classes]
    out["has_model_runs"] = (
        "class_name",
        np.array(ran),
        {"units": "1", "long_name": f"class was run with the {model} model"},
    )
    rs = cube["Rs_mm"]
    ratio = float(cube.attrs["vertical_ratio"])
    lo, hi = displacement_limits_mm(cube["mu_n"].values[:, None], rs.values[None, :], ratio)
    out["limit_lower_mm"] = (("mu_n", "Tb_s"), np.asarray(lo), {"units": "mm", "long_name": "mu_n 2 Rs (residual)"})
    out["limit_upper_mm"] = ("Tb_s", np.asarray(hi)[0], {"units": "mm", "long_name": f"{ratio:g} 2 Rs (vertical)"})
    out = out.assign_coords(Rs_mm=rs)
    _add_mu0(out, cube, model)
    out.attrs.update(
        model=model,
        record_set=record_set,
        statistic="mean over the records of each class; ratios: mean of per-record ratios",
        vertical_ratio=ratio,
        mu0_source=mu0_source_of(cube),
        **{k: cube.attrs[k] for k in ("law", "law_sha256", "heat_partition") if k in cube.attrs},
    )
    if "source" in cube.encoding:  # a reader's error then names the cube's file
        out.encoding["source"] = cube.encoding["source"]
    return out


def leave_one_out_means(values) -> np.ndarray:
    """Mean of the other records, for each record left out in turn (NaN with fewer than 2 records)."""
    v = np.asarray(values, dtype=float)
    if v.size < 2:
        return np.full(v.size, np.nan)
    return (v.sum() - v) / (v.size - 1)
