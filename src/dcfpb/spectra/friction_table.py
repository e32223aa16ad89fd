"""mu_n -> mu0 of the spectra bearings (Table 4-7 analogue, section 4.3, eq 4-1).

mu0 is found once per config (``dcfpb.calibration.mu0_from_mu_n``, T05
protocol, 60 MPa, 400 mm/s, +-200 mm) and reused for every Tb and record: the
T05 protocol is displacement controlled, so Rs does not enter mu_n.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..calibration import mu0_from_mu_n, mu_n_from_mu0
from ..model import BearingModel
from .grid import SpectraGrid

CALIBRATIONS = ("per_model", "simplified")


def calibration_base(grid: SpectraGrid, model: str) -> BearingModel:
    """Bearing on which the T05 calibration of ``model`` runs (slider phi_mm; 1D monitor spacing if precise)."""
    spacing = grid.grid_spacing_1d_mm if model == "precise" else None
    return BearingModel(phi_mm=grid.phi_mm, model=model, T0_c=grid.T0_c, grid_spacing_mm=spacing,
                        grid_extent_mm=grid.grid_extent_mm)


def mu0_table(grid: SpectraGrid, calibration: str = "per_model") -> xr.Dataset:
    """mu0(mu_n, model) and the mu_n each model reproduces with it (eq 4-1).

    calibration: "per_model" (each model's own T05 run gives its mu0, so both
    models share the nominal mu_n) or "simplified" (the simplified model's mu0
    is used for every model, as one printed Table 4-7 would).
    """
    if calibration not in CALIBRATIONS:
        raise ValueError(f"mu0 calibration {calibration!r}: expected one of {CALIBRATIONS}")
    mu0 = np.zeros((len(grid.mu_n), len(grid.models)))
    check = np.zeros_like(mu0)
    by_source: dict[str, list[float]] = {}
    for k, model in enumerate(grid.models):
        source = model if calibration == "per_model" else "simplified"
        if source not in by_source:
            base = calibration_base(grid, source)
            by_source[source] = [mu0_from_mu_n(mu_n, base, grid.dt_s) for mu_n in grid.mu_n]
        mu0[:, k] = by_source[source]
        own = calibration_base(grid, model)
        check[:, k] = [mu_n_from_mu0(own.replace(mu0=m), grid.dt_s) for m in mu0[:, k]]
    return xr.Dataset(
        {"mu0": (("mu_n", "model"), mu0, {"units": "1", "long_name": "reference friction coefficient mu0 "
                                           "(60 MPa, 400 mm/s, 20 degC)"}),
         "mu_n_check": (("mu_n", "model"), check, {"units": "1", "long_name": "mu_n of eq 4-1 (T05) with this mu0 "
                                                   "and this model"})},
        coords={"mu_n": ("mu_n", np.asarray(grid.mu_n), {"units": "1", "long_name": "nominal friction coefficient"}),
                "model": ("model", list(grid.models))},
        attrs={"mu0_calibration": calibration, "phi_mm": grid.phi_mm},
    )
