"""Report tables of chapter 4: Tables 4-7, 4-8, 4-9 and 4-10 (ours, with the thesis where it prints values)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import xarray as xr

from ..audit.provenance.attributes import required_attr
from ..bearing.model import radius_from_period
from ..bearing.mu0_source import mu0_source_of
from ..thesis import tables as thesis_tables
from .grid import radius_from_period_thesis, vertical_limit_ratio, within_limits
from .selection import RULE, fine_optimum, select_optimum

TABLE_4_10_COLUMNS = ("mu_n", "d_1d_mm", "a_1d_g", "d2d_d1d", "a2d_a1d", "dtxy_d1d", "atxy_a1d")
# Tables 4-8 and 4-10 as printed (dcfpb.thesis): Tb (s) -> (Rs mm, 15 % * 2 Rs mm); class -> Tb (s) -> the
# TABLE_4_10_COLUMNS values, None for a row printed empty
THESIS_TABLE_4_8 = thesis_tables.table_4_8()
THESIS_TABLE_4_10 = thesis_tables.table_4_10(TABLE_4_10_COLUMNS)


MU0_SOURCE_SUFFIX = {"thesis": "thesis_mu0", "calibrated": "calibrated_mu0"}
"""Column suffix of our values with mu0 from each source (``dcfpb.bearing.mu0_source.MU0_SOURCES``);
``_thesis`` alone marks a value printed by the thesis."""


def table_4_7(mu0: xr.Dataset) -> pd.DataFrame:
    """Table 4-7 analogue: mu0 per mu_n (phi100, eq 4-1), printed, from the thesis points and our T05 calibration.

    ``mu0_thesis``: printed by the thesis (Table 4-9's mu0 row; Table 4-7 itself is not printed
    as text; NaN where nothing is printed); ``mu0_thesis_mu0``: source "thesis" (printed point,
    interpolated, or extrapolated: ``thesis_mu0_basis``, ``thesis_mu0_extrapolated``);
    ``mu0_calibrated_mu0_<model>``: our T05 calibration (section 2.4.4) and its gap to the printed
    value; ``mu_n_T05_<source>_<model>``: the mu_n our T05 run gives with that mu0.
    """
    rows = []
    src = mu0_source_of(mu0)
    for mu_n in mu0["mu_n"].values:
        sel = mu0.sel(mu_n=mu_n)
        printed = float(sel["mu0_published"]) if "mu0_published" in mu0 else math.nan
        row = {
            "mu_n": float(mu_n),
            "mu0_thesis": printed,
            "mu0_thesis_mu0": float(sel["mu0_thesis"]) if "mu0_thesis" in mu0 else math.nan,
            "thesis_mu0_basis": str(sel["mu0_thesis_basis"].values) if "mu0_thesis_basis" in mu0 else "",
            "thesis_mu0_extrapolated": bool(sel["mu0_thesis_extrapolated"])
            if "mu0_thesis_extrapolated" in mu0
            else False,
        }
        for m in mu0["model"].values:
            cal = (
                float(sel["mu0_calibrated"].sel(model=m))
                if "mu0_calibrated" in mu0
                else (float(sel["mu0"].sel(model=m)) if src == "calibrated" else math.nan)
            )
            row[f"mu0_calibrated_mu0_{m}"] = cal
            row[f"calibrated_vs_thesis_pct_{m}"] = 100 * (cal / printed - 1) if np.isfinite(printed) else math.nan
            for source in ("thesis", "calibrated"):
                name = f"mu_n_check_{source}"
                value = (
                    sel[name].sel(model=m)
                    if name in mu0
                    else sel["mu_n_check"].sel(model=m)
                    if source == src
                    else math.nan
                )
                row[f"mu_n_T05_{source}_mu0_{m}"] = float(value)
        row["mu0_source"] = src
        rows.append(row)
    return pd.DataFrame(rows)


def table_4_8(tb_s) -> pd.DataFrame:
    """Rs (eq 4-2) and 15 % * 2 Rs per Tb: ours (g = 9806.65 mm/s^2), g = 9.8 m/s^2 as the thesis, and Table 4-8."""
    rows = []
    for tb in tb_s:
        rs = radius_from_period(tb)
        rs98 = radius_from_period_thesis(tb)
        th = THESIS_TABLE_4_8.get(int(tb)) if float(tb).is_integer() else None
        rows.append(
            {
                "Tb_s": float(tb),
                "Rs_mm": rs,
                "limit_15pct_2Rs_mm": vertical_limit_ratio() * 2 * rs,
                "Rs_g9800_mm": rs98,
                "limit_15pct_2Rs_g9800_mm": vertical_limit_ratio() * 2 * rs98,
                "Rs_thesis_mm": th[0] if th else math.nan,
                "limit_thesis_mm": th[1] if th else math.nan,
                "Rs_gap_pct": 100 * (rs / th[0] - 1) if th else math.nan,
            }
        )
    return pd.DataFrame(rows)


def _per_mu(mus, values) -> dict:
    """One Table 4-9 column per mu_n: {"0.015": value, ...}."""
    return {f"{m:g}": float(v) for m, v in zip(mus, values, strict=False)}


_BLANK_RECORD = {"RSN": "", "Tp_s": math.nan, "role": "", "record_sets": ""}  # the record columns of a mu0 row


def _mu0_rows(cube: xr.Dataset, cubes: dict, order: list, mus, model: str) -> list[dict]:
    """Table 4-9's mu0 rows: the thesis's printed row, then the mu0 of each source (extrapolated mu_n named)."""
    rows = []
    if "mu0_published" in cube:
        rows.append(
            {
                "row": "mu0 (thesis, Table 4-9)",
                "mu0_source": "printed",
                **_BLANK_RECORD,
                **_per_mu(mus, cube["mu0_published"].sel(mu_n=mus).values),
            }
        )
    for source in order:
        c = cubes[source]
        mu0 = c["mu0"].sel(model=model).reindex(mu_n=mus)
        label = "mu0 (thesis points)" if source == "thesis" else f"mu0 (T05 calibration, {model} model)"
        if source == "thesis" and "mu0_extrapolated" in c:
            flags = c["mu0_extrapolated"].reindex(mu_n=mus, fill_value=False).values
            ext = [f"{m:g}" for m, e in zip(mus, flags, strict=False) if e]
            label += f"; extrapolated beyond Table 4-9 at mu_n {', '.join(ext)}" if ext else ""
        rows.append({"row": label, "mu0_source": source, **_BLANK_RECORD, **_per_mu(mus, mu0.values)})
    return rows


def _class_members(cube: xr.Dataset, cls: str):
    """(records of the class in either record set, {RSN: the record sets that hold it})."""
    in_classified = cube["cls"].values.astype(str) == cls
    in_thesis = (
        cube["thesis_cls"].values.astype(str) == cls if "thesis_cls" in cube.coords else np.zeros_like(in_classified)
    )
    members = cube["record"].values[in_classified | in_thesis]
    sets = {
        int(r): ", ".join(n for n, f in (("thesis_tables", t), ("classified", c)) if f)
        for r, t, c in zip(cube["record"].values, in_thesis, in_classified, strict=True)
    }
    return members, sets


def _record_rows(cube, cubes: dict, order: list, thesis_rsns, members, sets: dict, tb: float, mus, model: str):
    """Table 4-9's d_1D rows: per record (thesis records first), one row per mu0 source; NaN where not run."""
    rows = []
    ordered = [r for r in thesis_rsns if r in members] + [r for r in members if r not in thesis_rsns]
    for rsn in ordered:
        role = "thesis record" if rsn in thesis_rsns else "substitute (member of the class by our classifier)"
        for source in order:
            c = cubes[source]
            if rsn not in c["record"].values or tb not in c["Tb_s"].values:
                d = np.full(len(mus), np.nan)
            else:
                d = c["d_mm"].sel(record=rsn, Tb_s=tb, dims=1, model=model).reindex(mu_n=mus).values
            rows.append(
                {
                    "row": f"d_1D (RSN {rsn})",
                    "mu0_source": source,
                    "RSN": int(rsn),
                    "Tp_s": float(cube["Tp_s"].sel(record=rsn)),
                    "role": role,
                    "record_sets": sets[int(rsn)],
                    **_per_mu(mus, d),
                }
            )
    return rows


