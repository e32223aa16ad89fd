"""The real case: diagnose the gap between the validation stage's model and the thesis's experiment-derived values.

The thesis publishes no test records, only scalar values derived from them
(``src/dcfpb/data/thesis/thesis_validation_values.csv``, source = experiment):

* mu_n = 0.043: mean mu at points e, f (third cycle) of T05, phi200 / phi300 / phi400 (section 2.4.4);
* 1.19 = mu(50 mm/s, point a of T02) / mu(400 mm/s, point d of T05), phi200 (eq 2-16);
* mu0 = 0.075: straight trend line of mu at the T05 zero points a..g, phi300, at t -> 0 (Fig 2-30);
* Spec. L: mu_n = mu0 = 0.013 (section 3.3.2; slider size not given, the validation config's phi).

The model observable of each is computed the same way on the validation
stage's model (``config['validation']``, ``config['model']``: mu0 of Spec. M / L,
T0 policy, Rs, dt) with the Table 2-2 protocols.  Candidates are the
catalogue effects that act on these values (not: coupling (1D),
sensor_lag (no temperature record), pressure (all at 60 MPa),
static_friction (zero points lie 200 mm from any reversal); the platen
inertia vanishes at zero displacement, so rig_inertia_friction acts through
the machine friction F_m only; wear is referred to the start of T05, where
mu0 was read, so earlier tests of the velocity series are less worn).  Each is fitted with one parameter on one
calibration value (default mu_n of phi400) and checked on the others;
the analysis value T(point d of T05) = 103 degC is shown for context only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ...bearing import kernels as K
from ...bearing.model import BearingModel
from ...bearing.protocols import zero_points
from ...testing_format.effects import Settings
from ...testing_format.laws import scaled_law
from ..axes import PAIR_GAIN
from .orbit_prefix import orbit_prefix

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
OBSERVATIONS = ("mu_n_phi200", "mu_n_phi300", "mu_n_phi400", "ratio_eq_2_16", "mu0_trend_phi300", "mu_n_spec_l")


@dataclass(frozen=True)
class CaseConfig:
    """The validation stage's model parameters used for the real case (units in the names)."""

    mu0_m: float
    mu0_l: float
    phi_l_mm: float
    Rs_mm: float
    dt_s: float
    T0_policy: object
    model: str


def case_config(cfg: dict, model: str = "simplified") -> CaseConfig:
    v = cfg["validation"]
    return CaseConfig(
        mu0_m=float(v["spec_m"]["mu0"]),
        mu0_l=float(v["spec_l"]["mu0"]),
        phi_l_mm=float(v["spec_l"]["phi_mm"]),
        Rs_mm=float(cfg["model"]["Rs_mm"]),
        dt_s=float(cfg["model"]["dt_s"]),
        T0_policy=v["T0_policy"],
        model=model,
    )


def measured_values(data_dir=None) -> dict[str, float]:
    """The experiment-derived thesis values, read from thesis_validation_values.csv."""
    from ...thesis.lab_tests import load_thesis_values

    v = load_thesis_values(data_dir)
    mu_n = float(v["mu_n_spec_m"]["value"])
    return {
        "mu_n_phi200": mu_n,
        "mu_n_phi300": mu_n,
        "mu_n_phi400": mu_n,
        "ratio_eq_2_16": float(v["ratio_mu50a_mu400d"]["value"]),
        "mu0_trend_phi300": float(v["mu0_spec_m"]["value"]),
        "mu_n_spec_l": float(v["mu_n_spec_l"]["value"]),
        "T_T05_d_analysis": float(v["T_T05_d"]["value"]),
    }


