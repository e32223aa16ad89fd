"""Response histories of single records (Figs 4-8, 4-9, 4-10) and the mu_n definition (Fig 4-2).

Figs 4-9 / 4-10: 1D (C1) displacement histories of an NF65 pulse record under
several mu_n at one Tb, or several Tb at one mu_n (section 4.5).  Fig 4-2:
the T05 protocol history of mu with the points e, f of eq 4-1.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..audit.provenance.attributes import required_attr
from ..bearing.intensity import displacement_mm
from ..bearing.mu0_source import mu0_source_of
from ..bearing.simulate import simulate_orbit, simulate_sdof
from ..bearing.t05 import mu_n_of_points, t05_bearing, t05_protocol
from .cube import bearing
from .friction_table import calibration_base
from .grid import SpectraGrid


def _subplots(*args, **kwargs):
    """``matplotlib.pyplot.subplots`` on the Agg backend, imported here: the runs never load matplotlib."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(*args, **kwargs)


def first_present(wanted, available) -> int | None:
    """First RSN of ``wanted`` that is in ``available`` (None if none is)."""
    avail = {int(a) for a in available}
    return next((int(w) for w in wanted if int(w) in avail), None)


def displacement_histories(record, grid: SpectraGrid, mu0: xr.Dataset, cells, model: str = "simplified") -> xr.Dataset:
    """d(t) (mm) under C1 for each (mu_n, Tb) cell, plus the ground displacement of C1 (eq 2-22 runs).

    cells: sequence of (mu_n, Tb_s) taken from the grid; mu0: ``mu0_table`` output.
    """
    tb_list = list(grid.Tb_s)
    runs = []
    for mu_n, tb in cells:
        m0 = float(mu0["mu0"].sel(model=model).sel(mu_n=mu_n, method="nearest"))
        b = bearing(grid, model, m0, tb_list.index(float(tb)))
        ds = simulate_sdof(record.acc_c1_g, None, record.dt_s, b, grid.dt_s)
        runs.append(ds["ux"].values)
    n = min(r.size for r in runs)
    t = np.arange(n) * grid.dt_s
    ug = displacement_mm(record.acc_c1_g, record.dt_s)
    out = xr.Dataset(
        {
            "d_mm": (
                ("run", "time"),
                np.stack([r[:n] for r in runs]),
                {"units": "mm", "long_name": "bearing displacement (C1)"},
            ),
            "ground_disp_mm": (
                "time_ground",
                ug,
                {"units": "mm", "long_name": "ground displacement of C1 (trapezoidal, no baseline)"},
            ),
        },
        coords={
            "time": ("time", t, {"units": "s", "long_name": "time of the bearing history"}),
            "time_ground": (
                "time_ground",
                np.arange(ug.size) * record.dt_s,
                {"units": "s", "long_name": "time of the ground record"},
            ),
            "mu_n": ("run", [float(c[0]) for c in cells], {"units": "1", "long_name": "nominal friction coefficient"}),
            "Tb_s": ("run", [float(c[1]) for c in cells], {"units": "s", "long_name": "isolation period"}),
        },
        attrs={"rsn": int(record.rsn), "model": model, "component": "C1", "scaling": "none"},
    )
    return out


def plot_ground_displacement(h: xr.Dataset):
    """Fig 4-8: ground displacement history of the record's C1."""
    fig, ax = _subplots(figsize=(8, 3.2))
    ax.plot(h["time_ground"], h["ground_disp_mm"], "k-", lw=1)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("ground displacement (mm)")
    ax.grid(alpha=0.3)
    ax.set_title(f"Ground displacement history of RSN {h.attrs['rsn']} (C1, unscaled)", fontsize=10)
    fig.tight_layout()
    return fig


