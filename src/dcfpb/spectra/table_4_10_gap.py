"""Why our Table 4-10 differs from the thesis's: each input or choice, measured, per filled row.

Reference configuration: record set ``thesis_tables`` (the present records of Tables 4-2..4-6),
the thesis's mu0 points, C1 alone, class mean, the utopia rule on the fine mu_n grid
(``fine_selection``).  Two gaps per row: the class-mean d_1D (mm) and a_1D (g) at the thesis's own
cell (its mu_n and Tb) against its printed values, and our selected mu_n against its mu_n.  Each
factor changes one thing and the gaps are measured again:

1. record set: ``classified`` (every catalogue record our classifier puts in the class);
2. records: leaving one record out (the range of the leave-one-out means), and, where records of
   the thesis table are missing, the range the class mean could take if the missing records lay
   within the range of the present ones (a bound; no record is invented);
3. mu_n resolution: the utopia optimum on the Table 4-7 grid (``spectra.mu_n``) vs the fine grid;
4. selection rule: the rules of ``selection_rules``, one chosen on the NF rows by a score fixed
   before computing it (``choose_rule``), reported on the SD and LD rows as held out;
5. component: C2 alone, the worse of C1/C2 per record, the larger-PGV component (C2 runs at the
   thesis's cells only, ``components``);
6. statistic: the class median instead of the mean;
7. mu0 source: our T05 calibration instead of the thesis's points.

``attribute_gap`` and ``attribute_mu`` turn the numbers into the verdict; nothing is tuned toward
the thesis and no parameter is fitted per row.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import xarray as xr

from ..audit.provenance.attributes import required_attr
from .components import component_statistics
from .fine_selection import source_slice
from .grid import within_limits
from .selection_rules import RULES, rule
from .stats import class_spectra, leave_one_out_means, set_classes
from .tables import THESIS_TABLE_4_10, gap_pct

TABLE = "table_4-10_gap"
TOLERANCE_PCT = 15.0
"""A gap within +-15 % counts as agreement: the thesis reads its Table 4-10 values off its figures
("around 400 mm") and prints one or two significant digits."""
CHOICE_CLASSES = ("NF65", "NF70", "NF75")
"""Rows the selection rule is chosen on; every other row is held out."""
REFERENCE = ("thesis_tables", "thesis")
"""(record set, mu0 source) of the reference configuration."""

# labels of the measured alternatives and bounds of the response gap, in report order
ALTERNATIVES = {
    "classified": "record set classified",
    "C2": "C2 alone",
    "worse": "worse of C1/C2",
    "larger_pgv": "larger-PGV component",
    "median": "class median",
    "calibrated": "mu0 calibrated",
}
BOUNDS = {"one_record": "one record left out", "missing": "missing records"}


def closest_in_range(lo: float, hi: float, target: float) -> float:
    """The value in [lo, hi] closest to ``target``."""
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return math.nan
    lo, hi = min(lo, hi), max(lo, hi)
    return float(min(max(target, lo), hi))


def missing_record_range(values, n_missing: int) -> tuple[float, float]:
    """(lowest, highest) class mean with ``n_missing`` more records, each within [min, max] of ``values``."""
    v = np.asarray(values, dtype=float)
    if v.size == 0 or n_missing <= 0:
        m = float(np.mean(v)) if v.size else math.nan
        return m, m
    n = v.size
    return (n * v.mean() + n_missing * v.min()) / (n + n_missing), (n * v.mean() + n_missing * v.max()) / (
        n + n_missing
    )


# --------------------------------------------------------------------------- rows
@dataclass
class RowInputs:
    """Everything one Table 4-10 row's diagnosis reads.

    Per-record arrays are (record, mu_n) over the fine grid ``mu_n`` at this Tb; ``c2_d`` / ``c2_a``
    are the C2 1D peaks at the thesis's cell of the reference records (None: not run).
    """

    cls: str
    Tb_s: float
    mu_n_thesis: float
    d_thesis: float
    a_thesis: float
    mu_n: np.ndarray
    selectable: np.ndarray
    on_table_grid: np.ndarray
    Rs_mm: float
    d_rec: dict
    a_rec: dict
    rsns: np.ndarray
    n_listed: int
    pgv_c1: np.ndarray
    pgv_c2: np.ndarray
    c2_d: np.ndarray | None = None
    c2_a: np.ndarray | None = None
    vertical_ratio: float | None = None

    @property
    def cell(self) -> int | None:
        hit = np.flatnonzero(np.isclose(self.mu_n, self.mu_n_thesis, rtol=0, atol=1e-9))
        return int(hit[0]) if hit.size else None


def row_inputs(
    fine: xr.Dataset,
    cls: str,
    tb: float,
    selection_mu_n,
    table_mu_n,
    model: str = "simplified",
    c2: dict | None = None,
) -> RowInputs | None:
    """The inputs of row (cls, tb) from the fine selection grid (both mu0 sources); None if it has none.

    ``d_rec`` / ``a_rec`` keys: the reference (``ref``), record set ``classified``, mu0 ``calibrated``.
    c2: {(cls, tb): (d, a)} of ``components.one_component_runs`` at the thesis's cell.
    """
    th = THESIS_TABLE_4_10.get(cls, {}).get(int(tb)) if float(tb).is_integer() else None
    if th is None or float(tb) not in set(map(float, fine["Tb_s"].values)):
        return None
    mu = fine["mu_n"].values.astype(float)
    d_rec, a_rec = {}, {}
    rsns = np.array([], dtype=int)
    for key, record_set, source in (
        ("ref", *REFERENCE),
        ("classified", "classified", REFERENCE[1]),
        ("calibrated", REFERENCE[0], "calibrated"),
    ):
        if source not in fine["mu0_source"].values:
            continue
        s = source_slice(fine, source)
        members = set_classes(s, record_set) == cls
        if not members.any():
            continue
        c = s.sel(Tb_s=float(tb), model=model).isel(record=np.flatnonzero(members))
        d_rec[key] = c["d_mm"].sel(dims=1).transpose("record", "mu_n").values
        a_rec[key] = c["a_g"].sel(dims=1).transpose("record", "mu_n").values
        if key == "ref":
            rsns = c["record"].values.astype(int)
            pgv1 = c["pgv_c1_mm_s"].values if "pgv_c1_mm_s" in c.coords else np.full(rsns.size, np.nan)
            pgv2 = c["pgv_c2_mm_s"].values if "pgv_c2_mm_s" in c.coords else np.full(rsns.size, np.nan)
    if "ref" not in d_rec:
        return None
    cs = class_spectra(source_slice(fine, REFERENCE[1]), model, [cls], REFERENCE[0])
    runs = (c2 or {}).get((cls, float(tb)))
    return RowInputs(
        cls=cls,
        Tb_s=float(tb),
        mu_n_thesis=float(th[0]),
        d_thesis=float(th[1]),
        a_thesis=float(th[2]),
        mu_n=mu,
        selectable=np.isin(np.round(mu, 6), np.round(np.asarray(selection_mu_n, dtype=float), 6)),
        on_table_grid=np.isin(np.round(mu, 6), np.round(np.asarray(table_mu_n, dtype=float), 6)),
        Rs_mm=float(fine["Rs_mm"].sel(Tb_s=float(tb))),
        d_rec=d_rec,
        a_rec=a_rec,
        rsns=rsns,
        n_listed=int(cs["n_thesis_table"].sel(class_name=cls)),
        pgv_c1=np.asarray(pgv1, dtype=float),
        pgv_c2=np.asarray(pgv2, dtype=float),
        c2_d=None if runs is None else np.asarray(runs[0], dtype=float),
        c2_a=None if runs is None else np.asarray(runs[1], dtype=float),
        vertical_ratio=float(required_attr(fine, "vertical_ratio", "the upper Dd/(2 Rs) limit of section 4.3")),
    )


def select_mu(row: RowInputs, d_mean, a_mean, rule_name: str = "utopia", cells=None) -> float:
    """mu_n the rule picks from class-mean spectra over the row's selectable mu_n (or ``cells``); NaN: none."""
    pick_from = row.selectable if cells is None else cells
    ok = within_limits(d_mean, row.mu_n, row.Rs_mm, row.vertical_ratio) & pick_from
    k = rule(rule_name).pick(d_mean, a_mean, ok)
    return math.nan if k is None else float(row.mu_n[k])


