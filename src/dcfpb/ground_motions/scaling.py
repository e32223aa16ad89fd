"""Amplitude scaling of a record pair to a target PGV of C1 (chapters 2-3: 250/500/750/1000 mm/s)."""

from __future__ import annotations

import numpy as np

from dcfpb.bearing.intensity import velocity_mm_s


def pgv_scale_factor(acc_c1_g: np.ndarray, dt_s: float, target_pgv_mm_s: float) -> float:
    """Factor f so that PGV(f * acc_c1_g) = target_pgv_mm_s (trapezoidal velocity, mm/s)."""
    if not target_pgv_mm_s > 0:
        raise ValueError(f"target PGV must be > 0 mm/s, got {target_pgv_mm_s}")
    pgv = float(np.max(np.abs(velocity_mm_s(acc_c1_g, dt_s)))) if len(acc_c1_g) else 0.0
    if pgv == 0.0:
        raise ValueError("cannot scale a record whose C1 has zero PGV")
    return target_pgv_mm_s / pgv


def scale_pair(
    acc_c1_g: np.ndarray, acc_c2_g: np.ndarray, dt_s: float, target_pgv_mm_s: float
) -> tuple[float, np.ndarray, np.ndarray]:
    """``(factor, f*acc_c1_g, f*acc_c2_g)``: the same factor on both components, so C1 reaches the target."""
    f = pgv_scale_factor(acc_c1_g, dt_s, target_pgv_mm_s)
    return f, f * np.asarray(acc_c1_g, dtype=np.float64), f * np.asarray(acc_c2_g, dtype=np.float64)
