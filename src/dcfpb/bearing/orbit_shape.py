"""Orbit shape factor C of a planar orbit (thesis section 3.2.3, eqs 3-1..3-3, Table 3-3).

    A   = sum_i 1/2 |x_i y_{i+1} - x_{i+1} y_i|      (eq 3-1, cumulative swept area, mm^2)
    r_a = 2 A / D_t                                   (eq 3-2, average radius, mm)
    C   = r_a / (d_max / 2)                           (eq 3-3)

D_t is the total path length and d_max the largest distance between two
points of the orbit.  Points closer to the origin than ``inner_fraction`` x
D_max (D_max = largest distance from the origin) are excluded; a pair
(i, i+1) contributes to A and D_t only when both points are kept, so the
jump across an excluded stretch is not counted as path.  d_max is taken over
the kept points.  Circle -> 1 (a sampled N-gon gives cos(pi/N)), straight
line through the origin -> 0, ellipse a x b (b >= inner_fraction*a) ->
2 pi b / perimeter (0.469 for 400 x 133 mm).
"""

from __future__ import annotations

import numpy as np


def orbit_shape_factor(x: np.ndarray, y: np.ndarray, inner_fraction: float = 0.2) -> float:
    """Circular degree factor C (eqs 3-1..3-3) of the orbit (x_i, y_i) in mm; 0 <= C <~ 1.

    Returns 0.0 for an orbit with no kept segment (e.g. all points at the origin).
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError(f"orbit x and y must be 1-D arrays of equal length, got {x.shape} and {y.shape}")
    if not 0.0 <= inner_fraction < 1.0:
        raise ValueError(f"inner_fraction must be in [0, 1), got {inner_fraction}")
    r = np.hypot(x, y)
    if x.size < 2 or r.max() == 0.0:
        return 0.0
    kept = r >= inner_fraction * r.max()
    pair = kept[:-1] & kept[1:]
    if not pair.any():
        return 0.0
    area = 0.5 * np.abs(x[:-1] * y[1:] - x[1:] * y[:-1])[pair].sum()  # eq 3-1
    path = np.hypot(np.diff(x), np.diff(y))[pair].sum()
    if path == 0.0:
        return 0.0
    r_a = 2.0 * area / path  # eq 3-2
    d_max = max_pairwise_distance(x[kept], y[kept])
    return float(r_a / (d_max / 2.0)) if d_max > 0 else 0.0  # eq 3-3


def max_pairwise_distance(x: np.ndarray, y: np.ndarray) -> float:
    """Largest distance between two of the points (mm): rotating calipers on the convex hull."""
    pts = _unique_points(x, y)
    if len(pts) < 2:
        return 0.0
    hull = _hull_points(pts)
    if len(hull) <= 3:
        return float(max(np.hypot(*(p - q)) for p in hull for q in hull))
    return _calipers(hull)


def _unique_points(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The distinct points (x, y), sorted by x then y: ``np.unique(..., axis=0)`` in a fifth of its time."""
    order = np.lexsort((y, x))
    pts = np.column_stack([x[order], y[order]])
    keep = np.ones(len(pts), dtype=bool)
    keep[1:] = (pts[1:] != pts[:-1]).any(axis=1)
    return pts[keep]


def _calipers(hull: np.ndarray) -> float:
    # hull vertices in counter-clockwise order; for each edge advance the antipodal vertex
    # while the triangle area (distance from the edge) grows
    n = len(hull)
    hx, hy = hull[:, 0].tolist(), hull[:, 1].tolist()

    def area2(i: int, k: int, m: int) -> float:
        return abs((hx[k] - hx[i]) * (hy[m] - hy[i]) - (hy[k] - hy[i]) * (hx[m] - hx[i]))

    best, j = 0.0, 1
    for i in range(n):
        k = (i + 1) % n
        while area2(i, k, (j + 1) % n) > area2(i, k, j):
            j = (j + 1) % n
        best = max(best, (hx[i] - hx[j]) ** 2 + (hy[i] - hy[j]) ** 2, (hx[k] - hx[j]) ** 2 + (hy[k] - hy[j]) ** 2)
    return float(np.sqrt(best))


def _hull_points(pts: np.ndarray) -> np.ndarray:
    from scipy.spatial import ConvexHull, QhullError

    if len(pts) < 3:
        return pts
    try:
        return pts[ConvexHull(pts).vertices]
    except QhullError:
        # collinear points: the two extremes along the principal axis are the diameter
        centred = pts - pts.mean(axis=0)
        axis = np.linalg.svd(centred, full_matrices=False)[2][0]
        proj = centred @ axis
        return pts[[int(np.argmin(proj)), int(np.argmax(proj))]]