def _missing_record_rows(thesis_rsns, members, mus) -> list[dict]:
    """A NaN row for each thesis record of Table 4-9 missing from the catalogues."""
    rows = []
    for rsn in thesis_rsns:
        if rsn not in members:
            rows.append(
                {
                    "row": f"d_1D (RSN {rsn})",
                    "mu0_source": "",
                    "RSN": int(rsn),
                    "Tp_s": math.nan,
                    "role": "thesis record missing from the catalogues",
                    "record_sets": "",
                    **{f"{m:g}": math.nan for m in mus},
                }
            )
    return rows


def table_4_9(
    cube: xr.Dataset,
    thesis_rsns,
    tb_s: float = 6.0,
    model: str = "simplified",
    cls: str = "NF65",
    other: xr.Dataset | None = None,
) -> pd.DataFrame:
    """Table 4-9: d_1D (mm) vs mu_n at Tb = tb_s for the class's records (thesis records first).

    Columns: one per mu_n.  Rows: the thesis's printed mu0 row (Table 4-9), the mu0 of each
    source, then per record d_1D with mu0 from each source (``mu0_source`` column): ``cube``
    holds the configured source, ``other`` (optional) the other one, run for the same cells.
    The thesis d_1D values are withheld; thesis records missing from the catalogues are listed
    with NaN.  ``record_sets`` names the record sets of the class that hold each record
    (``thesis_tables``: listed by the class's thesis table; ``classified``: put in the class by our
    classifier).  A mu_n whose thesis mu0 is extrapolated is named in the mu0 row's label.
    """
    tb = float(cube["Tb_s"].sel(Tb_s=tb_s, method="nearest"))
    mus = cube["mu_n"].values
    cubes = {mu0_source_of(cube): cube}
    if other is not None:
        cubes.setdefault(mu0_source_of(other), other)
    order = [s for s in ("thesis", "calibrated") if s in cubes]
    rows = _mu0_rows(cube, cubes, order, mus, model)
    members, sets = _class_members(cube, cls)
    rows += _record_rows(cube, cubes, order, thesis_rsns, members, sets, tb, mus, model)
    rows += _missing_record_rows(thesis_rsns, members, mus)
    df = pd.DataFrame(rows)
    df.insert(1, "Tb_s", tb)
    return df


