"""Markdown of the Table 4-10 gap diagnosis (``table_4_10_gap``): the factor tables and the verdict.

The verdict is written from the computed attributions only, so it stays true when the numbers move.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..audit.precision import format_number
from ..audit.provenance import markdown_table
from .selection_rules import RULES, SLACK
from .table_4_10_gap import ALTERNATIVES, BOUNDS, CHOICE_CLASSES, TABLE, TOLERANCE_PCT, Attribution

LABELS = {
    **ALTERNATIVES,
    **BOUNDS,
    "table_grid": "the Table 4-7 grid (utopia)",
    **{f"rule {r.name}": f"rule {r.name}" for r in RULES},
}


def _pct(v: float) -> str:
    return "n/a" if not np.isfinite(v) else f"{'+' if v > 0 else ''}{format_number(v, 'gap_pct', TABLE)} %"


def _mu(v: float) -> str:
    return "none" if not np.isfinite(v) else format_number(v, "mu_n", TABLE)


def _row_name(key) -> str:
    return f"{key[0]} {key[1]:g} s"


def _pivot(table: pd.DataFrame, factor_variants: list[tuple[str, str, str]], value: str) -> pd.DataFrame:
    """class, Tb_s and one column per (factor, variant) -> column name, of ``value``."""
    keys = table[["class", "Tb_s"]].drop_duplicates().reset_index(drop=True)
    out = keys.copy()
    for factor, variant, col in factor_variants:
        sub = table[(table["factor"] == factor) & (table["variant"] == variant)][["class", "Tb_s", value]]
        out[col] = keys.merge(sub, on=["class", "Tb_s"], how="left")[value].values
    return out


def response_view(table: pd.DataFrame, q: str) -> pd.DataFrame:
    """Gap (%) of d_1D (q='d') or a_1D (q='a') at the thesis's cell with each measured alternative."""
    cols = [
        ("reference", "thesis_tables, thesis mu0, C1, mean", "reference_pct"),
        ("record_set", "record set classified", "classified_pct"),
        ("component", ALTERNATIVES["C2"], "C2_pct"),
        ("component", ALTERNATIVES["worse"], "worse_C1_C2_pct"),
        ("component", ALTERNATIVES["larger_pgv"], "larger_pgv_pct"),
        ("statistic", "class median", "median_pct"),
        ("mu0_source", "mu0 source calibrated", "mu0_calibrated_pct"),
    ]
    unit = "d_1d_gap_pct" if q == "d" else "a_1d_gap_pct"
    view = _pivot(table, cols, unit)
    return view.loc[:, [c for c in view.columns if c in ("class", "Tb_s") or view[c].notna().any()]]


def records_view(res: dict, table: pd.DataFrame) -> pd.DataFrame:
    """Records factor: leave-one-out and missing-record ranges of the gap at the thesis's cell (%)."""
    view = _pivot(
        table,
        [
            ("records", "one record left out, lowest mean", "d_loo_low_pct"),
            ("records", "one record left out, highest mean", "d_loo_high_pct"),
            ("records", "missing records, lowest mean", "d_missing_low_pct"),
            ("records", "missing records, highest mean", "d_missing_high_pct"),
        ],
        "d_1d_gap_pct",
    )
    view2 = _pivot(
        table,
        [
            ("records", "one record left out, lowest mean", "a_loo_low_pct"),
            ("records", "one record left out, highest mean", "a_loo_high_pct"),
            ("records", "missing records, lowest mean", "a_missing_low_pct"),
            ("records", "missing records, highest mean", "a_missing_high_pct"),
        ],
        "a_1d_gap_pct",
    )
    rows = res["rows"]
    view.insert(
        2,
        "records",
        [f"{rows[k]['n_records']}/{rows[k]['n_listed']}" for k in zip(view["class"], view["Tb_s"], strict=True)],
    )
    view.insert(3, "reference_d_pct", response_view(table, "d")["reference_pct"].values)
    out = pd.concat([view, view2.drop(columns=["class", "Tb_s"])], axis=1)
    out.insert(8, "reference_a_pct", response_view(table, "a")["reference_pct"].values)
    return out


