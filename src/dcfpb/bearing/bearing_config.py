"""The study bearing from the pipeline config's shared ``model`` section.

Every stage that simulates "the" bearing of config/config.yaml (decomposition, chapter 2.5 and the
appendices) builds it here, so they cannot disagree about which keys count.
"""

from __future__ import annotations

from .model import BearingModel

MODEL_KEYS = ("phi_mm", "Rs_mm", "mu0", "pressure_mpa", "T0_c")


def bearing_from_config(model_cfg: dict) -> BearingModel:
    """The study bearing from the config's ``model`` section (phi_mm, Rs_mm, mu0, pressure_mpa, T0_c, model)."""
    missing = [k for k in (*MODEL_KEYS, "model") if k not in model_cfg]
    if missing:
        raise ValueError(f"config model: missing {missing} (expected {', '.join(MODEL_KEYS)}, model)")
    kw = {k: float(model_cfg[k]) for k in MODEL_KEYS}
    return BearingModel(model=str(model_cfg["model"]), **kw)