def optimum_rows(cs: xr.Dataset, tb_rows, classes=None, d_max_mm: float | None = None) -> pd.DataFrame:
    """Our optimum mu_n per class and Tb by the utopia rule (``selection``), with class-mean responses."""
    classes = list(classes if classes is not None else cs["class_name"].values)
    ratio = required_attr(cs, "vertical_ratio", "the upper Dd/(2 Rs) limit of section 4.3")
    none = {
        **({"mu0": math.nan} if "mu0" in cs else {}),
        **({"mu0_extrapolated": False} if "mu0_extrapolated" in cs else {}),
    }  # rows without an optimum
    rows = []
    for cls in classes:
        c = cs.sel(class_name=cls)
        for tb in tb_rows:
            row = {"class": cls, "Tb_s": float(tb), "n_records": int(c["n_records"])}
            on_grid = float(tb) in set(map(float, cs["Tb_s"].values))
            if not on_grid or not bool(c["has_model_runs"]):
                why = (
                    ("class empty" if int(c["n_records"]) == 0 else "class not run with this model")
                    if not bool(c["has_model_runs"])
                    else "Tb not on the spectra grid"
                )
                rows.append({**row, **{k: math.nan for k in TABLE_4_10_COLUMNS}, **none, "status": why})
                continue
            cc = c.sel(Tb_s=float(tb))
            d, a = cc["d_1d_mm"].values, cc["a_1d_g"].values
            ok = within_limits(d, cc["mu_n"].values, float(cc["Rs_mm"]), ratio)
            if d_max_mm is not None:
                ok &= d <= d_max_mm
            k = select_optimum(d, a, ok)
            if k is None:
                rows.append(
                    {
                        **row,
                        **{k_: math.nan for k_ in TABLE_4_10_COLUMNS},
                        **none,
                        "status": "no mu_n within the displacement limits",
                    }
                )
                continue
            sel = cc.isel(mu_n=k)
            extra = {}
            if "mu0" in cs:
                extra["mu0"] = float(sel["mu0"])
            if "mu0_extrapolated" in cs:
                extra["mu0_extrapolated"] = bool(sel["mu0_extrapolated"])
            rows.append(
                {
                    **row,
                    "mu_n": float(sel["mu_n"]),
                    **{v: float(sel[v]) for v in TABLE_4_10_COLUMNS[1:]},
                    **extra,
                    "status": f"optimum of {int(ok.sum())} admissible mu_n",
                }
            )
    return pd.DataFrame(rows)


