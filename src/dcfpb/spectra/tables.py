"""Report tables of chapter 4: Tables 4-7, 4-8, 4-9 and 4-10 (ours, with the thesis where it prints values)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import xarray as xr

from ..model import radius_from_period
from .grid import VERTICAL_LIMIT_RATIO, radius_from_period_thesis, within_limits
from .selection import RULE, select_optimum

# Table 4-8 as printed (Tb in s -> Rs in mm, 15 % * 2 Rs in mm)
THESIS_TABLE_4_8 = {
    3: (1117, 335),
    4: (1986, 596),
    5: (3103, 931),
    6: (4468, 1340),
    7: (6082, 1825),
    8: (7943, 2383),
    9: (10054, 3016),
}

# Table 4-10 as printed: class -> Tb -> (mu_n, d_1D mm, a_1D g, d2D/d1D, a2D/a1D, dTxy/d1D, aTxy/a1D); None = NaN row
THESIS_TABLE_4_10 = {
    "NF65": {
        3: (0.09, 250, 0.25, 1.29, 1.08, 1.02, 1.00),
        6: (0.05, 400, 0.10, 1.14, 1.01, 0.96, 1.00),
        9: (0.015, 600, 0.05, 1.15, 1.00, 1.00, 1.00),
    },
    "NF70": {
        3: (0.09, 200, 0.23, 1.48, 1.15, 1.16, 0.99),
        6: (0.06, 500, 0.14, 1.24, 1.07, 0.93, 0.99),
        9: (0.04, 800, 0.09, 1.09, 1.03, 0.91, 1.01),
    },
    "NF75": {
        3: (0.075, 300, 0.23, 1.65, 1.25, 1.24, 1.00),
        6: (0.045, 500, 0.10, 1.88, 1.38, 0.94, 1.02),
        9: (0.03, 700, 0.08, 1.60, 1.22, 0.95, 1.03),
    },
    "SD": {
        3: (0.06, 200, 0.17, 2.14, 1.30, 1.88, 1.17),
        6: (0.04, 300, 0.08, 1.35, 1.06, 1.10, 1.01),
        9: (0.02, 500, 0.05, 1.17, 1.07, 1.00, 1.00),
    },
    "LD": {3: (0.03, 100, 0.08, 1.52, 1.26, 1.07, 1.01), 6: None, 9: None},
}
TABLE_4_10_COLUMNS = ("mu_n", "d_1d_mm", "a_1d_g", "d2d_d1d", "a2d_a1d", "dtxy_d1d", "atxy_a1d")


MU0_SOURCE_SUFFIX = {"thesis": "thesis_mu0", "calibrated": "calibrated_mu0"}
"""Column suffix of our values with mu0 from each source (``dcfpb.calibration.MU0_SOURCES``);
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
    src = mu0.attrs.get("mu0_source", "calibrated")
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
                "limit_15pct_2Rs_mm": VERTICAL_LIMIT_RATIO * 2 * rs,
                "Rs_g9800_mm": rs98,
                "limit_15pct_2Rs_g9800_mm": VERTICAL_LIMIT_RATIO * 2 * rs98,
                "Rs_thesis_mm": th[0] if th else math.nan,
                "limit_thesis_mm": th[1] if th else math.nan,
                "Rs_gap_pct": 100 * (rs / th[0] - 1) if th else math.nan,
            }
        )
    return pd.DataFrame(rows)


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
    with NaN.  A mu_n whose thesis mu0 is extrapolated is named in the mu0 row's label.
    """
    tb = float(cube["Tb_s"].sel(Tb_s=tb_s, method="nearest"))
    mus = cube["mu_n"].values
    cubes = {cube.attrs.get("mu0_source", "calibrated"): cube}
    if other is not None:
        cubes.setdefault(other.attrs.get("mu0_source", "calibrated"), other)
    order = [s for s in ("thesis", "calibrated") if s in cubes]

    def per_mu(values):
        return {f"{m:g}": float(v) for m, v in zip(mus, values, strict=False)}

    blank = {"RSN": "", "Tp_s": math.nan, "role": ""}
    rows = []
    if "mu0_published" in cube:
        rows.append(
            {
                "row": "mu0 (thesis, Table 4-9)",
                "mu0_source": "printed",
                **blank,
                **per_mu(cube["mu0_published"].sel(mu_n=mus).values),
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
        rows.append({"row": label, "mu0_source": source, **blank, **per_mu(mu0.values)})
    members = cube["record"].values[cube["cls"].values == cls]
    ordered = [r for r in thesis_rsns if r in members] + [r for r in members if r not in thesis_rsns]
    for rsn in ordered:
        role = "thesis record" if rsn in thesis_rsns else "substitute (FEMA P695 member of the class)"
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
                    **per_mu(d),
                }
            )
    for rsn in thesis_rsns:
        if rsn not in members:
            rows.append(
                {
                    "row": f"d_1D (RSN {rsn})",
                    "mu0_source": "",
                    "RSN": int(rsn),
                    "Tp_s": math.nan,
                    "role": "thesis record missing from the catalogues",
                    **{f"{m:g}": math.nan for m in mus},
                }
            )
    df = pd.DataFrame(rows)
    df.insert(1, "Tb_s", tb)
    return df


def optimum_rows(cs: xr.Dataset, tb_rows, classes=None, d_max_mm: float | None = None) -> pd.DataFrame:
    """Our optimum mu_n per class and Tb by the utopia rule (``selection``), with class-mean responses."""
    classes = list(classes if classes is not None else cs["class_name"].values)
    ratio = cs.attrs.get("vertical_ratio", VERTICAL_LIMIT_RATIO)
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


def table_4_10(cs: xr.Dataset, tb_rows=(3, 6, 9), classes=None, other: xr.Dataset | None = None) -> pd.DataFrame:
    """Table 4-10: the thesis row beside our optimum rows with mu0 from each source, and the gaps to the thesis.

    ``cs``: class spectra (``stats.class_spectra``) of the configured mu0 source (attribute
    ``mu0_source``); ``other``: those of the other source for the same Tb rows (optional).
    Columns per Table 4-10 quantity: ``<q>_thesis`` (printed), ``<q>_thesis_mu0`` (ours, mu0
    from the thesis's published points), ``<q>_calibrated_mu0`` (ours, our T05 calibration);
    then the mu0 of each selected cell, the relative gaps of d_1D / a_1D to the thesis per
    source and each source's status.  So a gap that is the same in both sources comes from the
    record set and the rule, the difference between them from the mu_n -> mu0 mapping.
    ``mu0_source`` names the configured source (the one the figures show).
    """
    configured = cs.attrs.get("mu0_source", "calibrated")
    spectra = {configured: cs}
    if other is not None:
        spectra.setdefault(other.attrs.get("mu0_source", "calibrated"), other)
    classes = list(classes if classes is not None else cs["class_name"].values)
    by_source = {
        src: {(o["class"], float(o["Tb_s"])): o for _, o in optimum_rows(c, tb_rows, classes).iterrows()}
        for src, c in spectra.items()
    }
    out = []
    for key, r in by_source[configured].items():
        th = THESIS_TABLE_4_10.get(r["class"], {}).get(int(r["Tb_s"])) if float(r["Tb_s"]).is_integer() else None
        row = {"class": r["class"], "Tb_s": r["Tb_s"], "n_records": r["n_records"], "mu0_source": configured}
        ours = {src: by_source[src].get(key) if src in by_source else None for src in MU0_SOURCE_SUFFIX}
        for i, col in enumerate(TABLE_4_10_COLUMNS):
            row[f"{col}_thesis"] = th[i] if th else math.nan
            for src, suffix in MU0_SOURCE_SUFFIX.items():
                row[f"{col}_{suffix}"] = ours[src][col] if ours[src] is not None else math.nan
        for src, suffix in MU0_SOURCE_SUFFIX.items():
            o = ours[src]
            row[f"mu0_{suffix}"] = o.get("mu0", math.nan) if o is not None else math.nan
        o = ours["thesis"]
        row["mu0_extrapolated_thesis_mu0"] = bool(o.get("mu0_extrapolated", False)) if o is not None else False
        for src, suffix in MU0_SOURCE_SUFFIX.items():
            o = ours[src]
            for q, k in (("d_1d", 1), ("a_1d", 2)):
                v = o[TABLE_4_10_COLUMNS[k]] if o is not None else math.nan
                row[f"{q}_gap_pct_{suffix}"] = 100 * (v / th[k] - 1) if th and np.isfinite(v) else math.nan
        for src, suffix in MU0_SOURCE_SUFFIX.items():
            row[f"status_{suffix}"] = (
                ours[src]["status"]
                if ours[src] is not None
                else "not run with this mu0 source"
                if src not in by_source
                else "Tb not run"
            )
        out.append(row)
    df = pd.DataFrame(out)
    df.attrs["rule"] = RULE
    return df


def table_4_10_for_source(table: pd.DataFrame, mu0_source: str | None = None) -> pd.DataFrame:
    """Our optimum rows of one mu0 source from a ``table_4_10`` (default: its configured source), as
    unsuffixed columns (class, Tb_s, mu_n, d_1d_mm, ...) for the figures of section 4.7 (Figs 4-27..4-29)."""
    src = mu0_source or str(table["mu0_source"].iloc[0])
    if src not in MU0_SOURCE_SUFFIX:
        raise ValueError(f"mu0 source {src!r}: expected one of {', '.join(MU0_SOURCE_SUFFIX)}")
    suffix = MU0_SOURCE_SUFFIX[src]
    cols = {f"{c}_{suffix}": c for c in TABLE_4_10_COLUMNS}
    cols[f"status_{suffix}"] = "status"
    missing = [c for c in cols if c not in table.columns]
    if missing:
        raise ValueError(f"Table 4-10 has no columns {', '.join(missing)} (not a table_4_10 output?)")
    return table[["class", "Tb_s", "n_records", *cols]].rename(columns=cols)
