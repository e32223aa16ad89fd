"""The mu_n x Tb grid of the chapter-4 spectra and its displacement limits (section 4.3).

* mu_n: nominal friction coefficient (eq 4-1), 0.015..0.12 step 0.015 (Table 4-7 range);
* Tb: isolation period 3..9 s, Rs from eq 4-2 (Table 4-8);
* limits on the design displacement Dd (= the mean d_1D of a class here):
  mu_n < Dd / (2 Rs) < spectra.vertical_limit_ratio (the thesis: 15 %; residual displacement [4-10] /
  vertical displacement [4-12]).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..audit.config_schema import fill_defaults
from ..bearing.constants import DT_S, PRESSURE_MPA, T0_C
from ..bearing.model import radius_from_period

MODELS = ("simplified", "precise")


@functools.cache
def spectra_defaults() -> dict:
    """The ``spectra`` section as the schema fills it (the thesis study): the library's defaults, written there
    only and read on first use (a copy: callers may change it)."""
    return fill_defaults("spectra", {})


def vertical_limit_ratio() -> float:
    """Upper limit of Dd/(2 Rs) (section 4.3), ``spectra.vertical_limit_ratio`` of the schema."""
    return float(spectra_defaults()["vertical_limit_ratio"])


def radius_from_period_thesis(tb_s: float) -> float:
    """Rs (mm) by eq 4-2 with the g behind the thesis's Table 4-8 (9800 mm/s^2, ``section_4-3.csv``; the library
    uses 9806.65)."""
    from .. import thesis

    return thesis.value("section_4-3", "g_mm_s2") * (tb_s / (2.0 * math.pi)) ** 2 / 2.0


def displacement_limits_mm(mu_n, rs_mm, vertical_ratio: float | None = None):
    """(lower, upper) limits of the design displacement Dd in mm: mu_n 2 Rs and vertical_ratio 2 Rs (section 4.3;
    vertical_ratio None: the schema's)."""
    vertical_ratio = vertical_limit_ratio() if vertical_ratio is None else vertical_ratio
    two_rs = 2.0 * np.asarray(rs_mm, dtype=float)
    return np.asarray(mu_n, dtype=float) * two_rs, vertical_ratio * two_rs


def within_limits(d_mm, mu_n, rs_mm, vertical_ratio: float | None = None):
    """True where mu_n < d / (2 Rs) < vertical_ratio (strict, section 4.3); NaN d is never admissible."""
    lo, hi = displacement_limits_mm(mu_n, rs_mm, vertical_ratio)
    d = np.asarray(d_mm, dtype=float)
    with np.errstate(invalid="ignore"):
        return (d > lo) & (d < hi)


SCHEMA_KEYS = {
    "mu_n": "mu_n",
    "Tb_s": "Tb_s",
    "phi_mm": "phi_mm",
    "grid_spacing_1d_mm": "grid_spacing_1d_mm",
    "grid_spacing_2d_mm": "grid_spacing_2d_mm",
    "grid_extent_mm": "grid_extent_mm",
    "vertical_ratio": "vertical_limit_ratio",
}
"""SpectraGrid field -> the spectra config key whose schema default it takes when None."""


@dataclass(frozen=True)
class SpectraGrid:
    """Bearings of the spectra: every (mu_n, Tb) pair at one slider size and pressure.

    phi_mm: slider diameter (100 mm, section 4.3); pressure_mpa: 60 MPa;
    grid_spacing_1d_mm / _2d_mm: precise-model monitor spacing (10 / 25 mm, section 4.4).
    """

    # None: the schema's spectra.<key> (SCHEMA_KEYS)
    mu_n: tuple | None = None
    Tb_s: tuple | None = None
    phi_mm: float | None = None
    pressure_mpa: float = PRESSURE_MPA
    T0_c: float = T0_C
    dt_s: float = DT_S
    grid_spacing_1d_mm: float | None = None
    grid_spacing_2d_mm: float | None = None
    grid_extent_mm: float | None = None
    vertical_ratio: float | None = None
    models: tuple = ("simplified",)
    law: object = "thesis"  # law name or FrictionLaw (a law file read by dcfpb.bearing.law_file)
    heat_partition: float = 1.0

    def __post_init__(self):
        for name, key in SCHEMA_KEYS.items():
            if getattr(self, name) is None:
                v = spectra_defaults()[key]
                object.__setattr__(self, name, tuple(v) if isinstance(v, list) else float(v))
        for name in ("mu_n", "Tb_s"):
            vals = tuple(float(v) for v in getattr(self, name))
            if not vals:
                raise ValueError(f"SpectraGrid.{name}: expected at least one value")
            if any(not (math.isfinite(v) and v > 0) for v in vals):
                raise ValueError(f"SpectraGrid.{name}={vals}: expected positive values")
            if len(set(vals)) != len(vals):
                raise ValueError(f"SpectraGrid.{name}={vals}: values must be unique")
            object.__setattr__(self, name, tuple(sorted(vals)))
        bad = [m for m in self.models if m not in MODELS]
        if bad or not self.models:
            raise ValueError(f"SpectraGrid.models={self.models}: expected a non-empty subset of {MODELS}")
        for name in ("phi_mm", "pressure_mpa", "dt_s", "grid_spacing_1d_mm", "grid_spacing_2d_mm", "grid_extent_mm"):
            if not getattr(self, name) > 0:
                raise ValueError(f"SpectraGrid.{name}={getattr(self, name)!r}: expected a positive value")
        if not 0 < self.heat_partition <= 1:
            raise ValueError(f"SpectraGrid.heat_partition={self.heat_partition!r}: expected a fraction in (0, 1]")
        if not 0 < self.vertical_ratio < 1:
            raise ValueError(f"SpectraGrid.vertical_ratio={self.vertical_ratio!r}: expected a fraction in (0, 1)")

    @property
    def Rs_mm(self) -> np.ndarray:
        """Plate radius per Tb, eq 4-2 (library g)."""
        return np.array([radius_from_period(t) for t in self.Tb_s])

    def limits_mm(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) displacement limits, shape (n_mu, n_Tb) and (n_Tb,)."""
        lo, hi = displacement_limits_mm(np.asarray(self.mu_n)[:, None], self.Rs_mm[None, :], self.vertical_ratio)
        return lo, hi[0]