def _cell_values(c: xr.Dataset, k: int) -> dict:
    """Table 4-10 quantities (and mu0) of cell ``k`` of one class and Tb of a class_spectra slice."""
    sel = c.isel(mu_n=k)
    out = {"mu_n": float(sel["mu_n"]), **{v: float(sel[v]) for v in TABLE_4_10_COLUMNS[1:]}}
    out["mu0"] = float(sel["mu0"]) if "mu0" in c else math.nan
    out["mu0_extrapolated"] = bool(sel["mu0_extrapolated"]) if "mu0_extrapolated" in c else False
    return out


def gap_pct(ours: float, thesis: float) -> float:
    """Relative gap of ours to the thesis's value (%)."""
    if not (np.isfinite(ours) and np.isfinite(thesis)) or thesis == 0:
        return math.nan
    return 100.0 * (ours / thesis - 1.0)


def _grid_optimum_row(cs: xr.Dataset, cls: str, tb, record_set: str, source: str, configured) -> tuple[dict, object]:
    """(the Table 4-10 row of one class, Tb, record set and mu0 source with its grid optimum, the class's slice)."""
    opt = optimum_rows(cs, [tb], [cls]).iloc[0].to_dict()
    c = cs.sel(class_name=cls) if cls in cs["class_name"].values else None
    row = {
        "class": cls,
        "Tb_s": float(tb),
        "record_set": record_set,
        "mu0_source": source,
        "configured": configured == (record_set, source),
        "n_records": int(opt["n_records"]),
        "n_thesis_records": int(c["n_thesis_records"]) if c is not None and "n_thesis_records" in c else 0,
        "n_thesis_table": int(c["n_thesis_table"]) if c is not None and "n_thesis_table" in c else 0,
        "thesis_records_missing": str(c["thesis_records_missing"].values)
        if c is not None and "thesis_records_missing" in c
        else "",
        **{col: opt.get(col, math.nan) for col in TABLE_4_10_COLUMNS},
        "mu0": opt.get("mu0", math.nan),
        "mu0_extrapolated": bool(opt.get("mu0_extrapolated", False)),
        "status": opt["status"],
    }
    return row, c


def _fine_and_thesis_cell(fcs, cs: xr.Dataset, c, cls: str, tb, th, selection_mu_n) -> tuple[dict, dict, str]:
    """(fine optimum's values, the class means at the thesis's own cell, fine status) of one Table 4-10 row.

    The thesis cell is read from the fine grid, else from the Table 4-7 grid when its mu_n is on it.
    """
    fine_vals, at_cell, fine_status = {}, {}, "no fine grid"
    if fcs is not None and cls in fcs["class_name"].values and float(tb) in set(map(float, fcs["Tb_s"])):
        fc = fcs.sel(class_name=cls, Tb_s=float(tb))
        k = fine_optimum(fcs, cls, tb, selection_mu_n) if int(fc["n_records"]) else None
        if k is not None:
            fine_vals = _cell_values(fc, k)
            n_ok = int(np.isin(np.round(fc["mu_n"].values, 6), np.round(selection_mu_n, 6)).sum())
            fine_status = f"optimum of {n_ok} fine mu_n"
        else:
            fine_status = "class empty" if not int(fc["n_records"]) else "no fine mu_n within the limits"
        if th is not None and np.isclose(fc["mu_n"].values, th[0]).any():
            at_cell = _cell_values(fc, int(np.flatnonzero(np.isclose(fc["mu_n"].values, th[0]))[0]))
    if not at_cell and th is not None and c is not None and float(tb) in set(map(float, cs["Tb_s"])):
        cc = c.sel(Tb_s=float(tb))
        hit = np.flatnonzero(np.isclose(cc["mu_n"].values, th[0]))
        if hit.size:
            at_cell = _cell_values(cc, int(hit[0]))
    return fine_vals, at_cell, fine_status


