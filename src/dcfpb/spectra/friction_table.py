"""mu_n -> mu0 of the spectra bearings (Table 4-7 analogue, section 4.3, eq 4-1).

mu0 is found once per config by ``dcfpb.bearing.mu0_source.mu0_for_mu_n`` and reused
for every Tb and record.  Both sources are always tabulated, so the tables can
show them side by side: "thesis" (the published points of Table 4-9's mu0 row,
interpolated between them, the end segment extended and flagged beyond them)
and "calibrated" (our T05 run, 60 MPa, 400 mm/s, +-200 mm, per model; the T05
protocol is displacement controlled, so Rs does not enter mu_n).  ``mu0`` is
the configured source's value, the one the spectra runs use.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..bearing.calibration import mu_n_from_mu0
from ..bearing.model import BearingModel
from ..bearing.mu0_source import MU0_SOURCES, mu0_for_mu_n
from .grid import SpectraGrid

CALIBRATIONS = ("per_model", "simplified")


def calibration_base(grid: SpectraGrid, model: str) -> BearingModel:
    """Bearing on which the T05 calibration of ``model`` runs (slider phi_mm; 1D monitor spacing if precise)."""
    spacing = grid.grid_spacing_1d_mm if model == "precise" else None
    return BearingModel(
        phi_mm=grid.phi_mm,
        model=model,
        T0_c=grid.T0_c,
        grid_spacing_mm=spacing,
        grid_extent_mm=grid.grid_extent_mm,
        law=grid.law,
        heat_partition=grid.heat_partition,
    )


_MU0_REF = "reference friction coefficient mu0 (60 MPa, 400 mm/s, 20 degC)"


def _thesis_point_mu0(grid: SpectraGrid, mu0_source: str) -> tuple[np.ndarray, list, np.ndarray]:
    """(mu0, basis, extrapolated) per mu_n from the thesis points (Table 4-9 mu0 row, section 2.4.4)."""
    # a mu_n the points refuse is NaN with the reason in its basis; fatal only when the runs use these points
    n_mu = len(grid.mu_n)
    thesis = np.full(n_mu, np.nan)
    basis, extrapolated = [], np.zeros(n_mu, dtype=bool)
    for i, mu_n in enumerate(grid.mu_n):
        try:
            r = mu0_for_mu_n(mu_n, grid.phi_mm, "thesis", calibration_base(grid, "simplified"))
        except ValueError as exc:
            if mu0_source == "thesis":
                raise ValueError(
                    f"spectra mu_n {mu_n:g} (phi {grid.phi_mm:g} mm), mu0 source 'thesis': {exc}"
                ) from None
            basis.append(f"refused: {exc}")
            continue
        thesis[i], extrapolated[i] = r.mu0, r.extrapolated
        basis.append(r.basis)
    return thesis, basis, extrapolated


def _calibrated_mu0(grid: SpectraGrid, calibration: str) -> np.ndarray:
    """mu0 (mu_n, model) by our T05 calibration (section 2.4.4): each model's own, or the simplified one for all."""
    calibrated = np.zeros((len(grid.mu_n), len(grid.models)))
    by_source: dict[str, list[float]] = {}
    for k, model in enumerate(grid.models):
        source = model if calibration == "per_model" else "simplified"
        if source not in by_source:
            base = calibration_base(grid, source)
            by_source[source] = [
                mu0_for_mu_n(mu_n, grid.phi_mm, "calibrated", base, grid.dt_s).mu0 for mu_n in grid.mu_n
            ]
        calibrated[:, k] = by_source[source]
    return calibrated


def _t05_checks(grid: SpectraGrid, by_name: dict, like: np.ndarray) -> dict[str, np.ndarray]:
    """{source: mu_n (mu_n, model)} each model reproduces on T05 (eq 4-1) with that source's mu0; NaN: no mu0."""
    checks = {name: np.full_like(like, np.nan) for name in by_name}
    for name, vals in by_name.items():
        for k, model in enumerate(grid.models):
            own = calibration_base(grid, model)
            checks[name][:, k] = [
                mu_n_from_mu0(own.replace(mu0=m), grid.dt_s) if np.isfinite(m) else np.nan for m in vals[:, k]
            ]
    return checks


def _thesis_variables(thesis, basis, extrapolated, mu0_source: str) -> dict:
    """The thesis-source variables of the table: mu0, its basis and whether it is extrapolated."""
    return {
        "mu0_thesis": (
            "mu_n",
            thesis,
            {
                "units": "1",
                "long_name": f"{_MU0_REF} from the thesis's published points "
                "(Table 4-9 mu0 row, section 2.4.4; dcfpb/data/thesis/thesis_mu0.csv)",
            },
        ),
        "mu0_thesis_basis": (
            "mu_n",
            basis,
            {"long_name": "published | interpolated | proportional | extrapolated | refused: reason"},
        ),
        "mu0_extrapolated": (
            "mu_n",
            extrapolated if mu0_source == "thesis" else np.zeros(len(thesis), dtype=bool),
            {
                "units": "1",
                "long_name": "mu0 used by the runs lies outside the published points "
                "(extended end segment / proportional rule)",
            },
        ),
        "mu0_thesis_extrapolated": (
            "mu_n",
            extrapolated,
            {"units": "1", "long_name": "thesis-source mu0 outside the published points"},
        ),
    }


