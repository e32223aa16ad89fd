"""Least-squares regressions of section 3.6 (eqs 3-24, 3-28..3-30) and the LSM slopes of 3.5.3.

Temperatures in degC, PGV in mm/s, pressure in MPa, time in s.  The heat gain
sqrt(D)/(k sqrt(pi)) is ``dcfpb.bearing.heat.heat_gain()`` (degC mm^2 / (W s^0.5)); mu P PGV
in MPa mm/s is converted to W/mm^2 by 1e-3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..bearing.friction import get_law
from ..bearing.heat import heat_gain

MPA_MM_S_TO_W_MM2 = 1e-3
"""1 MPa * 1 mm/s = 1 N/(mm s) = 1e-3 W/mm^2."""


def _clean(x, y):
    x = np.asarray(x, dtype=np.float64).ravel()
    y = np.asarray(y, dtype=np.float64).ravel()
    if x.shape != y.shape:
        raise ValueError(f"regression: x and y must have the same size, got {x.size} and {y.size}")
    ok = np.isfinite(x) & np.isfinite(y)
    return x[ok], y[ok]


def pearson_r(x, y) -> float:
    """Coefficient of correlation R of the finite (x, y) pairs; NaN for fewer than 2 or no spread."""
    x, y = _clean(x, y)
    if x.size < 2:
        return float("nan")
    sx, sy = x - x.mean(), y - y.mean()
    den = math.sqrt(float(np.dot(sx, sx)) * float(np.dot(sy, sy)))
    return float(np.dot(sx, sy) / den) if den > 0 else float("nan")


def r_squared(y, y_fit) -> float:
    """Coefficient of determination 1 - SS_res/SS_tot of a trend line (SS_tot about the mean of y)."""
    y, y_fit = _clean(y, y_fit)
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    return 1.0 - float(np.sum((y - y_fit) ** 2)) / ss_tot if ss_tot > 0 else float("nan")


def lsm_slope(x, y) -> float:
    """Least-squares slope through the origin, sum x y / sum x^2 (the 'LSM' lines of Figs 3-26/3-27)."""
    x, y = _clean(x, y)
    den = float(np.dot(x, x))
    return float(np.dot(x, y) / den) if den > 0 else float("nan")


@dataclass(frozen=True)
class LineFit:
    """y = slope x + intercept with R (Pearson) and R^2 of the line, over n points."""

    slope: float
    intercept: float
    r: float
    r2: float
    n: int


def linear_fit(x, y) -> LineFit:
    """Ordinary least squares y = slope x + intercept (NaN pairs dropped)."""
    x, y = _clean(x, y)
    if x.size < 2 or np.ptp(x) == 0:
        return LineFit(float("nan"), float("nan"), float("nan"), float("nan"), int(x.size))
    slope, intercept = np.polyfit(x, y, 1)
    return LineFit(float(slope), float(intercept), pearson_r(x, y), r_squared(y, slope * x + intercept), int(x.size))


def rise_per_pgv(mu_n: float, pressure_mpa: float) -> float:
    """sqrt(D)/(k sqrt(pi)) mu_n P (eq 3-24 without a_s sqrt(dt_s)): degC per (mm/s * s^0.5)."""
    return heat_gain() * mu_n * pressure_mpa * MPA_MM_S_TO_W_MM2


@dataclass(frozen=True)
class TemperatureRiseFit:
    """Eq 3-24 fitted: dT_1D = K a_s sqrt(dt_s) PGV with K = sqrt(D)/(k sqrt(pi)) mu_n P.

    ``a_s_sqrt_dts`` in s^0.5; ``r`` = Pearson R of (PGV, dT_1D); ``r2`` = R^2 of the
    line through the origin.
    """

    a_s_sqrt_dts: float
    K_c_per_mm_s_sqrt_s: float
    r: float
    r2: float
    n: int

    def predict(self, pgv_mm_s):
        """dT_1D (degC) of eq 3-24 at PGV (mm/s)."""
        return self.K_c_per_mm_s_sqrt_s * self.a_s_sqrt_dts * np.asarray(pgv_mm_s, dtype=np.float64)


def fit_temperature_rise(pgv_mm_s, dT1d_c, mu_n: float, pressure_mpa: float) -> TemperatureRiseFit:
    """LSM value of a_s sqrt(dt_s) in eq 3-24 from (PGV, peak dT_1D) data (Fig 3-30)."""
    pgv, dT = _clean(pgv_mm_s, dT1d_c)
    K = rise_per_pgv(mu_n, pressure_mpa)
    a = lsm_slope(K * pgv, dT)
    return TemperatureRiseFit(a, K, pearson_r(pgv, dT), r_squared(dT, K * a * pgv), int(pgv.size))


@dataclass(frozen=True)
class TemperatureIncreaseFit:
    """Eq 3-28 fitted: dT_2D - dT_1D = (a2 - 1) dT_1D + c2 (degC), with R and R^2."""

    a2: float
    c2_c: float
    r: float
    r2: float
    n: int

    def predict(self, dT1d_c):
        """dT_2D - dT_1D (degC) of eq 3-28."""
        return (self.a2 - 1.0) * np.asarray(dT1d_c, dtype=np.float64) + self.c2_c


def fit_temperature_increase(dT1d_c, dT2d_c) -> TemperatureIncreaseFit:
    """a2 and c2 of eq 3-28 by ordinary least squares on (dT_1D, dT_2D - dT_1D) (Fig 3-31)."""
    x, y2 = _clean(dT1d_c, dT2d_c)
    line = linear_fit(x, y2 - x)
    return TemperatureIncreaseFit(line.slope + 1.0, line.intercept, line.r, line.r2, line.n)


def temperature_decay_rate(law="thesis") -> float:
    """The 0.007 /degC of beta = c0 exp(-c1 T) (eq 3-10), read from the friction law set."""
    fac = get_law(law).temperature
    if fac.form != "exp":
        raise ValueError(f"eq 3-29 needs an exponential temperature factor, law {get_law(law).name!r} has {fac.form!r}")
    return float(fac.coeffs[1])


def mu_ratio_from_temperature(dT2d_minus_dT1d_c, law="thesis"):
    """mu_2D/mu_1D = exp(-0.007 (dT_2D - dT_1D)) (eq 3-29), temperatures in degC."""
    return np.exp(-temperature_decay_rate(law) * np.asarray(dT2d_minus_dT1d_c, dtype=np.float64))


def predicted_mu_ratio(pgv_mm_s, rise: TemperatureRiseFit, increase: TemperatureIncreaseFit, law="thesis"):
    """mu_2D/mu_1D of eq 3-30 at PGV (mm/s): eq 3-29 with dT_2D - dT_1D from eqs 3-24 and 3-28."""
    return mu_ratio_from_temperature(increase.predict(rise.predict(pgv_mm_s)), law)
