"""Displacement protocols of the unidirectional laboratory tests (Tables 2-2, 2-3; Fig 2-13).

Each test is a pure sine u(t) = A sin(2 pi t / T) of ``cycles`` cycles that
starts at zero displacement with the peak velocity (Fig 2-13, Fig 2-16).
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

import numpy as np

from ..constants import DT_S
from ..protocols import period_for_velocity, sine_protocol, zero_points
from .tables import LabTest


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