def _check_variables(check, checks: dict) -> dict:
    """The T05 checks of eq 4-1: with the mu0 the runs use, and with either source's."""
    return {
        "mu_n_check": (
            ("mu_n", "model"),
            check,
            {"units": "1", "long_name": "mu_n of eq 4-1 (T05) with the mu0 used by the runs and this model"},
        ),
        "mu_n_check_thesis": (
            ("mu_n", "model"),
            checks["thesis"],
            {"units": "1", "long_name": "mu_n of eq 4-1 (T05) our model gives with the thesis mu0"},
        ),
        "mu_n_check_calibrated": (
            ("mu_n", "model"),
            checks["calibrated"],
            {"units": "1", "long_name": "mu_n of eq 4-1 (T05) with the calibrated mu0"},
        ),
    }


def mu0_table(grid: SpectraGrid, calibration: str = "per_model", mu0_source: str = "thesis") -> xr.Dataset:
    """mu0(mu_n, model) of the configured ``mu0_source``, both sources beside, and the mu_n each model
    reproduces on T05 with the configured mu0 (eq 4-1).

    calibration: "per_model" (each model's own T05 run gives its calibrated mu0, so both
    models share the nominal mu_n) or "simplified" (the simplified model's mu0 is used for
    every model, as one printed Table 4-7 would).  The thesis mu0 is a property of the
    bearing, the same for every model.  Variables: ``mu0`` (used by the runs),
    ``mu0_thesis`` / ``mu0_thesis_basis`` / ``mu0_extrapolated`` (source "thesis",
    NaN with the reason in the basis where it refuses a mu_n), ``mu0_calibrated``,
    ``mu0_published`` (Table 4-9's printed mu0, NaN where the thesis prints none), ``mu_n_check``
    (and ``mu_n_check_thesis`` / ``mu_n_check_calibrated`` for either source).
    """
    if calibration not in CALIBRATIONS:
        raise ValueError(f"mu0 calibration {calibration!r}: expected one of {CALIBRATIONS}")
    if mu0_source not in MU0_SOURCES:
        raise ValueError(f"mu0 source {mu0_source!r}: expected one of {', '.join(MU0_SOURCES)}")
    thesis, basis, extrapolated = _thesis_point_mu0(grid, mu0_source)
    published = np.array([thesis[i] if b == "published" else np.nan for i, b in enumerate(basis)])
    calibrated = _calibrated_mu0(grid, calibration)
    by_name = {"thesis": np.repeat(thesis[:, None], len(grid.models), axis=1), "calibrated": calibrated}
    mu0 = by_name[mu0_source].copy()
    checks = _t05_checks(grid, by_name, mu0)
    return xr.Dataset(
        {
            "mu0": (
                ("mu_n", "model"),
                mu0,
                {"units": "1", "long_name": f"{_MU0_REF}, source {mu0_source!r} (used by the runs)"},
            ),
            **_thesis_variables(thesis, basis, extrapolated, mu0_source),
            "mu0_calibrated": (
                ("mu_n", "model"),
                calibrated,
                {"units": "1", "long_name": f"{_MU0_REF} by our T05 calibration (section 2.4.4, '{calibration}')"},
            ),
            "mu0_published": (
                "mu_n",
                published,
                {
                    "units": "1",
                    "long_name": "mu0 printed by the thesis for this mu_n (Table 4-9 mu0 row; NaN: not printed)",
                },
            ),
            **_check_variables(checks[mu0_source], checks),
        },
        coords={
            "mu_n": ("mu_n", np.asarray(grid.mu_n), {"units": "1", "long_name": "nominal friction coefficient"}),
            "model": ("model", list(grid.models)),
        },
        attrs={"mu0_source": mu0_source, "mu0_calibration": calibration, "phi_mm": grid.phi_mm},
    )


def with_mu0_source(table: xr.Dataset, mu0_source: str) -> xr.Dataset:
    """``table`` (a ``mu0_table``) with ``mu0`` switched to the other source's values, for the runs of that source.

    ``mu_n_check`` becomes that source's T05 check; a thesis mu0 the source refused stays NaN,
    and the runs skip that mu_n.
    """
    if mu0_source not in MU0_SOURCES:
        raise ValueError(f"mu0 source {mu0_source!r}: expected one of {', '.join(MU0_SOURCES)}")
    out = table.copy(deep=True)
    if mu0_source == "thesis":
        vals = np.repeat(table["mu0_thesis"].values[:, None], table.sizes["model"], axis=1)
        out["mu0_extrapolated"] = table["mu0_thesis_extrapolated"].copy()
    else:
        vals = table["mu0_calibrated"].values.copy()
        out["mu0_extrapolated"] = xr.zeros_like(table["mu0_thesis_extrapolated"])
    out["mu0"] = (
        ("mu_n", "model"),
        vals,
        {
            **table["mu0"].attrs,
            "long_name": table["mu0"]
            .attrs["long_name"]
            .replace(f"source {table.attrs['mu0_source']!r}", f"source {mu0_source!r}"),
        },
    )
    out["mu_n_check"] = table[f"mu_n_check_{mu0_source}"].copy()
    out.attrs["mu0_source"] = mu0_source
    return out