def summary_view(table: pd.DataFrame) -> pd.DataFrame:
    """Per measured choice: mean |gap| of d_1D and a_1D over the rows, and the rows within the tolerance."""
    d, a = response_view(table, "d"), response_view(table, "a")
    out = []
    for col in [c for c in d.columns if c.endswith("_pct")]:
        dv, av = d[col].to_numpy(dtype=float), a[col].to_numpy(dtype=float)
        out.append(
            {
                "choice": col.removesuffix("_pct"),
                "d_1d_mean_abs_gap_pct": float(np.nanmean(np.abs(dv))),
                "a_1d_mean_abs_gap_pct": float(np.nanmean(np.abs(av))),
                "n_rows": int(np.isfinite(dv).sum()),
                "n_d_1d_within": int((np.abs(dv) <= TOLERANCE_PCT).sum()),
                "n_a_1d_within": int((np.abs(av) <= TOLERANCE_PCT).sum()),
            }
        )
    return pd.DataFrame(out)


def mu_view(table: pd.DataFrame) -> pd.DataFrame:
    """Selected mu_n of every selection choice beside the thesis's."""
    cols = [
        ("mu_n_resolution", "Table 4-7 grid (utopia)", "mu_n_grid"),
        ("mu_n_resolution", "fine grid (utopia)", "mu_n_fine"),
    ]
    for r in RULES:
        variants = table.loc[table["factor"] == "selection_rule", "variant"]
        v = next((x for x in variants if x.split(" ")[0] == r.name), r.name)
        cols.append(("selection_rule", v, f"mu_n_selected_{r.name}"))
    cols += [
        ("record_set", "record set classified", "mu_n_fine_classified"),
        ("statistic", "class median", "mu_n_fine_median"),
        ("mu0_source", "mu0 source calibrated", "mu_n_fine_mu0_calibrated"),
    ]
    view = _pivot(table, cols, "mu_n_selected")
    th = table[table["factor"] == "reference"][["class", "Tb_s", "mu_n_thesis"]]
    view = view.merge(th, on=["class", "Tb_s"], how="left")
    view.insert(2, "rows", ["choice" if c in CHOICE_CLASSES else "held out" for c in view["class"]])
    view.insert(3, "mu_n_thesis", view.pop("mu_n_thesis"))
    return view


def _describe(att: Attribution, what: str, bounds: dict, n_missing: int) -> str:
    """One clause on one gap, from its attribution and the ranges of the record bounds."""
    head = f"{what} {_pct(att.value)}"
    if att.status == "agrees":
        return f"{head}: within ±{TOLERANCE_PCT:g} %"
    if att.status == "explained":
        return f"{head}: closed by " + ", ".join(f"{LABELS[k]} ({_pct(g)})" for k, g in att.by)
    if att.status == "bounded":
        parts = []
        for k, _ in att.by:
            lo, hi = sorted(bounds[k])
            if k == "one_record":
                parts.append(
                    f"leaving one record out spans {_pct(lo)} to {_pct(hi)} (nearest: without RSN "
                    f"{bounds['one_record_rsn']}, {_pct(bounds['one_record_best'])})"
                )
            else:
                parts.append(
                    f"the {n_missing} missing records, each within the present records' range, could move it to "
                    f"{_pct(lo)} .. {_pct(hi)}"
                )
        return f"{head}: no measured choice closes it, the records could: " + "; ".join(parts)
    if att.status == "unexplained":
        best = f"; closest: {LABELS[att.best[0]]} ({_pct(att.best[1])})" if att.best else ""
        return f"{head}: unexplained{best}"
    return f"{head}: not computed"


def _describe_mu(att: Attribution, mu_thesis: float, on_grid: bool) -> str:
    head = f"mu_n ours {_mu(att.value)}, thesis {_mu(mu_thesis)}"
    if att.status == "agrees":
        return f"{head}: the same"
    grid = "" if on_grid else " (not on the Table 4-7 grid)"
    if att.status == "explained":
        return f"{head}{grid}: selected by " + ", ".join(LABELS[k] for k, _ in att.by)
    near = f"; nearest: {LABELS[att.best[0]]} ({_mu(att.best[1])})" if att.best else ""
    return f"{head}{grid}: no tested choice selects it{near}"