def _mean(x):
    return np.mean(x, axis=0)


def _median(x):
    return np.median(x, axis=0)


def rule_picks(rows: list[RowInputs]) -> dict[str, dict[tuple[str, float], float]]:
    """{rule: {(class, Tb): mu_n picked}} of every rule on the reference class means."""
    return {
        r.name: {
            (row.cls, row.Tb_s): select_mu(row, _mean(row.d_rec["ref"]), _mean(row.a_rec["ref"]), r.name)
            for row in rows
        }
        for r in RULES
    }


def mu_distance(picked: float, thesis: float, miss: float) -> float:
    """|ln(picked / thesis)|; ``miss`` where the rule picks nothing."""
    return abs(math.log(picked / thesis)) if np.isfinite(picked) and picked > 0 else miss


def rule_scores(
    picks: dict, thesis: dict, miss: float, choice_classes=CHOICE_CLASSES
) -> tuple[pd.DataFrame, str | None]:
    """Score of every rule on the choice rows and on the held-out rows, and the chosen rule.

    Score (fixed before it is computed): the number of choice rows whose picked mu_n is the
    thesis's, more is better; ties by the mean |ln(mu_picked / mu_thesis)| over the choice rows,
    smaller is better; remaining ties by the order of ``selection_rules.RULES`` (the pipeline's rule
    first).  Only the choice rows enter the choice; the held-out columns are reported, not used.
    """
    out = []
    for name in (r.name for r in RULES):
        rec = {"rule": name, "statement": rule(name).statement}
        for part, inside in (("choice", True), ("held_out", False)):
            keys = [k for k in thesis if (k[0] in choice_classes) == inside]
            hits = [np.isclose(picks[name].get(k, math.nan), thesis[k], rtol=0, atol=1e-9) for k in keys]
            dist = [mu_distance(picks[name].get(k, math.nan), thesis[k], miss) for k in keys]
            rec[f"n_{part}_rows"] = len(keys)
            rec[f"n_{part}_matched"] = int(sum(hits))
            rec[f"mu_n_log_distance_{part}"] = float(np.mean(dist)) if dist else math.nan
        out.append(rec)
    df = pd.DataFrame(out)
    chosen = None
    if len(df) and df["n_choice_rows"].iloc[0] > 0:
        order = sorted(
            range(len(df)), key=lambda i: (-df["n_choice_matched"].iloc[i], df["mu_n_log_distance_choice"].iloc[i], i)
        )
        chosen = str(df["rule"].iloc[order[0]])
    df["chosen"] = df["rule"] == chosen
    return df, chosen