class ThesisCase:
    """Model observables of the thesis values for given Settings (runs cached).

    A run is cached by the fields that change the simulation only (machine friction F_m
    acts on the measured force, not on the run), once per heat model, and keeps only mu, T
    at the protocol's zero points: the observables read nothing else.  A run stops at the
    last zero point an observable reads; it keeps the heat kernel (SOE table) of the whole
    protocol, so every step it computes is the same as in the whole run (the kernel is causal).
    """

    def __init__(self, cc: CaseConfig, data_dir=None):
        from ...bearing.protocols import lab_protocol, protocol_period_s
        from ...thesis.lab_tests import initial_temperature, load_dependency_tests, load_specimens

        self.cc = cc
        self.phi_mm = {name: sp.phi_mm for name, sp in load_specimens(data_dir).items()}  # Table 2-1
        tests = {t.test: t for t in load_dependency_tests(data_dir)}
        self.runs = {}
        self.memo: dict = {}
        self.n_runs = 0
        for name in ("T02", "T05"):
            t = tests[name]
            period = protocol_period_s(t)
            _, u = lab_protocol(t, cc.dt_s)
            if name == "T02":
                u = u[: int(round(0.6 * period / cc.dt_s)) + 1]  # point a = T/2: the rest cannot change it
            points = {
                p: int(round(ts / cc.dt_s))
                for p, ts in zero_points(period, t.cycles).items()
                if int(round(ts / cc.dt_s)) < u.size
            }
            self.runs[name] = {"u": u, "period": period, "cycles": t.cycles, "test": t, "points": points}
        self.T0 = {
            (name, phi): initial_temperature(self.runs[name]["test"], phi, cc.T0_policy)[0]
            for name in ("T02", "T05")
            for phi in ("phi200", "phi300", "phi400")
        }
        # Table 2-2's velocity series ran T01..T07 in order on one specimen: travel before each test (wear)
        self.travel_before_mm = {}
        acc = 0.0
        for t in load_dependency_tests(data_dir):
            if t.series != "velocity":
                continue
            self.travel_before_mm[t.test] = acc
            acc += 4.0 * t.amplitude_mm * t.cycles

    def _kind_run(self, kind: str, name: str, phi_mm: float, mu0: float, T0: float, s: Settings, upto: int):
        """(mu, T in degC) at the first ``upto`` zero points of one heat model's run, cached on what it depends on."""
        key = (kind, name, phi_mm, mu0, T0, s.T0_offset_c, s.pressure, s.velocity, s.temperature)
        key += (s.heat_partition, s.wear_per_m)
        hit = self.memo.get(key)
        if hit is not None and hit[0].size >= upto:
            return hit[0][:upto], hit[1][:upto]
        r = self.runs[name]
        m = BearingModel(
            phi_mm=phi_mm,
            Rs_mm=self.cc.Rs_mm,
            mu0=mu0,
            model=kind,
            pressure_mpa=r["test"].pressure_mpa,
            T0_c=T0 + s.T0_offset_c,
            law=scaled_law("thesis", s.pressure, max(s.velocity, 0.0), max(s.temperature, 0.0)),
            velocity_dep=s.velocity > 0,
            temperature_dep=s.temperature > 0,
            heat_partition=min(max(s.heat_partition, 0.0), 1.0),
            grid_extent_mm=250.0,
        )
        idx = np.array(list(r["points"].values())[:upto], dtype=np.int64)
        mf = None
        if s.wear_per_m != 0.0:
            # mu0 was read at t -> 0 of T05 (Fig 2-30): the wear factor is 1 there, < 1 on earlier tests
            start = self.travel_before_mm[name] - self.travel_before_mm["T05"]
            travel = start + np.concatenate([[0.0], np.cumsum(np.abs(np.diff(r["u"])))])
            mf = np.maximum(1.0 + s.wear_per_m * travel * 1e-3, 0.05)
        hist = orbit_prefix(r["u"], int(idx[-1]) + 1, self.cc.dt_s, m, mf)
        out = (hist[idx, K.H_MU], hist[idx, K.H_T])
        self.n_runs += 1
        self.memo[key] = out
        return out

    def _run(self, name: str, phi_mm: float, mu0: float, T0: float, s: Settings, upto: int):
        """(mu, T) at the first ``upto`` zero points: the heat models mixed by ``s.heat_resolution``."""
        out = None
        for k, w in ((self.cc.model, 1.0 - s.heat_resolution), ("precise", s.heat_resolution)):
            if w <= 0:
                continue
            mu, T = self._kind_run(k, name, phi_mm, mu0, T0, s, upto)
            out = (w * mu, w * T) if out is None else (out[0] + w * mu, out[1] + w * T)
        return out

    def point(self, name, phi_mm, spec_name, mu0, s: Settings, point: str, last: str | None = None):
        """(mu, T) at a named zero-displacement point; mu includes the machine friction F_m / N.

        ``last``: the latest point the caller reads from this run (default ``point``), so one run serves them.
        """
        r = self.runs[name]
        T0 = self.T0[(name, spec_name)] if spec_name in ("phi200", "phi300", "phi400") else self.T0[(name, "phi400")]
        order = list(r["points"])
        i = order.index(point)
        mu, T = self._run(name, phi_mm, mu0, T0, s, max(i, order.index(last or point)) + 1)
        n_kn = r["test"].pressure_mpa * math.pi * phi_mm**2 / 4.0 / 1e3
        return float(mu[i]) + s.machine_friction_kN / n_kn, float(T[i])

    def observables(self, s: Settings, names=None) -> dict[str, float]:
        """Model values of the thesis observations (and T at T05 point d, phi200, for context).

        ``names``: only these observations (a fit needs its targets only); default all.
        """
        from ...bearing.calibration import trend_line_intercept

        cc = self.cc
        want = set(OBSERVATIONS + ("T_T05_d_phi200",) if names is None else names)
        out = {}
        for spec in ("phi200", "phi300", "phi400"):
            if f"mu_n_{spec}" not in want:
                continue
            phi = self.phi_mm[spec]
            e = self.point("T05", phi, spec, cc.mu0_m, s, "e", "f")[0]
            f = self.point("T05", phi, spec, cc.mu0_m, s, "f")[0]
            out[f"mu_n_{spec}"] = 0.5 * (e + f)
        if want & {"ratio_eq_2_16", "T_T05_d_phi200"}:
            a = self.point("T02", self.phi_mm["phi200"], "phi200", cc.mu0_m, s, "a")[0]
            d, T_d = self.point("T05", self.phi_mm["phi200"], "phi200", cc.mu0_m, s, "d")
            out["ratio_eq_2_16"] = a / d
        if "mu0_trend_phi300" in want:
            r = self.runs["T05"]
            names_ = list(zero_points(r["period"], r["cycles"]))
            ts = [zero_points(r["period"], r["cycles"])[p] for p in names_]
            mus = [self.point("T05", self.phi_mm["phi300"], "phi300", cc.mu0_m, s, p, names_[-1])[0] for p in names_]
            out["mu0_trend_phi300"] = trend_line_intercept(ts, mus)
        if "mu_n_spec_l" in want:
            e = self.point("T05", cc.phi_l_mm, "specL", cc.mu0_l, s, "e", "f")[0]
            f = self.point("T05", cc.phi_l_mm, "specL", cc.mu0_l, s, "f")[0]
            out["mu_n_spec_l"] = 0.5 * (e + f)
        if "T_T05_d_phi200" in want:
            out["T_T05_d_phi200"] = T_d
        return out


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


