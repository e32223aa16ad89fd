"""The four analyses of one ground-motion pair (section 3.5.3, Fig 3-25).

* d_1D:  C1 alone;
* d_2D:  C1 and C2 together;
* d_Vxy: C1 alone, with the 2D run's speed history V_xy in mu and its own temperature T_x;
* d_Txy: C1 alone, with the 2D run's temperature history T_xy in mu and its own speed V_x.

All four are ``dcfpb.bearing.kernels.sdof_kernel`` runs with its override hooks (speed / temperature
in mu); in the override runs heat is still generated from the run's own sliding speed.  The
components are cut to a common length first so every history lives on the same analysis grid.
``four_runs`` returns them as ``simulate_sdof`` Datasets (Figs 3-25, 3-29); ``decompose`` reads
the kernel's history arrays directly (``run_views``), which give the same numbers without
building four labelled Datasets per case.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from ..bearing import kernels as K
from ..bearing.constants import DT_S, G_MM_S2
from ..bearing.heat import soe_kernel
from ..bearing.model import BearingModel
from ..bearing.orbit_shape import orbit_shape_factor
from ..bearing.simulate import resample, simulate_sdof
from .coefficients import b_coefficients, eta_factors
from .peaks import peaks_around_dmax

# name: (units, long_name)
QUANTITIES: dict[str, tuple[str, str]] = {
    "d1D_mm": ("mm", "peak displacement under C1 alone, d_1D"),
    "dVxy_mm": ("mm", "peak displacement under C1 with the 2D speed in mu, d_Vxy"),
    "dTxy_mm": ("mm", "peak displacement under C1 with the 2D temperature in mu, d_Txy"),
    "d2D_mm": ("mm", "peak displacement under C1 + C2, d_2D"),
    "etaV": ("1", "d_Vxy / d_1D (eq 3-17)"),
    "etaT": ("1", "d_Txy / d_1D (eq 3-18)"),
    "eta0C": ("1", "eta0*etaC = d_2D / d_Txy (eq 3-19)"),
    "ratio_2D_1D": ("1", "d_2D / d_1D"),
    "bT": ("1", "eq 3-20 with T in degC as printed"),
    "bT_rise": ("1", "eq 3-20 with the temperature rise T - T0 instead of T"),
    "bv": ("1", "eq 3-21 with the bearing speed |v|"),
    "bmu": ("1", "eq 3-22"),
    "T1D_max_c": ("degC", "peak contact temperature, 1D"),
    "T2D_max_c": ("degC", "peak contact temperature, 2D"),
    "dT1D_peak_c": ("degC", "peak temperature rise before the 1D peak displacement (section 3.6)"),
    "dT2D_peak_c": ("degC", "peak temperature rise before the 2D peak displacement (section 3.6)"),
    "mu1D_peak": ("1", "peak friction coefficient after the 1D peak displacement (section 3.6)"),
    "mu2D_peak": ("1", "peak friction coefficient after the 2D peak displacement (section 3.6)"),
    "t_dmax1D_s": ("s", "time of the 1D peak displacement"),
    "t_dmax2D_s": ("s", "time of the 2D peak displacement"),
    "orbit_C": ("1", "circular degree factor C of the 2D response orbit (eqs 3-1..3-3)"),
    "E_input_1D_J": ("J", "input energy at the end, 1D"),
    "E_input_2D_J": ("J", "input energy at the end, 2D"),
    "scale_factor": ("1", "amplitude factor applied to both components"),
    "pgv_c1_mm_s": ("mm/s", "PGV of the (scaled) C1 component"),
    "pgv_c2_mm_s": ("mm/s", "PGV of the (scaled) C2 component"),
    "duration_s": ("s", "length of the common analysis grid"),
}
QUANTITY_NAMES = tuple(QUANTITIES)


@dataclass
class CaseResult:
    """Scalar results of one case (``values``, keys of QUANTITIES) and, if kept, the four runs."""

    values: dict[str, float]
    runs: dict[str, xr.Dataset] = field(default_factory=dict)


def common_length(acc_c1_g, acc_c2_g) -> tuple[np.ndarray, np.ndarray]:
    """Both components cut to the shorter one's length (g)."""
    c1 = np.asarray(acc_c1_g, dtype=np.float64)
    c2 = np.asarray(acc_c2_g, dtype=np.float64)
    n = min(c1.size, c2.size)
    return c1[:n], c2[:n]