def _add_thesis_comparison(row: dict, fine_vals: dict, at_cell: dict, fine_status: str, th) -> None:
    """The fine-optimum and thesis-cell columns, the thesis's printed Table 4-10 values and the gaps (%)."""
    for col in TABLE_4_10_COLUMNS:
        row[f"{col}_fine"] = fine_vals.get(col, math.nan)
    row["mu0_fine"] = fine_vals.get("mu0", math.nan)
    row["status_fine"] = fine_status
    row["d_1d_mm_at_thesis_cell"] = at_cell.get("d_1d_mm", math.nan)
    row["a_1d_g_at_thesis_cell"] = at_cell.get("a_1d_g", math.nan)
    row["mu0_at_thesis_cell"] = at_cell.get("mu0", math.nan)
    for i, col in enumerate(TABLE_4_10_COLUMNS):
        row[f"{col}_thesis"] = th[i] if th else math.nan
    for q, col in (("d_1d", "d_1d_mm"), ("a_1d", "a_1d_g")):
        t = row[f"{col}_thesis"]
        row[f"{q}_gap_pct"] = gap_pct(row[col], t)
        row[f"{q}_fine_gap_pct"] = gap_pct(row[f"{col}_fine"], t)
        row[f"{q}_at_thesis_cell_gap_pct"] = gap_pct(row[f"{col}_at_thesis_cell"], t)


def table_4_10(
    spectra,
    tb_rows=(3, 6, 9),
    classes=None,
    fine=None,
    selection_mu_n=(),
    configured: tuple[str, str] | None = None,
) -> pd.DataFrame:
    """Table 4-10 in long form: one row per (class, Tb_s, record_set, mu0_source).

    ``spectra``: {(record_set, mu0_source): class spectra (``stats.class_spectra``) of the Table 4-7 grid};
    ``fine``: the same keys for the fine selection grid (``fine_selection``; optional).  Per row:

    * ``n_records`` (records averaged), ``n_thesis_records`` (of them listed by the class's thesis
      table), ``n_thesis_table`` (listed), ``thesis_records_missing`` (RSNs not averaged);
    * the grid optimum by the utopia rule (``selection``): ``mu_n``, ``d_1d_mm``, ``a_1d_g``,
      ``d2d_d1d``, ``a2d_a1d``, ``dtxy_d1d``, ``atxy_a1d``, ``mu0``, ``status``;
    * the fine optimum among ``selection_mu_n`` (``*_fine``), run, not interpolated;
    * the class means at the thesis's own optimum cell (its mu_n and Tb), from runs at that mu_n:
      ``d_1d_mm_at_thesis_cell``, ``a_1d_g_at_thesis_cell`` (the fine grid; else the Table 4-7 grid
      when the thesis mu_n is on it; else NaN);
    * the thesis's printed values (``*_thesis``) and the relative gaps in % of d_1D and a_1D
      (grid optimum, fine optimum, thesis cell).

    ``configured``: (record_set, mu0_source) of the run's config (column ``configured``).
    """
    keys = list(spectra)
    first = spectra[keys[0]]
    classes = list(classes if classes is not None else first["class_name"].values)
    out = []
    for cls in classes:
        for tb in tb_rows:
            th = THESIS_TABLE_4_10.get(cls, {}).get(int(tb)) if float(tb).is_integer() else None
            for record_set, source in keys:
                cs = spectra[(record_set, source)]
                row, c = _grid_optimum_row(cs, cls, tb, record_set, source, configured)
                fcs = (fine or {}).get((record_set, source))
                fine_vals, at_cell, fine_status = _fine_and_thesis_cell(fcs, cs, c, cls, tb, th, selection_mu_n)
                _add_thesis_comparison(row, fine_vals, at_cell, fine_status, th)
                out.append(row)
    df = pd.DataFrame(out)
    df.attrs["rule"] = RULE
    return df


