"""Friction law mu(sigma, v, T) = mu0 * gamma(sigma) * alpha(v) * beta(T)  (eq 2-7 / 3-7).

Laws are data: a law set names, for each of the three factors, a functional
*form* and its coefficients.  The kernels receive the set packed as a (3, 5)
float array ``[form, c0, c1, c2, c3]`` per factor (rows: pressure, velocity,
temperature), so a new law set needs no new kernel code.

Units: sigma in MPa, v in mm/s, T in degC.

Forms (``f(x)``):
  0 ``unity``                 1
  1 ``power_plus_const``      c0 * x**c1 + c2
  2 ``one_minus_exp``         1 - c0 * exp(-c1 * x)
  3 ``exp``                   c0 * exp(-c1 * x)
  4 ``base_power_shift``      c0 ** (c1 * (x - c2))
  5 ``scaled_base_power``     c0 * (c1 ** (c2 * x) + c3)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..audit.numba_cache import njit

FORMS = {
    "unity": 0,
    "power_plus_const": 1,
    "one_minus_exp": 2,
    "exp": 3,
    "base_power_shift": 4,
    "scaled_base_power": 5,
}

ROW_PRESSURE, ROW_VELOCITY, ROW_TEMPERATURE = 0, 1, 2


@dataclass(frozen=True)
class Factor:
    """One dependency factor: a form name and up to four coefficients."""

    form: str
    coeffs: tuple[float, ...] = ()
    source: str = ""

    def row(self) -> np.ndarray:
        if self.form not in FORMS:
            raise ValueError(f"unknown friction-factor form {self.form!r}; expected one of {sorted(FORMS)}")
        c = list(self.coeffs) + [0.0] * (4 - len(self.coeffs))
        return np.array([FORMS[self.form]] + c[:4], dtype=np.float64)


@dataclass(frozen=True)
class FrictionLaw:
    """A named set of pressure / velocity / temperature factors."""

    name: str
    pressure: Factor
    velocity: Factor
    temperature: Factor
    notes: str = field(default="", compare=False)
    digest: str = field(default="", compare=False)  # SHA-256 of the law file it was read from, if any

    def as_array(self) -> np.ndarray:
        """Pack as the (3, 5) float64 array the kernels take."""
        return np.stack([self.pressure.row(), self.velocity.row(), self.temperature.row()])


THESIS = FrictionLaw(
    name="thesis",
    pressure=Factor("power_plus_const", (2.03, -0.19, 0.068), "eq 2-4 / 3-8: gamma = 2.03 sigma^-0.19 + 0.068"),
    velocity=Factor("one_minus_exp", (0.55, 0.019), "eq 2-5 / 3-9: alpha = 1 - 0.55 exp(-0.019 v), v in mm/s"),
    temperature=Factor("exp", (1.13, 0.007), "eq 2-6 / 3-10: beta = 1.13 exp(-0.007 T), T in degC"),
    notes="Thesis laws as printed; note gamma(60 MPa) = 1.0004 and beta(20 degC) = 0.982, not exactly 1.",
)


def kumar2015(p_ref_mpa: float = 60.0, rate_s_per_m: float = 100.0) -> FrictionLaw:
    """Kumar et al. (2015) laws of OpenSees FPBearingPTV.

    kp = 0.7^(0.02 (p - p0)), kv = 1 - 0.5 exp(-a v), kT = 0.79 (0.7^(0.02 T) + 0.40);
    p in MPa, v in mm/s (a given in s/m, converted), T in degC.
    """
    return FrictionLaw(
        name="kumar2015",
        pressure=Factor("base_power_shift", (0.7, 0.02, p_ref_mpa), "kp = 0.7^(0.02 (p - p0))"),
        velocity=Factor("one_minus_exp", (0.5, rate_s_per_m / 1000.0), "kv = 1 - 0.5 exp(-a v)"),
        temperature=Factor("scaled_base_power", (0.79, 0.7, 0.02, 0.40), "kT = 0.79 (0.7^(0.02 T) + 0.40)"),
    )


LAWS = {"thesis": THESIS, "kumar2015": kumar2015()}


def get_law(name: str | FrictionLaw) -> FrictionLaw:
    """Look a law set up by name (``thesis`` or ``kumar2015``)."""
    if isinstance(name, FrictionLaw):
        return name
    try:
        return LAWS[name]
    except KeyError:
        raise ValueError(
            f"unknown friction law {name!r}; expected one of {sorted(LAWS)} "
            "(a law file is read by dcfpb.bearing.law_file.resolve_law)"
        ) from None


@njit(cache=True, inline="always")
def factor_value(row, x):
    """Evaluate one dependency factor (form + coefficients in ``row``) at x."""
    form = int(row[0])
    c0, c1, c2, c3 = row[1], row[2], row[3], row[4]
    if form == 0:
        return 1.0
    if form == 1:
        return c0 * x**c1 + c2
    if form == 2:
        return 1.0 - c0 * np.exp(-c1 * x)
    if form == 3:
        return c0 * np.exp(-c1 * x)
    if form == 4:
        return c0 ** (c1 * (x - c2))
    if form == 5:
        return c0 * (c1 ** (c2 * x) + c3)
    return np.nan


@njit(cache=True, inline="always")
def friction_coefficient(mu0, law, sigma_mpa, v_mm_s, t_c, use_p, use_v, use_t):
    """mu = mu0 * gamma(sigma) * alpha(v) * beta(T) with each factor switchable (eq 2-7)."""
    mu = mu0
    if use_p:
        mu *= factor_value(law[ROW_PRESSURE], sigma_mpa)
    if use_v:
        mu *= factor_value(law[ROW_VELOCITY], v_mm_s)
    if use_t:
        mu *= factor_value(law[ROW_TEMPERATURE], t_c)
    return mu


def log_slope(row, x) -> np.ndarray:
    """d ln f / dx of one dependency factor (form + coefficients in ``row``) at the points x (numpy arrays).

    How much a small change of the factor's variable moves the friction, relatively: for the temperature
    factor of eq 2-6, beta = 1.13 exp(-0.007 T), it is -0.007 per degC everywhere.
    """
    form = int(row[0])
    c0, c1, c2, c3 = (float(c) for c in row[1:5])
    x = np.asarray(x, dtype=np.float64)
    if form == 0:
        return np.zeros_like(x)
    if form == 1:  # c0 x^c1 + c2
        xp = c0 * np.power(x, c1)
        return c1 * xp / (x * (xp + c2))
    if form == 2:  # 1 - c0 exp(-c1 x)
        e = c0 * np.exp(-c1 * x)
        return c1 * e / (1.0 - e)
    if form == 3:  # c0 exp(-c1 x)
        return np.full_like(x, -c1)
    if form == 4:  # c0^(c1 (x - c2))
        return np.full_like(x, c1 * math.log(c0))
    if form == 5:  # c0 (c1^(c2 x) + c3)
        p = np.power(c1, c2 * x)
        return c2 * math.log(c1) * p / (p + c3)
    raise ValueError(f"unknown friction-factor form code {form}")


def _vectorised(row_index: int):
    def f(x, law: str | FrictionLaw = "thesis"):
        row = get_law(law).as_array()[row_index]
        xs = np.asarray(x, dtype=np.float64)
        out = np.vectorize(lambda xi: factor_value(row, xi), otypes=[float])(xs)
        return out if out.ndim else float(out)

    return f


gamma = _vectorised(ROW_PRESSURE)
gamma.__doc__ = "Pressure factor gamma(sigma), sigma in MPa (eq 2-4)."
alpha = _vectorised(ROW_VELOCITY)
alpha.__doc__ = "Velocity factor alpha(v), v in mm/s (eq 2-5)."
beta = _vectorised(ROW_TEMPERATURE)
beta.__doc__ = "Temperature factor beta(T), T in degC (eq 2-6)."


def mu(mu0, sigma_mpa, v_mm_s, t_c, law="thesis", pressure=True, velocity=True, temperature=True):
    """Friction coefficient of eq 2-7 for scalars or arrays (numpy broadcasting)."""
    arr = get_law(law).as_array()
    s, v, t = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (sigma_mpa, v_mm_s, t_c)))
    out = np.empty(s.shape)
    for idx in np.ndindex(s.shape):
        out[idx] = friction_coefficient(mu0, arr, s[idx], v[idx], t[idx], pressure, velocity, temperature)
    return out if out.ndim else float(out)