def _adequacy_text(adq, obs_label) -> list[str]:
    lines = [
        "",
        "### Adequacy of the best effect (the check applied to measured histories, reduced to scalar values)",
        "",
        "The per-axis breakdown and the data-driven correction need test records, which the thesis does not "
        "publish. On its scalar values the adequacy check reads: a value still shows its gap when at least "
        f"{SURVIVE_FRACTION:.0%} of it survives the effect and the remainder is at least {SURVIVE_MIN:.0%} of "
        "the measured value.",
        "",
        "| check value | gap before | gap after | share left | survives |",
        "|---|---|---|---|---|",
    ]
    for r in adq["checks"]:
        lines.append(
            f"| {obs_label[r['value']]} | {r['gap_before']:+.1%} | {r['gap_after']:+.1%} | "
            f"{r['left']:.0%} | {'**yes**' if r['survives'] else ''} |"
        )
    surv = [r for r in adq["checks"] if r["survives"]]
    if surv:
        lines += [
            "",
            f"**`{adq['effect']}` is a partial explanation, not the cause**: the gap survives it on "
            + "; ".join(
                f"{obs_label[r['value']]} (the measured "
                f"{'ratio' if r['value'].startswith('ratio') else 'friction'} is about "
                f"{abs(1 / (1 + r['gap_after']) - 1):.0%} "
                f"{'above' if r['gap_after'] < 0 else 'below'} the model's)"
                for r in surv
            )
            + ". No catalogue effect explains the gap there (unexplained).",
        ]
    else:
        lines += ["", f"`{adq['effect']}` passes: no check value keeps its gap."]
    lines += [
        "",
        "The record-based rules of the adequacy check -- the data-driven correction fitted and scored on "
        "the force and the sensor-temperature channel (a friction multiplier scales the frictional heat), "
        "and a catalogue effect named only as a partial explanation when that correction closes >= "
        f"{PAIR_GAIN:.0%} more of the held-out gap than the effect -- need test records, so they do not act "
        "on these scalar values and do not change this verdict: it rests on the scalar rule above alone.",
    ]
    return lines


