"""Python wrappers of the drivers: arrays in, labelled xarray.Dataset out.

``simulate_sdof``: rigid mass on a DCFP bearing under ground acceleration
(eqs 2-22, 3-11..3-16).  ``simulate_orbit``: imposed bearing displacement
(laboratory protocols).  Both attach units, long_name and the model to the
result; peaks are attributes (``d_max_mm``, ``a_max_g``, ``T_max_C``).
"""

from __future__ import annotations

import functools
import time

import numpy as np
import xarray as xr

from .. import __version__
from . import kernels as K
from .constants import DT_S, G_MM_S2
from .heat import soe_kernel
from .model import BearingModel

_EMPTY = np.zeros(0)

VARIABLES = {
    # name: (column, units, long_name, scale)
    "ux": (K.H_UX, "mm", "bearing displacement d, x", 1.0),
    "uy": (K.H_UY, "mm", "bearing displacement d, y", 1.0),
    "vx": (K.H_VX, "mm/s", "bearing velocity, x", 1.0),
    "vy": (K.H_VY, "mm/s", "bearing velocity, y", 1.0),
    "Fx": (K.H_FX, "N", "bearing horizontal force N d/(2Rs) + Ff, x", 1.0),
    "Fy": (K.H_FY, "N", "bearing horizontal force N d/(2Rs) + Ff, y", 1.0),
    "Ffx": (K.H_FFX, "N", "friction force, x", 1.0),
    "Ffy": (K.H_FFY, "N", "friction force, y", 1.0),
    "mu": (K.H_MU, "1", "friction coefficient", 1.0),
    "T": (K.H_T, "degC", "effective contact temperature", 1.0),
    "sliding": (K.H_SLIDING, "1", "sliding state (1 sliding, 0 sticking)", 1.0),
    "q": (K.H_Q, "W/mm2", "heat flux into each plate under the slider", 1.0),
    "E_input": (K.H_EIN, "J", "input energy", 1e-3),
    "E_dissipated": (K.H_EDISS, "J", "energy dissipated by friction", 1e-3),
    "E_kinetic": (K.H_EKIN, "J", "kinetic energy (relative motion)", 1e-3),
    "E_pendulum": (K.H_EPEND, "J", "pendulum potential energy N d^2/(4Rs)", 1e-3),
    "E_elastic": (K.H_EEL, "J", "energy in the elastic spring kf", 1e-3),
}


