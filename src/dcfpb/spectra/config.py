"""The ``spectra:`` / ``design:`` config sections -> grid and options (defaults = the thesis study).

Bearing-wide values (pressure, T0, dt) come from the shared ``model:`` section;
the slider is ``spectra.phi_mm`` (100 mm, section 4.3).
"""

from __future__ import annotations

import copy

from ..constants import DT_S
from ..law_file import is_law_file, read_law_file
from .grid import CLASSES_DEFAULT, MU_N_DEFAULT, TB_DEFAULT_S, SpectraGrid

DEFAULTS = {
    "mu_n": list(MU_N_DEFAULT),
    "Tb_s": list(TB_DEFAULT_S),
    "phi_mm": 100.0,
    "classes": list(CLASSES_DEFAULT),
    "models": ["simplified", "precise"],
    "precise_classes": ["NF65"],
    "mu0_calibration": "per_model",
    "grid_spacing_1d_mm": 10.0,
    "grid_spacing_2d_mm": 25.0,
    "grid_extent_mm": 1500.0,
    "vertical_limit_ratio": 0.15,
    "records_per_class": None,
    "batch_size": 400,
    "plot_Tb_s": [3, 6, 9],
    "plot_mu_n": [0.015, 0.045, 0.075],
    "table_4_9": {"class": "NF65", "Tb_s": 6.0, "thesis_table": "data/raw/thesis_table_4-2.csv"},
    "histories": {
        "model": "simplified",
        "fig_4_9": {"rsn": [1063], "Tb_s": 6.0, "mu_n": [0.015, 0.045, 0.075, 0.105]},
        "fig_4_10": {"rsn": [180, 182], "mu_n": 0.015, "Tb_s": [3, 6, 9]},
    },
    "fig_4_2_mu_n": 0.045,
}
DESIGN_DEFAULTS = {
    "table_Tb_s": [3, 6, 9],
    "model": "simplified",
    "example": {"class": "NF65", "d_max_mm": 400.0, "Ts_s": 0.5, "aspect": 2.0},
}


def _merge(dst: dict, src: dict) -> dict:
    out = copy.deepcopy(dst)
    for k, v in (src or {}).items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def spectra_options(cfg: dict) -> dict:
    """The ``spectra`` section (of the whole config or the section itself) over DEFAULTS."""
    sec = cfg.get("spectra", cfg) if isinstance(cfg, dict) else {}
    return _merge(DEFAULTS, sec)


def design_options(cfg: dict) -> dict:
    """The ``design`` section over DESIGN_DEFAULTS."""
    return _merge(DESIGN_DEFAULTS, (cfg or {}).get("design", {}) or {})


def bearing_law(model_cfg: dict):
    """(law, heat partition) of the ``model`` section: ``model.law`` a law name or a law file
    (``dcfpb.law_file``; its heat_partition, if any, replaces ``model.heat_partition``, default 1)."""
    spec = (model_cfg or {}).get("law", "thesis")
    lf = read_law_file(spec) if is_law_file(spec) else None
    law = lf.law if lf else spec
    hp = (
        lf.heat_partition
        if lf and lf.heat_partition is not None
        else float((model_cfg or {}).get("heat_partition", 1.0))
    )
    return law, hp


def grid_from_config(cfg: dict) -> SpectraGrid:
    """SpectraGrid of the ``spectra`` section with pressure/T0/dt of ``model`` (ValueError names the bad key)."""
    opt = spectra_options(cfg)
    model = cfg.get("model", {}) if isinstance(cfg, dict) else {}
    law, heat_partition = bearing_law(model)
    try:
        return SpectraGrid(
            mu_n=tuple(opt["mu_n"]),
            Tb_s=tuple(opt["Tb_s"]),
            phi_mm=float(opt["phi_mm"]),
            pressure_mpa=float(model.get("pressure_mpa", 60.0)),
            T0_c=float(model.get("T0_c", 20.0)),
            dt_s=float(model.get("dt_s", DT_S)),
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