def _row_verdicts(rows: dict) -> list[str]:
    """One line per filled row of Table 4-10: what explains its d_1D, a_1D and mu_n gaps."""
    lines = []
    for key, r in rows.items():
        lines.append(
            f"- **{_row_name(key)}** ({r['n_records']}/{r['n_listed']} records): "
            + "; ".join(
                [
                    _describe(r["d"], "d_1D", r["bounds_d"], r["n_listed"] - r["n_records"]),
                    _describe(r["a"], "a_1D", r["bounds_a"], r["n_listed"] - r["n_records"]),
                    _describe_mu(r["mu"], r["mu_thesis"], r["mu_on_table_grid"]),
                ]
            )
            + "."
        )
    return lines


def _with_status(rows: dict, q: str, status: str) -> list:
    """The rows whose attribution of ``q`` (d, a or mu) has ``status``."""
    return [k for k, r in rows.items() if r[q].status == status]


def _factor_lines(rows: dict) -> list[str]:
    """Per measured choice, the rows where it closes a gap (or selects the thesis's mu_n)."""
    lines = []
    factors = list(ALTERNATIVES) + list(BOUNDS) + ["table_grid"] + [f"rule {r.name}" for r in RULES[1:]]
    for f in factors:
        parts = []
        for q, what in (("d", "d_1D"), ("a", "a_1D"), ("mu", "mu_n")):
            got = [k for k, r in rows.items() if any(x == f for x, _ in r[q].by)]
            if got:
                verb = "selects the thesis's mu_n" if q == "mu" else f"brings {what} within ±{TOLERANCE_PCT:g} %"
                kind = " (as a bound)" if q != "mu" and any(rows[k][q].status == "bounded" for k in got) else ""
                parts.append(f"{verb}{kind} in {', '.join(_row_name(k) for k in got)}")
        if parts:
            lines.append(f"- {LABELS[f]}: " + "; ".join(parts) + ".")
    return lines


def _rule_choice_line(sc: pd.DataFrame, chosen: str, n: int) -> str:
    """The selection rule chosen on the choice classes' rows against utopia, on those and the held-out rows."""
    c = sc[sc["rule"] == chosen].iloc[0]
    u = sc[sc["rule"] == "utopia"].iloc[0]
    held = (
        f"on the held-out rows it matches {int(c['n_held_out_matched'])}/{int(c['n_held_out_rows'])} "
        f"(utopia {int(u['n_held_out_matched'])}/{int(u['n_held_out_rows'])})"
        if int(c["n_held_out_rows"])
        else "this configuration has no held-out rows"
    )
    return (
        f"- Selection rule chosen on the {', '.join(CHOICE_CLASSES)} rows: {chosen} "
        f"({int(c['n_choice_matched'])}/{int(c['n_choice_rows'])} thesis mu_n matched, mean |ln mu| "
        f"{format_number(c['mu_n_log_distance_choice'], 'mu_n_log_distance', TABLE)}; utopia "
        f"{int(u['n_choice_matched'])}/{int(u['n_choice_rows'])}); {held}. Its picks differ from the "
        f"thesis's by a factor of {format_number(math.exp(c['mu_n_log_distance_choice']), 'ratio', TABLE)} "
        "on average (exp of the mean |ln mu|, choice rows): no coded rule reproduces most of the thesis's "
        "picks, which the thesis read off its figures."
        if (sc["n_choice_matched"] + sc["n_held_out_matched"]).max() < n / 2
        else f"{int(u['n_choice_matched'])}/{int(u['n_choice_rows'])}); {held}."
    )


def _open_gap_lines(rows: dict, un: dict) -> list[str]:
    """The gaps no measured factor closes, and those only the choice of records could (bounded)."""
    lines = []
    if any(un.values()):
        parts = [
            f"{what} in {', '.join(_row_name(k) for k in un[q])}"
            for q, what in (("d", "d_1D"), ("a", "a_1D"), ("mu", "mu_n"))
            if un[q]
        ]
        lines.append("- Unexplained by every factor measured here: " + "; ".join(parts) + ".")
    else:
        lines.append("- Every gap outside the tolerance is closed or bounded by one of the factors measured here.")
    bounded = {q: _with_status(rows, q, "bounded") for q in ("d", "a")}
    if any(bounded.values()):
        lines.append(
            "- Bounded only (no measured choice closes it, but the records could): "
            + "; ".join(
                f"{what} in {', '.join(_row_name(k) for k in bounded[q])}"
                for q, what in (("d", "d_1D"), ("a", "a_1D"))
                if bounded[q]
            )
            + ". These gaps are the size of one record's share of the class mean (or of the missing records'): "
            "the data cannot say more without the thesis's own per-record values."
        )
    return lines