def four_runs(acc_c1_g, acc_c2_g, dt_input_s: float, model: BearingModel, dt_s: float = DT_S) -> dict[str, xr.Dataset]:
    """The runs '1D', '2D', 'Vxy', 'Txy' of Fig 3-25 (ground acceleration in g, steps in s)."""
    c1, c2 = common_length(acc_c1_g, acc_c2_g)
    ds2 = simulate_sdof(c1, c2, dt_input_s, model, dt_s)
    ds1 = simulate_sdof(c1, None, dt_input_s, model, dt_s)
    dsv = simulate_sdof(c1, None, dt_input_s, model, dt_s, v_override_mm_s=ds2["speed"].values)
    dst = simulate_sdof(c1, None, dt_input_s, model, dt_s, T_override_c=ds2["T"].values)
    return {"1D": ds1, "2D": ds2, "Vxy": dsv, "Txy": dst}


@dataclass
class RunView:
    """What ``case_values`` reads of one run: histories (mm, degC, mm/s, -) and peaks.

    ``d_max_mm`` / ``T_max_c`` are the ``d_max_mm`` / ``T_max_C`` of ``simulate_sdof``;
    ``E_input_end_J`` is the last input energy; ``n_steps`` and ``dt_s`` the analysis grid.
    """

    ux: np.ndarray
    uy: np.ndarray
    T: np.ndarray
    mu: np.ndarray
    speed: np.ndarray
    d_max_mm: float
    T_max_c: float
    E_input_end_J: float
    n_steps: int
    dt_s: float


def _speed(hist) -> np.ndarray:
    vx, vy = hist[:, K.H_VX], hist[:, K.H_VY]
    # the expression of simulate._to_dataset, so the Vxy override equals the Dataset path bit for bit
    return np.sqrt(vx * vx + vy * vy)


def _view_of_hist(hist, dt_s: float) -> RunView:
    return RunView(
        ux=hist[:, K.H_UX],
        uy=hist[:, K.H_UY],
        T=hist[:, K.H_T],
        mu=hist[:, K.H_MU],
        speed=_speed(hist),
        d_max_mm=float(np.hypot(hist[:, K.H_UX], hist[:, K.H_UY]).max()),
        T_max_c=float(np.nanmax(hist[:, K.H_T])),
        E_input_end_J=float(hist[-1, K.H_EIN] * 1e-3),
        n_steps=int(hist.shape[0]),
        dt_s=float(dt_s),
    )


def view_of_dataset(ds: xr.Dataset) -> RunView:
    """The ``RunView`` of a ``simulate_sdof`` Dataset."""
    return RunView(
        ux=ds["ux"].values,
        uy=ds["uy"].values,
        T=ds["T"].values,
        mu=ds["mu"].values,
        speed=ds["speed"].values,
        d_max_mm=float(ds.attrs["d_max_mm"]),
        T_max_c=float(ds.attrs["T_max_C"]),
        E_input_end_J=float(ds["E_input"].values[-1]),
        n_steps=int(ds.sizes["time"]),
        dt_s=float(ds.attrs["dt_s"]),
    )


