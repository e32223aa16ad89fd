"""The equivalent lateral force estimate of the design displacement of a friction pendulum (ASCE 7-16 17.5).

At displacement D (mm) a friction pendulum of friction mu and effective radius R_eff (2 Rs for a DCFP
bearing) has the effective stiffness k = W (1 / R_eff + mu / D), the effective period
T_M = 2 pi sqrt(W / (k g)) = 2 pi sqrt(D / (g (mu + D / R_eff))) (Eq 17.5-2) and the effective damping
beta = 2 mu / (pi (mu + D / R_eff)) (the loop 4 mu W D over 2 pi k D^2).  The displacement is the fixed
point of D = g Sa(T_M) T_M^2 / (4 pi^2 B_M) (Eq 17.5-1, Sa from the target spectrum: g S_M1 T_M / (4 pi^2
B_M) on its 1/T branch).
"""

from __future__ import annotations

import math

from ..bearing.constants import G_MM_S2
from .lambdas import CodeInputError, damping_coefficient


def effective_period_s(D_mm: float, mu: float, R_eff_mm: float) -> float:
    """T_M (s) of a friction pendulum at displacement D (Eq 17.5-2)."""
    return 2.0 * math.pi * math.sqrt(D_mm / (G_MM_S2 * (mu + D_mm / R_eff_mm)))


def effective_damping(D_mm: float, mu: float, R_eff_mm: float) -> float:
    """beta_M (fraction) of a friction pendulum at displacement D."""
    return 2.0 * mu / (math.pi * (mu + D_mm / R_eff_mm))


def design_displacement(target, mu: float, R_eff_mm: float, tol: float = 1e-6, max_iter: int = 200) -> dict:
    """{D_M_mm, T_M_s, beta_M, B_M} at the fixed point of Eq 17.5-1 for the target spectrum."""
    if not (math.isfinite(mu) and mu > 0 and math.isfinite(R_eff_mm) and R_eff_mm > 0):
        raise CodeInputError(f"design displacement: mu {mu!r}, R_eff {R_eff_mm!r} mm: expected positive values")
    D = 0.5 * R_eff_mm * mu + 100.0
    for _ in range(max_iter):
        T = effective_period_s(D, mu, R_eff_mm)
        beta = effective_damping(D, mu, R_eff_mm)
        B = damping_coefficient(beta)
        D_new = G_MM_S2 * float(target.sa_g(T)) * T * T / (4.0 * math.pi**2 * B)
        if abs(D_new - D) <= tol * max(D, 1.0):
            D = D_new
            break
        D = 0.5 * (D + D_new)  # damped: the fixed point map is steep where beta changes fast
    T = effective_period_s(D, mu, R_eff_mm)
    beta = effective_damping(D, mu, R_eff_mm)
    return {"D_M_mm": D, "T_M_s": T, "beta_M": beta, "B_M": damping_coefficient(beta)}
