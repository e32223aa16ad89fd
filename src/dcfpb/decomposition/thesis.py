"""Thesis values of sections 3.5-3.7 and the comparison table (ours beside the thesis).

The numbers are the ones printed in the thesis text (no figure digitised), read from the
package data of ``dcfpb.thesis``; they are never used by the computation, only shown beside
our results.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import thesis as thesis_data
from ..audit.provenance.attributes import required_attr


def _where(row: dict) -> str:
    return f"{row['section']} / {row['figure']}" if row.get("figure") else row["section"]


THESIS_VALUES = {
    key: (thesis_data.number(row["value"], f"sections_3-5_3-6 {key}"), _where(row), row["meaning"])
    for key, row in thesis_data.rows("sections_3-5_3-6", key="id").items()
}
"""Sections 3.5-3.6 (dcfpb/data/thesis/sections_3-5_3-6.csv): key -> (thesis value, where, what); NaN: not printed."""

THESIS_P75 = {
    key: (
        thesis_data.number(row["value"], f"section_3-7_p75 {key}"),
        _where(row),
        (row["quantity"], row["grouping"], row["group"]),
    )
    for key, row in thesis_data.rows("section_3-7_p75", key="id").items()
}
"""75 % values of section 3.7 (base bearing IS-0.075-6-400; dcfpb/data/thesis/section_3-7_p75.csv):
key -> (thesis value, where, (quantity, grouping, group))."""


def record_set_note(set_ds) -> str:
    """'present: IVD, NCC; unavailable: JKB (RSN 1106), TSD' from a ``run_record_set`` dataset."""
    present = ", ".join(str(v) for v in set_ds["label"].values)
    labels = [x for x in str(required_attr(set_ds, "unavailable_labels", "labels not found")).split(",") if x]
    rsns = str(required_attr(set_ds, "unavailable_rsns", "their RSNs")).split(",")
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
