"""The prototype test sequence of the code, run through the bearing's P-V-T model: mu per cycle and lambda_test.

Sequence (``test_sequence``, ASCE 7-16 17.8.2.2; counts and amplitudes from the constants table): the wind
cycles (when a wind displacement is given), three fully reversed cycles at each of 0.25, 0.5, 0.67 and
1.0 D_M, three at D_TM, and the long test, max(10, 30 S_M1 / (S_MS B_M)) cycles at 0.75 D_M; every test a
sine at the effective period T_M (the code's dynamic tests), each starting from the ambient temperature
(the plates cool between tests).  The thesis's T01-T13 follow the same pattern.

Per cycle the friction coefficient is read the code's way, from the energy the loop dissipates:
mu = E_cycle / (4 N A), N the vertical load and A the amplitude (the pendulum force N u / R_eff stores
and returns its energy, so the loop area is the friction's alone; ``mu_per_cycle``).  The nominal value
is the mean of the three cycles at D_M; lambda_test,max and lambda_test,min are the largest and the
smallest cycle of that test over it (``dcfpb.code_check.lambdas.lambda_test``).  The heating share of
each factor is the part of (lambda - 1) that goes when the temperature dependence is switched off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..bearing.model import BearingModel
from ..bearing.protocols import sine_protocol
from ..bearing.simulate import simulate_orbit
from . import constants as C
from .lambdas import CodeInputError, lambda_test


@dataclass(frozen=True)
class CyclicTest:
    """One test of the sequence: a sine of ``amplitude_mm`` over ``cycles`` cycles of ``period_s``."""

    name: str
    amplitude_mm: float
    cycles: int
    period_s: float


def long_test_cycles(S_MS: float, S_M1: float, B_M: float) -> int:
    """Cycles of the long test: 30 S_M1 / (S_MS B_M), not less than 10 (rounded up)."""
    n = C.value("prototype_long_cycles_factor") * S_M1 / (S_MS * B_M)
    return int(max(C.value("prototype_long_cycles_min"), math.ceil(n)))


def test_sequence(D_M: float, D_TM: float, T_M: float, long_cycles: int, wind_amplitude_mm: float | None = None):
    """The code's prototype tests (see the module docstring), displacements in mm, period in s."""
    for name, v in (("D_M", D_M), ("D_TM", D_TM), ("T_M", T_M)):
        if not (math.isfinite(v) and v > 0):
            raise CodeInputError(f"prototype tests: {name} {v!r}: expected a positive value")
    n3 = int(C.value("prototype_cycles_per_amplitude"))
    out = []
    if wind_amplitude_mm:
        out.append(CyclicTest("wind", float(wind_amplitude_mm), int(C.value("prototype_wind_cycles")), T_M))
    for f in C.values("prototype_amplitudes_DM"):
        out.append(CyclicTest(f"{f:g} D_M", f * D_M, n3, T_M))
    out.append(CyclicTest("D_TM", D_TM, n3, T_M))
    out.append(
        CyclicTest(
            f"{C.value('prototype_long_amplitude_DM'):g} D_M long",
            C.value("prototype_long_amplitude_DM") * D_M,
            long_cycles,
            T_M,
        )
    )
    return out


def mu_per_cycle(u_mm, F_N, N_N: float, amplitude_mm: float, steps_per_cycle: int) -> np.ndarray:
    """mu of every full cycle of a sine test: the loop's dissipated energy over 4 N A."""
    u = np.asarray(u_mm, dtype=float)
    F = np.asarray(F_N, dtype=float)
    work = 0.5 * (F[1:] + F[:-1]) * np.diff(u)  # N mm per step
    n = work.size // steps_per_cycle
    e = work[: n * steps_per_cycle].reshape(n, steps_per_cycle).sum(axis=1)
    return e / (4.0 * N_N * amplitude_mm)


def run_test(model: BearingModel, test: CyclicTest, dt_s: float) -> dict:
    """One test through the model: mu per cycle, the peak contact temperature (degC) and the loop."""
    steps = int(round(test.period_s / dt_s))
    dt = test.period_s / steps  # a whole number of steps per cycle
    t, u = sine_protocol(test.amplitude_mm, test.period_s, test.cycles, dt)
    ds = simulate_orbit(u, None, dt, model)
    F = ds["Fx"].values
    return {
        "test": test.name,
        "amplitude_mm": test.amplitude_mm,
        "cycles": test.cycles,
        "period_s": test.period_s,
        "peak_velocity_mm_s": 2.0 * math.pi * test.amplitude_mm / test.period_s,
        "mu_cycle": mu_per_cycle(u, F, model.vertical_load_n, test.amplitude_mm, steps).tolist(),
        "T_max_C": float(np.nanmax(ds["T"].values)),
        "u_mm": u,
        "F_N": F,
    }


def run_sequence(model: BearingModel, tests, dt_s: float) -> list[dict]:
    """Every test of ``tests`` through ``model``, each from its T0 (the ambient temperature)."""
    return [run_test(model, t, dt_s) for t in tests]


def nominal_and_lambdas(results: list[dict]) -> dict:
    """The nominal mu (mean of the three cycles at 1.0 D_M) and lambda_test,max/min of that test."""
    dm = next((r for r in results if r["test"] == "1 D_M"), None)
    if dm is None:
        raise CodeInputError("prototype tests: no test at 1.0 D_M in the sequence")
    cycles = np.asarray(dm["mu_cycle"], dtype=float)
    nominal = float(cycles.mean())
    lmax, lmin = lambda_test(cycles, nominal)
    every = np.concatenate([np.asarray(r["mu_cycle"], dtype=float) for r in results])
    return {
        "mu_nominal": nominal,
        "lambda_test_max": lmax,
        "lambda_test_min": lmin,
        "mu_cycle_min_all": float(every.min()),
        "mu_cycle_max_all": float(every.max()),
    }


def heating_share(lam: float, lam_without_heat: float) -> float:
    """Part of (lambda - 1) that the frictional heating accounts for (nan when lambda = 1)."""
    return (lam - lam_without_heat) / (lam - 1.0) if abs(lam - 1.0) > 1e-12 else math.nan
