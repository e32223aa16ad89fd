"""The ``spectra:`` / ``design:`` config sections -> grid and options (schema defaults = the thesis study).

Bearing-wide values (pressure, T0, dt) come from the shared ``model:`` section;
the slider is ``spectra.phi_mm`` (100 mm, section 4.3).
"""

from __future__ import annotations

from ..bearing.law_file import heat_partition_override, open_law
from .grid import SpectraGrid


def spectra_options(cfg: dict) -> dict:
    """The ``spectra`` section of a validated config (or the section itself).

    Its defaults (the thesis study) are in the workflow schema, which fills them before a rule runs.
    """
    return cfg["spectra"] if "spectra" in cfg else cfg


def design_options(cfg: dict) -> dict:
    """The ``design`` section of a validated config (defaults filled by the workflow schema)."""
    return cfg["design"]


def bearing_law(model_cfg: dict):
    """(law, heat partition) of the ``model`` section: ``model.law`` a law name or a law file
    (``dcfpb.bearing.law_file``; its heat_partition, if any, replaces ``model.heat_partition``, default 1)."""
    law, lf = open_law(model_cfg["law"])
    return law, float(heat_partition_override(lf).get("heat_partition", model_cfg["heat_partition"]))


def grid_from_config(cfg: dict, Tb_s=None) -> SpectraGrid:
    """SpectraGrid of the ``spectra`` section with pressure/T0/dt of ``model`` (ValueError names the bad key).

    Tb_s: the isolation periods (s) instead of ``spectra.Tb_s``, for a rule that runs some periods of the grid
    and does not read the list.
    """
    opt = spectra_options(cfg)
    model = cfg["model"]
    law, heat_partition = bearing_law(model)
    try:
        return SpectraGrid(
            mu_n=tuple(opt["mu_n"]),
            Tb_s=tuple(opt["Tb_s"] if Tb_s is None else Tb_s),
            phi_mm=float(opt["phi_mm"]),
            pressure_mpa=float(model["pressure_mpa"]),
            T0_c=float(model["T0_c"]),
            dt_s=float(model["dt_s"]),
            grid_spacing_1d_mm=float(opt["grid_spacing_1d_mm"]),
            grid_spacing_2d_mm=float(opt["grid_spacing_2d_mm"]),
            grid_extent_mm=float(opt["grid_extent_mm"]),
            vertical_ratio=float(opt["vertical_limit_ratio"]),
            models=tuple(opt["models"]),
            law=law,
            heat_partition=heat_partition,
        )
    except (TypeError, ValueError) as exc:
        raise ValueError(f"config spectra: {exc}") from None
