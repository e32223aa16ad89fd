"""Validation runs with the three friction models (sections 2.4, 3.3-3.5).

* ``lab_bearing``: the BearingModel of one specimen and friction model
  ("precise", "simplified": mu0 with all dependencies; "constant": mu_n).
* ``run_lab_test`` / ``run_lab_sequence``: the Table 2-2 / 2-3 sine tests,
  displacement controlled, run in table order per specimen; each test starts
  from its own T0 (the plate cools between tests) while the travel
  (accumulated displacement, Table 2-3) is summed over the sequence.
* ``run_orbit``: a 2D imposed orbit (Tables 3-1/3-2).
* ``ragged_dataset``: many runs of different lengths in one netCDF-friendly
  Dataset (CF contiguous ragged layout: variables on ``obs`` plus
  ``run_start``/``run_count`` per run); ``run_history`` reads one back.

Values at the zero-displacement points (where v = v_max and the pendulum
force vanishes, so mu = Ff / N) are read at the analysis step nearest to
t = k T / 2, k = 1 .. 2 cycles - 1 (points a, b, c, ...).
"""

from __future__ import annotations

import math
import string
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..bearing.constants import DT_S
from ..bearing.model import BearingModel
from ..bearing.protocols import accumulated_displacement_mm, lab_protocol, protocol_period_s
from ..bearing.simulate import simulate_orbit
from ..thesis import SPECIMEN
from ..thesis.lab_tests import LabTest, initial_temperature

MODEL_KINDS = ("precise", "simplified", "constant")


@dataclass(frozen=True)
class Friction:
    """Friction data of a specimen: mu0 (precise/simplified) and the constant mu_n (eq 3-4)."""

    mu0: float
    mu_n: float


def lab_bearing(
    kind: str,
    phi_mm: float,
    friction: Friction,
    pressure_mpa: float,
    T0_c: float,
    Rs_mm: float = SPECIMEN.Rs_mm,
    grid_spacing_mm: float | None = None,
    grid_extent_mm: float = 1500.0,
    coupling: bool = True,
) -> BearingModel:
    """BearingModel of one specimen for friction model ``kind`` (constant: mu = mu_n)."""
    if kind not in MODEL_KINDS:
        raise ValueError(f"friction model {kind!r}: expected one of {MODEL_KINDS}")
    mu = friction.mu_n if kind == "constant" else friction.mu0
    return BearingModel(
        phi_mm=phi_mm,
        Rs_mm=Rs_mm,
        mu0=mu,
        model=kind,
        pressure_mpa=pressure_mpa,
        T0_c=T0_c,
        grid_spacing_mm=grid_spacing_mm,
        grid_extent_mm=grid_extent_mm,
        coupling=coupling,
    )


def point_names(n: int) -> list[str]:
    """a, b, c, ... then p27, p28, ... for long tests."""
    return [string.ascii_lowercase[k] if k < 26 else f"p{k + 1}" for k in range(n)]


def zero_point_steps(period_s: float, cycles: int, dt_s: float) -> np.ndarray:
    """Analysis steps nearest to t = k T/2, k = 1 .. 2 cycles - 1."""
    k = np.arange(1, 2 * cycles)
    return np.round(k * period_s / 2.0 / dt_s).astype(np.int64)


def summarize_run(ds: xr.Dataset) -> dict[str, float]:
    """Peak force (N), dissipated energy (J), peak temperature (degC) and peak |d| (mm) of a run."""
    force = np.hypot(ds["Fx"].values, ds["Fy"].values)
    return {
        "F_max_N": float(np.nanmax(force)),
        "E_diss_J": float(ds["E_dissipated"].values[-1]),
        "T_max_C": float(np.nanmax(ds["T"].values)),
        "d_max_mm": float(ds.attrs["d_max_mm"]),
    }


