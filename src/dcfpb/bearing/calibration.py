"""Nominal friction coefficient mu_n <-> reference mu0 (section 2.4.4, eq 4-1).

mu_n is the mean friction coefficient at the zero-displacement points e and f
(third cycle: t = 5T/2 and t = 3T) of the T05 dependency test of Table 2-2
(``dcfpb.bearing.t05``: protocol, pressure and the model's mu at the points, the one
implementation).  At those points the velocity is the peak velocity and the
restoring force of the curvature is zero, so mu = Ff / N there; the model value
is mu of eq 2-7 at that step.

A bearing labelled by mu_n (chapter 4, Appendix B) gets its mu0 from
``mu0_for_mu_n``, the one switch between the thesis's published points
(source "thesis", ``thesis_mu0``) and our T05 calibration (source
"calibrated", ``mu0_from_mu_n``).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import thesis
from ..audit.provenance.attributes import MissingAttributeError, required_attr, source_of
from .constants import DT_S
from .friction import THESIS
from .model import BearingModel
from .t05 import mu_at_points, mu_n_of_points


def mu_n_from_mu0(model: BearingModel, dt_s: float = DT_S) -> float:
    """mu_n = (mu(e) + mu(f)) / 2 on the T05 protocol for the model's mu0 (eq 4-1)."""
    if model.model == "constant":
        return model.mu0
    return mu_n_of_points(mu_at_points(model, ("e", "f"), dt_s))


def mu0_from_mu_n(mu_n: float, model: BearingModel, dt_s: float = DT_S, tol: float = 1e-7) -> float:
    """The mu0 whose T05 points e, f average to mu_n (inverse of ``mu_n_from_mu0``, Brent's method)."""
    if mu_n <= 0:
        raise ValueError(f"mu_n must be positive, got {mu_n}")
    if model.model == "constant":
        return mu_n

    def gap(mu0):
        return mu_n_from_mu0(model.replace(mu0=mu0), dt_s) - mu_n

    lo, hi = mu_n, 2.0 * mu_n
    while gap(hi) < 0:
        lo, hi = hi, 2.0 * hi
        if hi > 10.0:
            raise ValueError(f"no mu0 <= 10 reproduces mu_n={mu_n} with this model")
    if gap(lo) > 0:
        lo = mu_n * 0.5
        above = gap(lo)
        if above > 0:
            raise ValueError(
                f"no mu0 between {lo:.4g} and {hi:.4g} reproduces mu_n={mu_n} with this model "
                f"on the T05 protocol (mu0={lo:.4g} already gives mu_n={above + mu_n:.4g})"
            )
    from scipy.optimize import brentq  # here: scipy.optimize is ~0.7 s of every job that imports this module

    return float(brentq(gap, lo, hi, xtol=tol))


# --------------------------------------------------------------------------- mu_n -> mu0, one switch
MU0_SOURCES = ("thesis", "calibrated")
"""Where mu0 of a bearing labelled by mu_n comes from (config ``friction.mu0_source``, CLI ``--mu0-source``).

``thesis``: the thesis's own published mu_n <-> mu0 points (``THESIS_MU0_CSV``: Table 4-9's mu0
row for phi100, section 2.4.4 for the phi200..phi600 sliders), used as inputs;
``calibrated``: our T05 calibration (``mu0_from_mu_n``, section 2.4.4, eq 4-1) with the model's
own friction and heat law, which needs a higher mu0 than the thesis for the same mu_n."""

THESIS_MU0_CSV = thesis.path("thesis_mu0.csv")
"""The published mu_n -> mu0 points, shipped with the package (found from any working directory)."""
THESIS_MU0_COLUMNS = ("phi_mm", "mu_n", "mu0", "specimen", "source", "note")
_SAME = 1e-9


@dataclass(frozen=True)
class Mu0:
    """mu0 for a nominal mu_n: the value, whether it lies outside the published points, and how it was found.

    basis: "published" (a thesis point), "interpolated" (between Table 4-9 points),
    "proportional" (mu_n x the one published mu0/mu_n ratio of the slider),
    "extrapolated" (beyond the end points of Table 4-9), "T05 calibration" or
    "constant model" (mu0 is the constant mu_n itself).
    """

    mu0: float
    extrapolated: bool
    source: str
    basis: str


