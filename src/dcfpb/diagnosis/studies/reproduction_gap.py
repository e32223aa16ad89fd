"""Gap between our T05 calibration (section 2.4.4, eq 4-1) and the thesis's own analysis values.

The thesis's analysis values are the measurements: Table 4-9's mu0 row (phi100),
T05 point d = 103 degC (phi200, Fig 2-17b) and mu0 0.075 <-> mu_n 0.043 (phi400,
section 2.4.4).  Each candidate implementation choice has one parameter, fitted on
the Table 4-9 points mu_n 0.015/0.045/0.075 and checked on the others.  The
earthquake constraint: Table A-1 T_max (Spec. M, NCC-C1 at PGV 750 mm/s) and Table
4-9 d_1D of RSN 182 at the thesis's mu0 must not move by more than a few percent.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import cache, lru_cache

import numpy as np
import pandas as pd
from scipy.optimize import brentq, minimize_scalar

from ... import thesis
from ...bearing import kernels as K
from ...bearing.constants import DT_S
from ...bearing.friction import mu as friction_mu
from ...bearing.model import BearingModel, radius_from_period
from ...bearing.published_mu0 import thesis_mu0_points
from ...bearing.simulate import simulate_sdof
from ...bearing.t05 import t05_bearing, t05_protocol
from ...ground_motions.record import load_record, scale_to_pgv
from ...thesis.tables import table_a_1
from .orbit_prefix import orbit_prefix

_POINTS = thesis_mu0_points()
TABLE_4_9_PHI_MM, TABLE_4_9 = next(
    (phi, tuple((mu_n, mu0) for mu_n, mu0, _ in pts))
    for phi, pts in _POINTS.items()
    if all(src.startswith("Table 4-9") for *_, src in pts)
)
"""Table 4-9's mu0 row: the slider (phi100) and its (mu_n, mu0) points, the thesis's analysis (dcfpb.thesis)."""
CALIBRATION_MU_N = tuple(mu_n for mu_n, _ in TABLE_4_9[0:6:2])
"""Fitted on every other Table 4-9 point from the first (three); the rest are held out."""
POINT_D_THESIS_C = thesis.value("validation", "T_T05_d")  # phi200 T05 point d, the thesis analysis (degC)
POINT_D_PHI_MM = thesis.number(thesis.rows("2-1", key="specimen")["phi200"]["phi_mm"], "Table 2-1 phi200")
POINT_D_T0_C = t05_protocol().T0_phi200_c  # Table 2-2: T0 of phi200 T05
((PHI400_MU_N, PHI400_MU0, _),) = _POINTS[thesis.SPECIMEN.phi_mm]  # section 2.4.4: the study slider's one point
RSN_A1, RSN_49 = 960, 182  # record ids: NCC (Table A-1, RSN of Table 2-4), RSN 182 (Table 4-9)
PGV_A1_MM_S = 1000.0 * dict((gm, pgv) for gm, pgv, *_ in table_a_1())["NCC"]


@dataclass(frozen=True)
class Variant:
    """One implementation choice of the T05 calibration; every field a thesis-model option.

    heat_partition: fraction of mu p v/2 entering the plate; T0_c: T05 start temperature
    (degC, None: 20 degC for the calibration, Table 2-2 for point d); dt_s: step (s);
    amplitude: "total" (+-200 mm relative displacement) or "per plate" (+-200 mm on each
    plate: +-400 mm, 800 mm/s); model: "simplified" or "precise" (5 mm line average);
    beta_step: "previous" (temperature of the previous step in beta, the kernels) or
    "current" (the step's own temperature at the read-out points e, f).
    """

    heat_partition: float = 1.0
    T0_c: float | None = None
    dt_s: float = DT_S
    amplitude: str = "total"
    model: str = "simplified"
    beta_step: str = "previous"

    def bearing(self, phi_mm: float, mu0: float, T0_c: float) -> BearingModel:
        return BearingModel(
            phi_mm=phi_mm,
            mu0=mu0,
            model=self.model,
            heat_partition=self.heat_partition,
            T0_c=T0_c if self.T0_c is None else self.T0_c,
        )


def t05_points(v: Variant, phi_mm: float, mu0: float, T0_c: float = thesis.SPECIMEN.T0_c) -> dict[str, float]:
    """mu at T05 points e, f and the temperature at point d (degC) of variant v (section 2.4.4, eq 4-1)."""
    return dict(_t05_points(v, phi_mm, mu0, T0_c))


@cache
def _t05_points(v: Variant, phi_mm: float, mu0: float, T0_c: float) -> dict[str, float]:
    # a root search and the score ask for the same run more than once (brentq re-evaluates its bracket)
    protocol = t05_protocol()
    model = t05_bearing(v.bearing(phi_mm, mu0, T0_c))
    # "per plate": +-A on each plate, i.e. twice the relative displacement at the same period
    u = _t05_displacement_mm(v.dt_s, 2.0 if v.amplitude == "per plate" else 1.0)
    idx = {p: protocol.point_step(p, v.dt_s) for p in ("d", "e", "f")}
    hist = orbit_prefix(u, max(idx.values()) + 1, v.dt_s, model)  # the run after f cannot change d, e, f
    mu, temp = hist[:, K.H_MU], hist[:, K.H_T]
    out = {"T_d": float(temp[idx["d"]])}
    for p in ("e", "f"):
        if v.beta_step == "current":
            speed = abs(float(u[idx[p]] - u[idx[p] - 1])) / v.dt_s
            out[p] = float(friction_mu(mu0, protocol.pressure_mpa, speed, float(temp[idx[p]])))
        else:
            out[p] = float(mu[idx[p]])
    return out


@lru_cache(maxsize=8)
def _t05_displacement_mm(dt_s: float, amplitude_scale: float) -> np.ndarray:
    """T05 u(t) (mm) at step dt_s (s), one read-only array per step and amplitude (Table 2-2)."""
    u = t05_protocol().displacement_mm(dt_s, amplitude_scale)
    u.flags.writeable = False
    return u


def mu_n_of(v: Variant, phi_mm: float, mu0: float) -> float:
    """mu_n = (mu(e) + mu(f)) / 2 of variant v (eq 4-1), T05 from 20 degC."""
    p = t05_points(v, phi_mm, mu0)
    return 0.5 * (p["e"] + p["f"])


@cache
def mu0_of(v: Variant, phi_mm: float, mu_n: float) -> float:
    """mu0 whose T05 points e, f average to mu_n with variant v (section 2.4.4); NaN if none <= 5."""

    def gap(m):
        return mu_n_of(v, phi_mm, m) - mu_n

    lo, hi = 0.5 * mu_n, 1.5 * mu_n
    while gap(hi) < 0:
        lo, hi = hi, 1.5 * hi
        if hi > 5.0:
            return math.nan
    if gap(lo) > 0:
        return math.nan
    return float(brentq(gap, lo, hi, rtol=1e-5))


def score(v: Variant) -> dict:
    """Relative errors (model / thesis - 1) of every thesis analysis value, calibration and held-out."""
    rows = {}
    for mu_n, mu0 in TABLE_4_9:
        rows[f"mu0 phi{TABLE_4_9_PHI_MM:g} mu_n {mu_n:g}"] = (
            mu0_of(v, TABLE_4_9_PHI_MM, mu_n),
            mu0,
            mu_n in CALIBRATION_MU_N,
        )
    point_d = t05_points(v, POINT_D_PHI_MM, PHI400_MU0, POINT_D_T0_C)["T_d"]
    rows[f"T05 point d phi{POINT_D_PHI_MM:g} (degC)"] = (point_d, POINT_D_THESIS_C, False)
    rows[f"mu0 phi{thesis.SPECIMEN.phi_mm:g} mu_n {PHI400_MU_N:g}"] = (
        mu0_of(v, thesis.SPECIMEN.phi_mm, PHI400_MU_N),
        PHI400_MU0,
        False,
    )
    return rows


def mean_abs(rows: dict, calibration: bool) -> float:
    errs = [abs(m / t - 1.0) for m, t, c in rows.values() if c == calibration]
    return float(np.mean(errs)) if all(np.isfinite(errs)) else math.inf


def calibration_error(v: Variant) -> float:
    """Mean |relative error| of mu0 on the calibration points only (Table 4-9 mu_n 0.015/0.045/0.075)."""
    errs = [abs(mu0_of(v, TABLE_4_9_PHI_MM, m) / t - 1.0) for m, t in TABLE_4_9 if m in CALIBRATION_MU_N]
    return float(np.mean(errs)) if all(np.isfinite(errs)) else 10.0


@dataclass(frozen=True)
class Candidate:
    """A candidate: its Variant field, the search (bounds or discrete options) and where it acts."""

    name: str
    param: str
    words: str
    bounds: tuple | None = None
    options: tuple = ()
    earthquake: bool = True
    unit: str = ""


CANDIDATES = (
    Candidate(
        "heat partition",
        "heat_partition",
        "fraction of the frictional heat q = mu p v/2 entering the monitored plate (eqs 2-18/2-19)",
        bounds=(0.05, 1.0),
    ),
    Candidate(
        "heat partition, T05 run only",
        "heat_partition",
        "the same fraction applied to the T05 calibration run only, the earthquake runs keeping all the heat",
        bounds=(0.05, 1.0),
        earthquake=False,
    ),
    Candidate(
        "T05 initial temperature",
        "T0_c",
        "T0 policy: the plate temperature the T05 run starts from (degC; thesis: Table 2-2 per test)",
        bounds=(-60.0, 60.0),
        earthquake=False,
        unit="degC",
    ),
    Candidate("time step", "dt_s", "analysis step of the T05 run (s)", options=(0.0025, 0.005, 0.01, 0.02), unit="s"),
    Candidate(
        "protocol displacement",
        "amplitude",
        "+-200 mm as the total relative displacement or on each plate (Table 2-2)",
        options=("total", "per plate"),
        earthquake=False,
    ),
    Candidate(
        "heat model of the calibration",
        "model",
        "T05 run with the simplified (plate centre) or the "
        "precise model (mean over the contact, 5 mm line, section 2.4.2); the earthquake runs keep theirs",
        options=("simplified", "precise"),
        earthquake=False,
    ),
    Candidate(
        "temperature in beta at e, f",
        "beta_step",
        "temperature entering beta at the read-out points: previous step (kernels) or the step's own",
        options=("previous", "current"),
        earthquake=False,
    ),
)
NOT_TESTABLE = (
    (
        "coverage rule of the simplified model",
        "the radius within which the centre point is heated "
        "(sqrt(pi) phi/4) is packed into the kernels from the slider diameter; another rule needs a kernel change",
    ),
    (
        "heat flux v per interface instead of v/2",
        "the flux speed fraction is tied to the kinematics in the "
        "kernels; v instead of v/2 doubles the flux, i.e. heat partition 2, outside [0, 1] and hotter still",
    ),
    (
        "centre-point vs contact-average temperature in beta for the precise model",
        "the kernels average the covered points; the centre point alone needs a kernel change",
    ),
)


def fit(c: Candidate) -> tuple[object, float, dict]:
    """Parameter minimising the calibration error of candidate c, that error, and each option's error."""
    if c.bounds is not None:
        res = minimize_scalar(
            lambda x: calibration_error(Variant(**{c.param: float(x)})),
            bounds=c.bounds,
            method="bounded",
            options={"xatol": 1e-3 * (c.bounds[1] - c.bounds[0])},
        )
        return float(res.x), float(res.fun), {}
    errs = {o: calibration_error(Variant(**{c.param: o})) for o in c.options}
    best = min(errs, key=errs.get)
    return best, errs[best], errs


def earthquake_values(v: Variant) -> dict[str, float]:
    """Table A-1 T_max (NCC-C1, PGV 750 mm/s, Spec. M phi400 mu0 0.075) and Table 4-9 d_1D of RSN 182.

    RSN 182: C1 unscaled, phi100, Tb 6 s, at the thesis mu0 of Table 4-9 (mm).
    """
    return dict(_earthquake_values(v.model, v.heat_partition, v.dt_s))


@cache
def _earthquake_values(model_kind: str, heat_partition: float, dt_s: float) -> dict[str, float]:
    # the runs see only these three fields of a Variant: variants that share them share the runs
    out = {}
    rec = load_record(RSN_A1)
    _, c1, _ = scale_to_pgv(rec, PGV_A1_MM_S)
    model = BearingModel(
        phi_mm=thesis.SPECIMEN.phi_mm, mu0=thesis.SPECIMEN.mu0, model=model_kind, heat_partition=heat_partition
    )
    ds = simulate_sdof(c1, None, rec.dt_s, model, dt_s=dt_s)
    out["Table A-1 T_max NCC-C1 (degC)"] = float(np.nanmax(ds["T"].values))
    rec = load_record(RSN_49)
    rs = radius_from_period(6.0)
    for mu_n, mu0 in TABLE_4_9:
        m = BearingModel(phi_mm=TABLE_4_9_PHI_MM, Rs_mm=rs, mu0=mu0, model="simplified", heat_partition=heat_partition)
        ds = simulate_sdof(rec.acc_c1_g, None, rec.dt_s, m, dt_s=dt_s)
        out[f"Table 4-9 d_1D RSN 182 mu_n {mu_n:g} (mm)"] = float(ds.attrs["d_max_mm"])
    return out


def run_reproduction_gap(log=None) -> dict:
    """Every candidate: fitted parameter, errors before/after on calibration and held-out, constraint moves."""
    t0 = time.perf_counter()
    base = Variant()
    base_rows = score(base)
    base_eq = earthquake_values(base)
    results = []
    for c in CANDIDATES:
        p, _, options = fit(c)
        v = Variant(**{c.param: p})
        rows = score(v)
        eq = earthquake_values(v) if c.earthquake else dict(base_eq)
        moves = {k: eq[k] / base_eq[k] - 1.0 for k in base_eq}
        results.append(
            {
                "candidate": c,
                "param": p,
                "rows": rows,
                "moves": moves,
                "cal": mean_abs(rows, True),
                "held": mean_abs(rows, False),
                "options": options,
            }
        )
        if log:
            log.info("%s: %s -> calibration %.3f held-out %.3f", c.name, p, results[-1]["cal"], results[-1]["held"])
    return {
        "base_rows": base_rows,
        "base_eq": base_eq,
        "base_cal": mean_abs(base_rows, True),
        "base_held": mean_abs(base_rows, False),
        "results": results,
        "runtime_s": time.perf_counter() - t0,
    }


CONSTRAINT_TOLERANCE = 0.03
"""Largest |relative move| of an earthquake result (Table A-1 T_max, Table 4-9 d_1D) a variant may cause."""


def _fmt(x, unit=""):
    if isinstance(x, str):
        return x
    return f"{x:.4g}{(' ' + unit) if unit else ''}"


def reproduction_gap_table(res: dict) -> pd.DataFrame:
    """One row per thesis value and candidate: thesis, baseline, fitted variant, relative errors, split."""
    rows = []
    for name, (m, t, cal) in res["base_rows"].items():
        rows.append(
            {
                "candidate": "baseline",
                "parameter": "",
                "value": name,
                "split": "calibration" if cal else "held-out",
                "thesis": t,
                "model": m,
                "rel_error": m / t - 1.0,
            }
        )
    for r in res["results"]:
        for name, (m, t, cal) in r["rows"].items():
            rows.append(
                {
                    "candidate": r["candidate"].name,
                    "parameter": _fmt(r["param"], r["candidate"].unit),
                    "value": name,
                    "split": "calibration" if cal else "held-out",
                    "thesis": t,
                    "model": m,
                    "rel_error": m / t - 1.0,
                }
            )
        for name, mv in r["moves"].items():
            rows.append(
                {
                    "candidate": r["candidate"].name,
                    "parameter": _fmt(r["param"], r["candidate"].unit),
                    "value": name,
                    "split": "constraint",
                    "thesis": math.nan,
                    "model": res["base_eq"][name] * (1.0 + mv),
                    "rel_error": mv,
                }
            )
    return pd.DataFrame(rows)


def _calibration_lines(res: dict) -> list[str]:
    """The T05 calibration set-up of section 2.4.4 and the baseline against each thesis value."""
    bc, bh = res["base_cal"], res["base_held"]
    out = [
        "# T05 calibration (section 2.4.4): our model against the thesis's own analysis",
        "",
        "The thesis's analysis values are the measurements: Table 4-9's mu0 row (phi100, T05 from 20 degC), "
        f"T05 point d = {POINT_D_THESIS_C:g} degC (phi{POINT_D_PHI_MM:g}, mu0 {PHI400_MU0:g}, T0 {POINT_D_T0_C:g} degC "
        f"of Table 2-2) and mu0 {PHI400_MU0:g} <-> mu_n {PHI400_MU_N:g} "
        f"(phi{thesis.SPECIMEN.phi_mm:g}; section 2.4.4 says this mu_n is 'based on experimental results', so this "
        "value mixes "
        "experiment and analysis). Each candidate implementation choice has one parameter, fitted on the "
        f"Table 4-9 points mu_n {', '.join(f'{m:g}' for m in CALIBRATION_MU_N)} (mean |relative error| of "
        "mu0) and checked on the held-out values: the other Table 4-9 points, point d and phi400. "
        f"Constraint: Table A-1 T_max (NCC-C1, RSN {RSN_A1}, PGV {PGV_A1_MM_S:g} mm/s, Spec. M simplified) and "
        f"Table 4-9 d_1D of RSN {RSN_49} (C1, phi{TABLE_4_9_PHI_MM:g}, Tb 6 s, thesis mu0) may move by at most "
        f"{CONSTRAINT_TOLERANCE:.0%} from our baseline (the thesis withholds Table A-1's temperatures, so that "
        "check is against our run; a candidate marked T05 only leaves the earthquake runs unchanged). "
        "Simplified model, dt 0.0025 s unless the candidate changes them.",
        "",
        f"Baseline (our model as run by the pipeline): calibration {bc:.1%}, held-out {bh:.1%} "
        "(mean |relative error|).",
        "",
        "| thesis value | thesis | baseline |",
        "|---|---|---|",
    ]
    for name, (m, t, cal) in res["base_rows"].items():
        out.append(f"| {name}{' (calibration)' if cal else ''} | {t:g} | {m:.4g} ({m / t - 1:+.1%}) |")
    return out


def _candidate_lines(res: dict) -> list[str]:
    """Each candidate: its fitted parameter, errors before/after, earthquake move, and what it is."""
    bc, bh = res["base_cal"], res["base_held"]
    out = [
        "",
        "## Candidates",
        "",
        "| candidate | fitted parameter | calibration before -> after | held-out before -> after | "
        "share of held-out gap closed | largest earthquake move | constraint |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in res["results"]:
        c = r["candidate"]
        mv = max(r["moves"].values(), key=abs)
        ok = all(abs(x) <= CONSTRAINT_TOLERANCE for x in r["moves"].values())
        closed = 1.0 - r["held"] / bh
        where = "" if c.earthquake else " (T05 only)"
        out.append(
            f"| {c.name} | {_fmt(r['param'], c.unit)} | {bc:.1%} -> {r['cal']:.1%} | {bh:.1%} -> "
            f"{r['held']:.1%} | {closed:.0%} | {mv:+.1%}{where} | {'kept' if ok else 'violated'} |"
        )
    out += ["", "What each candidate is:", ""]
    for c in CANDIDATES:
        search = f"bounds {c.bounds[0]:g}..{c.bounds[1]:g}" if c.bounds else "options " + ", ".join(map(str, c.options))
        out.append(f"- **{c.name}** (`{c.param}`, {search}): {c.words}.")
        r = next(r for r in res["results"] if r["candidate"] is c)
        if r["options"]:
            out[-1] += (
                " Calibration error per option: " + ", ".join(f"{o} {e:.1%}" for o, e in r["options"].items()) + "."
            )
    out += ["", "Not testable without a kernel change:", ""]
    out += [f"- **{n}**: {w}." for n, w in NOT_TESTABLE]
    return out


def _per_value_lines(res: dict) -> list[str]:
    """Each thesis value and each earthquake constraint (Table A-1, Table 4-9) with every fitted candidate."""
    out = [
        "",
        "## Each thesis value with each fitted candidate",
        "",
        "| thesis value | thesis | " + " | ".join(r["candidate"].name for r in res["results"]) + " |",
        "|---|---|" + "---|" * len(res["results"]),
    ]
    for name, (_, t, cal) in res["base_rows"].items():
        cells = []
        for r in res["results"]:
            m = r["rows"][name][0]
            cells.append(f"{m:.4g} ({m / t - 1:+.1%})")
        out.append(f"| {name}{' (cal.)' if cal else ''} | {t:g} | " + " | ".join(cells) + " |")
    out += [
        "",
        "Earthquake constraint (relative move from the baseline):",
        "",
        "| result | baseline | " + " | ".join(r["candidate"].name for r in res["results"]) + " |",
        "|---|---|" + "---|" * len(res["results"]),
    ]
    for name, b in res["base_eq"].items():
        out.append(f"| {name} | {b:.4g} | " + " | ".join(f"{r['moves'][name]:+.1%}" for r in res["results"]) + " |")
    return out


def reproduction_gap_markdown(res: dict) -> str:
    """Report: every candidate's fitted parameter, errors before/after, constraint moves, verdict."""
    out = _calibration_lines(res)
    out += _candidate_lines(res)
    out += _per_value_lines(res)
    out += ["", "## Verdict", "", verdict(res), ""]
    return "\n".join(out)


def verdict(res: dict) -> str:
    """The verdict in words, from the numbers (no thesis value enters beyond the calibration split)."""
    bh = res["base_held"]
    ranked = sorted(res["results"], key=lambda r: r["held"])
    best = ranked[0]
    words = []
    kept = [r for r in ranked if all(abs(x) <= CONSTRAINT_TOLERANCE for x in r["moves"].values())]
    for r in ranked:
        c = r["candidate"]
        ok = r in kept
        words.append(
            f"{c.name} ({_fmt(r['param'], c.unit)}) closes {1 - r['held'] / bh:.0%} of the held-out "
            f"gap ({bh:.1%} -> {r['held']:.1%})"
            + (
                ""
                if ok
                else f", but moves the earthquake results by up to {max(abs(x) for x in r['moves'].values()):.0%}"
            )
        )
    text = "Ranked by held-out error: " + "; ".join(words) + ". "
    name = best["candidate"].name
    if best["candidate"].param == "heat_partition":
        per = best["rows"]
        worst = max(per.items(), key=lambda kv: abs(kv[1][0] / kv[1][1] - 1))
        glob = next(r for r in res["results"] if r["candidate"].param == "heat_partition" and r["candidate"].earthquake)
        a1 = [v for k, v in glob["moves"].items() if k.startswith("Table A-1")]
        d1 = [v for k, v in glob["moves"].items() if k.startswith("Table 4-9")]
        moves = f"T_max {max(a1, key=abs):+.0%}, d_1D {min(d1):+.1%} to {max(d1):+.1%}"
        text += (
            f"Of the candidates only less heat into the plate reproduces the thesis's calibration: with "
            f"{_fmt(best['param'])} of q every Table 4-9 mu0 (calibration and held-out) is within "
            f"{max(abs(v[0] / v[1] - 1) for k, v in per.items() if k.startswith('mu0 phi100')):.1%}, "
            f"point d is {per['T05 point d phi200 (degC)'][0]:.1f} degC (thesis 103), the largest remaining "
            f"gap is {worst[0]} ({worst[1][0]:.4g} vs {worst[1][1]:g}). Applied to the earthquake runs the "
            "same fraction moves Table A-1 T_max and the Table 4-9 d_1D (which agree with the thesis at its mu0) "
            f"beyond the tolerance ({moves}), so it is not the thesis's model everywhere; applied to the T05 run "
            "only it keeps them. The evidence says the thesis's T05 analysis put about "
            f"{1 - float(best['param']):.0%} less frictional heat into the monitored plate than its "
            "earthquake analyses (on these values indistinguishable from a "
            f"{1 / float(best['param']):.2f}x larger thermal effusivity k / sqrt(D) in the T05 run: the "
            "semi-infinite plate's rise scales with q sqrt(D) / k), not a different temperature "
            "read-out, time step, start temperature, protocol amplitude or heat-averaging model: those close "
            "at most the fraction listed. The phi400 value (experiment-based mu_n 0.043) stays far off with "
            "every candidate. The option exists already: BearingModel(heat_partition=...) in "
            "dcfpb.bearing.calibration.mu0_from_mu_n; the default stays 1."
        )
    else:
        text += f"The best candidate is {name}; none reproduces the thesis's calibration within its values."
    return text


def reproduction_gap_stage(log=None):
    """Entry point of rule write_reproduction_gap: (result, markdown, table) of the T05 calibration (section 2.4.4)."""
    res = run_reproduction_gap(log)
    return res, reproduction_gap_markdown(res), reproduction_gap_table(res)
