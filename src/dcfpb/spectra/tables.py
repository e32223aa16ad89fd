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
THESIS_TABLE_4_8 = {3: (1117, 335), 4: (1986, 596), 5: (3103, 931), 6: (4468, 1340), 7: (6082, 1825),
                    8: (7943, 2383), 9: (10054, 3016)}

# Table 4-10 as printed: class -> Tb -> (mu_n, d_1D mm, a_1D g, d2D/d1D, a2D/a1D, dTxy/d1D, aTxy/a1D); None = NaN row
THESIS_TABLE_4_10 = {
    "NF65": {3: (0.09, 250, 0.25, 1.29, 1.08, 1.02, 1.00), 6: (0.05, 400, 0.10, 1.14, 1.01, 0.96, 1.00),
             9: (0.015, 600, 0.05, 1.15, 1.00, 1.00, 1.00)},
    "NF70": {3: (0.09, 200, 0.23, 1.48, 1.15, 1.16, 0.99), 6: (0.06, 500, 0.14, 1.24, 1.07, 0.93, 0.99),
             9: (0.04, 800, 0.09, 1.09, 1.03, 0.91, 1.01)},
    "NF75": {3: (0.075, 300, 0.23, 1.65, 1.25, 1.24, 1.00), 6: (0.045, 500, 0.10, 1.88, 1.38, 0.94, 1.02),
             9: (0.03, 700, 0.08, 1.60, 1.22, 0.95, 1.03)},
    "SD": {3: (0.06, 200, 0.17, 2.14, 1.30, 1.88, 1.17), 6: (0.04, 300, 0.08, 1.35, 1.06, 1.10, 1.01),
           9: (0.02, 500, 0.05, 1.17, 1.07, 1.00, 1.00)},
    "LD": {3: (0.03, 100, 0.08, 1.52, 1.26, 1.07, 1.01), 6: None, 9: None},
}
TABLE_4_10_COLUMNS = ("mu_n", "d_1d_mm", "a_1d_g", "d2d_d1d", "a2d_a1d", "dtxy_d1d", "atxy_a1d")


def table_4_7(mu0: xr.Dataset) -> pd.DataFrame:
    """Our mu0 for each mu_n (eq 4-1, phi100); the thesis mu0 values are withheld and not shown."""
    rows = []
    for mu_n in mu0["mu_n"].values:
        row = {"mu_n": float(mu_n)}
        for m in mu0["model"].values:
            row[f"mu0_{m}"] = float(mu0["mu0"].sel(mu_n=mu_n, model=m))
            row[f"mu_n_check_{m}"] = float(mu0["mu_n_check"].sel(mu_n=mu_n, model=m))
        row["mu0_thesis"] = "withheld"
        rows.append(row)
    return pd.DataFrame(rows)


def table_4_8(tb_s) -> pd.DataFrame:
    """Rs (eq 4-2) and 15 % * 2 Rs per Tb: ours (g = 9806.65 mm/s^2), g = 9.8 m/s^2 as the thesis, and Table 4-8."""
    rows = []
    for tb in tb_s:
        rs = radius_from_period(tb)
        rs98 = radius_from_period_thesis(tb)
        th = THESIS_TABLE_4_8.get(int(tb)) if float(tb).is_integer() else None
        rows.append({"Tb_s": float(tb), "Rs_mm": rs, "limit_15pct_2Rs_mm": VERTICAL_LIMIT_RATIO * 2 * rs,
                     "Rs_g9800_mm": rs98, "limit_15pct_2Rs_g9800_mm": VERTICAL_LIMIT_RATIO * 2 * rs98,
                     "Rs_thesis_mm": th[0] if th else math.nan, "limit_thesis_mm": th[1] if th else math.nan,
                     "Rs_gap_pct": 100 * (rs / th[0] - 1) if th else math.nan})
    return pd.DataFrame(rows)


