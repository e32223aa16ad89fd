"""Bearing model configuration: geometry, friction model, heating layout (chapters 2-3).

``BearingModel`` is the one description every stage passes around; it packs
itself into the parameter vector of ``dcfpb.bearing.kernels``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..thesis import SPECIMEN
from . import kernels as K
from .constants import (
    DT_S,
    ELASTIC_STIFFNESS_N_MM,
    G_MM_S2,
    NEWMARK_BETA,
    PRESSURE_MPA,
    T0_C,
)
from .friction import FrictionLaw, get_law
from .heat import contact_side_mm, heat_gain

MODELS = ("simplified", "precise", "constant")


def radius_from_period(tb_s: float) -> float:
    """Spherical radius Rs (mm) giving isolation period Tb (s): Tb = 2 pi sqrt(2 Rs / g) (eq 4-2)."""
    return G_MM_S2 * (tb_s / (2.0 * math.pi)) ** 2 / 2.0


def period_from_radius(rs_mm: float) -> float:
    """Isolation period Tb (s) of a DCFP bearing with plate radius Rs (mm) (eq 4-2)."""
    return 2.0 * math.pi * math.sqrt(2.0 * rs_mm / G_MM_S2)


@dataclass(frozen=True)
class BearingModel:
    """A DCFP bearing under a rigid mass, with its friction and heating model.

    phi_mm: slider diameter; Rs_mm: radius of each concave plate; mu0: reference
    friction coefficient at 60 MPa, 400 mm/s, 20 degC (for ``model='constant'``
    the constant mu_n).  pressure_mpa fixes N = p pi phi^2/4 and the mass N/g.
    grid_spacing_mm: precise-model monitor spacing (default 5 mm on the 1D
    line, section 2.4.2; 25 mm on the 2D grid, section 4.4); the points cover
    -grid_extent_mm..+grid_extent_mm in plate coordinates.
    kinematics: "double" (DCFP: slider at d/2 on each plate, sliding at v/2,
    pendulum stiffness N/(2 Rs)) or "single" (single concave surface of
    radius Rs: slider at d, sliding at v, stiffness N/Rs; for comparisons with
    single-FP elements such as OpenSees FPBearingPTV).
    """

    phi_mm: float = SPECIMEN.phi_mm
    Rs_mm: float = SPECIMEN.Rs_mm
    mu0: float = SPECIMEN.mu0
    model: str = "simplified"
    pressure_mpa: float = PRESSURE_MPA
    T0_c: float = T0_C
    law: str | FrictionLaw = "thesis"
    pressure_dep: bool = True
    velocity_dep: bool = True
    temperature_dep: bool = True
    coupling: bool = True
    kf_n_mm: float = ELASTIC_STIFFNESS_N_MM
    heat_partition: float = 1.0
    heat_partition_per_100c: float = 0.0
    grid_spacing_mm: float | None = None
    grid_extent_mm: float = 1500.0
    heat_method: str = "fast"
    damping_n_s_mm: float = 0.0
    kinematics: str = "double"

    def __post_init__(self):
        checks = [
            ("phi_mm", self.phi_mm > 0, "a positive slider diameter in mm"),
            ("Rs_mm", self.Rs_mm > 0, "a positive plate radius in mm"),
            ("mu0", self.mu0 >= 0, "a non-negative friction coefficient"),
            ("pressure_mpa", self.pressure_mpa > 0, "a positive pressure in MPa"),
            ("kf_n_mm", self.kf_n_mm > 0, "a positive elastic stiffness in N/mm"),
            ("heat_partition", 0 <= self.heat_partition <= 1, "a fraction in [0, 1]"),
            ("grid_extent_mm", self.grid_extent_mm > 0, "a positive extent in mm"),
            ("model", self.model in MODELS, f"one of {MODELS}"),
            ("heat_method", self.heat_method in ("fast", "exact"), "'fast' or 'exact'"),
            ("kinematics", self.kinematics in ("double", "single"), "'double' (DCFP) or 'single' (single concave)"),
        ]
        for name, ok, expected in checks:
            if not ok:
                raise ValueError(f"BearingModel.{name}={getattr(self, name)!r}: expected {expected}")
        if self.grid_spacing_mm is not None and self.grid_spacing_mm <= 0:
            raise ValueError(
                f"BearingModel.grid_spacing_mm={self.grid_spacing_mm!r}: expected a positive spacing in mm"
            )
        get_law(self.law)

    # --- derived quantities -------------------------------------------------------------------
    @property
    def area_mm2(self) -> float:
        return math.pi * self.phi_mm**2 / 4.0

    @property
    def vertical_load_n(self) -> float:
        return self.pressure_mpa * self.area_mm2

    @property
    def mass(self) -> float:
        """Mass giving the contact pressure, N s^2/mm."""
        return self.vertical_load_n / G_MM_S2

    @property
    def pendulum_stiffness_n_mm(self) -> float:
        """Pendulum stiffness N/(2 Rs) (eq 2-2, spring (a) of Fig 2-34); N/Rs for a single surface."""
        return self.vertical_load_n / (self.surfaces * self.Rs_mm)

    @property
    def surfaces(self) -> int:
        return 2 if self.kinematics == "double" else 1

    @property
    def Tb_s(self) -> float:
        return period_from_radius(self.Rs_mm * self.surfaces / 2.0)

    def replace(self, **changes) -> BearingModel:
        return dataclasses.replace(self, **changes)

    # --- packing for the kernels -----------------------------------------------------------------
    def monitor_grid(self, two_d: bool):
        """(x0, hx, nx, y0, hy, ny) of the monitor points in plate coordinates (mm)."""
        if self.model != "precise":
            return 0.0, 1.0, 1, 0.0, 1.0, 1
        h = self.grid_spacing_mm or (25.0 if two_d else 5.0)
        n = int(round(2 * self.grid_extent_mm / h)) + 1
        x0 = -h * (n - 1) / 2.0
        if two_d:
            return x0, h, n, x0, h, n
        return x0, h, n, 0.0, 1.0, 1

    def monitor_points(self, two_d: bool) -> tuple[np.ndarray, np.ndarray]:
        """Coordinates (x, y) in mm of every monitor point, point index order of the kernels."""
        x0, hx, nx, y0, hy, ny = self.monitor_grid(two_d)
        yy, xx = np.meshgrid(y0 + hy * np.arange(ny), x0 + hx * np.arange(nx), indexing="ij")
        return xx.ravel(), yy.ravel()

    def kernel_params(self, dt_s: float, two_d: bool) -> np.ndarray:
        constant = self.model == "constant"
        x0, hx, nx, y0, hy, ny = self.monitor_grid(two_d)
        par = np.zeros(K.N_PAR)
        par[K.P_MU0] = self.mu0
        par[K.P_SIGMA] = self.pressure_mpa
        par[K.P_N] = self.vertical_load_n
        par[K.P_KP] = self.pendulum_stiffness_n_mm
        par[K.P_KF] = self.kf_n_mm
        par[K.P_USE_P] = float(self.pressure_dep and not constant)
        par[K.P_USE_V] = float(self.velocity_dep and not constant)
        par[K.P_USE_T] = float(self.temperature_dep and not constant)
        par[K.P_COUPLED] = float(self.coupling)
        par[K.P_HEAT_PART] = self.heat_partition
        par[K.P_HEAT_PART_SLOPE] = self.heat_partition_per_100c
        par[K.P_HALF] = contact_side_mm(self.phi_mm) / 2.0
        par[K.P_X0], par[K.P_HX], par[K.P_NX] = x0, hx, nx
        par[K.P_Y0], par[K.P_HY], par[K.P_NY] = y0, hy, ny
        par[K.P_PRECISE] = float(self.model == "precise")
        par[K.P_EXACT] = float(self.heat_method == "exact")
        par[K.P_CGAIN] = heat_gain()
        par[K.P_DT] = dt_s
        par[K.P_T0] = self.T0_c
        par[K.P_MASS] = self.mass
        par[K.P_BETA] = NEWMARK_BETA
        par[K.P_DAMP] = self.damping_n_s_mm
        par[K.P_SLIDER_FRAC] = par[K.P_SLIP_FRAC] = 1.0 / self.surfaces
        return par

    def law_array(self) -> np.ndarray:
        return get_law(self.law).as_array()

    def describe(self) -> dict:
        """Flat dict of the parameters, for attributes and provenance."""
        d = dataclasses.asdict(self)
        law = self.law
        d["law"] = law if isinstance(law, str) else law.name
        if not isinstance(law, str) and law.digest:
            d["law_sha256"] = law.digest
        d["grid_spacing_mm"] = -1.0 if self.grid_spacing_mm is None else self.grid_spacing_mm
        d.update(Tb_s=self.Tb_s, vertical_load_n=self.vertical_load_n, dt_default_s=DT_S)
        return d