def _where_text(base_row, meas, obs_label) -> str:
    gap = {o: base_row[o] / meas[o] - 1 for o in OBSERVATIONS}
    order = sorted(OBSERVATIONS, key=lambda o: -abs(gap[o]))
    text = "Largest gaps first: " + "; ".join(f"{obs_label[o]} {gap[o]:+.1%}" for o in order) + "."
    hot_low = all(gap[o] < -0.05 for o in ("mu_n_phi200", "mu_n_phi300", "mu_n_phi400", "mu_n_spec_l"))
    if hot_low:
        text += " The model's mu is too low in the hot third cycle for every slider size and for Spec. L"
        if gap["mu0_trend_phi300"] < -0.05:
            text += (
                ", it falls faster than the measured mu already in the first cycle (its straight trend through "
                "points a-g meets t = 0 well below mu0)"
            )
        if gap["ratio_eq_2_16"] > 0.05:
            text += ", and the cool/hot ratio of eq 2-16 is too large"
        text += ": the model runs hotter, or reacts more to temperature, than the bearing."
    return text


def _verdict_text(best, others, checks, meas, obs_label) -> str:
    close = [obs_label[c] for c in checks if abs(best[c] / meas[c] - 1) <= 0.05]
    far = [f"{obs_label[c]} ({best[c] / meas[c] - 1:+.1%})" for c in checks if abs(best[c] / meas[c] - 1) > 0.05]
    tied = [
        o["effect"]
        for o in others
        if math.isfinite(o["check_error_mean"]) and o["check_error_mean"] <= best["check_error_mean"] + 0.02
    ]
    text = (
        f"Best single effect on the checks: **{best['effect']}** ({best['param']} = {best['value']:.4g}), check error "
        f"{best['check_error_mean']:.1%}: within 5 % on "
        + (", ".join(close) or "none")
        + "; still off on "
        + (", ".join(far) or "none")
        + "."
    )
    if tied:
        text += " Within 2 points of it: " + ", ".join(tied) + " - these scalar values cannot tell them apart."
    return text


def _baseline_gap_lines(model: str, m: dict, meas: dict, obs_label: dict) -> list[str]:
    """A model's heading and where its baseline misses the thesis values (Table 2-2 protocols, eq 2-16)."""
    lines = [
        f"## Model: {model} (mu0 Spec. M {m['mu0_m']}, Spec. L {m['mu0_l']}, T0 policy {m['T0_policy']})",
        "",
        "### Where the gap lies (baseline)",
        "",
        "| value | measured | model | gap |",
        "|---|---|---|---|",
    ]
    b = m["rows"][0]
    for o in OBSERVATIONS:
        lines.append(f"| {obs_label[o]} | {meas[o]:.4g} | {b[o]:.4g} | {b[o] / meas[o] - 1:+.1%} |")
    lines.append(
        f"| T at T05 point d, phi200 (thesis analysis, context only) | {meas['T_T05_d_analysis']:.4g} degC "
        f"| {b['T_T05_d_phi200']:.4g} degC | {b['T_T05_d_phi200'] / meas['T_T05_d_analysis'] - 1:+.1%} |"
    )
    lines += ["", _where_text(b, meas, obs_label)]
    return lines


def _single_effect_lines(m: dict, res: dict, meas: dict, obs_label: dict) -> list[str]:
    """The candidate effects ranked by check error, the best one's verdict and its adequacy check."""
    rows = m["rows"]
    lines = [
        "",
        "### Which effect closes it (calibrated on one value, checked on the others)",
        "",
        "| effect | parameter | fitted | "
        + " | ".join(obs_label[o] for o in OBSERVATIONS)
        + " | check error mean | max | shrink of check error |",
        "|---|---|---|" + "---|" * len(OBSERVATIONS) + "---|---|---|",
    ]
    # the baseline stays first; a candidate that cannot reach the calibration value ranks last
    ranked = [rows[0]] + sorted(
        rows[1:], key=lambda r: r["check_error_mean"] if math.isfinite(r["check_error_mean"]) else math.inf
    )
    best = ranked[1] if len(ranked) > 1 and math.isfinite(ranked[1]["check_error_mean"]) else None
    for r in ranked:
        if r["effect"] != "(baseline)" and not math.isfinite(r["value"]):
            lines.append(
                f"| {r['effect']} | {r['param']} | no value in range reproduces the calibration value |"
                + " - |" * (len(OBSERVATIONS) + 3)
            )
            continue
        vals = " | ".join(f"{r[o]:.4g}" for o in OBSERVATIONS)
        fitted = "-" if not math.isfinite(r["value"]) else f"{r['value']:.4g}"
        lines.append(
            f"| {r['effect']} | {r['param'] or '-'} | {fitted} | {vals} | {r['check_error_mean']:.1%} | "
            f"{r['check_error_max']:.1%} | {r['shrink_checks']:+.0%} |"
        )
    if best is not None:
        lines += ["", _verdict_text(best, ranked[2:], res["checks"], meas, obs_label)]
        if m.get("adequacy"):
            lines += _adequacy_text(m["adequacy"], obs_label)
    return lines