def table_4_9(cube: xr.Dataset, thesis_rsns, tb_s: float = 6.0, model: str = "simplified",
              cls: str = "NF65") -> pd.DataFrame:
    """d_1D (mm) vs mu_n at Tb = tb_s for the class's records (thesis records first), with our mu0.

    Thesis records missing from the catalogues are listed with NaN; the thesis values are withheld.
    """
    tb = float(cube["Tb_s"].sel(Tb_s=tb_s, method="nearest"))
    mus = cube["mu_n"].values
    rows = [{"row": "mu0 (ours)", "RSN": "", "Tp_s": math.nan, "role": "",
             **{f"{m:g}": float(cube["mu0"].sel(mu_n=m, model=model)) for m in mus}}]
    members = cube["record"].values[cube["cls"].values == cls]
    ordered = [r for r in thesis_rsns if r in members] + [r for r in members if r not in thesis_rsns]
    for rsn in ordered:
        d = cube["d_mm"].sel(record=rsn, Tb_s=tb, dims=1, model=model)
        rows.append({"row": f"d_1D (RSN {rsn})", "RSN": int(rsn), "Tp_s": float(cube["Tp_s"].sel(record=rsn)),
                     "role": "thesis record" if rsn in thesis_rsns else "substitute (FEMA P695 member of the class)",
                     **{f"{m:g}": float(d.sel(mu_n=m)) for m in mus}})
    for rsn in thesis_rsns:
        if rsn not in members:
            rows.append({"row": f"d_1D (RSN {rsn})", "RSN": int(rsn), "Tp_s": math.nan,
                         "role": "thesis record missing from the catalogues", **{f"{m:g}": math.nan for m in mus}})
    df = pd.DataFrame(rows)
    df.insert(1, "Tb_s", tb)
    return df


def optimum_rows(cs: xr.Dataset, tb_rows, classes=None, d_max_mm: float | None = None) -> pd.DataFrame:
    """Our optimum mu_n per class and Tb by the utopia rule (``selection``), with class-mean responses."""
    classes = list(classes if classes is not None else cs["class_name"].values)
    ratio = cs.attrs.get("vertical_ratio", VERTICAL_LIMIT_RATIO)
    rows = []
    for cls in classes:
        c = cs.sel(class_name=cls)
        for tb in tb_rows:
            row = {"class": cls, "Tb_s": float(tb), "n_records": int(c["n_records"])}
            on_grid = float(tb) in set(map(float, cs["Tb_s"].values))
            if not on_grid or not bool(c["has_model_runs"]):
                why = ("class empty" if int(c["n_records"]) == 0 else "class not run with this model") \
                    if not bool(c["has_model_runs"]) else "Tb not on the spectra grid"
                rows.append({**row, **{k: math.nan for k in TABLE_4_10_COLUMNS}, "status": why})
                continue
            cc = c.sel(Tb_s=float(tb))
            d, a = cc["d_1d_mm"].values, cc["a_1d_g"].values
            ok = within_limits(d, cc["mu_n"].values, float(cc["Rs_mm"]), ratio)
            if d_max_mm is not None:
                ok &= d <= d_max_mm
            k = select_optimum(d, a, ok)
            if k is None:
                rows.append({**row, **{k_: math.nan for k_ in TABLE_4_10_COLUMNS},
                             "status": "no mu_n within the displacement limits"})
                continue
            sel = cc.isel(mu_n=k)
            rows.append({**row, "mu_n": float(sel["mu_n"]), **{v: float(sel[v]) for v in TABLE_4_10_COLUMNS[1:]},
                         "status": f"optimum of {int(ok.sum())} admissible mu_n"})
    return pd.DataFrame(rows)


def table_4_10(cs: xr.Dataset, tb_rows=(3, 6, 9), classes=None) -> pd.DataFrame:
    """Table 4-10: our optimum rows beside the thesis rows, with the differences (ours - thesis)."""
    ours = optimum_rows(cs, tb_rows, classes)
    out = []
    for _, r in ours.iterrows():
        th = THESIS_TABLE_4_10.get(r["class"], {}).get(int(r["Tb_s"])) if float(r["Tb_s"]).is_integer() else None
        row = {"class": r["class"], "Tb_s": r["Tb_s"], "n_records": r["n_records"]}
        for i, col in enumerate(TABLE_4_10_COLUMNS):
            row[col] = r[col]
            row[f"{col}_thesis"] = th[i] if th else math.nan
        row["d_1d_gap_pct"] = 100 * (r["d_1d_mm"] / th[1] - 1) if th and np.isfinite(r["d_1d_mm"]) else math.nan
        row["a_1d_gap_pct"] = 100 * (r["a_1d_g"] / th[2] - 1) if th and np.isfinite(r["a_1d_g"]) else math.nan
        row["status"] = r["status"]
        out.append(row)
    df = pd.DataFrame(out)
    df.attrs["rule"] = RULE
    return df