def run_views(acc_c1_g, acc_c2_g, dt_input_s: float, model: BearingModel, dt_s: float = DT_S) -> dict[str, RunView]:
    """The runs of ``four_runs`` as ``RunView`` s, straight from the kernel (eqs 2-22, 3-11..3-18).

    Same inputs as ``simulate_sdof`` builds (checked, resampled to ``dt_s``, in mm/s^2), so each view
    holds the numbers of the corresponding ``four_runs`` Dataset.
    """
    if dt_s <= 0 or dt_input_s <= 0:
        raise ValueError(f"dt must be positive: dt_s={dt_s}, dt_input_s={dt_input_s}")
    c1, c2 = common_length(acc_c1_g, acc_c2_g)
    for name, a in (("ag_x_g", c1), ("ag_y_g", c2)):
        if a.size < 2 or not np.all(np.isfinite(a)):
            raise ValueError(f"{name}: expected a finite 1-D series with at least 2 values")
    agx = resample(c1, dt_input_s, dt_s) * G_MM_S2
    agy = resample(c2, dt_input_s, dt_s) * G_MM_S2
    n = min(agx.size, agy.size)
    agx, agy = np.ascontiguousarray(agx[:n]), np.ascontiguousarray(agy[:n])
    zeros, empty = np.zeros(n), np.zeros(0)
    law = model.law_array()
    s, w = soe_kernel(dt_s, max(n * dt_s, 2 * dt_s))
    par1, par2 = model.kernel_params(dt_s, False), model.kernel_params(dt_s, True)
    h2, _ = K.sdof_kernel(agx, agy, True, par2, law, s, w, empty, empty, empty)
    h1, _ = K.sdof_kernel(agx, zeros, False, par1, law, s, w, empty, empty, empty)
    speed2 = _speed(h2)
    hv, _ = K.sdof_kernel(agx, zeros, False, par1, law, s, w, speed2, empty, empty)
    ht, _ = K.sdof_kernel(agx, zeros, False, par1, law, s, w, empty, np.ascontiguousarray(h2[:, K.H_T]), empty)
    return {
        "1D": _view_of_hist(h1, dt_s),
        "2D": _view_of_hist(h2, dt_s),
        "Vxy": _view_of_hist(hv, dt_s),
        "Txy": _view_of_hist(ht, dt_s),
    }


def case_values(runs: dict, model: BearingModel, peak_window_tb: float = 0.5) -> dict[str, float]:
    """Every quantity of QUANTITIES that follows from the four runs (the record ones are NaN).

    runs: ``four_runs`` Datasets or ``run_views``; eqs 3-17..3-22, section 3.6 picks, eqs 3-1..3-3.
    """
    runs = {k: v if isinstance(v, RunView) else view_of_dataset(v) for k, v in runs.items()}
    r1, r2 = runs["1D"], runs["2D"]
    dt = r1.dt_s
    out = {k: float("nan") for k in QUANTITIES}
    d = {k: runs[k].d_max_mm for k in runs}
    out.update(d1D_mm=d["1D"], dVxy_mm=d["Vxy"], dTxy_mm=d["Txy"], d2D_mm=d["2D"])
    out.update(eta_factors(d["1D"], d["Vxy"], d["Txy"], d["2D"]))
    out.update(b_coefficients(r1.T, r2.T, r1.speed, r2.speed, r1.mu, r2.mu, model.T0_c))
    window = max(1, int(round(peak_window_tb * model.Tb_s / dt)))
    p1 = peaks_around_dmax(r1.ux, None, r1.T, r1.mu, model.T0_c, window)
    p2 = peaks_around_dmax(r2.ux, r2.uy, r2.T, r2.mu, model.T0_c, window)
    out.update(
        T1D_max_c=r1.T_max_c,
        T2D_max_c=r2.T_max_c,
        dT1D_peak_c=p1["dT_peak_c"],
        dT2D_peak_c=p2["dT_peak_c"],
        mu1D_peak=p1["mu_peak"],
        mu2D_peak=p2["mu_peak"],
        t_dmax1D_s=p1["step"] * dt,
        t_dmax2D_s=p2["step"] * dt,
        orbit_C=orbit_shape_factor(r2.ux, r2.uy),
        E_input_1D_J=r1.E_input_end_J,
        E_input_2D_J=r2.E_input_end_J,
        duration_s=(r1.n_steps - 1) * dt,
    )
    return out


def decompose(
    acc_c1_g,
    acc_c2_g,
    dt_input_s: float,
    model: BearingModel | None = None,
    dt_s: float = DT_S,
    peak_window_tb: float = 0.5,
    keep_runs: bool = False,
) -> CaseResult:
    """d_1D, d_Vxy, d_Txy, d_2D and the factors of eqs 3-17..3-22 for one pair (accelerations in g)."""
    model = model or BearingModel()
    if keep_runs:
        runs = four_runs(acc_c1_g, acc_c2_g, dt_input_s, model, dt_s)
        return CaseResult(case_values(runs, model, peak_window_tb), runs)
    return CaseResult(case_values(run_views(acc_c1_g, acc_c2_g, dt_input_s, model, dt_s), model, peak_window_tb))