def thesis_mu0_points(path: str | Path | None = None) -> dict[float, list[tuple[float, float, str]]]:
    """Published (mu_n, mu0, source) per slider diameter phi_mm (mm), sorted by mu_n.

    Reads ``THESIS_MU0_CSV`` (Table 4-9's mu0 row for phi100; section 2.4.4: mu0 0.075 <-> mu_n
    0.043 for phi200/300/400 and Spec. M; phi600 of Table 3-5).  Checks every row: positive
    numbers, mu0 > mu_n (eq 2-7 at the T05 points e, f: gamma alpha beta < 1), no repeated
    (phi, mu_n), mu0 increasing with mu_n per slider; ValueError names the file and line.
    """
    path = Path(path) if path is not None else THESIS_MU0_CSV
    if not path.is_file():
        raise ValueError(f"{path}: published mu_n -> mu0 points not found (shipped in dcfpb/data/thesis/)")
    points: dict[float, list[tuple[float, float, str]]] = {}
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in THESIS_MU0_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(
                f"{path}: missing column(s) {', '.join(missing)}; expected {', '.join(THESIS_MU0_COLUMNS)}"
            )
        for line, row in enumerate(reader, start=2):
            try:
                phi, mu_n, mu0 = (float(row[k]) for k in ("phi_mm", "mu_n", "mu0"))
            except (TypeError, ValueError):
                raise ValueError(f"{path}: line {line}: phi_mm, mu_n and mu0 must be numbers") from None
            if not all(math.isfinite(v) and v > 0 for v in (phi, mu_n, mu0)):
                raise ValueError(f"{path}: line {line}: phi_mm, mu_n and mu0 must be positive")
            if mu0 <= mu_n:
                raise ValueError(
                    f"{path}: line {line}: mu0 {mu0:g} <= mu_n {mu_n:g}; eq 2-7 gives mu0 > mu_n "
                    "(heating lowers mu below mu0 at the T05 points e and f)"
                )
            pts = points.setdefault(phi, [])
            if any(abs(p[0] - mu_n) < _SAME for p in pts):
                raise ValueError(f"{path}: line {line}: mu_n {mu_n:g} repeated for phi {phi:g} mm")
            pts.append((mu_n, mu0, str(row["source"] or "").strip()))
    for phi, pts in points.items():
        pts.sort()
        if any(b[1] <= a[1] for a, b in zip(pts, pts[1:], strict=False)):
            raise ValueError(f"{path}: mu0 of phi {phi:g} mm does not increase with mu_n: {[p[:2] for p in pts]}")
    return points


def thesis_mu0(mu_n: float, phi_mm: float, path: str | Path | None = None) -> Mu0:
    """mu0 of a phi_mm slider with nominal mu_n from the thesis's published points (Table 4-9, section 2.4.4).

    * a published point: exactly its mu0;
    * several points (phi100, Table 4-9): piecewise-linear in mu_n between them; beyond the end
      points the end segment is extended and the result flagged ``extrapolated`` (the spectra
      grid's mu_n 0.12 lies above Table 4-9's 0.105);
    * one point (phi200..phi600, section 2.4.4: mu0 0.075 <-> mu_n 0.043): it fixes only a
      ratio, so mu0 = mu_n x 0.075 / 0.043, flagged ``extrapolated`` away from mu_n 0.043.
    ValueError (with what to use instead) for a slider without published points, or where the
    extension gives mu0 <= mu_n, which eq 2-7 rules out.
    """
    if not (math.isfinite(mu_n) and mu_n > 0):
        raise ValueError(f"mu_n must be a positive number, got {mu_n}")
    points = thesis_mu0_points(path)
    pts = next((p for phi, p in points.items() if abs(phi - float(phi_mm)) < _SAME), None)
    if pts is None:
        raise ValueError(
            f"no published mu0 for a phi {phi_mm:g} mm slider (the thesis gives mu_n -> mu0 for phi "
            f"{', '.join(f'{p:g}' for p in sorted(points))} mm); use mu0 source 'calibrated' "
            "(T05 calibration) or give mu0 itself"
        )
    for p_mu_n, p_mu0, _ in pts:
        if abs(p_mu_n - mu_n) < _SAME:
            return Mu0(p_mu0, False, "thesis", "published")
    lo, hi = pts[0][0], pts[-1][0]
    if len(pts) == 1:
        mu0, basis = mu_n * pts[0][1] / pts[0][0], "proportional"
    elif lo < mu_n < hi:
        mu0 = float(np.interp(mu_n, [p[0] for p in pts], [p[1] for p in pts]))
        basis = "interpolated"
    else:
        (x0, y0, _), (x1, y1, _) = (pts[0], pts[1]) if mu_n < lo else (pts[-2], pts[-1])
        mu0, basis = y0 + (y1 - y0) * (mu_n - x0) / (x1 - x0), "extrapolated"
    if mu0 <= mu_n:
        raise ValueError(
            f"mu_n {mu_n:g} is outside the published points of phi {phi_mm:g} mm (mu_n {lo:g}..{hi:g}) "
            f"and extending them gives mu0 {mu0:.4g} <= mu_n, which eq 2-7 rules out; use mu0 source "
            "'calibrated' or give mu0 itself"
        )
    return Mu0(float(mu0), not (lo <= mu_n <= hi), "thesis", basis)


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


def trend_line_intercept(t_s, mu) -> float:
    """Least-squares straight line through (t, mu), value at t = 0: the mu0 method of Fig 2-30."""
    t = np.asarray(t_s, dtype=float)
    m = np.asarray(mu, dtype=float)
    ok = np.isfinite(t) & np.isfinite(m)
    slope, intercept = np.polyfit(t[ok], m[ok], 1)
    return float(intercept)