def run_lab_test(
    test: LabTest,
    specimen: str,
    phi_mm: float,
    kind: str,
    friction: Friction,
    T0_policy="table",
    dt_s: float = DT_S,
    Rs_mm: float = SPECIMEN.Rs_mm,
    grid_spacing_mm: float | None = None,
) -> tuple[xr.Dataset, dict]:
    """One sine test on one specimen: (dataset of the run, summary with values at the zero points)."""
    T0, T0_source = initial_temperature(test, specimen, T0_policy)
    model = lab_bearing(kind, phi_mm, friction, test.pressure_mpa, T0, Rs_mm, grid_spacing_mm)
    _, u = lab_protocol(test, dt_s)
    ds = simulate_orbit(u, None, dt_s, model)
    period = protocol_period_s(test)
    steps = zero_point_steps(period, test.cycles, dt_s)
    info = {
        "table": test.table,
        "series": test.series,
        "test": test.test,
        "specimen": specimen,
        "model": kind,
        "phi_mm": phi_mm,
        "pressure_mpa": test.pressure_mpa,
        "amplitude_mm": test.amplitude_mm,
        "velocity_mm_s": test.velocity_mm_s,
        "period_s": period,
        "period_listed_s": test.period_s,
        "cycles": test.cycles,
        "T0_c": T0,
        "T0_source": T0_source,
        "mu0": model.mu0,
        "travel_mm": accumulated_displacement_mm(u),
        "accumulated_listed_m": test.accumulated_m,
        "point_time_s": steps * dt_s,
        "point_mu": ds["mu"].values[steps],
        "point_T_C": ds["T"].values[steps],
        "point_speed_mm_s": ds["speed"].values[steps],
        **summarize_run(ds),
    }
    return ds, info


def run_lab_sequence(
    tests: list[LabTest],
    specimen: str,
    phi_mm: float,
    kind: str,
    friction: Friction,
    T0_policy="table",
    dt_s: float = DT_S,
    Rs_mm: float = SPECIMEN.Rs_mm,
    grid_spacing_mm: float | None = None,
    log=None,
):
    """Run ``tests`` in order on one specimen; yields (dataset, summary) with the running travel.

    ``accumulated_model_m`` is the travel of this and every earlier test of
    the sequence (m); compare with Table 2-3's ``accumulated_listed_m``.
    """
    total_mm = 0.0
    for test in tests:
        if specimen not in test.specimens:
            continue
        ds, info = run_lab_test(test, specimen, phi_mm, kind, friction, T0_policy, dt_s, Rs_mm, grid_spacing_mm)
        total_mm += info["travel_mm"]
        info["accumulated_model_m"] = total_mm / 1000.0
        if log is not None:
            log.info(
                "%s %s %s %s: T_max %.1f degC, F_max %.1f kN",
                test.table,
                test.test,
                specimen,
                kind,
                info["T_max_C"],
                info["F_max_N"] / 1e3,
            )
        yield ds, info


def run_orbit(x_mm, y_mm, dt_s: float, model: BearingModel, snapshot_times_s=None) -> tuple[xr.Dataset, dict]:
    """A 2D imposed orbit with one model: (dataset, summary)."""
    ds = simulate_orbit(np.asarray(x_mm), np.asarray(y_mm), dt_s, model, snapshot_times_s=snapshot_times_s)
    return ds, summarize_run(ds)