def verdict(res: dict) -> list[str]:
    """Verdict lines: one per row, then the summary per factor and what stays unexplained."""
    rows = res["rows"]
    lines = _row_verdicts(rows)
    n = len(rows)
    lines.append("")
    agree_d, agree_a = _with_status(rows, "d", "agrees"), _with_status(rows, "a", "agrees")
    agree_mu = _with_status(rows, "mu", "agrees")
    lines.append(
        f"Reference configuration: d_1D within ±{TOLERANCE_PCT:g} % in {len(agree_d)}/{n} rows, a_1D in "
        f"{len(agree_a)}/{n}, our mu_n equal to the thesis's in {len(agree_mu)}/{n}."
    )
    lines.append(
        f"Each choice, in the rows where the reference's gap is outside ±{TOLERANCE_PCT:g} % or its mu_n is not the "
        "thesis's:"
    )
    lines += _factor_lines(rows)
    on_grid = [k for k, r in rows.items() if r["mu_on_table_grid"]]
    grid_hits = [k for k, r in rows.items() if np.isclose(r["mu_n_grid"], r["mu_thesis"], rtol=0, atol=1e-9)]
    lines.append(
        f"- mu_n resolution: the utopia rule picks the thesis's mu_n in {len(grid_hits)}/{n} rows on the Table 4-7 "
        f"grid (the thesis's mu_n lies on that grid in {len(on_grid)}/{n}) and in {len(agree_mu)}/{n} on the fine grid."
    )
    sc, chosen = res["scores"], res["chosen"]
    if chosen is not None:
        lines.append(_rule_choice_line(sc, chosen, n))
    un = {q: _with_status(rows, q, "unexplained") for q in ("d", "a", "mu")}
    lines += _open_gap_lines(rows, un)
    lines += ["", *overall(res, un)]
    return lines


def overall(res: dict, unexplained: dict) -> list[str]:
    """The closing paragraph: how many gaps each kind of explanation covers, and whether any choice helps overall."""
    rows = res["rows"]
    outside = [k for k, r in rows.items() if r["d"].status != "agrees" or r["a"].status != "agrees"]
    gaps = [(k, q) for k in outside for q in ("d", "a") if rows[k][q].status not in ("agrees", "not computed")]
    by_status = {s: sum(rows[k][q].status == s for k, q in gaps) for s in ("explained", "bounded", "unexplained")}
    summ = summary_view(res["table"]).set_index("choice")
    text = (
        f"In short: {len(outside)} of {len(rows)} rows have a d_1D or a_1D gap outside ±{TOLERANCE_PCT:g} % "
        f"({len(gaps)} gaps): {by_status['explained']} are closed by one measured choice, {by_status['bounded']} "
        f"are within what the records alone can do, {by_status['unexplained']} stay unexplained."
    )
    if "reference" in summ.index and len(summ) > 1:
        ref = summ.loc["reference"]
        better = [
            c
            for c in summ.index
            if c != "reference"
            and summ.loc[c, "d_1d_mean_abs_gap_pct"] <= ref["d_1d_mean_abs_gap_pct"]
            and summ.loc[c, "a_1d_mean_abs_gap_pct"] <= ref["a_1d_mean_abs_gap_pct"]
            and (
                summ.loc[c, "d_1d_mean_abs_gap_pct"] < ref["d_1d_mean_abs_gap_pct"]
                or summ.loc[c, "a_1d_mean_abs_gap_pct"] < ref["a_1d_mean_abs_gap_pct"]
            )
        ]
        mean_d = format_number(ref["d_1d_mean_abs_gap_pct"], "gap_pct", TABLE)
        mean_a = format_number(ref["a_1d_mean_abs_gap_pct"], "gap_pct", TABLE)
        if better:
            text += (
                f" Over all rows {', '.join(better)} lowers the mean |gaps| below the reference's "
                f"({mean_d} %, {mean_a} %)."
            )
        else:
            text += (
                " No measured choice lowers the mean |gaps| below the reference's "
                f"(d_1D {mean_d} %, a_1D {mean_a} %): "
                "each one closes some rows and opens others, so none is the thesis's setting everywhere; the "
                "per-row closures above are what each choice can account for, not a correction."
            )
    n_mu = sum(r["mu"].status != "agrees" for r in rows.values())
    text += (
        f" The selected mu_n differs from the thesis's in {n_mu} of {len(rows)} rows, "
        f"{len(unexplained['mu'])} of them with no tested resolution, rule, record set, statistic or mu0 source "
        "that selects the thesis's value."
    )
    return [text]


