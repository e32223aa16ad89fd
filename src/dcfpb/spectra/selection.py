"""Optimum (Tb, mu_n) selection: minimise both d_1D and a_1D within the limits (sections 4.6.1, 4.7.1 c).

The thesis picks its optima by eye ("minimization of both superstructure
acceleration and the displacement of the isolation layer").  The coded rule,
applied identically to every class and Tb:

1. candidates: grid cells whose class-mean d_1D satisfies mu_n < d_1D/(2 Rs) < 0.15
   (section 4.3; optionally also d_1D <= d_max for the design procedure);
2. utopia point: (d*, a*) = the smallest d_1D and the smallest a_1D among the candidates;
3. score = sqrt(((d - d*)/d*)^2 + ((a - a*)/a*)^2), the distance to the utopia
   point in relative (dimensionless) excess; the candidate with the smallest
   score is the optimum (ties: the smaller mu_n, then the smaller Tb).

Minimising a distance to the utopia point always returns a Pareto-optimal
candidate (no other candidate has both a smaller d and a smaller a).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..audit.provenance.attributes import required_attr
from .grid import within_limits

if TYPE_CHECKING:
    import xarray as xr

RULE = (
    "utopia distance: among cells with mu_n < d_1D/(2Rs) < 0.15 pick min sqrt(((d-d*)/d*)^2 + ((a-a*)/a*)^2), "
    "d*, a* = smallest admissible class-mean d_1D and a_1D"
)


def utopia_scores(d, a, admissible) -> np.ndarray:
    """Relative distance of every candidate to the utopia point (NaN where not admissible)."""
    d = np.asarray(d, dtype=float)
    a = np.asarray(a, dtype=float)
    ok = np.asarray(admissible, dtype=bool) & np.isfinite(d) & np.isfinite(a) & (d > 0) & (a > 0)
    score = np.full(d.shape, np.nan)
    if not ok.any():
        return score
    d_star, a_star = d[ok].min(), a[ok].min()
    score[ok] = np.hypot((d[ok] - d_star) / d_star, (a[ok] - a_star) / a_star)
    return score


def select_optimum(d, a, admissible):
    """Flat index (into the raveled inputs, C order) of the optimum, or None if no cell is admissible.

    Ties are broken by the lowest flat index; with inputs shaped (mu_n, Tb) or (mu_n,)
    that is the smaller mu_n first.
    """
    score = utopia_scores(d, a, admissible).ravel()
    if not np.isfinite(score).any():
        return None
    best = np.nanmin(score)
    return int(np.flatnonzero(score <= best + 1e-12 * max(1.0, best))[0])


def pareto_mask(d, a, admissible) -> np.ndarray:
    """True for admissible cells not dominated by another admissible cell (smaller-or-equal d and a, one strictly)."""
    d = np.asarray(d, dtype=float).ravel()
    a = np.asarray(a, dtype=float).ravel()
    ok = np.asarray(admissible, dtype=bool).ravel() & np.isfinite(d) & np.isfinite(a)
    out = np.zeros(d.size, dtype=bool)
    idx = np.flatnonzero(ok)
    for i in idx:
        dom = (d[idx] <= d[i]) & (a[idx] <= a[i]) & ((d[idx] < d[i]) | (a[idx] < a[i]))
        out[i] = not dom.any()
    return out.reshape(np.shape(admissible))


def fine_optimum(cs: xr.Dataset, cls: str, tb: float, selection_mu_n) -> int | None:
    """Index into cs.mu_n of the utopia-rule optimum among the ``selection_mu_n`` values (None: no admissible)."""
    c = cs.sel(class_name=cls, Tb_s=float(tb))
    mus = c["mu_n"].values
    pick = np.isin(np.round(mus, 6), np.round(np.asarray(selection_mu_n, dtype=float), 6))
    if not pick.any():
        return None
    d, a = c["d_1d_mm"].values, c["a_1d_g"].values
    ok = (
        within_limits(
            d, mus, float(c["Rs_mm"]), required_attr(cs, "vertical_ratio", "the upper Dd/(2 Rs) limit of section 4.3")
        )
        & pick
    )
    return select_optimum(d, a, ok)
