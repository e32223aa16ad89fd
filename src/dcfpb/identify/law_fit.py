"""A bearing's friction law from its own tests: mu0 and the factor coefficients of eq 2-7.

The model of a test is the library's simplified model (``dcfpb.bearing.simulate.orbit_history``,
eqs 2-1..2-7 with the plate-centre heating of section 2.4.3) run on the measured
displacement and vertical load.  The fitted numbers are ``mu0`` and named
coefficients of the chosen base law, ``pressure.c1``, ``velocity.c0``, ...
(``dcfpb.bearing.friction``: c0..c3 of each factor's form), optionally
``heat_partition``.  The objective is the sum over tests of the squared
normalised force residual (each test weighs equally): NRMSE = RMS|F_pred -
F_meas| / RMS|F_meas|; when ``heat_partition`` is free the sensor temperature
joins it (RMS residual over the measured excursion), since without it the heat
partition cannot be told from the temperature decay.

* held-out error: every test predicted by the law fitted on the others (leave one test out);
* uncertainty: jackknife standard error over those leave-one-out fits;
* identifiability: correlations of the local least-squares covariance (J^T J)^-1;
  a pair above ``CORRELATION_WARN`` is reported as not separable by these tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import least_squares

from ..bearing import kernels as K
from ..bearing.friction import Factor, FrictionLaw, get_law
from ..bearing.law_file import law_mapping
from ..bearing.model import BearingModel
from ..bearing.simulate import orbit_history
from ..testing_format.baseline import baseline_from_dict
from ..testing_format.measured import MeasuredTest
from ..testing_format.predict import TestCase
from ..testing_format.sensor import sensor_temperature_rise
from ..thesis import SPECIMEN

CORRELATION_WARN = 0.95
SEPARABLE_REL_SE = 0.10  # a correlated pair is "not separable" once either is known to worse than 10 %
# Coefficients fitted by default per factor form: the shape ones.  The others scale the factor and
# trade one for one with mu0 (e.g. c0 of beta = c0 exp(-c1 T)), so freeing them is left to the user.
SHAPE_COEFFS = {
    "unity": (),
    "power_plus_const": (1,),
    "one_minus_exp": (0, 1),
    "exp": (1,),
    "base_power_shift": (1,),
    "scaled_base_power": (2,),
}
COEFF_COUNT = {
    "unity": 0,
    "power_plus_const": 3,
    "one_minus_exp": 2,
    "exp": 2,
    "base_power_shift": 3,
    "scaled_base_power": 4,
}
PRESSURE_SPAN_MIN = 1.3  # highest / lowest test pressure below which the pressure factor is not fitted
# (lower, upper) bounds of each coefficient by form; mu0 and heat_partition below
BOUNDS = {
    "power_plus_const": ((0.0, 50.0), (-2.0, 1.0), (-5.0, 5.0), (-1.0, 1.0)),
    "one_minus_exp": ((0.0, 0.99), (1e-4, 1.0), (-1.0, 1.0), (-1.0, 1.0)),
    "exp": ((0.05, 20.0), (-0.02, 0.05), (-1.0, 1.0), (-1.0, 1.0)),
    "base_power_shift": ((0.05, 0.999), (1e-4, 1.0), (0.0, 200.0), (-1.0, 1.0)),
    "scaled_base_power": ((0.05, 20.0), (0.05, 0.999), (1e-4, 1.0), (0.0, 5.0)),
}
MU0_BOUNDS = (1e-3, 0.6)
HEAT_PARTITION_BOUNDS = (0.05, 1.0)
FACTOR_NAMES = ("pressure", "velocity", "temperature")


class FitInputError(ValueError):
    """The tests or the requested free parameters cannot give a fit (message says why)."""


@dataclass
class FitResult:
    """A fitted law with its held-out error, uncertainty and warnings (units in docstring of the module)."""

    law: FrictionLaw
    mu0: float
    heat_partition: float | None
    free: list[str]
    values: dict
    uncertainty: dict
    heldout_nrmse: float
    heldout_per_test: dict
    heldout_nrmse_base: float
    fit_nrmse: float
    correlations: dict
    warnings: list[str] = field(default_factory=list)
    tests: list[str] = field(default_factory=list)

    def summary(self) -> dict:
        """The JSON of ``dcfpb fit --json``."""
        return {
            "mu0": self.mu0,
            "law": {k: law_mapping(self.law)[k] for k in FACTOR_NAMES},
            "heat_partition": self.heat_partition,
            "free": self.free,
            "values": self.values,
            "heldout_nrmse": self.heldout_nrmse,
            "heldout_nrmse_per_test": self.heldout_per_test,
            "heldout_nrmse_base_law": self.heldout_nrmse_base,
            "fit_nrmse": self.fit_nrmse,
            "uncertainty": self.uncertainty,
            "correlations": self.correlations,
            "warnings": self.warnings,
            "tests": self.tests,
        }


def _coeff(name: str) -> tuple[str, int]:
    factor, _, c = name.partition(".")
    return factor, int(c[1:])


def law_with(base: FrictionLaw, values: dict, name: str) -> FrictionLaw:
    """``base`` with the coefficients named in ``values`` ("velocity.c0": 0.4, ...) replaced."""
    factors = {}
    for fname in FACTOR_NAMES:
        f = getattr(base, fname)
        c = list(f.coeffs)
        changed = False
        for key, v in values.items():
            if key.startswith(fname + "."):
                i = _coeff(key)[1]
                c += [0.0] * (i + 1 - len(c))
                c[i] = float(v)
                changed = True
        factors[fname] = Factor(f.form, tuple(c), f"{f.source}; fitted" if changed else f.source) if changed else f
    return FrictionLaw(name=name, notes=f"{base.name} law with coefficients fitted to tests", **factors)


def parameter_names(base: FrictionLaw, pressures_mpa) -> tuple[list[str], list[str]]:
    """(default free parameters, warnings): mu0 + the shape coefficients the tests can determine."""
    names, warns = ["mu0"], []
    span = max(pressures_mpa) / min(pressures_mpa)
    for fname in FACTOR_NAMES:
        form = getattr(base, fname).form
        if fname == "pressure" and span < PRESSURE_SPAN_MIN and SHAPE_COEFFS[form]:
            warns.append(
                f"pressure factor kept as in the {base.name} law: the tests span only "
                f"{min(pressures_mpa):.0f}-{max(pressures_mpa):.0f} MPa (ratio < {PRESSURE_SPAN_MIN})"
            )
            continue
        names += [f"{fname}.c{i}" for i in SHAPE_COEFFS[form]]
    return names, warns


def check_free(base: FrictionLaw, free: list[str]) -> None:
    """Refuse names that are no parameter of ``base`` (FitInputError naming the valid ones)."""
    valid = ["mu0", "heat_partition"] + [
        f"{f}.c{i}" for f in FACTOR_NAMES for i in range(COEFF_COUNT[getattr(base, f).form])
    ]
    bad = [n for n in free if n not in valid]
    if bad:
        raise FitInputError(
            f"--free {','.join(bad)}: not a parameter of the {base.name} law; expected names from {', '.join(valid)}"
        )
    if len(set(free)) != len(free):
        raise FitInputError(f"--free {','.join(free)}: a name is given twice")


class LawFit:
    """Prepared tests and the least-squares fit of named law parameters to them."""

    def __init__(
        self,
        tests: list[MeasuredTest],
        base: str | FrictionLaw = "thesis",
        mu0_start: float = SPECIMEN.mu0,
        phi_mm: float | None = None,
        Rs_mm: float | None = None,
        dt_max_s: float | None = None,
        max_samples: int = 1500,
    ):
        if len(tests) < 2:
            raise FitInputError(f"{len(tests)} test(s) given; the held-out check needs at least 2")
        self.base = get_law(base)
        given = {"mu0": mu0_start, "phi": phi_mm, "Rs": Rs_mm, "dt_max_s": dt_max_s}
        try:
            bl = baseline_from_dict({k: v for k, v in given.items() if v is not None}, "dcfpb fit")
        except ValueError as exc:
            raise FitInputError(str(exc)) from None
        self.cases = []
        for t in tests:
            try:
                self.cases.append(TestCase(t, bl, mu0_start, 0.0))
            except ValueError as exc:
                raise FitInputError(str(exc)) from None
        self.labels = [c.test.label() for c in self.cases]
        self.mu0_start = float(mu0_start)
        # residual samples per test (evenly spaced): the runs use every step, the objective needs fewer
        self.sample = [
            np.unique(np.linspace(0, c.test.n - 1, min(c.test.n, max_samples)).astype(int)) for c in self.cases
        ]

    @property
    def pressures_mpa(self) -> list[float]:
        return [c.pressure_mpa for c in self.cases]

    # ------------------------------------------------------------------ model of one test
    def _model(self, c: TestCase, law: FrictionLaw, mu0: float, hp: float) -> BearingModel:
        return BearingModel(
            phi_mm=c.phi_mm,
            Rs_mm=c.Rs_mm,
            mu0=mu0,
            model="simplified",
            pressure_mpa=c.pressure_mpa,
            T0_c=c.T0_c,
            law=law,
            heat_partition=hp,
            grid_extent_mm=c.extent_mm,
        )

    def predict(self, i: int, law: FrictionLaw, mu0: float, hp: float = 1.0):
        """(F kN (n, 2), sensor temperature degC or None) of test i."""
        c = self.cases[i]
        h = orbit_history(c.ux, c.uy if c.two_d else None, c.dt_m, self._model(c, law, mu0, hp), N_n=c.N_n)[0]
        F = h[c.idx][:, [K.H_FX, K.H_FY]] / 1e3
        T = None
        if c.T_meas is not None:
            q = h[:, K.H_Q] * c.centre_cover
            T = c.T0_c + sensor_temperature_rise(q, c.dt_m, 0.0, None)[c.idx]
        return F, T

    def nrmse(self, i: int, F) -> float:
        c = self.cases[i]
        return float(np.sqrt(np.mean(np.sum((F - c.F_meas) ** 2, axis=1))) / c.F_scale)

    # ------------------------------------------------------------------ parameters
    def bounds(self, free: list[str]):
        lo, hi = [], []
        for n in free:
            if n == "mu0":
                b = MU0_BOUNDS
            elif n == "heat_partition":
                b = HEAT_PARTITION_BOUNDS
            else:
                fname, i = _coeff(n)
                b = BOUNDS[getattr(self.base, fname).form][i]
            lo.append(b[0])
            hi.append(b[1])
        return np.array(lo), np.array(hi)

    def start(self, free: list[str]) -> np.ndarray:
        out = []
        for n in free:
            if n == "mu0":
                out.append(self.mu0_start)
            elif n == "heat_partition":
                out.append(1.0)
            else:
                fname, i = _coeff(n)
                c = list(getattr(self.base, fname).coeffs) + [0.0] * 4
                out.append(c[i])
        return np.array(out, dtype=float)

    def unpack(self, free: list[str], x) -> tuple[FrictionLaw, float, float]:
        vals = dict(zip(free, (float(v) for v in x), strict=False))
        mu0 = vals.pop("mu0", self.mu0_start)
        hp = vals.pop("heat_partition", 1.0)
        return law_with(self.base, vals, "fitted"), mu0, hp

    def residuals(self, free: list[str], x, idx) -> np.ndarray:
        law, mu0, hp = self.unpack(free, x)
        use_t = "heat_partition" in free
        parts = []
        for i in idx:
            c, s = self.cases[i], self.sample[i]
            F, T = self.predict(i, law, mu0, hp)
            w = 1.0 / math.sqrt(s.size)
            parts.append(((F[s] - c.F_meas[s]) / c.F_scale * w).ravel())
            if use_t and T is not None:
                parts.append((T[s] - c.T_meas[s]) / c.T_scale * w)
        return np.concatenate(parts)

    def fit(self, free: list[str], idx, x0=None):
        """Least-squares fit of ``free`` on tests ``idx``: (x, Jacobian at x, cost)."""
        lo, hi = self.bounds(free)
        x0 = np.clip(
            self.start(free) if x0 is None else np.asarray(x0, float), lo + 1e-9 * (hi - lo), hi - 1e-9 * (hi - lo)
        )
        scale = np.maximum(np.abs(x0), 1e-3 * (hi - lo))
        res = least_squares(
            lambda z: self.residuals(free, z * scale, idx),
            x0 / scale,
            bounds=(lo / scale, hi / scale),
            method="trf",
            diff_step=1e-4,
            xtol=1e-6,
            ftol=1e-7,
            max_nfev=40 * (len(free) + 1),
        )
        return res.x * scale, res.jac / scale[None, :], float(res.cost)


def _local_covariance(jac: np.ndarray, cost: float) -> tuple[np.ndarray, dict]:
    """(standard errors, correlations) of the least-squares covariance s^2 (J^T J)^-1 at the optimum.

    The residuals are serially correlated, so these SEs are too small to quote; they serve to find
    directions the tests do not determine (a near-singular J^T J gives a huge SE and |r| near 1).
    """
    m, p = jac.shape
    s2 = 2.0 * cost / max(m - p, 1)
    norm = np.maximum(np.linalg.norm(jac, axis=0), 1e-300)
    # no singular value is cut: a direction the tests do not determine must show as a huge SE
    _, sv, vt = np.linalg.svd(jac / norm, full_matrices=False)
    cov = (vt.T / np.maximum(sv, 1e-150) ** 2) @ vt * s2 / np.outer(norm, norm)
    d = np.sqrt(np.clip(np.diag(cov), 1e-300, None))
    return d, cov / np.outer(d, d)


def _correlations(corr, free: list[str]) -> dict:
    out = {}
    for a in range(len(free)):
        for b in range(a + 1, len(free)):
            out[f"{free[a]}~{free[b]}"] = float(np.clip(corr[a, b], -1.0, 1.0))
    return out


def _held_out_fits(lf: LawFit, free: list[str], x, mu0: float, log=None):
    """(leave-one-out parameters, held-out NRMSE per test, held-out NRMSE of the base law with mu0 alone)."""
    everything = list(range(len(lf.cases)))
    loo_x, held, held_base = [], {}, []
    for k in everything:
        cal = [i for i in everything if i != k]
        xk, _, _ = lf.fit(free, cal, x0=x)
        loo_x.append(xk)
        lk, m0k, hpk = lf.unpack(free, xk)
        held[lf.labels[k]] = lf.nrmse(k, lf.predict(k, lk, m0k, hpk)[0])
        # the base law with mu0 alone fitted on the same tests: what the coefficients add
        xb, _, _ = lf.fit(["mu0"], cal, x0=[mu0])
        held_base.append(lf.nrmse(k, lf.predict(k, lf.base, float(xb[0]), 1.0)[0]))
        if log:
            log.info("held out %s: NRMSE %.4f (base law %.4f)", lf.labels[k], held[lf.labels[k]], held_base[-1])
    return loo_x, held, held_base


def _parameter_uncertainty(free: list[str], x, se, se_local, lo, hi, warns: list[str]) -> dict:
    """Each parameter's value and standard errors; a warning appended for one on its bound or barely determined."""
    uncertainty = {}
    for j, p in enumerate(free):
        uncertainty[p] = {
            "value": float(x[j]),
            "se": float(se[j]),
            "method": "jackknife over tests (leave one out)",
            # optimistic for well-determined parameters (serially correlated residuals), but the one that
            # shows a direction no test determines (the jackknife fits never leave their start there)
            "se_local": float(se_local[j]),
        }
        if min(x[j] - lo[j], hi[j] - x[j]) <= 1e-6 * (hi[j] - lo[j]):
            warns.append(
                f"{p} = {x[j]:.6g} sits on its bound [{lo[j]:g}, {hi[j]:g}]: the tests push it outside "
                "the range this law form allows"
            )
        if abs(x[j]) > 0 and se[j] > 0.5 * abs(x[j]):
            warns.append(f"{p} = {x[j]:.4g} +- {se[j]:.2g}: the tests barely determine it (SE > 50 %)")
    return uncertainty


