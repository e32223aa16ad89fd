"""Sine displacement protocols of the laboratory tests (Tables 2-2, 2-3).

Sine protocols start at zero displacement with the peak velocity
v_max = 2 pi A / T, as in Fig 2-13 / Fig 2-16; zero-displacement points are
named a, b, c, ... in order (a = T/2, b = T, ...), so the third-cycle points
e and f of section 2.4.4 are t = 5T/2 and t = 3T.

The protocol of a listed test (``lab_protocol``): each test is a pure sine
u(t) = A sin(2 pi t / T) of ``cycles`` cycles that starts at zero displacement
with the peak velocity (Fig 2-13, Fig 2-16).
The period is taken from the listed amplitude and peak velocity,
T = 2 pi A / v_max: for Table 2-2 this is the listed period; for Table 2-3
the listed velocities imply T = 4.293 s while 4.26 s is printed (0.8 %),
so the velocity, printed to 3 decimals, wins.

Start-up / ramp choice: none.  The thesis does not describe how the
actuators approach or leave the sine, so the protocol is the sine alone and
its travel is exactly 4 A per cycle.  Table 2-3's accumulated displacement
grows by about 4 A n + 2.3 A per test, i.e. the machine travelled some 2.3 A
more per test than the sine (moving out to and back from the start of the
protocol, presumably); the sequence table reports this difference per test
instead of inventing a start-up path.
"""

from __future__ import annotations

import math
import string

import numpy as np

from ..thesis.lab_tests import LabTest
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


def protocol_period_s(test: LabTest) -> float:
    """Period T = 2 pi A / v_max (s) of the test's sine (see the module docstring)."""
    return period_for_velocity(test.amplitude_mm, test.velocity_mm_s)


def lab_protocol(test: LabTest, dt_s: float = DT_S) -> tuple[np.ndarray, np.ndarray]:
    """(t_s, u_mm) of the test's sine protocol at step dt_s."""
    return sine_protocol(test.amplitude_mm, protocol_period_s(test), test.cycles, dt_s)


def protocol_zero_points(test: LabTest) -> dict[str, float]:
    """Times (s) of the interior zero-displacement points a, b, c, ... (a = T/2, b = T, ...)."""
    return zero_points(protocol_period_s(test), test.cycles)


def accumulated_displacement_mm(u_mm) -> float:
    """Travel of a displacement history, sum |du| (mm): the 'accumulated displacement' of Table 2-3."""
    u = np.asarray(u_mm, dtype=np.float64)
    return float(np.abs(np.diff(u)).sum())


def protocol_properties(t_s, u_mm) -> dict[str, float]:
    """Amplitude, period, peak velocity, cycle count and travel measured on a sampled sine protocol.

    Period from the mean spacing of the upward zero crossings (linear
    interpolation), peak velocity from central differences, cycles = travel /
    (4 amplitude).  Units mm, s, mm/s.
    """
    t = np.asarray(t_s, dtype=np.float64)
    u = np.asarray(u_mm, dtype=np.float64)
    amp = float(np.abs(u).max())
    up = np.flatnonzero((u[:-1] < 0.0) & (u[1:] >= 0.0))
    crossings = t[up] - u[up] * (t[up + 1] - t[up]) / (u[up + 1] - u[up])
    period = float(np.diff(crossings).mean()) if crossings.size >= 2 else math.nan
    if crossings.size < 2:
        # fewer than two full interior crossings (1-cycle tests): twice the spacing of downward crossings
        down = np.flatnonzero((u[:-1] > 0.0) & (u[1:] <= 0.0))
        if down.size:
            tc = t[down] - u[down] * (t[down + 1] - t[down]) / (u[down + 1] - u[down])
            period = float(2.0 * tc[0])
    v = np.gradient(u, t)
    travel = accumulated_displacement_mm(u)
    return {
        "amplitude_mm": amp,
        "period_s": period,
        "peak_velocity_mm_s": float(np.abs(v).max()),
        "cycles": travel / (4.0 * amp),
        "travel_mm": travel,
    }