# --------------------------------------------------------------------------- storage
def ragged_dataset(
    runs: list[dict],
    histories: list[dict[str, np.ndarray]],
    dt_s: float,
    units: dict[str, str],
    point_fields: tuple[str, ...] = (),
    long_names: dict[str, str] | None = None,
) -> xr.Dataset:
    """Runs of different lengths in one Dataset.

    ``runs``: one dict of scalars per run (become variables on ``run``; list
    values named in ``point_fields`` become (run, point) arrays padded with
    NaN); ``histories``: one dict of equal-length arrays per run (stored on
    ``obs``, float32, with ``run_start``/``run_count``); ``units`` names the
    unit of every history and run variable that has one, ``long_names`` its long_name.
    """
    if len(runs) != len(histories):
        raise ValueError("ragged_dataset: one history per run expected")
    long_names = long_names or {}

    def attrs(key: str, default_unit: str | None = None) -> dict:
        unit = units.get(key, default_unit)
        out = {} if unit is None else {"units": unit}
        return {**out, "long_name": long_names[key]} if key in long_names else out

    data: dict[str, tuple] = {}
    scalar_keys = [k for k in runs[0] if k not in point_fields] if runs else []
    for key in scalar_keys:
        vals = [r.get(key) for r in runs]
        arr = np.asarray(vals, dtype=object)
        if all(isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool) for v in vals):
            arr = np.asarray(vals, dtype=np.float64)
        else:
            arr = np.asarray([str(v) for v in vals], dtype=str)
        data[key] = ("run", arr, attrs(key))
    if point_fields:
        n_pt = max(len(r[point_fields[0]]) for r in runs)
        for key in point_fields:
            arr = np.full((len(runs), n_pt), np.nan)
            for i, r in enumerate(runs):
                arr[i, : len(r[key])] = r[key]
            data[key] = (("run", "point"), arr, attrs(key, "1"))
    counts = np.array([len(next(iter(h.values()))) for h in histories], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
    data["run_start"] = ("run", starts, {"units": "1", "long_name": "first obs index of the run"})
    data["run_count"] = (
        "run",
        counts,
        {"units": "1", "long_name": "number of obs of the run", "sample_dimension": "obs"},
    )
    for key in histories[0] if histories else []:
        cat = np.concatenate([np.asarray(h[key], dtype=np.float32) for h in histories])
        data[key] = ("obs", cat, attrs(key, "1"))
    ds = xr.Dataset(data)
    if point_fields:
        ds = ds.assign_coords(point_name=("point", point_names(ds.sizes["point"])))
    ds.attrs["dt_stored_s"] = dt_s
    return ds


def run_history(ds: xr.Dataset, run: int) -> xr.Dataset:
    """The ``obs`` variables of one run of a ``ragged_dataset`` as a Dataset on ``obs``."""
    s, c = int(ds["run_start"].values[run]), int(ds["run_count"].values[run])
    obs_vars = [v for v in ds.data_vars if ds[v].dims == ("obs",)]
    return ds[obs_vars].isel(obs=slice(s, s + c))


def select_run(ds: xr.Dataset, **match) -> int:
    """Index of the single run whose string/number fields equal ``match`` (ValueError otherwise)."""
    ok = np.ones(ds.sizes["run"], dtype=bool)
    for key, val in match.items():
        vals = ds[key].values
        ok &= (vals == val) if vals.dtype.kind in "US" else np.isclose(vals.astype(float), float(val))
    idx = np.flatnonzero(ok)
    if idx.size != 1:
        raise ValueError(f"select_run{match}: {idx.size} matching runs")
    return int(idx[0])


def history_of(ds: xr.Dataset, names: tuple[str, ...], stride: int) -> dict[str, np.ndarray]:
    """Every ``stride``-th sample of the named variables of a simulation dataset (plus time)."""
    out = {"time": ds["time"].values[::stride]}
    for n in names:
        out[n] = ds[n].values[::stride]
    return out


def stride_for(dt_s: float, dt_store_s: float) -> int:
    """Storage decimation: every k-th analysis step, k = round(dt_store / dt) >= 1."""
    return max(1, int(round(dt_store_s / dt_s))) if math.isfinite(dt_store_s) and dt_store_s > 0 else 1


def netcdf_encoding(ds: xr.Dataset) -> dict:
    """zlib compression for the numeric variables of a ragged run Dataset (histories compress ~3x)."""
    return {v: {"zlib": True, "complevel": 4} for v in ds.data_vars if ds[v].dtype.kind in "fiu"}
