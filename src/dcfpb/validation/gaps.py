"""Thesis-vs-model comparison table of the validation stage (reports/tables/validation_gaps.csv).

One row per quantity: the thesis value (number, or a claim such as '>1' /
'~1' for statements of Figs 3-19/3-20/3-23 whose values are not printed),
the model value for each friction model (precise / simplified / constant),
the relative gap (model - thesis) / thesis, where the thesis value comes from
(experiment | analysis) and a note.  Model-independent quantities (protocol
travel, orbit C factors and velocities) carry the same value in all three
model columns.  Nothing is calibrated here: the model runs start from the
thesis parameters (mu0 = 0.075, mu_n = 0.043, Spec. L 0.013).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import xarray as xr

from ..audit.provenance.attributes import required_attr
from ..bearing.calibration import trend_line_intercept
from ..bearing.constants import T0_C
from ..bearing.friction import alpha, beta
from ..thesis.lab_tests import load_dependency_tests, load_specimens
from .runs import MODEL_KINDS, run_lab_test, select_run

COLUMNS = [
    "quantity",
    "specimen",
    "test_or_input",
    "thesis_value",
    "unit",
    "model_precise",
    "model_simplified",
    "model_constant",
    "gap_precise",
    "gap_simplified",
    "gap_constant",
    "source",
    "reference",
    "note",
]


def _num(text) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def _row(values, key, model_vals, specimen="", test="", note="", thesis=None, quantity=None, unit=None):
    ref = values[key]
    thesis_value = ref["value"] if thesis is None else thesis
    t = _num(thesis_value)
    row = {
        "quantity": quantity or ref["quantity"],
        "specimen": specimen or ref.get("specimen", ""),
        "test_or_input": test or ref.get("test", ""),
        "thesis_value": thesis_value,
        "unit": ref["unit"] if unit is None else unit,
        "source": ref["source"],
        "reference": f"section {ref['section']}; {ref['reference']}",
        "note": note,
    }
    for kind in MODEL_KINDS:
        v = model_vals.get(kind, math.nan)
        row[f"model_{kind}"] = v
        row[f"gap_{kind}"] = (v - t) / t if (math.isfinite(t) and t != 0 and math.isfinite(v)) else math.nan
    verdict = _claim_verdict(str(thesis_value), model_vals)
    if verdict:
        row["note"] = (note + "; " if note else "") + verdict
    return row


def _claim_verdict(claim: str, vals: dict) -> str:
    """For claims '>1' / '<1' on ratios: does the model agree?  Reported in the note."""
    if claim not in (">1", "<1"):
        return ""
    parts = []
    for kind, v in vals.items():
        if math.isfinite(v):
            ok = v > 1 if claim == ">1" else v < 1
            parts.append(f"{kind} {v:.3f} {'agrees' if ok else 'DISAGREES'}")
    return "claim " + claim + ": " + ", ".join(parts)


def _point(ds, name, **match):
    i = select_run(ds, **match)
    names = list(ds["point_name"].values)
    j = names.index(name)
    return {f: float(ds[f].values[i, j]) for f in ("point_mu", "point_T_C", "point_speed_mm_s", "point_time_s")}


def _per_model(ds, name, field, **match):
    out = {}
    for kind in MODEL_KINDS:
        try:
            out[kind] = _point(ds, name, model=kind, **match)[field]
        except ValueError:
            out[kind] = math.nan
    return out


def _mu_ef(ds, **match):
    out = {}
    for kind in MODEL_KINDS:
        try:
            e = _point(ds, "e", model=kind, **match)["point_mu"]
            f = _point(ds, "f", model=kind, **match)["point_mu"]
            out[kind] = 0.5 * (e + f)
        except ValueError:
            out[kind] = math.nan
    return out


def t0_reference_runs(cfg, data_dir=None, T0_c: float = T0_C, specimens=("phi200", "phi400")):
    """T02 / T05 dependency tests of ``specimens`` (Table 2-1 names) started at T0 = T0_c (the lead's check),
    as a small lab-runs Dataset."""
    from .runs import ragged_dataset
    from .stage import LAB_LONG_NAMES, LAB_POINT_FIELDS, LAB_UNITS, dt_of, friction_of

    tests = {t.test: t for t in load_dependency_tests(data_dir)}
    runs, hists = [], []
    dt = dt_of(cfg)
    grid = cfg["validation"]["grid_spacing_1d_mm"]
    sizes = load_specimens(data_dir)  # Table 2-1
    for spec_key, fr in (("M", friction_of(cfg, "M")), ("L", friction_of(cfg, "L"))):
        for name in specimens:
            phi = sizes[name].phi_mm
            for test in ("T02", "T05"):
                if spec_key == "L" and (test != "T05" or name != "phi400"):
                    continue
                for kind in MODEL_KINDS:
                    _, info = run_lab_test(
                        tests[test], name, phi, kind, fr, T0_c, dt, float(cfg["model"]["Rs_mm"]), grid
                    )
                    info["friction_spec"] = spec_key
                    runs.append(info)
                    hists.append({"time": np.zeros(0)})
    return ragged_dataset(runs, hists, dt, LAB_UNITS, LAB_POINT_FIELDS, LAB_LONG_NAMES)


def _ratio_means(ds: xr.Dataset, field: str, num: str, den: str, **match) -> tuple[float, str]:
    """Mean over inputs of field[num] / field[den] (runs matched by input), and 'min-max (n)' text."""
    key = "num" if "num" in ds else "abv"
    sel = np.ones(ds.sizes["run"], dtype=bool)
    for k, v in match.items():
        sel &= ds[k].values == v
    groups = {}
    extra = ["pgv_target_mm_s"] if "pgv_target_mm_s" in ds else []
    for i in np.flatnonzero(sel):
        g = (str(ds[key].values[i]),) + tuple(float(ds[e].values[i]) for e in extra)
        groups.setdefault(g, {})[str(ds["model"].values[i])] = float(ds[field].values[i])
    ratios = [g[num] / g[den] for g in groups.values() if num in g and den in g and g[den] != 0]
    if not ratios:
        return math.nan, "no runs"
    return float(np.mean(ratios)), f"mean of {len(ratios)} inputs, range {min(ratios):.3f}-{max(ratios):.3f}"


def implied_mu0(
    mu_n: float, specimens=("phi200", "phi300", "phi400"), T0_c: float = T0_C
) -> dict[str, dict[str, float]]:
    """{specimen: {model: mu0}} reproducing mu_n at T05 points e, f (section 2.4.4); constant: mu_n."""
    from .calibrate import calibrate

    sizes, out = load_specimens(), {}  # Table 2-1
    for name in specimens:
        phi = sizes[name].phi_mm
        out[name] = {k: calibrate(phi, mu_n=mu_n, model=k, T0_c=T0_c)["mu0"] for k in ("precise", "simplified")}
        out[name]["constant"] = mu_n
    return out


def _mu0_trend_rows(values: dict, lab: xr.Dataset, specs_run: list[str]) -> list[dict]:
    """mu0 recovered by the trend-line method of Fig 2-30 (phi300-T05 in the thesis), per specimen run."""
    rows = []
    for spec in specs_run:
        vals = {}
        for kind in MODEL_KINDS:
            try:
                i = select_run(lab, table="2-2", test="T05", specimen=spec, model=kind)
            except ValueError:
                continue
            vals[kind] = trend_line_intercept(lab["point_time_s"].values[i], lab["point_mu"].values[i])
        if vals:
            rows.append(
                _row(
                    values,
                    "mu0_spec_m",
                    vals,
                    specimen=spec,
                    test="dependency T05, points a-g",
                    quantity="mu0 recovered by the Fig 2-30 trend line (mu at points a-g vs t, value at t = 0) "
                    "from the model run started at mu0 = 0.075",
                    note="T0 from Table 2-2 (phi200 column); the model input mu0 is 0.075, the constant model "
                    "returns mu_n by definition",
                )
            )
    return rows


def _mu_n_spec_m_rows(values: dict, lab: xr.Dataset, ref20: xr.Dataset, specs_run: list[str]) -> list[dict]:
    """mu_n of Spec. M (section 2.4.4): mu(e, f) of T05 from mu0 = 0.075, at the Table 2-2 T0 and at 20 degC."""
    rows = []
    for spec in specs_run:
        vals = _mu_ef(lab, table="2-2", test="T05", specimen=spec)
        if any(math.isfinite(v) for v in vals.values()):
            rows.append(
                _row(
                    values,
                    "mu_n_spec_m",
                    vals,
                    specimen=spec,
                    test="dependency T05 (T0 Table 2-2)",
                    quantity="mu_n: mean model mu at T05 points e, f started from mu0 = 0.075",
                    note="T0 = 23.82 degC (Table 2-2 phi200 column, reused for phi300/phi400)",
                )
            )
    for spec in ("phi200", "phi400"):
        vals = _mu_ef(ref20, table="2-2", test="T05", specimen=spec, friction_spec="M")
        rows.append(
            _row(
                values,
                "mu_n_spec_m",
                vals,
                specimen=spec,
                test="dependency T05 (T0 = 20 degC)",
                quantity="mu_n: mean model mu at T05 points e, f started from mu0 = 0.075",
                note="T0 = 20 degC (the reference temperature of mu0; lead's check)",
            )
        )
    return rows


def _implied_mu0_rows(values: dict, implied: dict | None) -> list[dict]:
    """mu0 each model needs to reproduce mu_n = 0.043 at T05 (``implied_mu0``; shown, never applied)."""
    return [
        _row(
            values,
            "mu0_spec_m",
            mu0s,
            specimen=spec,
            test="dependency T05 (T0 = 20 degC)",
            quantity="mu0 the model needs for mu(e, f) = mu_n = 0.043 (dcfpb calibrate --mu-n 0.043)",
            note="not applied anywhere: shows how far the thesis pair mu0 = 0.075 / mu_n = 0.043 is "
            "from the model's own T05 relation; constant model: mu0 = mu_n by definition",
        )
        for spec, mu0s in (implied or {}).items()
    ]


def _mu_n_spec_l_row(values: dict, ref20: xr.Dataset) -> dict:
    """mu_n of Spec. L: mu(e, f) of T05 from mu0 = 0.013 (phi400 assumed, T0 = 20 degC)."""
    vals = _mu_ef(ref20, table="2-2", test="T05", specimen="phi400", friction_spec="L")
    return _row(
        values,
        "mu_n_spec_l",
        vals,
        specimen="Spec. L (phi400 assumed)",
        test="dependency T05 (T0 = 20 degC)",
        quantity="mu_n of Spec. L: mean model mu at T05 points e, f started from mu0 = 0.013",
        note="the thesis sets mu0 = mu_n = 0.013 although eqs 2-4..2-6 still apply to the model",
    )


def _velocity_factor_rows(values: dict, label: str, ds: xr.Dataset, match: dict) -> list[dict]:
    """phi200 T02 a / T05 d rows of eqs 2-13..2-17: T, beta(T), the mu ratio and the beta-eliminated alpha ratio."""
    try:
        ta = _per_model(ds, "a", "point_T_C", table="2-2", test="T02", specimen="phi200", **match)
        td = _per_model(ds, "d", "point_T_C", table="2-2", test="T05", specimen="phi200", **match)
        ma = _per_model(ds, "a", "point_mu", table="2-2", test="T02", specimen="phi200", **match)
        md = _per_model(ds, "d", "point_mu", table="2-2", test="T05", specimen="phi200", **match)
        va = _per_model(ds, "a", "point_speed_mm_s", table="2-2", test="T02", specimen="phi200", **match)
    except ValueError:
        return []
    t0_note = "T0 = 21.42 / 23.82 degC (Table 2-2)" if label.startswith("T0 Table") else "T0 = 20 degC"
    rows = [
        _row(values, "T_T02_a", ta, test=f"dependency T02 point a ({label})", note=t0_note),
        _row(values, "T_T05_d", td, test=f"dependency T05 point d ({label})", note=t0_note),
        _row(
            values,
            "beta_44",
            {k: float(beta(v)) for k, v in ta.items()},
            quantity="beta at the model temperature of T02 point a (eq 2-6)",
            test=f"T02 a ({label})",
        ),
        _row(
            values,
            "beta_103",
            {k: float(beta(v)) for k, v in td.items()},
            quantity="beta at the model temperature of T05 point d (eq 2-6)",
            test=f"T05 d ({label})",
        ),
    ]
    ratio = {k: ma[k] / md[k] for k in MODEL_KINDS}
    rows.append(_row(values, "ratio_mu50a_mu400d", ratio, test=f"T02 a / T05 d ({label})", note=t0_note))
    elim = {
        k: (ma[k] / float(beta(ta[k]))) / (md[k] / float(beta(td[k]))) if k != "constant" else math.nan
        for k in MODEL_KINDS
    }
    rows.append(
        _row(
            values,
            "alpha_50_eliminated",
            elim,
            test=f"T02 a / T05 d ({label})",
            note="model: mu/beta(T_model) ratio = alpha(v_a)/alpha(v_d) by construction of eq 2-7 "
            f"(alpha(v_a) = {float(alpha(va['simplified'])):.3f}); constant model not applicable",
        )
    )
    return rows


def _protocol_travel_row(protocol_23: pd.DataFrame) -> dict:
    """Accumulated displacement after the last ASCE test (Table 2-3), the same in every model column."""
    last = protocol_23.iloc[-1]
    v = float(last["accumulated_protocol_m"])
    return {
        "quantity": "accumulated displacement after the last ASCE test (protocol travel, sum |du|)",
        "specimen": "all",
        "test_or_input": f"ASCE T01-{last['test']}",
        "thesis_value": f"{float(last['accumulated_listed_m']):.2f}",
        "unit": "m",
        **{f"model_{k}": v for k in MODEL_KINDS},
        **{
            f"gap_{k}": (v - float(last["accumulated_listed_m"])) / float(last["accumulated_listed_m"])
            for k in MODEL_KINDS
        },
        "source": "experiment",
        "reference": "section 2.2.4; Table 2-3",
        "note": "pure sine protocols (4 A per cycle, no start-up path); the table adds ~2.3 A per test "
        "(column extra_travel_listed_per_amplitude of table_2-3); independent of the friction model",
    }


def _orbit_pgv_row(orbits: xr.Dataset, i: int, comp: str, num: str) -> dict:
    """Peak velocity of component ``comp`` of an artificial orbit (Tables 3-1/3-2) vs the generated one."""
    t = float(orbits[f"input_pgv_{comp}_mm_s"].values[i])
    m = float(orbits[f"input_pgv_{comp}_model_mm_s"].values[i])
    return {
        "quantity": f"peak velocity {comp.upper()} of the imposed orbit",
        "specimen": f"Spec. {orbits['input_spec'].values[i]}",
        "test_or_input": num,
        "thesis_value": f"{t:g}",
        "unit": "mm/s",
        **{f"model_{k}": m for k in MODEL_KINDS},
        **{f"gap_{k}": (m - t) / t for k in MODEL_KINDS},
        "source": "experiment",
        "reference": "section 3.2.2; Tables 3-1/3-2",
        "note": "orbit generator with linear start-up/ramp-down; independent of the friction model",
    }


def _orbit_input_rows(values: dict, orbits: xr.Dataset) -> list[dict]:
    """Per orbit of Tables 3-1/3-2: its C factor and, for artificial orbits, the peak velocities of C1, C2."""
    rows = []
    for i in range(orbits.sizes["orbit"]):
        num = str(orbits["input_num"].values[i])
        key = f"C_{num}"
        if key not in values:
            continue
        avail = int(orbits["input_available"].values[i]) == 1
        c = float(orbits["input_C_model"].values[i]) if avail else math.nan
        note = (
            ("independent of the friction model; " + str(orbits["input_startup"].values[i]))
            if avail
            else f"unavailable: {orbits['input_reason'].values[i]}"
        )
        rows.append(_row(values, key, {k: c for k in MODEL_KINDS}, note=note))
        if avail and str(orbits["input_kind"].values[i]) == "artificial":
            rows += [_orbit_pgv_row(orbits, i, comp, num) for comp in ("c1", "c2")]
    return rows


def _orbit_claim_rows(values: dict, orbits: xr.Dataset) -> list[dict]:
    """The Figs 3-19 / 3-20 claims (simplified or constant over precise: force, energy, temperature) per spec."""
    rows = []
    for spec in ("M", "L"):
        for claim, field, num in (
            ("claim_fig_3_19_force", "F_max_N", "simplified"),
            ("claim_fig_3_19_energy", "E_diss_J", "simplified"),
            ("claim_fig_3_19_force_constant", "F_max_N", "constant"),
            ("claim_fig_3_19_energy_constant", "E_diss_J", "constant"),
            ("claim_fig_3_20_temperature", "T_max_C", "simplified"),
        ):
            r, txt = _ratio_means(orbits, field, num, "precise", spec=spec)
            if math.isfinite(r):
                rows.append(
                    _row(
                        values,
                        claim,
                        {num: r},
                        specimen=f"Spec. {spec}",
                        test="available orbits of Table 3-" + ("1" if spec == "M" else "2"),
                        note=txt,
                    )
                )
    return rows


def _response_claim_rows(values: dict, response: xr.Dataset) -> list[dict]:
    """The Fig 3-23 claims (simplified or constant over precise: d_max, T_max) on the section 3.5.2 records."""
    rows = []
    missing = required_attr(response, "unavailable", "the records not found")
    for claim, field, num in (
        ("claim_fig_3_23_dmax", "d_max_mm", "simplified"),
        ("claim_fig_3_23_dmax_constant", "d_max_mm", "constant"),
        ("claim_fig_3_23_temperature", "T_max_C", "simplified"),
    ):
        r, txt = _ratio_means(response, field, num, "precise")
        rows.append(
            _row(
                values,
                claim,
                {num: r},
                note=f"{txt}; records x PGV-C1 of section 3.5.2 (unavailable: {missing})",
            )
        )
    return rows


def gap_table(
    values: dict,
    lab: xr.Dataset,
    ref20: xr.Dataset,
    orbits: xr.Dataset | None,
    response: xr.Dataset | None,
    protocol_23: pd.DataFrame | None = None,
    implied_mu0: dict | None = None,
) -> pd.DataFrame:
    """Every comparison row (see the module docstring); ``implied_mu0`` from ``implied_mu0()``.

    The phi200 rows T02 a / T05 d follow the thesis's argument of eqs 2-13..2-17: the ratio
    mu(50 mm/s, a) / mu(400 mm/s, d), the temperatures behind beta(44 degC) and beta(103 degC), and
    the beta-eliminated velocity factor.
    """
    specs_run = sorted(set(str(s) for s in lab["specimen"].values))
    rows = _mu0_trend_rows(values, lab, specs_run)
    rows += _mu_n_spec_m_rows(values, lab, ref20, specs_run)
    rows += _implied_mu0_rows(values, implied_mu0)
    rows.append(_mu_n_spec_l_row(values, ref20))
    # the lead's check: the same argument at the Table 2-2 T0 and at the reference 20 degC of mu0
    for label, ds, match in (("T0 Table 2-2", lab, {}), ("T0 = 20 degC", ref20, {"friction_spec": "M"})):
        rows += _velocity_factor_rows(values, label, ds, match)
    if protocol_23 is not None and len(protocol_23):
        rows.append(_protocol_travel_row(protocol_23))
    if orbits is not None and "input_num" in orbits:
        rows += _orbit_input_rows(values, orbits)
        rows += _orbit_claim_rows(values, orbits)
    if response is not None and response.sizes.get("run", 0):
        rows += _response_claim_rows(values, response)
    return pd.DataFrame(rows, columns=COLUMNS)
