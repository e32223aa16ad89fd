"""Fig 3-33: d_1D and d_2D predictions with mu_1D and with mu_2D of eq 3-30 (section 3.6.4).

The thesis predicts d_1D from PGV with the energy-based method of its reference
[3-3], which the thesis does not reproduce, so it cannot be redrawn.  What we
compute instead: d_1D of a 1D analysis with a constant friction coefficient
(``model='constant'``) equal to mu_n ("prediction with mu_1D") or to
mu_n * (mu_2D/mu_1D of eq 3-30) ("with mu_2D"); the 2D prediction multiplies
either by the LSM eta0*etaC of the set (eq 3-19).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from ..bearing.constants import DT_S
from ..bearing.model import BearingModel
from ..bearing.simulate import simulate_sdof
from ..ground_motions import Record, scale_to_pgv
from .regression import (
    TemperatureIncreaseFit,
    TemperatureRiseFit,
    fit_temperature_increase,
    fit_temperature_rise,
    predicted_mu_ratio,
)


def constant_mu_d1d(record: Record, pgv_mm_s: float, mu: float, base: BearingModel, dt_s: float = DT_S) -> float:
    """Peak displacement (mm) under C1 scaled to PGV (mm/s) with a constant friction coefficient mu."""
    _, c1, _ = scale_to_pgv(record, pgv_mm_s)
    model = base.replace(model="constant", mu0=float(mu))
    return float(simulate_sdof(c1, None, record.dt_s, model, dt_s).attrs["d_max_mm"])


def predictions(
    records: Sequence[Record],
    pgv_mm_s: Sequence[float],
    base: BearingModel,
    mu_n: float,
    rise: TemperatureRiseFit,
    increase: TemperatureIncreaseFit,
    eta0c: float,
    dt_s: float = DT_S,
) -> xr.Dataset:
    """Fig 3-33 predictions per record and target PGV (mm; ratio dimensionless), dims (record, pgv)."""
    pgvs = np.asarray(pgv_mm_s, dtype=np.float64)
    ratio = predicted_mu_ratio(pgvs, rise, increase, base.law)
    d_mu1 = np.array([[constant_mu_d1d(r, p, mu_n, base, dt_s) for p in pgvs] for r in records])
    d_mu2 = np.array(
        [[constant_mu_d1d(r, p, mu_n * k, base, dt_s) for p, k in zip(pgvs, ratio, strict=False)] for r in records]
    )
    coords = {
        "record": ("record", [r.rsn for r in records], {"units": "1", "long_name": "PEER record sequence number RSN"}),
        "pgv": ("pgv", pgvs, {"units": "mm/s", "long_name": "target PGV of C1"}),
    }
    return xr.Dataset(
        {
            "mu_ratio_eq330": ("pgv", ratio, {"units": "1", "long_name": "mu_2D/mu_1D of eq 3-30"}),
            "d1D_const_mu1D_mm": (
                ("record", "pgv"),
                d_mu1,
                {"units": "mm", "long_name": "d_1D, 1D analysis with constant mu = mu_n"},
            ),
            "d1D_const_mu2D_mm": (
                ("record", "pgv"),
                d_mu2,
                {"units": "mm", "long_name": "d_1D, 1D analysis with constant mu = mu_n * eq 3-30"},
            ),
            "d2D_pred_mu1D_mm": (
                ("record", "pgv"),
                eta0c * d_mu1,
                {"units": "mm", "long_name": "d_2D predicted with mu_1D: eta0C_LSM * d1D(mu_n)"},
            ),
            "d2D_pred_mu2D_mm": (
                ("record", "pgv"),
                eta0c * d_mu2,
                {"units": "mm", "long_name": "d_2D predicted with mu_2D: eta0C_LSM * d1D(mu_n eq 3-30)"},
            ),
        },
        coords=coords,
        attrs={
            "mu_n": mu_n,
            "eta0C_lsm": eta0c,
            "note": "reference [3-3] (energy-based d_1D from PGV) is not available; constant-mu 1D analyses "
            "stand in for it",
        },
    )


def set_fits(
    set_ds: xr.Dataset, records: Sequence[Record], base: BearingModel, mu_n: float, dt_s: float = DT_S
) -> xr.Dataset:
    """Section 3.5-3.6 summary of the set (LSM factors, eqs 3-24/3-28/3-29 fits as ``summary_*``
    attributes) plus the Fig 3-33 predictions; ``records`` in the order of ``set_ds.record``."""
    from .summary import q, set_summary

    if [r.rsn for r in records] != [int(x) for x in set_ds["record"].values]:
        raise ValueError("set_fits: records must be given in the order of the dataset's record coordinate")
    summary = set_summary(set_ds, mu_n, base.pressure_mpa, base.law)
    pgv = set_ds["pgv"].values
    rise = fit_temperature_rise(
        np.broadcast_to(pgv, (set_ds.sizes["record"], pgv.size)).ravel(),
        q(set_ds, "dT1D_peak_c").values.ravel(),
        mu_n,
        base.pressure_mpa,
    )
    inc = fit_temperature_increase(q(set_ds, "dT1D_peak_c").values.ravel(), q(set_ds, "dT2D_peak_c").values.ravel())
    out = predictions(records, pgv, base, mu_n, rise, inc, summary["eta0C_lsm"], dt_s)
    out.attrs.update({f"summary_{k}": v for k, v in summary.items()})
    return out


def summary_of(fits: xr.Dataset) -> dict:
    """The ``summary_*`` attributes of a ``set_fits`` dataset as a dict."""
    return {k[len("summary_") :]: v for k, v in fits.attrs.items() if k.startswith("summary_")}
