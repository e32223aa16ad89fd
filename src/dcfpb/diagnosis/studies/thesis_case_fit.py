"""Which catalogue effect closes the real case's gap: each candidate (and each pair) fitted on thesis values.

Candidates are the catalogue effects that act on these values (not: coupling (1D), sensor_lag (no
temperature record), pressure (all at 60 MPa), static_friction (zero points lie 200 mm from any
reversal); the platen inertia vanishes at zero displacement, so rig_inertia_friction acts through
the machine friction F_m only; wear is referred to the start of T05, where mu0 was read, so earlier
tests of the velocity series are less worn).  Each is fitted with one parameter on one calibration
value (default mu_n of phi400) and checked on the others (``adequacy_scalar``: which check values
keep their gap).  The values and their model observables are ``thesis_case``'s.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ...testing_format.effects import Settings
from .thesis_case import OBSERVATIONS, ThesisCase, case_config, measured_values

CANDIDATES = (
    "heat_partition",
    "temperature",
    "heat_resolution",
    "initial_temperature",
    "velocity",
    "wear",
    "rig_inertia_friction",
)
FIT_FIELD = {
    "heat_partition": ("heat_partition", 0.02, 1.0),
    "temperature": ("temperature", 0.0, 2.0),
    "heat_resolution": ("heat_resolution", 0.0, 1.0),
    "initial_temperature": ("T0_offset_c", -60.0, 60.0),
    "velocity": ("velocity", 0.0, 1.8),
    "wear": ("wear_per_m", -0.1, 0.3),
    "rig_inertia_friction": ("machine_friction_kN", -200.0, 200.0),
}


def _fit(case: ThesisCase, base: Settings, effect: str, target: str, value: float):
    """The effect's parameter that makes the model's ``target`` observable equal ``value`` (None if out of range)."""
    field, lo, hi = FIT_FIELD[effect]

    def g(x):
        return case.observables(base.replace(**{field: x}), (target,))[target] - value

    xs = np.linspace(lo, hi, 13)
    gs = [g(x) for x in xs]
    for a, b, ga, gb in zip(xs[:-1], xs[1:], gs[:-1], gs[1:], strict=False):
        if ga == 0:
            return float(a)
        if ga * gb < 0:
            return float(brentq(g, a, b, xtol=1e-6 * (hi - lo)))
    k = int(np.argmin(np.abs(gs)))
    return None if abs(gs[k]) > 1e-3 * abs(value) else float(xs[k])


def _fit_pair(case: ThesisCase, base: Settings, effects, targets, meas, start=None):
    """Two effects' parameters reproducing two calibration values (bounded least squares).

    ``start``: the search's first point (e.g. the same pair's end point on a neighbouring model), else the
    base values (the range's middle for a base value on a bound).  Returns (the parameters or None when
    the search ends more than 2e-3 off a value, the search's end point).
    """
    from scipy.optimize import least_squares

    fields = [FIT_FIELD[e] for e in effects]
    lo = np.array([f[1] for f in fields])
    hi = np.array([f[2] for f in fields])

    def settings(x):
        return base.replace(**{f[0]: float(v) for f, v in zip(fields, x, strict=False)})

    def res(x):
        obs = case.observables(settings(x), targets)
        return [obs[t] / meas[t] - 1.0 for t in targets]

    off = np.array([getattr(base, f[0]) for f in fields])
    x0 = np.where((off > lo) & (off < hi), off, 0.5 * (lo + hi)) if start is None else np.asarray(start, dtype=float)
    x0 = np.clip(x0, lo + 1e-9, hi - 1e-9)
    sol = least_squares(res, x0, bounds=(lo, hi), x_scale=hi - lo, max_nfev=40, xtol=1e-6, ftol=1e-8)
    if np.max(np.abs(sol.fun)) > 2e-3:
        return None, sol.x
    return [float(v) for v in sol.x], sol.x


def _model_case(model: str, cfg: dict, calibrate_on: str, data_dir, log, pair_targets, meas, checks, starts=None):
    """The real case for one model kind (see ``run_thesis_case``) and the two-effect searches' end points.

    ``starts``: {pair of effects: first point of its search} (from another model), or None.
    """
    cc = case_config(cfg, model)
    case = ThesisCase(cc, data_dir)
    base = Settings(heat_resolution=1.0 if model == "precise" else 0.0)
    b = case.observables(base)
    rows = [{"effect": "(baseline)", "param": "", "value": math.nan, **b}]
    for eff in CANDIDATES:
        if model == "precise" and eff == "heat_resolution":
            continue
        x = _fit(case, base, eff, calibrate_on, meas[calibrate_on])
        field = FIT_FIELD[eff][0]
        row = {"effect": eff, "param": field, "value": math.nan if x is None else x}
        if x is not None:
            row.update(case.observables(base.replace(**{field: x})))
        if log is not None:
            log.info("thesis case %s: %s -> %s", model, eff, "no solution in range" if x is None else f"{x:.4g}")
        rows.append(row)
    for row in rows:
        errs = [abs(row.get(c, math.nan) / meas[c] - 1.0) for c in checks]
        row["check_error_mean"] = float(np.mean(errs)) if all(math.isfinite(e) for e in errs) else math.nan
        row["check_error_max"] = float(np.max(errs)) if all(math.isfinite(e) for e in errs) else math.nan
    base_err = rows[0]["check_error_mean"]
    for row in rows:
        row["shrink_checks"] = (
            1.0 - row["check_error_mean"] / base_err if math.isfinite(row["check_error_mean"]) else math.nan
        )
    fitted = [r for r in rows[1:] if math.isfinite(r["check_error_mean"])]
    best = min(fitted, key=lambda r: r["check_error_mean"]) if fitted else None
    adequacy = adequacy_scalar(rows[0], best, checks, meas) if best is not None else None
    pairs = []
    ends = {}
    pair_checks = [o for o in OBSERVATIONS if o not in (pair_targets or ())]
    names = [e for e in CANDIDATES if not (model == "precise" and e == "heat_resolution")] if pair_targets else []
    for a in range(len(names)):
        for b in range(a + 1, len(names)):
            eff = (names[a], names[b])
            x, ends[eff] = _fit_pair(case, base, eff, pair_targets, meas, (starts or {}).get(eff))
            row = {"effects": " + ".join(eff), "params": "", "values": None}
            if x is not None:
                s = base.replace(**{FIT_FIELD[e][0]: v for e, v in zip(eff, x, strict=False)})
                row.update(case.observables(s))
                row["params"] = ", ".join(f"{FIT_FIELD[e][0]} = {v:.4g}" for e, v in zip(eff, x, strict=False))
                errs = [abs(row[c] / meas[c] - 1.0) for c in pair_checks]
                row["check_error_mean"], row["check_error_max"] = float(np.mean(errs)), float(np.max(errs))
            if log is not None:
                log.info("thesis case %s: pair %s -> %s", model, row["effects"], row["params"] or "no solution")
            pairs.append(row)
    base_pair_err = float(np.mean([abs(rows[0][c] / meas[c] - 1.0) for c in pair_checks]))
    return ends, {
        "mu0_m": cc.mu0_m,
        "mu0_l": cc.mu0_l,
        "T0_policy": str(cc.T0_policy),
        "rows": rows,
        "pairs": pairs,
        "pair_targets": list(pair_targets or ()),
        "pair_checks": pair_checks,
        "adequacy": adequacy,
        "baseline_pair_check_error": base_pair_err,
    }


def run_thesis_case(
    cfg: dict,
    calibrate_on: str = "mu_n_phi400",
    models=("simplified", "precise"),
    data_dir=None,
    log=None,
    pair_targets=("mu_n_phi400", "ratio_eq_2_16"),
    workers: int = 1,
) -> dict:
    """Baseline gaps, per-candidate calibration on ``calibrate_on`` and the checks on the other values.

    With ``pair_targets`` (two observation names; None to skip) every pair of candidates is
    also calibrated on those two values and checked on the remaining ones.  The models run in
    the order given, each pair's search starting from its end point on the previous model (the
    models differ little, so the search is short; the solution is the same within its tolerance).
    ``workers`` has no effect (one process: the models depend on each other's end points).
    """
    meas = measured_values(data_dir)
    checks = [o for o in OBSERVATIONS if o != calibrate_on]
    out = {"measured": meas, "calibrate_on": calibrate_on, "checks": checks, "models": {}}
    starts = None
    for m in models:
        starts, out["models"][m] = _model_case(m, cfg, calibrate_on, data_dir, log, pair_targets, meas, checks, starts)
    return out


SURVIVE_FRACTION = 0.5  # a check value still shows its gap when at least half of it survives the effect
SURVIVE_MIN = 0.10  # ... and what survives is at least 10 % of the measured value (the bar of a second effect)


def adequacy_scalar(base_row, best_row, checks, meas) -> dict:
    """Adequacy check of the best effect on scalar values: which checks keep their gap (the histories' check reduced).

    Without test records the per-axis breakdown cannot run; each thesis value stands at one place on the axes
    (cycle, temperature, speed, slider size).  Its gap *survives* the effect when at least ``SURVIVE_FRACTION``
    of the baseline gap is left and the remainder is at least ``SURVIVE_MIN`` of the measured value.
    """
    rows = []
    for c in checks:
        g0 = base_row[c] / meas[c] - 1.0
        g1 = best_row[c] / meas[c] - 1.0
        left = g1 / g0 if g0 != 0 else math.nan
        rows.append(
            {
                "value": c,
                "gap_before": g0,
                "gap_after": g1,
                "left": left,
                "survives": bool(math.isfinite(left) and left >= SURVIVE_FRACTION and abs(g1) >= SURVIVE_MIN),
            }
        )
    return {"effect": best_row["effect"], "checks": rows, "survives": any(r["survives"] for r in rows)}
