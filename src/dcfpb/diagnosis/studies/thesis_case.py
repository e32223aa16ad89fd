"""The real case's observables: the thesis's experiment-derived values and the validation model's value of each.

The thesis publishes no test records, only scalar values derived from them
(``src/dcfpb/data/thesis/thesis_validation_values.csv``, source = experiment):

* mu_n = 0.043: mean mu at points e, f (third cycle) of T05, phi200 / phi300 / phi400 (section 2.4.4);
* 1.19 = mu(50 mm/s, point a of T02) / mu(400 mm/s, point d of T05), phi200 (eq 2-16);
* mu0 = 0.075: straight trend line of mu at the T05 zero points a..g, phi300, at t -> 0 (Fig 2-30);
* Spec. L: mu_n = mu0 = 0.013 (section 3.3.2; slider size not given, the validation config's phi).

The model observable of each is computed the same way on the validation
stage's model (``config['validation']``, ``config['model']``: mu0 of Spec. M / L,
T0 policy, Rs, dt) with the Table 2-2 protocols; the analysis value T(point d of T05) = 103 degC
is computed for context only.  ``thesis_case_fit`` fits the candidate effects to these values,
``thesis_case_report`` writes reports/diagnosis/thesis_case.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...bearing import kernels as K
from ...bearing.model import BearingModel
from ...bearing.protocols import zero_points
from ...testing_format.effects import Settings
from ...testing_format.laws import scaled_law
from .orbit_prefix import orbit_prefix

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
