"""Pipeline helpers of the decomposition stage: the bearing and the variants from the config."""

from __future__ import annotations

from ..bearing.bearing_config import MODEL_KEYS, bearing_from_config
from ..bearing.model import BearingModel
from .study import bis_variants

__all__ = ["MODEL_KEYS", "bearing_from_config", "variant_groups", "variants_from_config"]


def variants_from_config(cfg: dict) -> dict[str, BearingModel]:
    """Base bearing (``model``) + the Table 3-5 variants of ``decomposition.database.bis``."""
    bis = cfg["decomposition"]["database"]["bis"]
    return bis_variants(bearing_from_config(cfg["model"]), bis["mu0"], bis["Rs_mm"], bis["phi_mm"])


def variant_groups(models: dict[str, BearingModel], base: BearingModel) -> dict[str, list[str]]:
    """Labels of the bearings differing from the base in mu0 / Rs / phi only (base included), sorted by value."""
    out = {}
    for attr in ("mu0", "Rs_mm", "phi_mm"):
        others = [a for a in ("mu0", "Rs_mm", "phi_mm") if a != attr]
        keep = [
            (getattr(m, attr), k) for k, m in models.items() if all(getattr(m, o) == getattr(base, o) for o in others)
        ]
        out[attr] = [k for _, k in sorted(keep)]
    return out