def table_4_10_for_source(
    table: pd.DataFrame, mu0_source: str | None = None, record_set: str | None = None
) -> pd.DataFrame:
    """The grid-optimum rows of one (record_set, mu0_source) of a long-form ``table_4_10`` (default: the
    configured pair) with the plain columns class, Tb_s, n_records, mu_n, d_1d_mm, ..., status, for the
    figures of section 4.7 (Figs 4-27..4-29)."""
    missing = [c for c in ("class", "Tb_s", "record_set", "mu0_source", *TABLE_4_10_COLUMNS) if c not in table]
    if missing:
        raise ValueError(f"Table 4-10 has no columns {', '.join(missing)} (not a table_4_10 output?)")
    conf = table[table["configured"].astype(str).isin(["True", "true", "1"])] if "configured" in table else table
    src = mu0_source or (str(conf["mu0_source"].iloc[0]) if len(conf) else str(table["mu0_source"].iloc[0]))
    rs = record_set or (str(conf["record_set"].iloc[0]) if len(conf) else str(table["record_set"].iloc[0]))
    if src not in MU0_SOURCE_SUFFIX:
        raise ValueError(f"mu0 source {src!r}: expected one of {', '.join(MU0_SOURCE_SUFFIX)}")
    sel = table[(table["mu0_source"] == src) & (table["record_set"] == rs)]
    if sel.empty:
        raise ValueError(f"Table 4-10 has no rows of record set {rs!r} with mu0 source {src!r}")
    return sel[["class", "Tb_s", "n_records", *TABLE_4_10_COLUMNS, "status"]].reset_index(drop=True)


def thesis_cell_leave_one_out(fine: xr.Dataset, record_set: str, model: str, classes, tb_rows) -> pd.DataFrame:
    """How much one record moves a class mean at the thesis's own Table 4-10 cell (its mu_n and Tb).

    ``fine``: one mu0 source of the fine selection grid (``fine_selection.source_slice``), which runs the
    thesis's cells.  Per (class, Tb): the class means of d_1D and a_1D over the records of ``record_set``,
    and, leaving each record out in turn, the largest relative change of each mean (%) and the record
    that causes it.  A spread this large next to a gap to the thesis says the gap is within what the
    choice of records alone can do.
    """
    from .stats import leave_one_out_means, set_classes

    members = set_classes(fine, record_set)
    rows = []
    for cls in classes:
        for tb in tb_rows:
            th = THESIS_TABLE_4_10.get(cls, {}).get(int(tb)) if float(tb).is_integer() else None
            rsns = fine["record"].values[members == cls]
            if th is None or rsns.size < 2 or float(tb) not in set(map(float, fine["Tb_s"].values)):
                continue
            hit = np.flatnonzero(np.isclose(fine["mu_n"].values, th[0]))
            if not hit.size:
                continue
            cell = fine.sel(record=rsns, Tb_s=float(tb), model=model).isel(mu_n=int(hit[0]))
            row = {"class": cls, "Tb_s": float(tb), "record_set": record_set, "mu_n_thesis": th[0]}
            row["n_records"] = int(rsns.size)
            for q, var, k in (("d_1d", "d_mm", 1), ("a_1d", "a_g", 2)):
                v = cell[var].sel(dims=1).values
                mean = float(np.mean(v))
                loo = leave_one_out_means(v)
                i = int(np.argmax(np.abs(loo / mean - 1)))
                unit = "mm" if q == "d_1d" else "g"
                row[f"{q}_{unit}_mean"] = mean
                row[f"{q}_gap_pct"] = gap_pct(mean, th[k])
                row[f"{q}_loo_max_change_pct"] = 100 * (loo[i] / mean - 1)
                row[f"{q}_loo_record"] = int(rsns[i])
            rows.append(row)
    return pd.DataFrame(rows)


