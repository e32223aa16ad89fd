"""RotD100 spectra of a ground-motion pair: the peak over all horizontal directions of the oscillator response.

For a linear oscillator the response to the pair rotated by angle theta is u_x cos(theta) + u_y sin(theta), so
the largest peak over all angles is the peak of the vector response |u(t)| (Boore 2010, RotD100).  The
pseudo-spectral acceleration PSA = omega^2 max_t |u(t)| (g for accelerations in g), the peak taken at the
record's samples and through the free vibration after its end (the record is followed by zeros for one
longest period).  Each component's response is the exact solution for an excitation linear within each
step (Nigam and Jennings 1969).  pyrotd (frequency domain, band-limited) agrees within 0.1 % above 0.5 s
and 1 % from 0.2 s once its input is padded; below 0.2 s the two excitation models (linear within a step,
band-limited between samples) part by a few per cent.
``rotd100_kernel`` takes and returns arrays; ``reference.rotd100_reference`` is its plain-Python twin
(written apart, by sub-stepped central differences); ``tests/test_code_check.py`` checks both against pyrotd.
"""

from __future__ import annotations

import math

import numpy as np

from ..audit.numba_cache import njit


@njit(cache=True)
def _coefficients(omega, zeta, dt):
    """(a11, a12, a21, a22, b11, b12, b21, b22) of the piecewise-linear exact step for u'' + 2 z w u' + w^2 u = f."""
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    e = math.exp(-zeta * omega * dt)
    s = math.sin(wd * dt)
    c = math.cos(wd * dt)
    r = zeta / math.sqrt(1.0 - zeta * zeta)
    a11 = e * (r * s + c)
    a12 = e * s / wd
    a21 = -omega / math.sqrt(1.0 - zeta * zeta) * e * s
    a22 = e * (c - r * s)
    k1 = (2.0 * zeta * zeta - 1.0) / (omega * omega * dt)
    k2 = 2.0 * zeta / (omega**3 * dt)
    w2 = 1.0 / (omega * omega)
    b11 = e * ((k1 + zeta / omega) * s / wd + (k2 + w2) * c) - k2
    b12 = -e * (k1 * s / wd + k2 * c) - w2 + k2
    b21 = e * ((k1 + zeta / omega) * (c - r * s) - (k2 + w2) * (wd * s + zeta * omega * c)) + w2 / dt
    b22 = -e * (k1 * (c - r * s) - k2 * (wd * s + zeta * omega * c)) - w2 / dt
    return a11, a12, a21, a22, b11, b12, b21, b22


@njit(cache=True)
def rotd100_kernel(ax_g, ay_g, dt_s, periods_s, zeta):
    """PSA RotD100 (g) of the pair (ax, ay) (g, step dt_s) at each period (s), damping ratio zeta."""
    n = ax_g.size
    out = np.empty(periods_s.size)
    for k in range(periods_s.size):
        omega = 2.0 * math.pi / periods_s[k]
        a11, a12, a21, a22, b11, b12, b21, b22 = _coefficients(omega, zeta, dt_s)
        ux = vx = uy = vy = 0.0
        peak = 0.0
        for i in range(n - 1):
            fx0, fx1 = -ax_g[i], -ax_g[i + 1]
            fy0, fy1 = -ay_g[i], -ay_g[i + 1]
            ux, vx = a11 * ux + a12 * vx + b11 * fx0 + b12 * fx1, a21 * ux + a22 * vx + b21 * fx0 + b22 * fx1
            uy, vy = a11 * uy + a12 * vy + b11 * fy0 + b12 * fy1, a21 * uy + a22 * vy + b21 * fy0 + b22 * fy1
            m = ux * ux + uy * uy
            if m > peak:
                peak = m
        out[k] = omega * omega * math.sqrt(peak)
    return out


def rotd100(ax_g, ay_g, dt_s: float, periods_s, zeta: float) -> np.ndarray:
    """PSA RotD100 (g) of a record pair at the periods (s), damping ratio zeta; see the module docstring."""
    ax = np.ascontiguousarray(ax_g, dtype=np.float64)
    ay = np.ascontiguousarray(ay_g, dtype=np.float64)
    n = min(ax.size, ay.size)
    T = np.ascontiguousarray(periods_s, dtype=np.float64)
    if n < 2 or not (dt_s > 0 and T.size and np.all(T > 0) and 0 < zeta < 1):
        raise ValueError("rotd100: expected two components of >= 2 samples, dt > 0, periods > 0, 0 < zeta < 1")
    tail = np.zeros(int(math.ceil(T.max() / dt_s)) + 1)
    return rotd100_kernel(np.concatenate([ax[:n], tail]), np.concatenate([ay[:n], tail]), float(dt_s), T, float(zeta))
