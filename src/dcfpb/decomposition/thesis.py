"""Thesis values of sections 3.5-3.7 and the comparison table (ours beside the thesis).

The numbers are the ones printed in the thesis text (no figure digitised); they
are never used by the computation, only shown beside our results.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

# key: (thesis value, where, what)
THESIS_VALUES = {
    "etaT_lsm": (1.1, "3.5.3 / Fig 3-26b", "LSM eta_T = d_Txy/d_1D"),
    "etaV_lsm": (math.nan, "3.5.3 / Fig 3-26a", "LSM eta_V = d_Vxy/d_1D ('relatively negligible', no value printed)"),
    "eta0C_lsm": (1.18, "3.5.3 / Fig 3-27a", "LSM eta0*etaC = d_2D/d_Txy"),
    "ratio_2D_1D_lsm": (1.29, "3.5.3 / Fig 3-27b", "LSM d_2D/d_1D"),
    "ratio_2D_1D_max_pgv_le_500": (2.66, "3.5.3 / Fig 3-27b", "max d_2D/d_1D at PGV 250 and 500 mm/s"),
    "ratio_2D_1D_max_pgv_gt_500": (1.87, "3.5.3 / Fig 3-27b", "max d_2D/d_1D at PGV 750 and 1000 mm/s"),
    "bT_mean_pgv250": (1.23, "3.5.4 / Fig 3-28a", "mean bT at PGV 250 mm/s"),
    "bT_mean_pgv500": (1.34, "3.5.4 / Fig 3-28a", "mean bT at PGV 500 mm/s"),
    "bT_mean_pgv750": (1.32, "3.5.4 / Fig 3-28a", "mean bT at PGV 750 mm/s"),
    "bT_mean_pgv1000": (1.28, "3.5.4 / Fig 3-28a", "mean bT at PGV 1000 mm/s"),
    "bv_mean": (1.31, "3.5.4 / Fig 3-28b", "mean bv (all PGV)"),
    "bmu_mean_pgv250": (0.99, "3.5.4 / Fig 3-28c", "mean bmu at PGV 250 mm/s"),
    "bmu_mean_pgv500": (0.95, "3.5.4 / Fig 3-28c", "mean bmu at PGV 500 mm/s"),
    "bmu_mean_pgv750": (0.93, "3.5.4 / Fig 3-28c", "mean bmu at PGV 750 mm/s"),
    "bmu_mean_pgv1000": (0.93, "3.5.4 / Fig 3-28c", "mean bmu at PGV 1000 mm/s"),
    "a_s_sqrt_dts": (0.78, "3.6.1 / Fig 3-30", "a_s sqrt(dt_s) of eq 3-24, s^0.5"),
    "eq324_R": (0.87, "3.6.1 / Fig 3-30", "R of (PGV, dT_1D)"),
    "eq324_R2": (0.75, "3.6.1 / Fig 3-30", "R^2 of the eq 3-24 line"),
    "a2": (1.10, "3.6.2 / Fig 3-31", "a2 of eq 3-28"),
    "c2_c": (13.0, "3.6.2 / Fig 3-31", "c2 of eq 3-28, degC"),
    "eq328_R": (0.46, "3.6.2 / Fig 3-31", "R of (dT_1D, dT_2D - dT_1D)"),
    "eq328_R2": (0.21, "3.6.2 / Fig 3-31", "R^2 of the eq 3-28 line"),
}
# 75 % values of section 3.7 (base bearing IS-0.075-6-400): key -> (thesis, where, (quantity, grouping, group))
THESIS_P75 = {
    "etaT_p75_SS": (1.22, "3.7.2 / Fig 3-35a", ("etaT", "fault_class", "SS")),
    "etaT_p75_N": (1.22, "3.7.2 / Fig 3-35a", ("etaT", "fault_class", "N")),
    "etaT_p75_R": (1.22, "3.7.2 / Fig 3-35a", ("etaT", "fault_class", "R")),
    "etaT_p75_M7.0-7.5": (1.30, "3.7.2 / Fig 3-35b", ("etaT", "magnitude_band", "7.0-7.5")),
    "etaT_p75_M7.5+": (1.82, "3.7.2 / Fig 3-35b", ("etaT", "magnitude_band", "7.5+")),
    "etaT_p75_SD": (1.34, "3.7.2 / Fig 3-35c", ("etaT", "distance_class", "SD")),
    "eta0C_p75_SS": (1.4, "3.7.3 / Fig 3-38a", ("eta0C", "fault_class", "SS")),
    "eta0C_p75_N": (1.4, "3.7.3 / Fig 3-38a", ("eta0C", "fault_class", "N")),
    "eta0C_p75_R": (1.4, "3.7.3 / Fig 3-38a", ("eta0C", "fault_class", "R")),
    "eta0C_p75_M6.5-7.0": (1.4, "3.7.3 / Fig 3-38b", ("eta0C", "magnitude_band", "6.5-7.0")),
    "eta0C_p75_M7.0-7.5": (1.4, "3.7.3 / Fig 3-38b", ("eta0C", "magnitude_band", "7.0-7.5")),
    "eta0C_p75_M7.5+": (1.4, "3.7.3 / Fig 3-38b", ("eta0C", "magnitude_band", "7.5+")),
    "eta0C_p75_LD": (1.6, "3.7.3 / Fig 3-38c", ("eta0C", "distance_class", "LD")),
    "eta0C_p75_PGV<=1000": (1.4, "3.7.4 / Fig 3-39a", ("eta0C", "pgv_band", "<=1000")),
    "eta0C_p75_PGV>1000": (1.2, "3.7.4 / Fig 3-39a", ("eta0C", "pgv_band", ">1000")),
    "etaT_p75_PGV500-1000": (1.2, "3.7.4 / Fig 3-39b", ("etaT", "pgv_band", "500-1000")),
    "etaT_p75_PGV>1000": (1.4, "3.7.4 / Fig 3-39b", ("etaT", "pgv_band", ">1000")),
}


def record_set_note(set_ds) -> str:
    """'present: IVD, NCC; unavailable: JKB (RSN 1106), TSD' from a ``run_record_set`` dataset."""
    present = ", ".join(str(v) for v in set_ds["label"].values)
    labels = [x for x in str(set_ds.attrs.get("unavailable_labels", "")).split(",") if x]
    rsns = str(set_ds.attrs.get("unavailable_rsns", "")).split(",")
    padded = rsns + [""] * len(labels)
    missing = [f"{lab} (RSN {rsn})" if rsn else lab for lab, rsn in zip(labels, padded, strict=False)]
    return f"present: {present}; unavailable: {', '.join(missing) or 'none'}"


def relative_gap(ours: float, thesis: float) -> float:
    """(ours - thesis) / thesis; NaN when either is missing."""
    if not (np.isfinite(ours) and np.isfinite(thesis)) or thesis == 0:
        return float("nan")
    return (ours - thesis) / thesis


def pooled_p75(database, bis: str, quantity: str, pgv_max_mm_s: float) -> tuple[float, int]:
    """75 % value and count of a quantity over the records with PGV-C1 <= pgv_max (one bearing)."""
    from .statistics import finite, percentiles

    sub = database.sel(bis=bis)
    vals = sub["value"].sel(quantity=quantity).values
    keep = sub["pgv_c1_unscaled_mm_s"].values <= pgv_max_mm_s
    sample = finite(vals[keep])
    return float(percentiles(sample, [75.0])[0]), int(sample.size)


def comparison_table(
    set_summary: dict, set_note: str, box_table: pd.DataFrame | None, base_bis: str, database_note: str, database=None
) -> pd.DataFrame:
    """Rows: quantity, where in the thesis, thesis value, ours, relative gap, n, record set.

    ``box_table``: ``summary.distribution_table`` of the database; its base-bearing rows
    give the 75 % values.  ``database`` (the database dataset) gives the pooled band
    PGV <= 1000 mm/s the table does not hold.
    """
    rows = []
    for key, (thesis, where, what) in THESIS_VALUES.items():
        ours = float(set_summary.get(key, np.nan))
        rows.append(
            {
                "quantity": key,
                "meaning": what,
                "thesis_section": where,
                "thesis": thesis,
                "ours": ours,
                "relative_gap": relative_gap(ours, thesis),
                "n": set_summary.get("n_cases", np.nan),
                "record_set": set_note,
            }
        )
    for key, (thesis, where, (qty, grouping, group)) in THESIS_P75.items():
        ours, n = np.nan, 0
        if group.startswith("<="):
            if database is not None:
                ours, n = pooled_p75(database, base_bis, qty, float(group[2:]))
        elif box_table is not None:
            sel = box_table[
                (box_table.bis == base_bis)
                & (box_table.quantity == qty)
                & (box_table.grouping == grouping)
                & (box_table.group == group)
            ]
            if len(sel):
                ours, n = float(sel["p75"].iloc[0]), int(sel["n"].iloc[0])
        note = database_note if n else f"{database_note}; group empty in our set"
        rows.append(
            {
                "quantity": key,
                "meaning": f"75 % value of {qty} for {grouping} = {group}",
                "thesis_section": where,
                "thesis": thesis,
                "ours": ours,
                "relative_gap": relative_gap(ours, thesis),
                "n": n,
                "record_set": note,
            }
        )
    return pd.DataFrame(rows)