# --------------------------------------------------------------------------- attribution
@dataclass
class Attribution:
    """What explains one gap: ``status`` agrees / explained / bounded / unexplained, by which factor."""

    status: str
    value: float  # the reference gap (%) or, for mu_n, the reference's selected mu_n
    by: list = field(default_factory=list)  # [(factor, gap after, % in range or NaN)]
    best: tuple | None = None  # (factor, gap after) closest, when unexplained


def attribute_gap(ref_gap: float, alternatives: dict, bounds: dict, tol: float = TOLERANCE_PCT) -> Attribution:
    """Attribute a response gap (%): ``alternatives`` {factor: gap with it (%)}, ``bounds``
    {factor: (gap low, gap high) (%) of the range it allows}.

    agrees: |ref| <= tol; explained: measured alternatives that bring |gap| <= tol (closest first);
    bounded: else, bounds whose range reaches within tol (the gap is within what that factor can do);
    unexplained: else, with the alternative or bound that comes closest.
    """
    if not np.isfinite(ref_gap):
        return Attribution("not computed", ref_gap)
    if abs(ref_gap) <= tol:
        return Attribution("agrees", ref_gap)
    alt = sorted(((k, g) for k, g in alternatives.items() if np.isfinite(g)), key=lambda kg: abs(kg[1]))
    hit = [(k, g) for k, g in alt if abs(g) <= tol]
    if hit:
        return Attribution("explained", ref_gap, hit)
    reach = []
    for k, (lo, hi) in bounds.items():
        g = closest_in_range(lo, hi, 0.0)
        if np.isfinite(g):
            reach.append((k, g))
    reach.sort(key=lambda kg: abs(kg[1]))
    inside = [(k, g) for k, g in reach if abs(g) <= tol]
    if inside:
        return Attribution("bounded", ref_gap, inside)
    cands = sorted(alt + reach, key=lambda kg: abs(kg[1]))
    return Attribution("unexplained", ref_gap, [], cands[0] if cands else None)


