"""Nominal friction coefficient mu_n <-> reference mu0 (section 2.4.4, eq 4-1).

mu_n is the mean friction coefficient at the zero-displacement points e and f
(third cycle: t = 5T/2 and t = 3T, see ``dcfpb.protocols``) of the T05
dependency test: 60 MPa, peak velocity 400 mm/s, +-200 mm, 4 cycles
(T = 2 pi 200 / 400 = 3.14 s).  At those points the velocity is the peak
velocity and the restoring force of the curvature is zero, so
mu = Ff / N there; the model value is mu of eq 2-7 at that step.
"""
from __future__ import annotations

from scipy.optimize import brentq

from .constants import DT_S
from .model import BearingModel
from .protocols import period_for_velocity, sine_protocol, zero_points
from .simulate import simulate_orbit

T05_AMPLITUDE_MM = 200.0
T05_VELOCITY_MM_S = 400.0
T05_CYCLES = 4
T05_PRESSURE_MPA = 60.0


def mu_at_points(model: BearingModel, points=("e", "f"), dt_s: float = DT_S) -> dict[str, float]:
    """Model friction coefficient at the named zero-displacement points of the T05 protocol."""
    period = period_for_velocity(T05_AMPLITUDE_MM, T05_VELOCITY_MM_S)
    _, u = sine_protocol(T05_AMPLITUDE_MM, period, T05_CYCLES, dt_s)
    ds = simulate_orbit(u, None, dt_s, model.replace(pressure_mpa=T05_PRESSURE_MPA))
    times = zero_points(period, T05_CYCLES)
    mu = ds["mu"].values
    return {p: float(mu[int(round(times[p] / dt_s))]) for p in points}


def mu_n_from_mu0(model: BearingModel, dt_s: float = DT_S) -> float:
    """mu_n = (mu(e) + mu(f)) / 2 on the T05 protocol for the model's mu0 (eq 4-1)."""
    if model.model == "constant":
        return model.mu0
    vals = mu_at_points(model, ("e", "f"), dt_s)
    return 0.5 * (vals["e"] + vals["f"])


def mu0_from_mu_n(mu_n: float, model: BearingModel, dt_s: float = DT_S, tol: float = 1e-7) -> float:
    """The mu0 whose T05 points e, f average to mu_n (inverse of ``mu_n_from_mu0``, Brent's method)."""
    if mu_n <= 0:
        raise ValueError(f"mu_n must be positive, got {mu_n}")
    if model.model == "constant":
        return mu_n

    def gap(mu0):
        return mu_n_from_mu0(model.replace(mu0=mu0), dt_s) - mu_n

    lo, hi = mu_n, 2.0 * mu_n
    while gap(hi) < 0:
        lo, hi = hi, 2.0 * hi
        if hi > 10.0:
            raise ValueError(f"no mu0 <= 10 reproduces mu_n={mu_n} with this model")
    if gap(lo) > 0:
        lo = mu_n * 0.5
        above = gap(lo)
        if above > 0:
            raise ValueError(f"no mu0 between {lo:.4g} and {hi:.4g} reproduces mu_n={mu_n} with this model "
                             f"on the T05 protocol (mu0={lo:.4g} already gives mu_n={above + mu_n:.4g})")
    return float(brentq(gap, lo, hi, xtol=tol))