def _check_series(name: str, a) -> np.ndarray:
    arr = np.asarray(a, dtype=np.float64)
    if arr.ndim != 1 or arr.size < 2:
        raise ValueError(f"{name}: expected a 1-D series with at least 2 values, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.isfinite(arr))[0])
        raise ValueError(f"{name}: value {bad} is not finite ({arr[bad]!r})")
    return arr


def resample(values, dt_in_s: float, dt_out_s: float) -> np.ndarray:
    """Linear interpolation onto the analysis step (same start and end time).

    One implementation for the whole package (``dcfpb.bearing.intensity.resample``);
    coarsening is accepted here because the analysis step is the caller's choice.
    """
    from .intensity import resample as _resample

    return _resample(values, dt_in_s, dt_out_s, allow_coarsen=True)


def _optional(name: str, a, n: int) -> np.ndarray:
    if a is None:
        return _EMPTY
    arr = _check_series(name, a)
    if arr.size != n:
        raise ValueError(f"{name}: expected {n} values (one per analysis step), got {arr.size}")
    return arr


def _to_dataset(hist, dt_s, model: BearingModel, two_d: bool, kind: str, runtime_s: float, off_grid: int) -> xr.Dataset:
    n = hist.shape[0]
    coords = {"time": ("time", np.arange(n) * dt_s, {"units": "s", "long_name": "time"})}
    data = {
        name: ("time", hist[:, col] * scale, {"units": units, "long_name": long})
        for name, (col, units, long, scale) in VARIABLES.items()
    }
    ds = xr.Dataset(data, coords=coords)
    vx, vy = hist[:, K.H_VX], hist[:, K.H_VY]
    # same operations as the kernels, so feeding it back as v_override reproduces a run bit for bit
    ds["speed"] = ("time", np.sqrt(vx * vx + vy * vy), {"units": "mm/s", "long_name": "bearing speed |v|"})
    d = np.hypot(hist[:, K.H_UX], hist[:, K.H_UY])
    force = np.hypot(hist[:, K.H_FX], hist[:, K.H_FY])
    attrs = {f"model_{k}": (v if not isinstance(v, bool) else int(v)) for k, v in model.describe().items()}
    attrs.update(
        kind=kind,
        dims=2 if two_d else 1,
        dt_s=dt_s,
        n_steps=n,
        runtime_s=runtime_s,
        d_max_mm=float(d.max()),
        a_max_g=float(force.max() / model.mass / G_MM_S2),
        F_max_N=float(force.max()),
        T_max_C=float(np.nanmax(hist[:, K.H_T])),
        steps_off_monitor_grid=int(off_grid),
        dcfpb_version=__version__,
    )
    ds.attrs.update(attrs)
    return ds


def simulate_sdof(
    ag_x_g,
    ag_y_g=None,
    dt_input_s: float = 0.01,
    model: BearingModel | None = None,
    dt_s: float = DT_S,
    v_override_mm_s=None,
    T_override_c=None,
    mu_factor=None,
) -> xr.Dataset:
    """Response of a rigid mass on one DCFP bearing to ground acceleration (in g).

    The record is resampled (linear) to ``dt_s``; with ``ag_y_g`` the run is
    2D.  ``v_override_mm_s`` / ``T_override_c`` (one value per analysis step)
    replace the run's own speed / temperature in mu: the hooks behind d_Vxy and
    d_Txy (section 3.5.3).  Returns the histories and peaks as a Dataset.
    """
    model = model or BearingModel()
    if dt_s <= 0 or dt_input_s <= 0:
        raise ValueError(f"dt must be positive: dt_s={dt_s}, dt_input_s={dt_input_s}")
    agx = resample(_check_series("ag_x_g", ag_x_g), dt_input_s, dt_s) * G_MM_S2
    two_d = ag_y_g is not None
    if two_d:
        agy = resample(_check_series("ag_y_g", ag_y_g), dt_input_s, dt_s) * G_MM_S2
        n = min(agx.size, agy.size)
        agx, agy = agx[:n], agy[:n]
    else:
        agy = np.zeros_like(agx)
    n = agx.size
    vo = _optional("v_override_mm_s", v_override_mm_s, n)
    to = _optional("T_override_c", T_override_c, n)
    mf = _optional("mu_factor", mu_factor, n)
    par = model.kernel_params(dt_s, two_d)
    s, w = _soe(dt_s, n)
    t0 = time.perf_counter()
    hist, off = K.sdof_kernel(agx, agy, two_d, par, model.law_array(), s, w, vo, to, mf)
    runtime = time.perf_counter() - t0
    ds = _to_dataset(hist, dt_s, model, two_d, "sdof", runtime, off)
    ds["ag_x"] = ("time", agx / G_MM_S2, {"units": "g", "long_name": "ground acceleration, x"})
    if two_d:
        ds["ag_y"] = ("time", agy / G_MM_S2, {"units": "g", "long_name": "ground acceleration, y"})
    return ds


@functools.lru_cache(maxsize=64)
def _soe(dt_s: float, n: int):
    """SOE tables for a run of n steps (cached: many short runs share them)."""
    return soe_kernel(dt_s, max(n * dt_s, 2 * dt_s))


def orbit_history(ux, uy, dt_s: float, model: BearingModel, N_n=None, mu_factor=None, snap_steps=None):
    """Kernel call behind ``simulate_orbit`` without checks or the Dataset: (hist, off_grid, field).

    ``hist`` columns are ``dcfpb.bearing.kernels.H_*``; ``uy=None`` means 1D.  For callers
    that run many short orbits (fits) and have validated their inputs.
    """
    ux = np.ascontiguousarray(ux, dtype=np.float64)
    two_d = uy is not None
    uy = np.ascontiguousarray(uy, dtype=np.float64) if two_d else np.zeros_like(ux)
    s, w = _soe(dt_s, ux.size)
    return K.orbit_kernel(
        ux,
        uy,
        _EMPTY if N_n is None else np.ascontiguousarray(N_n, dtype=np.float64),
        model.kernel_params(dt_s, two_d),
        model.law_array(),
        s,
        w,
        _EMPTY if mu_factor is None else np.ascontiguousarray(mu_factor, dtype=np.float64),
        np.zeros(0, dtype=np.int64) if snap_steps is None else snap_steps,
    )


def simulate_orbit(
    ux_mm,
    uy_mm=None,
    dt_s: float = DT_S,
    model: BearingModel | None = None,
    N_n=None,
    mu_factor=None,
    snapshot_times_s=None,
) -> xr.Dataset:
    """Bearing force under an imposed displacement orbit d(t) = (ux, uy) in mm, step dt_s.

    ``N_n``: optional vertical-load history (N); ``mu_factor``: optional
    multiplier on mu per step; ``snapshot_times_s``: times at which the
    temperature of every monitor point is returned as ``T_field`` (Figs 3-7/3-8).
    """
    model = model or BearingModel()
    if dt_s <= 0:
        raise ValueError(f"dt_s must be positive, got {dt_s}")
    ux = _check_series("ux_mm", ux_mm)
    two_d = uy_mm is not None
    uy = _check_series("uy_mm", uy_mm) if two_d else None
    if two_d and uy.size != ux.size:
        raise ValueError(f"uy_mm: expected {ux.size} values like ux_mm, got {uy.size}")
    n = ux.size
    nl = _optional("N_n", N_n, n)
    mf = _optional("mu_factor", mu_factor, n)
    snaps = np.zeros(0, dtype=np.int64)
    if snapshot_times_s is not None:
        snaps = np.unique(np.clip(np.round(np.asarray(snapshot_times_s) / dt_s).astype(np.int64), 1, n - 1))
    t0 = time.perf_counter()
    hist, off, field = orbit_history(ux, uy, dt_s, model, nl if nl.size else None, mf if mf.size else None, snaps)
    runtime = time.perf_counter() - t0
    ds = _to_dataset(hist, dt_s, model, two_d, "orbit", runtime, off)
    if snaps.size:
        px, py = model.monitor_points(two_d)
        ds["T_field"] = (("snapshot", "point"), field, {"units": "degC", "long_name": "monitor-point temperature"})
        ds = ds.assign_coords(
            snapshot_time=("snapshot", snaps * dt_s, {"units": "s"}),
            point_x=("point", px, {"units": "mm", "long_name": "monitor point x (plate)"}),
            point_y=("point", py, {"units": "mm", "long_name": "monitor point y (plate)"}),
        )
    return ds


def warm_up() -> None:
    """Compile (or load from numba's cache) every kernel on a tiny input."""
    ag = np.zeros(8)
    ag[2] = 0.3
    for model in ("simplified", "precise"):
        m = BearingModel(model=model, grid_extent_mm=50.0)
        simulate_sdof(ag, None, DT_S, m)
        simulate_sdof(ag, ag, DT_S, m)
        simulate_orbit(np.linspace(0, 5, 8), None, DT_S, m)
        simulate_orbit(np.linspace(0, 5, 8), np.linspace(0, 2, 8), DT_S, m)