def attribute_mu(mu_thesis: float, ref_mu: float, alternatives: dict) -> Attribution:
    """Which choices select the thesis's mu_n: ``alternatives`` {factor: mu_n it selects}.

    agrees: the reference selects it; explained: the factors that do; unexplained: none does
    (``best``: the factor whose pick is nearest in |ln mu|).
    """
    same = lambda m: np.isfinite(m) and np.isclose(m, mu_thesis, rtol=0, atol=1e-9)  # noqa: E731
    if same(ref_mu):
        return Attribution("agrees", ref_mu)
    hit = [(k, m) for k, m in alternatives.items() if same(m)]
    if hit:
        return Attribution("explained", ref_mu, hit)
    near = sorted(
        ((k, m) for k, m in alternatives.items() if np.isfinite(m) and m > 0),
        key=lambda km: abs(math.log(km[1] / mu_thesis)),
    )
    return Attribution("unexplained", ref_mu, [], near[0] if near else None)


# --------------------------------------------------------------------------- the diagnosis
def _gap_record(row: RowInputs, factor, variant, at, mu_sel, d, a, n, note="") -> dict:
    """One row of the long table: a factor's variant, its d_1D / a_1D and their gaps to Table 4-10."""
    return {
        "class": row.cls,
        "Tb_s": row.Tb_s,
        "mu_n_thesis": row.mu_n_thesis,
        "factor": factor,
        "variant": variant,
        "at": at,
        "n_records": n,
        "mu_n_selected": mu_sel,
        "d_1d_mm": d,
        "a_1d_g": a,
        "d_1d_mm_thesis": row.d_thesis,
        "a_1d_g_thesis": row.a_thesis,
        "d_1d_gap_pct": gap_pct(d, row.d_thesis),
        "a_1d_gap_pct": gap_pct(a, row.a_thesis),
        "note": note,
    }


def _at_mu(row: RowInputs, mu_sel, d_arr, a_arr) -> tuple[float, float]:
    """(d, a) of the spectra at the selected mu_n; NaN where nothing is selected."""
    hit = np.flatnonzero(np.isclose(row.mu_n, mu_sel, rtol=0, atol=1e-9)) if np.isfinite(mu_sel) else []
    return (float(d_arr[hit[0]]), float(a_arr[hit[0]])) if len(hit) else (math.nan, math.nan)


def _other_input_rows(row: RowInputs, k) -> tuple[list, dict, dict, dict]:
    """Factors 1 and 7 (record set classified, mu0 calibrated): (rows, d gaps, a gaps, mu_n selected)."""
    recs, alt_d, alt_a, alt_mu = [], {}, {}, {}
    for key, variant in (("classified", "record set classified"), ("calibrated", "mu0 source calibrated")):
        if key not in row.d_rec:
            continue
        dd, aa = _mean(row.d_rec[key]), _mean(row.a_rec[key])
        mu_k = select_mu(row, dd, aa)
        dk, ak = (float(dd[k]), float(aa[k])) if k is not None else (math.nan, math.nan)
        factor = "record_set" if key == "classified" else "mu0_source"
        recs.append(_gap_record(row, factor, variant, "thesis cell", mu_k, dk, ak, len(row.d_rec[key])))
        alt_d[key], alt_a[key], alt_mu[key] = gap_pct(dk, row.d_thesis), gap_pct(ak, row.a_thesis), mu_k
    return recs, alt_d, alt_a, alt_mu


def _record_bounds(row: RowInputs, k, ref_d, ref_a, n) -> tuple[dict, dict]:
    """Factor 2 as bounds of the d / a gaps: the leave-one-out range and the range with the missing records."""
    bounds_d, bounds_a = {}, {}
    if k is None:
        return bounds_d, bounds_a
    for arr, target, bnd in (
        (ref_d[:, k], row.d_thesis, bounds_d),
        (ref_a[:, k], row.a_thesis, bounds_a),
    ):
        loo = leave_one_out_means(arr)
        if np.isfinite(loo).any():
            i_lo, i_hi = int(np.nanargmin(loo)), int(np.nanargmax(loo))
            bnd["one_record"] = (gap_pct(loo[i_lo], target), gap_pct(loo[i_hi], target))
            best = int(np.nanargmin(np.abs(loo - target)))
            bnd["one_record_rsn"] = int(row.rsns[best])
            bnd["one_record_best"] = gap_pct(loo[best], target)
        lo, hi = missing_record_range(arr, row.n_listed - n)
        if row.n_listed > n:
            bnd["missing"] = (gap_pct(lo, target), gap_pct(hi, target))
    return bounds_d, bounds_a