def _pair_lines(m: dict, obs_label: dict) -> list[str]:
    """The pairs of effects calibrated on two values, those that reach both ranked by check error."""
    ok = sorted(
        [p for p in m["pairs"] if p.get("check_error_mean") is not None and p["params"]],
        key=lambda p: p["check_error_mean"],
    )
    if not m["pair_targets"]:
        return [""]
    lines = [
        "",
        "### Two effects (calibrated on "
        + " and ".join(obs_label[t] for t in m["pair_targets"])
        + ", checked on "
        + ", ".join(obs_label[c] for c in m["pair_checks"])
        + ")",
        "",
        f"Baseline check error on these checks: {m['baseline_pair_check_error']:.1%}. "
        f"{len(m['pairs']) - len(ok)} of {len(m['pairs'])} pairs cannot reproduce both calibration values "
        "within their parameter ranges.",
        "",
        "| effects | fitted | " + " | ".join(obs_label[o] for o in OBSERVATIONS) + " | check error mean | max |",
        "|---|---|" + "---|" * len(OBSERVATIONS) + "---|---|",
    ]
    for p in ok:
        vals = " | ".join(f"{p[o]:.4g}" for o in OBSERVATIONS)
        lines.append(
            f"| {p['effects']} | {p['params']} | {vals} | {p['check_error_mean']:.1%} | {p['check_error_max']:.1%} |"
        )
    lines.append("")
    return lines


def thesis_case_markdown(res: dict) -> str:
    """reports/diagnosis/thesis_case.md."""
    meas = res["measured"]
    obs_label = {
        "mu_n_phi200": "mu_n phi200 (T05 e,f)",
        "mu_n_phi300": "mu_n phi300",
        "mu_n_phi400": "mu_n phi400",
        "ratio_eq_2_16": "ratio eq 2-16 (T02 a / T05 d, phi200)",
        "mu0_trend_phi300": "mu0 trend t->0 (T05, phi300)",
        "mu_n_spec_l": "mu_n Spec. L (mu0 0.013)",
    }
    lines = [
        "# Sim-to-real gap diagnosis: the thesis values (real case)",
        "",
        "The thesis publishes no test records, only values derived from them; this is a diagnosis of the "
        "validation stage's model against those values (no emulated data here). Measured values are from "
        "`src/dcfpb/data/thesis/thesis_validation_values.csv` (source: experiment); model values are computed on the "
        "Table 2-2 protocols with the validation config (T0 policy, Rs, dt). Each candidate effect gets one "
        f"parameter, calibrated on **{obs_label[res['calibrate_on']]}**, and is checked on the other values "
        "(check error = mean |model/measured - 1| over the checks). Nothing here is tuned toward a thesis number "
        "except the one calibration value per candidate, which is the point of the exercise.",
        "",
    ]
    for model, m in res["models"].items():
        lines += _baseline_gap_lines(model, m, meas, obs_label)
        lines += _single_effect_lines(m, res, meas, obs_label)
        lines += _pair_lines(m, obs_label)
    lines += ["Measured values: " + ", ".join(f"{obs_label[o]} = {meas[o]:g}" for o in OBSERVATIONS) + ".", ""]
    return "\n".join(lines)


def thesis_case_stage(cfg: dict, log=None):
    """Entry point of rule write_thesis_case: (result, Markdown, table) of the real case.

    The same as ``dcfpb.diagnosis.stage.thesis_case`` without importing the rest of the stage.
    """
    import pandas as pd

    from ...audit.config_schema import fill_defaults

    t = fill_defaults("diagnosis", cfg["diagnosis"])["thesis_case"]
    res = run_thesis_case(
        cfg,
        calibrate_on=t["calibrate_on"],
        models=tuple(t["models"]),
        log=log,
        pair_targets=tuple(t["pair_targets"]) if t["pairs"] else None,
    )
    rows = [{"model": model, **r} for model, m in res["models"].items() for r in m["rows"]]
    return res, thesis_case_markdown(res), pd.DataFrame(rows)
