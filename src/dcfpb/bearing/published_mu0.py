"""The thesis's published mu_n -> mu0 points (Table 4-9, section 2.4.4): read, checked, and mu0 taken from them."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import thesis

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