def _record_rows(row: RowInputs, k, ref_d, ref_a, n) -> list[dict]:
    """Factor 2 as rows: the lowest / highest leave-one-out class means and the means with the missing records."""
    recs = []
    if k is None:
        return recs
    for variant, pick in (("lowest", np.nanargmin), ("highest", np.nanargmax)):
        ld, la = leave_one_out_means(ref_d[:, k]), leave_one_out_means(ref_a[:, k])
        if np.isfinite(ld).any():
            i, j = int(pick(ld)), int(pick(la))
            recs.append(
                _gap_record(
                    row,
                    "records",
                    f"one record left out, {variant} mean",
                    "thesis cell",
                    math.nan,
                    float(ld[i]),
                    float(la[j]),
                    n - 1,
                    f"d: RSN {row.rsns[i]} left out; a: RSN {row.rsns[j]} left out",
                )
            )
    if row.n_listed > n:
        (dlo, dhi), (alo, ahi) = (
            missing_record_range(ref_d[:, k], row.n_listed - n),
            missing_record_range(ref_a[:, k], row.n_listed - n),
        )
        note = f"{row.n_listed - n} of {row.n_listed} listed records missing, each within the present records' range"
        recs.append(
            _gap_record(
                row, "records", "missing records, lowest mean", "thesis cell", math.nan, dlo, alo, row.n_listed, note
            )
        )
        recs.append(
            _gap_record(
                row, "records", "missing records, highest mean", "thesis cell", math.nan, dhi, ahi, row.n_listed, note
            )
        )
    return recs


def _resolution_rows(row: RowInputs, dm, am, ref_mu, n) -> tuple[list, float]:
    """Factor 3: the utopia optimum on the Table 4-7 grid and on the fine grid; (rows, mu_n on the table grid)."""
    grid_mu = select_mu(row, dm, am, cells=row.on_table_grid)
    gd, ga = _at_mu(row, grid_mu, dm, am)
    fd, fa = _at_mu(row, ref_mu, dm, am)
    recs = [
        _gap_record(row, "mu_n_resolution", "Table 4-7 grid (utopia)", "selected cell", grid_mu, gd, ga, n),
        _gap_record(row, "mu_n_resolution", "fine grid (utopia)", "selected cell", ref_mu, fd, fa, n),
    ]
    return recs, grid_mu


def _rule_rows(row: RowInputs, dm, am, chosen, n) -> tuple[list, dict]:
    """Factor 4: the pick of every selection rule on the class means; (rows, {'rule <name>': mu_n} but utopia)."""
    role = "choice" if row.cls in CHOICE_CLASSES else "held out"
    recs, picks = [], {}
    for r in RULES:
        m = select_mu(row, dm, am, r.name)
        rd, ra = _at_mu(row, m, dm, am)
        variant = r.name + (" (chosen)" if r.name == chosen else "")
        recs.append(_gap_record(row, "selection_rule", variant, "selected cell", m, rd, ra, n, role))
        if r.name != "utopia":
            picks[f"rule {r.name}"] = m
    return recs, picks


def _component_rows(row: RowInputs, k, ref_d, ref_a, n) -> tuple[list, dict, dict]:
    """Factor 5: C2 alone, the worse of C1/C2 and the larger-PGV component at the thesis cell; (rows, d, a gaps)."""
    recs, alt_d, alt_a = [], {}, {}
    if k is None or row.c2_d is None:
        return recs, alt_d, alt_a
    stats = component_statistics(ref_d[:, k], ref_a[:, k], row.c2_d, row.c2_a, row.pgv_c1, row.pgv_c2)
    n_swap = int(np.sum(row.pgv_c2 > row.pgv_c1))
    for key in ("C2", "worse", "larger_pgv"):
        d_c, a_c = stats[key]
        note = f"C2 has the larger PGV in {n_swap} of {n} records" if key == "larger_pgv" else ""
        recs.append(_gap_record(row, "component", ALTERNATIVES[key], "thesis cell", math.nan, d_c, a_c, n, note))
        alt_d[key], alt_a[key] = gap_pct(d_c, row.d_thesis), gap_pct(a_c, row.a_thesis)
    return recs, alt_d, alt_a