def plot_displacement_histories(h: xr.Dataset, vary: str):
    """Figs 4-9 (vary='mu_n') / 4-10 (vary='Tb_s'): d(t) of each run, ground displacement in grey."""
    fig, ax = _subplots(figsize=(8, 3.8))
    ax.plot(h["time_ground"], h["ground_disp_mm"], color="0.6", lw=1, label="ground displacement")
    fixed = "Tb_s" if vary == "mu_n" else "mu_n"
    for i in range(h.sizes["run"]):
        v = float(h[vary].values[i])
        ax.plot(
            h["time"],
            h["d_mm"].isel(run=i),
            lw=1,
            label=f"{'mu_n' if vary == 'mu_n' else 'Tb'} = {v:g}" + ("" if vary == "mu_n" else " s"),
        )
    fv = float(h[fixed].values[0])
    ax.set_xlabel("time (s)")
    ax.set_ylabel("displacement (mm)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(
        f"Response displacement history of RSN {h.attrs['rsn']} (C1) under various "
        f"{'mu_n' if vary == 'mu_n' else 'Tb'} ({'Tb' if fixed == 'Tb_s' else 'mu_n'} = {fv:g}"
        f"{' s' if fixed == 'Tb_s' else ''}; {h.attrs['model']} model)",
        fontsize=9,
    )
    fig.tight_layout()
    return fig


def t05_history(grid: SpectraGrid, mu0: xr.Dataset, mu_n: float, model: str = "simplified") -> xr.Dataset:
    """mu(t) and u(t) of the T05 protocol for the bearing of the table's mu_n nearest ``mu_n`` (eq 4-1, Fig 4-2).

    The bearing has the mu0 the spectra use (the table's ``mu0_source``); attribute ``mu_n_model``
    is the mean model mu at points e and f, which equals the nominal mu_n only for calibrated mu0.
    """
    row = mu0["mu0"].sel(model=model).sel(mu_n=mu_n, method="nearest")
    mu_n, m0 = float(row["mu_n"]), float(row)  # the grid value nearest the request
    protocol = t05_protocol()
    b = t05_bearing(calibration_base(grid, model).replace(mu0=m0))
    ds = simulate_orbit(protocol.displacement_mm(grid.dt_s), None, grid.dt_s, b)
    pts = protocol.point_times_s()
    out = ds[["ux", "mu", "T"]]
    mu = ds["mu"].values
    mu_n_model = mu_n_of_points({p: float(mu[protocol.point_step(p, grid.dt_s)]) for p in ("e", "f")})
    out.attrs = {
        "mu_n": float(mu_n),
        "mu0": m0,
        "model": model,
        "t_e_s": pts["e"],
        "t_f_s": pts["f"],
        "mu_n_model": mu_n_model,
        "mu0_source": mu0_source_of(mu0),
    }
    return out


def plot_t05(h: xr.Dataset):
    """Fig 4-2: mu history on T05 with points e, f (their mean is mu_n, eq 4-1) and mu0."""
    fig, ax = _subplots(2, 1, figsize=(8, 5.5), sharex=True)
    ax[0].plot(h["time"], h["ux"], "k-", lw=1)
    ax[0].set_ylabel("displacement (mm)")
    ax[1].plot(h["time"], h["mu"], "b-", lw=1, label="mu (model)")
    for p in ("e", "f"):
        t = h.attrs[f"t_{p}_s"]
        mu = float(h["mu"].sel(time=t, method="nearest"))
        ax[1].plot(t, mu, "ro")
        ax[1].annotate(p, (t, mu), textcoords="offset points", xytext=(4, 6))
        ax[0].axvline(t, color="r", lw=0.6)
    nominal, model_mean = h.attrs["mu_n"], required_attr(h, "mu_n_model", "the model's mean of e and f")
    source = mu0_source_of(h)
    ax[1].axhline(model_mean, color="r", ls="--", lw=1, label=f"mean of e, f = {model_mean:.4g} (model)")
    if abs(model_mean - nominal) > 1e-4:
        ax[1].axhline(nominal, color="m", ls="-.", lw=1, label=f"nominal mu_n = {nominal:g}")
    ax[1].axhline(
        h.attrs["mu0"],
        color="g",
        ls=":",
        lw=1,
        label=f"mu0 = {h.attrs['mu0']:.4f} ({'thesis points' if source == 'thesis' else 'T05 calibration'})",
    )
    ax[1].set_xlabel("time (s)")
    ax[1].set_ylabel("friction coefficient")
    for a in ax:
        a.grid(alpha=0.3)
    ax[1].legend(fontsize=7)
    fig.suptitle(
        f"Definition of mu_n and mu0: T05 protocol (60 MPa, 400 mm/s, +-200 mm), {h.attrs['model']} model", fontsize=10
    )
    fig.tight_layout()
    return fig