def _identifiability_warnings(free: list[str], x, se, se_local, corr: dict) -> list[str]:
    """A warning per pair correlated above ``CORRELATION_WARN``: not separable, or to be quoted together."""
    warns = []
    # relative uncertainty of each parameter: the larger of the jackknife and the local SE (the jackknife
    # cannot see a direction no test determines: every leave-one-out fit stays where it started)
    rel = {p: (max(se[j], se_local[j]) / abs(x[j]) if x[j] else math.inf) for j, p in enumerate(free)}
    for pair, r in corr.items():
        if abs(r) >= CORRELATION_WARN:
            a, b = pair.split("~")
            if max(rel[a], rel[b]) > SEPARABLE_REL_SE:
                warns.append(
                    f"{a} and {b} cannot be separated by these tests (correlation {r:+.3f}): only a "
                    "combination of them is determined; add tests that vary them apart, or fix one"
                )
            else:
                warns.append(
                    f"{a} and {b} are strongly correlated (correlation {r:+.3f}): their errors trade off, "
                    f"quote them together (each is still determined to +-{100 * max(rel[a], rel[b]):.1f} %)"
                )
    return warns


def fit_law(
    tests: list[MeasuredTest],
    base: str | FrictionLaw = "thesis",
    free: list[str] | None = None,
    mu0_start: float = SPECIMEN.mu0,
    phi_mm: float | None = None,
    Rs_mm: float | None = None,
    name: str = "fitted",
    log=None,
) -> FitResult:
    """Fit ``free`` (default: ``parameter_names``) to all tests; leave-one-test-out error and jackknife SE."""
    lf = LawFit(tests, base, mu0_start=mu0_start, phi_mm=phi_mm, Rs_mm=Rs_mm)
    warns: list[str] = []
    if free is None:
        free, warns = parameter_names(lf.base, lf.pressures_mpa)
    check_free(lf.base, free)
    if "heat_partition" in free and all(c.T_meas is None for c in lf.cases):
        raise FitInputError(
            "heat_partition: no test has a sensor temperature (T_sensor), so the heat partition "
            "cannot be told from the temperature factor; fit without it"
        )
    n = len(lf.cases)
    everything = list(range(n))
    x, jac, cost = lf.fit(free, everything)
    if log:
        log.info("fit on all %d tests: %s", n, dict(zip(free, np.round(x, 6), strict=False)))
    law, mu0, hp = lf.unpack(free, x)
    fit_err = float(np.mean([lf.nrmse(i, lf.predict(i, law, mu0, hp)[0]) for i in everything]))
    loo_x, held, held_base = _held_out_fits(lf, free, x, mu0, log)
    loo = np.array(loo_x)
    se = np.sqrt((n - 1) / n * np.sum((loo - loo.mean(axis=0)) ** 2, axis=0))
    se_local, corr_matrix = _local_covariance(jac, cost)
    corr = _correlations(corr_matrix, free) if len(free) > 1 else {}
    lo, hi = lf.bounds(free)
    uncertainty = _parameter_uncertainty(free, x, se, se_local, lo, hi, warns)
    warns += _identifiability_warnings(free, x, se, se_local, corr)
    final = replace(law, name=name)
    return FitResult(
        law=final,
        mu0=mu0,
        heat_partition=hp if "heat_partition" in free else None,
        free=list(free),
        values={p: float(v) for p, v in zip(free, x, strict=False)},
        uncertainty=uncertainty,
        heldout_nrmse=float(np.mean(list(held.values()))),
        heldout_per_test=held,
        heldout_nrmse_base=float(np.mean(held_base)),
        fit_nrmse=fit_err,
        correlations=corr,
        warnings=warns,
        tests=lf.labels,
    )