def table_4_10_markdown(table: pd.DataFrame, title: str, rule: str = RULE, loo: pd.DataFrame | None = None) -> str:
    """Readable Markdown of a long-form Table 4-10: the thesis's layout per record set (configured mu0
    source's fine optima when run, else grid optima) and a short comparison at the thesis's cells."""
    from ..audit.provenance import markdown_table

    conf = table[table["configured"]] if table["configured"].any() else table
    src = str(conf["mu0_source"].iloc[0])
    parts = [f"# {title}", "", f"Selection rule: {rule}.", ""]
    use_fine = table["mu_n_fine"].notna().any()
    sfx = "_fine" if use_fine else ""
    for rs in dict.fromkeys(table["record_set"]):
        sub = table[(table["record_set"] == rs) & (table["mu0_source"] == src)]
        view = pd.DataFrame(
            {
                "class": sub["class"],
                "Tb_s": sub["Tb_s"],
                "n_records": sub["n_records"].astype(str) + "/" + sub["n_thesis_table"].astype(str),
                **{col: sub[f"{col}{sfx}"] for col in TABLE_4_10_COLUMNS},
            }
        )
        parts += [
            f"## Record set {rs}, mu0 source {src}: {'fine' if use_fine else 'grid'} optima "
            "(n_records: averaged / listed by the thesis table)",
            "",
            markdown_table(view.reset_index(drop=True)),
        ]
    comp = table[table["mu_n_thesis"].notna() & (table["mu0_source"] == src)]
    sets = list(dict.fromkeys(comp["record_set"]))
    base = comp[comp["record_set"] == sets[0]].reset_index(drop=True) if sets else comp
    view = pd.DataFrame(
        {
            "class": base["class"],
            "Tb_s": base["Tb_s"],
            "mu_n_thesis": base["mu_n_thesis"],
            "d_1d_mm_thesis": base["d_1d_mm_thesis"],
            "a_1d_g_thesis": base["a_1d_g_thesis"],
        }
    )
    short = {"thesis_tables": "tt", "classified": "cl"}
    for rs in sets:
        sub = comp[comp["record_set"] == rs].reset_index(drop=True)
        k = short.get(rs, rs)
        view[f"d_1d_gap_pct_{k}"] = sub["d_1d_at_thesis_cell_gap_pct"]
        view[f"a_1d_gap_pct_{k}"] = sub["a_1d_at_thesis_cell_gap_pct"]
    if sets:
        view[f"mu_n{sfx}_{short.get(sets[0], sets[0])}"] = base[f"mu_n{sfx}"]
    parts += [
        f"## At the thesis's own optimum cells, mu0 source {src}: gaps of our class means (runs at the "
        "thesis's mu_n and Tb) to the thesis's values, per record set (tt: thesis_tables, cl: classified), "
        "and our optimum mu_n",
        "",
        markdown_table(view.reset_index(drop=True)),
        "The full table (grid and fine optima, every ratio, mu0, statuses, all gaps) is the CSV twin.",
        "",
    ]
    if loo is not None and not loo.empty:
        parts += [
            "## Why ours differs from Table 4-10",
            "",
            "At the thesis's own cell (its mu_n and Tb, mu0 source thesis): the class mean over the records "
            "of the record set, its gap to the thesis, and the largest change of that mean when one record "
            "is left out (the record named). Where the leave-one-out change is as large as the gap, the gap "
            "is within what the choice of records alone does; where the gap at the thesis's cell is small but "
            "our optimum mu_n differs, the difference is the selection (the thesis picked by eye on a grid "
            "it does not print; we apply one coded rule to every row). Nothing here is tuned toward the thesis.",
            "",
            markdown_table(loo.reset_index(drop=True)),
        ]
    return "\n".join(parts)