def _median_row(row: RowInputs, k, ref_d, ref_a, n) -> tuple[dict, float, float, float]:
    """Factor 6: the class median instead of the mean; (row, d gap, a gap, mu_n selected)."""
    dmed, amed = _median(ref_d), _median(ref_a)
    med_mu = select_mu(row, dmed, amed)
    dk, ak = (float(dmed[k]), float(amed[k])) if k is not None else (math.nan, math.nan)
    rec = _gap_record(row, "statistic", "class median", "thesis cell", med_mu, dk, ak, n)
    return rec, gap_pct(dk, row.d_thesis), gap_pct(ak, row.a_thesis), med_mu


def diagnose_row(row: RowInputs, chosen: str | None) -> dict:
    """All measured gaps of one row: {'records': long rows, 'd': Attribution, 'a': Attribution, 'mu': Attribution}."""
    k = row.cell
    ref_d, ref_a = row.d_rec["ref"], row.a_rec["ref"]
    dm, am = _mean(ref_d), _mean(ref_a)
    n = ref_d.shape[0]
    ref_mu = select_mu(row, dm, am)
    d_cell = float(dm[k]) if k is not None else math.nan
    a_cell = float(am[k]) if k is not None else math.nan
    recs = [
        _gap_record(row, "reference", "thesis_tables, thesis mu0, C1, mean", "thesis cell", ref_mu, d_cell, a_cell, n)
    ]
    other, alt_d, alt_a, alt_mu = _other_input_rows(row, k)
    bounds_d, bounds_a = _record_bounds(row, k, ref_d, ref_a, n)
    resolution, grid_mu = _resolution_rows(row, dm, am, ref_mu, n)
    rules, rule_mu = _rule_rows(row, dm, am, chosen, n)
    components, comp_d, comp_a = _component_rows(row, k, ref_d, ref_a, n)
    median, alt_d_med, alt_a_med, med_mu = _median_row(row, k, ref_d, ref_a, n)
    # long rows in factor order 1/7, 2, 3, 4, 5, 6; the alternatives in the order the attribution breaks ties by
    recs += other + _record_rows(row, k, ref_d, ref_a, n) + resolution + rules + components + [median]
    alt_d.update(comp_d)
    alt_a.update(comp_a)
    alt_d["median"], alt_a["median"] = alt_d_med, alt_a_med
    alt_mu["table_grid"] = grid_mu
    alt_mu.update(rule_mu)
    alt_mu["median"] = med_mu
    if chosen is not None and chosen != "utopia":
        alt_mu = {f"rule {chosen}": alt_mu.pop(f"rule {chosen}"), **alt_mu}
    return {
        "records": recs,
        "d": attribute_gap(gap_pct(d_cell, row.d_thesis), alt_d, {b: bounds_d[b] for b in BOUNDS if b in bounds_d}),
        "a": attribute_gap(gap_pct(a_cell, row.a_thesis), alt_a, {b: bounds_a[b] for b in BOUNDS if b in bounds_a}),
        "mu": attribute_mu(row.mu_n_thesis, ref_mu, alt_mu),
        "bounds_d": bounds_d,
        "bounds_a": bounds_a,
        "n_records": n,
        "n_listed": row.n_listed,
        "mu_thesis": row.mu_n_thesis,
        "mu_n_grid": grid_mu,
        "mu_on_table_grid": bool(np.isclose(row.mu_n[row.on_table_grid], row.mu_n_thesis, rtol=0, atol=1e-9).any()),
    }


def diagnose(rows: list[RowInputs]) -> dict:
    """The whole diagnosis: rule scores, chosen rule, per-row results and the long table."""
    thesis = {(r.cls, r.Tb_s): r.mu_n_thesis for r in rows}
    picks = rule_picks(rows)
    sel = np.concatenate([r.mu_n[r.selectable] for r in rows]) if rows else np.array([1.0])
    miss = math.log(sel.max() / sel.min()) if sel.size and sel.min() > 0 else math.log(8.0)
    scores, chosen = rule_scores(picks, thesis, miss)
    per_row = {(r.cls, r.Tb_s): diagnose_row(r, chosen) for r in rows}
    table = pd.DataFrame([rec for res in per_row.values() for rec in res["records"]])
    return {"scores": scores, "chosen": chosen, "rows": per_row, "table": table, "miss_distance": miss}
