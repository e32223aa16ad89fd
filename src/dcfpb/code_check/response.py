"""Response histories of the isolated mass on the scaled suite at the upper bound, the lower bound and with the
explicit P-V-T law (2D, the project's rigid-mass model, ``dcfpb.bearing.simulate.simulate_sdof``).

The bounds are the code's bilinear idealisation: a constant friction coefficient mu_nominal lambda_max or
mu_nominal lambda_min (``model='constant'``); the explicit run keeps the law's pressure, velocity and
temperature dependence with its heating.  Each record is followed by ``tail_s`` of zeros so that the
residual displacement is the one the mass comes to rest at.  Per case: the suite mean of the peak
vector displacement (D_M, ASCE 7-16 17.6.3.4: the mean when at least seven pairs are used), of the
peak horizontal force over the weight and of the residual displacement.
"""

from __future__ import annotations

import numpy as np

from ..bearing.model import BearingModel
from ..bearing.simulate import simulate_sdof

CASES = ("upper", "lower", "explicit")


def case_model(bearing: BearingModel, case: str, mu_upper: float, mu_lower: float) -> BearingModel:
    """The bearing of one case: constant mu at a bound, or the bearing itself (explicit law)."""
    if case == "upper":
        return bearing.replace(model="constant", mu0=mu_upper)
    if case == "lower":
        return bearing.replace(model="constant", mu0=mu_lower)
    return bearing


def run_pair(model: BearingModel, pair: dict, dt_s: float, tail_s: float) -> dict:
    """One scaled pair through one case: peaks, residual and the x loop (mm, N)."""
    s = pair["scale_factor"]
    tail = np.zeros(int(round(tail_s / pair["dt_s"])))
    ax = np.concatenate([s * pair["acc_x_g"], tail])
    ay = np.concatenate([s * pair["acc_y_g"], tail])
    ds = simulate_sdof(ax, ay, pair["dt_s"], model, dt_s=dt_s)
    ux, uy = ds["ux"].values, ds["uy"].values
    fx, fy = ds["Fx"].values, ds["Fy"].values
    W = model.vertical_load_n
    return {
        "rsn": pair["rsn"],
        "d_max_mm": float(np.max(np.hypot(ux, uy))),
        "force_max_W": float(np.max(np.hypot(fx, fy)) / W),
        "residual_mm": float(np.hypot(ux[-1], uy[-1])),
        "T_max_C": float(np.nanmax(ds["T"].values)) if "T" in ds else float("nan"),
        "ux_mm": ux,
        "Fx_N": fx,
    }


def run_cases(bearing: BearingModel, suite: dict, mu_upper: float, mu_lower: float, dt_s: float, tail_s: float):
    """{case: {runs: [...], D_M_mm, force_max_W, residual_mm}} for the three cases."""
    out = {}
    for case in CASES:
        m = case_model(bearing, case, mu_upper, mu_lower)
        runs = [run_pair(m, p, dt_s, tail_s) for p in suite["pairs"]]
        out[case] = {
            "runs": runs,
            "mu": mu_upper if case == "upper" else (mu_lower if case == "lower" else None),
            "D_M_mm": float(np.mean([r["d_max_mm"] for r in runs])),
            "force_max_W": float(np.mean([r["force_max_W"] for r in runs])),
            "residual_mm": float(np.mean([r["residual_mm"] for r in runs])),
            "residual_max_mm": float(np.max([r["residual_mm"] for r in runs])),
        }
    return out


def governing(cases: dict) -> dict:
    """Which case gives the largest of each quantity (the design value)."""
    return {q: max(CASES, key=lambda c: cases[c][q]) for q in ("D_M_mm", "force_max_W", "residual_mm")}
