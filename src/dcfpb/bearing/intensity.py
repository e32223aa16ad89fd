"""Peak values, component ordering, duration and resampling of ground accelerations.

Acceleration in g, velocity in mm/s, displacement in mm, time in s; g = 9806.65 mm/s^2.

How: velocity and displacement are cumulative trapezoidal integrals starting
from rest (v(0) = 0, u(0) = 0).  By default no baseline correction is applied,
because PEER/FEMA P695 records are already baseline-corrected and filtered by
their providers; PGA and PGV do not depend on it.  ``baseline="linear_velocity"``
removes the least-squares straight line from the velocity before the second
integration (only PGD changes): use it for records whose displacement drifts.
"""

from __future__ import annotations

import numpy as np

from dcfpb.bearing.bounds import check_steps
from dcfpb.bearing.constants import G_MM_S2

BASELINES = ("none", "linear_velocity")


def cumtrapz0(y: np.ndarray, dt_s: float) -> np.ndarray:
    """Cumulative trapezoidal integral of y sampled every dt_s, starting at 0 (same length as y)."""
    y = np.asarray(y, dtype=np.float64)
    out = np.zeros_like(y)
    if y.size > 1:
        out[1:] = np.cumsum(0.5 * (y[1:] + y[:-1]) * dt_s)
    return out


def velocity_mm_s(acc_g: np.ndarray, dt_s: float) -> np.ndarray:
    """Ground velocity, mm/s: trapezoidal integral of acc_g * g from rest."""
    return cumtrapz0(np.asarray(acc_g, dtype=np.float64) * G_MM_S2, dt_s)


def displacement_mm(acc_g: np.ndarray, dt_s: float, baseline: str = "none") -> np.ndarray:
    """Ground displacement, mm: trapezoidal integral of the velocity (see module doc for ``baseline``)."""
    vel = velocity_mm_s(acc_g, dt_s)
    if baseline == "linear_velocity" and vel.size > 1:
        t = np.arange(vel.size) * dt_s
        vel = vel - np.polyval(np.polyfit(t, vel, 1), t)
    elif baseline != "none":
        raise ValueError(f"baseline must be one of {BASELINES}, got {baseline!r}")
    return cumtrapz0(vel, dt_s)


def peak_values(acc_g: np.ndarray, dt_s: float, baseline: str = "none") -> dict[str, float]:
    """``{"pga_g", "pgv_mm_s", "pgd_mm"}``: maxima of |a|, |v|, |u| of one component."""
    acc = np.asarray(acc_g, dtype=np.float64)
    return {
        "pga_g": float(np.max(np.abs(acc))) if acc.size else 0.0,
        "pgv_mm_s": float(np.max(np.abs(velocity_mm_s(acc, dt_s)))) if acc.size else 0.0,
        "pgd_mm": float(np.max(np.abs(displacement_mm(acc, dt_s, baseline)))) if acc.size else 0.0,
    }


def order_components(acc_a: np.ndarray, acc_b: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray, bool]:
    """Return ``(c1, c2, swapped)``: C1 is the component with the larger PGV (thesis 2.5.2, 3.2.2).

    On an exact PGV tie the given order is kept (a -> C1).
    """
    pgv_a = np.max(np.abs(velocity_mm_s(acc_a, dt_s))) if len(acc_a) else 0.0
    pgv_b = np.max(np.abs(velocity_mm_s(acc_b, dt_s))) if len(acc_b) else 0.0
    if pgv_b > pgv_a:
        return np.asarray(acc_b), np.asarray(acc_a), True
    return np.asarray(acc_a), np.asarray(acc_b), False


def record_duration_s(npts: int, dt_s: float) -> float:
    """Record length, s: (npts - 1) * dt_s, the time of the last sample (the thesis 'Dur.')."""
    return max(int(npts) - 1, 0) * float(dt_s)


def significant_duration_s(acc_g: np.ndarray, dt_s: float, lo: float = 0.05, hi: float = 0.95) -> float:
    """Significant duration, s: time between lo and hi of the Arias intensity build-up (integral of a^2)."""
    acc = np.asarray(acc_g, dtype=np.float64)
    husid = cumtrapz0(acc * acc, dt_s)
    if acc.size < 2 or husid[-1] <= 0.0:
        return 0.0
    husid /= husid[-1]
    return float((np.searchsorted(husid, hi) - np.searchsorted(husid, lo)) * dt_s)


def resample(acc: np.ndarray, dt_in: float, dt_out: float, allow_coarsen: bool = False) -> np.ndarray:
    """Linear interpolation of acc from step dt_in to dt_out (s), over 0 .. (n-1)*dt_in.

    Refining (dt_out <= dt_in, e.g. to the 0.0025 s analysis step) is exact at the
    original samples.  Coarsening applies no low-pass filter, so it aliases: it is
    refused unless ``allow_coarsen=True``.
    """
    acc = np.asarray(acc, dtype=np.float64)
    if dt_in <= 0 or dt_out <= 0:
        raise ValueError(f"time steps must be > 0 s, got dt_in={dt_in}, dt_out={dt_out}")
    if dt_out > dt_in * (1 + 1e-9) and not allow_coarsen:
        raise ValueError(
            f"resample: dt_out={dt_out} s is coarser than dt_in={dt_in} s (no anti-alias filter); "
            "pass allow_coarsen=True to accept aliasing"
        )
    if acc.size == 0 or abs(dt_out - dt_in) <= 1e-12 * dt_in:
        return acc.copy()
    t_end = (acc.size - 1) * dt_in
    steps = t_end / dt_out + 1.0
    check_steps(steps, f"resample {t_end:g} s from DT {dt_in:g} s to DT {dt_out:g} s")
    n_out = int(np.floor(t_end / dt_out + 1e-9)) + 1
    return np.interp(np.arange(n_out) * dt_out, np.arange(acc.size) * dt_in, acc)
