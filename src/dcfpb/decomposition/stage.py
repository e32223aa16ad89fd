"""Pipeline helpers of the decomposition stage: the bearing and the variants from the config."""
from __future__ import annotations

from ..model import BearingModel
from .study import bis_variants

MODEL_KEYS = ("phi_mm", "Rs_mm", "mu0", "pressure_mpa", "T0_c")


def bearing_from_config(model_cfg: dict) -> BearingModel:
    """The study bearing from the config's ``model`` section (phi_mm, Rs_mm, mu0, pressure_mpa, T0_c, model)."""
    missing = [k for k in MODEL_KEYS if k not in model_cfg]
    if missing:
        raise ValueError(f"config model: missing {missing} (expected {', '.join(MODEL_KEYS)})")
    kw = {k: float(model_cfg[k]) for k in MODEL_KEYS}
    return BearingModel(model=str(model_cfg.get("model", "simplified")), **kw)


def variants_from_config(cfg: dict) -> dict[str, BearingModel]:
    """Base bearing (``model``) + the Table 3-5 variants of ``decomposition.database.bis``."""
    bis = cfg["decomposition"].get("database", {}).get("bis", {})
    return bis_variants(bearing_from_config(cfg["model"]), bis.get("mu0", []), bis.get("Rs_mm", []),
                        bis.get("phi_mm", []))


def variant_groups(models: dict[str, BearingModel], base: BearingModel) -> dict[str, list[str]]:
    """Labels of the bearings differing from the base in mu0 / Rs / phi only (base included), sorted by value."""
    out = {}
    for attr in ("mu0", "Rs_mm", "phi_mm"):
        others = [a for a in ("mu0", "Rs_mm", "phi_mm") if a != attr]
        keep = [(getattr(m, attr), k) for k, m in models.items()
                if all(getattr(m, o) == getattr(base, o) for o in others)]
        out[attr] = [k for _, k in sorted(keep)]
    return out