def table_4_10_gap_markdown(res: dict, c2_note: str) -> str:
    """The report ``reports/diagnosis/table_4-10_gap.md``."""
    table = res["table"]
    rules = "\n".join(f"- **{r.name}**: {r.statement}." for r in RULES)
    scores = res["scores"].drop(columns=["statement"])
    parts = [
        "# Table 4-10: why our optima and class means differ from the thesis's",
        "",
        "Reference configuration: record set thesis_tables (the present records of Tables 4-2..4-6), the "
        "thesis's mu0 points, 1D runs under C1, class mean, utopia rule on the fine mu_n grid "
        "(spectra.selection_mu_n), simplified model, unscaled records. Two gaps per filled row: our class-mean "
        "d_1D and a_1D at the thesis's own cell (its mu_n and Tb) against its printed values, and our selected "
        "mu_n against its mu_n. Each factor below changes one thing and the gap is measured again; nothing is "
        "tuned toward the thesis and no parameter is fitted per row.",
        "",
        f"A gap within ±{TOLERANCE_PCT:g} % counts as agreement (the thesis reads its Table 4-10 values off its "
        "figures and prints one or two significant digits). A measured choice *closes* a gap when it brings it "
        "within that tolerance; a bound (one record left out; missing records within the present records' "
        "range) *reaches* it when its range does; neither: *unexplained*.",
        "",
        "## Gap at the thesis's cell with each measured choice",
        "",
        "d_1D gap (%) at the thesis's mu_n and Tb: reference, record set classified, C2 alone, the worse of "
        "C1/C2 per record, the larger-PGV component per record, class median, mu0 from our T05 calibration.",
        "",
        markdown_table(response_view(table, "d"), table=TABLE),
        "a_1D gap (%), same columns.",
        "",
        markdown_table(response_view(table, "a"), table=TABLE),
        c2_note,
        "",
        "## Records: one record left out, missing records",
        "",
        "Range of the gap (%) when one present record is left out (lowest and highest class mean), and, where "
        "the thesis table lists records our catalogues lack, the range of the class mean if each missing record "
        "lay within the present records' range (a bound, not a record). records: averaged / listed.",
        "",
        markdown_table(records_view(res, table), table=TABLE),
        "## mu_n: resolution, selection rule, and the other choices",
        "",
        "Rules, each on the admissible cells (mu_n < d_1D/(2Rs) < 0.15), d*, a* = smallest admissible class-mean "
        f"d_1D, a_1D, parameters fixed before any score was computed (allowance {SLACK:g}):",
        "",
        rules,
        "",
        "Score, stated before computing it: the number of NF65, NF70 and NF75 rows whose selected mu_n is the "
        "thesis's (more is better), ties by the mean |ln(mu_selected/mu_thesis)| over those rows (a row with no "
        "pick counts as the full span of the fine grid), then by the order above. The SD and LD rows are held "
        "out: reported, not used.",
        "",
        markdown_table(scores, table=TABLE),
        "Selected mu_n per row (mu_n_grid: utopia on the Table 4-7 grid; mu_n_fine: utopia on the fine grid; "
        "mu_n_selected_*: each rule on the fine grid; the last three: utopia with the record set classified, "
        "the class median, mu0 calibrated):",
        "",
        markdown_table(mu_view(table), table=TABLE),
        "Every value above, with the class means behind the gaps, is in the long-form CSV "
        "`reports/tables/table_4-10_gap.csv`.",
        "",
        "## Verdict",
        "",
        "Mean |gap| (%) over the rows at the thesis's cell with each measured choice, and the rows within "
        f"±{TOLERANCE_PCT:g} %:",
        "",
        markdown_table(summary_view(table), table=TABLE),
        *verdict(res),
        "",
    ]
    return "\n".join(parts)
