"""The T05 dependency test (Table 2-2) and the friction coefficient at its zero-displacement points.

T05 is the test that defines mu0 (section 2.4.2, Fig 2-30) and the nominal mu_n = mean mu at
the third-cycle points e and f (section 2.4.4, eq 4-1): a sine of amplitude A and peak velocity
v over n cycles at the contact pressure p, all read from Table 2-2's T05 row (package data of
``dcfpb.thesis``).  At the zero-displacement points the velocity is the peak velocity and the
curvature's restoring force is zero, so the model's mu there is eq 2-7 at that step.

Every stage that needs T05 (the mu_n <-> mu0 calibration, the reproduction-gap study, Fig 4-2)
runs it here, so they cannot disagree about the protocol or the pressure.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .. import thesis
from . import kernels as K
from .constants import DT_S
from .model import BearingModel
from .protocols import period_for_velocity, sine_protocol, zero_points
from .simulate import orbit_history

T05_TEST = "T05"


@dataclass(frozen=True)
class T05Protocol:
    """T05 of Table 2-2: amplitude_mm (mm), velocity_mm_s (peak, mm/s), cycles, pressure_mpa (MPa),
    T0_phi200_c (listed initial temperature of phi200, degC)."""

    amplitude_mm: float
    velocity_mm_s: float
    cycles: int
    pressure_mpa: float
    T0_phi200_c: float

    @property
    def period_s(self) -> float:
        """Period T = 2 pi A / v (s) of the sine with the listed peak velocity (Table 2-2 prints 3.14 s)."""
        return period_for_velocity(self.amplitude_mm, self.velocity_mm_s)

    def displacement_mm(self, dt_s: float = DT_S, amplitude_scale: float = 1.0) -> np.ndarray:
        """u(t) (mm) at step dt_s; ``amplitude_scale`` multiplies the amplitude at the same period."""
        return sine_protocol(self.amplitude_mm * amplitude_scale, self.period_s, self.cycles, dt_s)[1]

    def point_times_s(self) -> dict[str, float]:
        """Times (s) of the zero-displacement points a, b, ... (e = 5T/2, f = 3T)."""
        return zero_points(self.period_s, self.cycles)

    def point_step(self, point: str, dt_s: float = DT_S) -> int:
        """Step index of zero-displacement point ``point`` at step dt_s."""
        return int(round(self.point_times_s()[point] / dt_s))


@lru_cache(maxsize=1)
def t05_protocol() -> T05Protocol:
    """T05 from Table 2-2 (``thesis_table_2-2.csv``); ThesisDataError names the file if the row is missing."""
    rows = thesis.rows("2-2", key="test")
    if T05_TEST not in rows:
        raise thesis.ThesisDataError(f"{thesis.path('thesis_table_2-2.csv')}: no test {T05_TEST}; expected its row")
    r = rows[T05_TEST]
    where = f"{thesis.path('thesis_table_2-2.csv')}: {T05_TEST}"
    return T05Protocol(
        amplitude_mm=thesis.number(r["amplitude_mm"], f"{where} amplitude_mm"),
        velocity_mm_s=thesis.number(r["velocity_mm_s"], f"{where} velocity_mm_s"),
        cycles=int(thesis.number(r["cycles"], f"{where} cycles")),
        pressure_mpa=thesis.number(r["pressure_mpa"], f"{where} pressure_mpa"),
        T0_phi200_c=thesis.number(r["T0_phi200_c"], f"{where} T0_phi200_c"),
    )


def t05_bearing(model: BearingModel) -> BearingModel:
    """``model`` at the T05 contact pressure (Table 2-2): mu_n is defined at the test's pressure."""
    return model.replace(pressure_mpa=t05_protocol().pressure_mpa)


def t05_run(model: BearingModel, dt_s: float = DT_S, amplitude_scale: float = 1.0):
    """(u_mm, hist) of T05 on ``model`` at the T05 pressure; hist columns ``kernels.H_*`` (eq 2-22 orbit run)."""
    u = t05_protocol().displacement_mm(dt_s, amplitude_scale)
    hist, _, _ = orbit_history(u, None, dt_s, t05_bearing(model))
    return u, hist


def mu_at_points(model: BearingModel, points=("e", "f"), dt_s: float = DT_S) -> dict[str, float]:
    """Model friction coefficient (eq 2-7) at the named zero-displacement points of T05."""
    _, hist = t05_run(model, dt_s)
    p = t05_protocol()
    return {name: float(hist[p.point_step(name, dt_s), K.H_MU]) for name in points}


def mu_n_of_points(mu: dict[str, float]) -> float:
    """mu_n = (mu(e) + mu(f)) / 2 (eq 4-1)."""
    return 0.5 * (mu["e"] + mu["f"])
