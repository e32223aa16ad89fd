"""Where the mu0 of a bearing labelled by mu_n comes from: the thesis's published points or our T05 calibration.

A bearing labelled by mu_n (chapter 4, Appendix B) gets its mu0 from
``mu0_for_mu_n``, the one switch between the thesis's published points
(source "thesis", ``dcfpb.bearing.published_mu0.thesis_mu0``) and our T05 calibration (source
"calibrated", ``dcfpb.bearing.calibration.mu0_from_mu_n``).  ``mu0_source_from_config`` and
``mu0_source_of`` read the source a config or a result file names.
"""

from __future__ import annotations

import math

import numpy as np

from ..audit.provenance.attributes import MissingAttributeError, required_attr, source_of
from .calibration import mu0_from_mu_n
from .constants import DT_S
from .friction import THESIS
from .model import BearingModel
from .published_mu0 import _SAME, Mu0, thesis_mu0

MU0_SOURCES = ("thesis", "calibrated")
"""Where mu0 of a bearing labelled by mu_n comes from (config ``friction.mu0_source``, CLI ``--mu0-source``).

``thesis``: the thesis's own published mu_n <-> mu0 points (``THESIS_MU0_CSV``: Table 4-9's mu0
row for phi100, section 2.4.4 for the phi200..phi600 sliders), used as inputs;
``calibrated``: our T05 calibration (``mu0_from_mu_n``, section 2.4.4, eq 4-1) with the model's
own friction and heat law, which needs a higher mu0 than the thesis for the same mu_n."""


def _law_name(model: BearingModel) -> str:
    return model.law if isinstance(model.law, str) else model.law.name


def _is_thesis_law(model: BearingModel) -> bool:
    return bool(np.array_equal(model.law_array(), THESIS.as_array()))


def mu0_for_mu_n(
    mu_n: float, phi_mm: float, source: str = "thesis", model: BearingModel | None = None, dt_s: float = DT_S
) -> Mu0:
    """The one place a nominal mu_n (eq 4-1) becomes the reference mu0 of eq 2-7 (60 MPa, 400 mm/s, 20 degC).

    source "thesis": ``thesis_mu0`` (published points of Table 4-9 / section 2.4.4, the rule for
    values between and beyond them); "calibrated": ``mu0_from_mu_n`` on the T05 protocol
    (section 2.4.4) with ``model`` (default: simplified model of a phi_mm slider; its phi_mm
    must equal phi_mm).  For ``model.model == "constant"`` mu0 is mu_n itself, whatever the source.
    """
    if source not in MU0_SOURCES:
        raise ValueError(f"mu0 source {source!r}: expected one of {', '.join(MU0_SOURCES)}")
    if not (math.isfinite(mu_n) and mu_n > 0):
        raise ValueError(f"mu_n must be a positive number, got {mu_n}")
    if model is not None and abs(model.phi_mm - float(phi_mm)) > _SAME:
        raise ValueError(f"model phi {model.phi_mm:g} mm differs from phi {phi_mm:g} mm")
    if model is not None and model.model == "constant":
        return Mu0(float(mu_n), False, source, "constant model")
    if source == "thesis":
        if model is not None and not _is_thesis_law(model):
            raise ValueError(
                f"the thesis's mu0 points belong to the thesis law, not to the {_law_name(model)} law; "
                "use mu0 source 'calibrated' (T05 with this law) or give mu0 itself"
            )
        return thesis_mu0(mu_n, phi_mm)
    base = model if model is not None else BearingModel(phi_mm=float(phi_mm))
    return Mu0(mu0_from_mu_n(mu_n, base, dt_s), False, "calibrated", "T05 calibration")


def model_for_mu_n(mu_n: float, mu0_source: str = "thesis", **kw) -> BearingModel:
    """Bearing labelled by the nominal mu_n (eq 4-1), its mu0 by ``mu0_for_mu_n``.

    ``kw`` are BearingModel fields (phi_mm, model, Rs_mm, ...).  mu0_source "thesis": the thesis's
    published mu_n -> mu0 points (Table 4-9, section 2.4.4); "calibrated": the mu0 that reproduces
    mu_n on the T05 protocol with this model (section 2.4.4).  For ``model="constant"`` mu0 is mu_n.
    Whether the thesis value was extrapolated is reported by ``mu0_for_mu_n``.
    """
    base = BearingModel(mu0=mu_n, **kw)
    return base.replace(mu0=mu0_for_mu_n(mu_n, base.phi_mm, mu0_source, model=base).mu0)


def mu0_source_from_config(cfg: dict | None) -> str:
    """``friction.mu0_source`` of a pipeline config (or of a ``config_subset``), the schema's default when absent."""
    from ..audit.config_schema import fill_defaults

    source = fill_defaults("friction", dict((cfg or {}).get("friction") or {}))["mu0_source"]
    if source not in MU0_SOURCES:
        raise ValueError(f"config friction.mu0_source {source!r}: expected one of {', '.join(MU0_SOURCES)}")
    return source


def mu0_source_of(ds) -> str:
    """The mu0 source a cube, mu0 table or history was run with: 'thesis' or 'calibrated' (its required
    attribute ``mu0_source``; ``mu0_source_from_config`` reads the same from a config)."""
    value = str(required_attr(ds, "mu0_source", "'thesis' or 'calibrated': where the runs' mu0 came from"))
    if value not in MU0_SOURCES:
        raise MissingAttributeError(f"{source_of(ds)}: mu0_source {value!r}: expected one of {', '.join(MU0_SOURCES)}")
    return value
