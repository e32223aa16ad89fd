"""Sine displacement protocols of the laboratory tests (Tables 2-2, 2-3).

Sine protocols start at zero displacement with the peak velocity
v_max = 2 pi A / T, as in Fig 2-13 / Fig 2-16; zero-displacement points are
named a, b, c, ... in order (a = T/2, b = T, ...), so the third-cycle points
e and f of section 2.4.4 are t = 5T/2 and t = 3T.
"""

from __future__ import annotations

import math
import string

import numpy as np

from .constants import DT_S


def sine_protocol(amplitude_mm: float, period_s: float, cycles: float, dt_s: float = DT_S):
    """Sinusoidal displacement u(t) = A sin(2 pi t / T) over ``cycles`` cycles: (t_s, u_mm)."""
    if amplitude_mm <= 0 or period_s <= 0 or cycles <= 0 or dt_s <= 0:
        raise ValueError(
            f"sine protocol needs positive amplitude, period, cycles, dt; got "
            f"{amplitude_mm}, {period_s}, {cycles}, {dt_s}"
        )
    n = int(round(cycles * period_s / dt_s)) + 1
    t = np.arange(n) * dt_s
    return t, amplitude_mm * np.sin(2.0 * math.pi * t / period_s)


def period_for_velocity(amplitude_mm: float, v_max_mm_s: float) -> float:
    """Period (s) of a sine of amplitude A (mm) whose peak velocity is v_max (mm/s)."""
    return 2.0 * math.pi * amplitude_mm / v_max_mm_s


def point_name(k: int) -> str:
    """Name of the k-th (0-based) zero-displacement point: a..z, then z1, z2, ... (long protocols)."""
    return string.ascii_lowercase[k] if k < 26 else f"z{k - 25}"


def zero_points(period_s: float, cycles: float) -> dict[str, float]:
    """Times (s) of the interior zero-displacement points a, b, c, ... of a sine protocol."""
    n = int(math.floor(2 * cycles + 1e-9)) - 1
    return {point_name(k): (k + 1) * period_s / 2.0 for k in range(n)}
