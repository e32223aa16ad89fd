"""T05 calibration: nominal friction coefficient mu_n <-> reference mu0 (section 2.4.4, eq 4-1).

mu_n is the mean friction coefficient at the zero-displacement points e and f
(third cycle: t = 5T/2 and t = 3T) of the T05 dependency test of Table 2-2
(``dcfpb.bearing.t05``: protocol, pressure and the model's mu at the points, the one
implementation).  At those points the velocity is the peak velocity and the
restoring force of the curvature is zero, so mu = Ff / N there; the model value
is mu of eq 2-7 at that step.

``trend_line_intercept`` is the thesis's other way of reading mu0 from T05: the straight trend
line of mu at the zero points, at t = 0 (Fig 2-30).  Which of the published points
(``dcfpb.bearing.published_mu0``) or this calibration gives a bearing its mu0 is decided by
``dcfpb.bearing.mu0_source``.
"""

from __future__ import annotations

import numpy as np

from .constants import DT_S
from .model import BearingModel
from .t05 import mu_at_points, mu_n_of_points


def mu_n_from_mu0(model: BearingModel, dt_s: float = DT_S) -> float:
    """mu_n = (mu(e) + mu(f)) / 2 on the T05 protocol for the model's mu0 (eq 4-1)."""
    if model.model == "constant":
        return model.mu0
    return mu_n_of_points(mu_at_points(model, ("e", "f"), dt_s))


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
            raise ValueError(
                f"no mu0 between {lo:.4g} and {hi:.4g} reproduces mu_n={mu_n} with this model "
                f"on the T05 protocol (mu0={lo:.4g} already gives mu_n={above + mu_n:.4g})"
            )
    from scipy.optimize import brentq  # here: scipy.optimize is ~0.7 s of every job that imports this module

    return float(brentq(gap, lo, hi, xtol=tol))


def trend_line_intercept(t_s, mu) -> float:
    """Least-squares straight line through (t, mu), value at t = 0: the mu0 method of Fig 2-30."""
    t = np.asarray(t_s, dtype=float)
    m = np.asarray(mu, dtype=float)
    ok = np.isfinite(t) & np.isfinite(m)
    slope, intercept = np.polyfit(t[ok], m[ok], 1)
    return float(intercept)
