"""Bidirectional input orbits of Tables 3-1 / 3-2 (Fig 3-2): artificial graphics and response orbits.

Artificial graphics (M1/L1 circle r = 400 mm, M2/L2 ellipse 400 x 133 mm):
x = e(t) a sin(w t), y = e(t) b cos(w t) with w = PGV-C1 / a (x is the
longitudinal C1 direction).  Start-up / ramp choice: the listed duration is
split into the largest whole number of full-amplitude cycles n and two equal
ramps r = (duration - n 2 pi / w) / 2, during which the envelope e(t) rises
linearly from 0 to 1 (and falls back at the end) at the same angular rate;
the orbit starts and ends at the origin.  (M1: n = 3, r = 2.58 s; M2: n = 4,
r = 2.43 s.)  The thesis gives no start-up description; the ramps lower C
(eq 3-3) of the circle below 1 and add ~b/r to the peak lateral velocity.

Response orbits (M3-M7, L3-L7): the thesis obtained them from a response
analysis with constant mu (0.043 Spec. M, 0.013 Spec. L) under the record
pair scaled by the table's factor (section 3.2.2).  ``response_orbit`` does
the same with ``dcfpb.bearing.simulate.simulate_sdof`` and the constant model.
"""

from __future__ import annotations

import math

import numpy as np

from .constants import DT_S
from .model import BearingModel
from .orbit_shape import orbit_shape_factor
from .simulate import simulate_sdof


def ramp_layout(a_mm: float, pgv_c1_mm_s: float, duration_s: float) -> tuple[float, int, float]:
    """(angular rate w in rad/s, full-amplitude cycles n, ramp duration r in s) of an artificial orbit."""
    if a_mm <= 0 or pgv_c1_mm_s <= 0 or duration_s <= 0:
        raise ValueError(
            f"artificial orbit needs positive a, PGV and duration, got {a_mm}, {pgv_c1_mm_s}, {duration_s}"
        )
    w = pgv_c1_mm_s / a_mm
    period = 2.0 * math.pi / w
    n = int(math.floor(duration_s / period + 1e-9))
    if n < 1:
        raise ValueError(f"duration {duration_s} s is shorter than one orbit period {period:.3f} s")
    return w, n, 0.5 * (duration_s - n * period)


def artificial_orbit(a_mm: float, b_mm: float, pgv_c1_mm_s: float, duration_s: float, dt_s: float = DT_S):
    """(t_s, x_mm, y_mm) of the circle (a = b) or ellipse orbit with linear start-up/ramp-down (module docstring)."""
    w, _, ramp = ramp_layout(a_mm, pgv_c1_mm_s, duration_s)
    n_steps = int(round(duration_s / dt_s)) + 1
    t = np.arange(n_steps) * dt_s
    env = np.ones_like(t)
    if ramp > 0:
        env = np.clip(np.minimum(t / ramp, (t[-1] - t) / ramp), 0.0, 1.0)
    return t, env * a_mm * np.sin(w * t), env * b_mm * np.cos(w * t)


def response_orbit(acc_c1_g, acc_c2_g, dt_input_s: float, scale_factor: float, model: BearingModel, dt_s: float = DT_S):
    """Bearing displacement orbit (x, y in mm at dt_s) of a 2D response analysis under the scaled pair.

    ``model`` should be the constant model with mu0 = mu_n (section 3.2.2);
    returns (t_s, x_mm, y_mm, dataset of the response analysis).
    """
    if not scale_factor > 0:
        raise ValueError(f"scale factor must be positive, got {scale_factor}")
    c1 = scale_factor * np.asarray(acc_c1_g, dtype=np.float64)
    c2 = scale_factor * np.asarray(acc_c2_g, dtype=np.float64)
    ds = simulate_sdof(c1, c2, dt_input_s, model, dt_s=dt_s)
    return ds["time"].values, ds["ux"].values, ds["uy"].values, ds


def orbit_peak_velocities(x_mm, y_mm, dt_s: float) -> tuple[float, float]:
    """Peak |vx|, |vy| (mm/s) of a sampled orbit, central differences."""
    return (
        float(np.abs(np.gradient(np.asarray(x_mm), dt_s)).max()),
        float(np.abs(np.gradient(np.asarray(y_mm), dt_s)).max()),
    )


def orbit_C(x_mm, y_mm, inner_fraction: float = 0.2) -> float:
    """Circular degree factor C of the orbit (eqs 3-1..3-3, inner 20 % of D_max excluded)."""
    return orbit_shape_factor(np.asarray(x_mm), np.asarray(y_mm), inner_fraction)
