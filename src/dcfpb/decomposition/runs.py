"""The four analyses of one ground-motion pair (section 3.5.3, Fig 3-25).

* d_1D:  C1 alone;
* d_2D:  C1 and C2 together;
* d_Vxy: C1 alone, with the 2D run's speed history V_xy in mu and its own temperature T_x;
* d_Txy: C1 alone, with the 2D run's temperature history T_xy in mu and its own speed V_x.

All four go through ``dcfpb.simulate.simulate_sdof`` and its override hooks
(``v_override_mm_s``, ``T_override_c``); in the override runs heat is still
generated from the run's own sliding speed.  The components are cut to a common
length first so every history lives on the same analysis grid.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from ..constants import DT_S
from ..model import BearingModel
from ..orbit_shape import orbit_shape_factor
from ..simulate import simulate_sdof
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


def case_values(runs: dict[str, xr.Dataset], model: BearingModel, peak_window_tb: float = 0.5) -> dict[str, float]:
    """Every quantity of QUANTITIES that follows from the four runs (the record ones are NaN)."""
    ds1, ds2 = runs["1D"], runs["2D"]
    dt = float(ds1.attrs["dt_s"])
    out = {k: float("nan") for k in QUANTITIES}
    d = {k: float(runs[k].attrs["d_max_mm"]) for k in runs}
    out.update(d1D_mm=d["1D"], dVxy_mm=d["Vxy"], dTxy_mm=d["Txy"], d2D_mm=d["2D"])
    out.update(eta_factors(d["1D"], d["Vxy"], d["Txy"], d["2D"]))
    out.update(
        b_coefficients(
            ds1["T"].values,
            ds2["T"].values,
            ds1["speed"].values,
            ds2["speed"].values,
            ds1["mu"].values,
            ds2["mu"].values,
            model.T0_c,
        )
    )
    window = max(1, int(round(peak_window_tb * model.Tb_s / dt)))
    p1 = peaks_around_dmax(ds1["ux"].values, None, ds1["T"].values, ds1["mu"].values, model.T0_c, window)
    p2 = peaks_around_dmax(ds2["ux"].values, ds2["uy"].values, ds2["T"].values, ds2["mu"].values, model.T0_c, window)
    out.update(
        T1D_max_c=float(ds1.attrs["T_max_C"]),
        T2D_max_c=float(ds2.attrs["T_max_C"]),
        dT1D_peak_c=p1["dT_peak_c"],
        dT2D_peak_c=p2["dT_peak_c"],
        mu1D_peak=p1["mu_peak"],
        mu2D_peak=p2["mu_peak"],
        t_dmax1D_s=p1["step"] * dt,
        t_dmax2D_s=p2["step"] * dt,
        orbit_C=orbit_shape_factor(ds2["ux"].values, ds2["uy"].values),
        E_input_1D_J=float(ds1["E_input"].values[-1]),
        E_input_2D_J=float(ds2["E_input"].values[-1]),
        duration_s=(ds1.sizes["time"] - 1) * dt,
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
    runs = four_runs(acc_c1_g, acc_c2_g, dt_input_s, model, dt_s)
    return CaseResult(case_values(runs, model, peak_window_tb), runs if keep_runs else {})
