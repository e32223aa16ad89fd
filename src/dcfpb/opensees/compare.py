"""dcfpb against OpenSees FPBearingPTV on the same SDOF, record and time step.

The comparison problem: a rigid mass on one single-concave bearing, effective
radius 4500 mm, slider phi 400 mm, 60 MPa, mu_ref 0.075, Kumar et al. (2015) laws
(p_ref 60 MPa, a = 100 s/m), centre-point heating, 20 degC, dt 0.0025 s, unscaled FEMA
P695 records.  Records are resampled to dt and then cut, or padded with zeros, to the
requested length.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..bearing.constants import DT_S
from ..bearing.friction import kumar2015
from ..bearing.model import BearingModel
from ..bearing.simulate import resample, simulate_sdof
from ..thesis import SPECIMEN
from . import emulate

P_REF_MPA = 60.0
"""Reference pressure of the Kumar pressure factor, MPa (= the static pressure, kp = 1)."""

RATE_S_PER_M = 100.0
"""Rate parameter a of the Kumar velocity factor, s/m (0.1 s/mm in FPBearingPTV's N-mm units)."""

COMPARISON_MODEL = dict(
    kinematics="single",
    Rs_mm=SPECIMEN.Rs_mm,
    phi_mm=SPECIMEN.phi_mm,
    pressure_mpa=SPECIMEN.pressure_mpa,
    mu0=SPECIMEN.mu0,
    model="simplified",
    T0_c=SPECIMEN.T0_c,
)


def comparison_model(**changes) -> BearingModel:
    """The comparison bearing as a dcfpb BearingModel (Kumar law set matching FPBearingPTV's inputs)."""
    kw = dict(COMPARISON_MODEL, law=kumar2015(p_ref_mpa=P_REF_MPA, rate_s_per_m=RATE_S_PER_M))
    kw.update(changes)
    return BearingModel(**kw)


@dataclass(frozen=True)
class Excitation:
    """Ground acceleration on the analysis grid (g) and how the record was fitted to the length."""

    rsn: int
    dims: int
    length_s: float
    dt_s: float
    ag_x_g: np.ndarray
    ag_y_g: np.ndarray | None
    record_s: float
    padded_s: float
    cut_s: float


def _components(rsn: int, catalogue_nc=None) -> tuple[np.ndarray, np.ndarray, float]:
    """(C1, C2, dt_s) of record rsn from dcfpb.ground_motions (the embedded FEMA P695 set)."""
    from ..ground_motions import load_record

    rec = load_record(rsn, catalogue_nc)
    return np.asarray(rec.acc_c1_g, dtype=float), np.asarray(rec.acc_c2_g, dtype=float), float(rec.dt_s)


def fit_length(values: np.ndarray, n: int) -> np.ndarray:
    """Cut to n samples, or pad with zeros (free vibration after the record) up to n."""
    out = np.zeros(n)
    k = min(n, values.size)
    out[:k] = values[:k]
    return out


def excitation(rsn: int, dims: int, length_s: float, dt_s: float = DT_S, catalogue_nc=None) -> Excitation:
    """Record rsn (C1 along x; C2 along y for dims=2) resampled to dt_s and cut/padded to length_s."""
    if dims not in (1, 2):
        raise ValueError(f"dims={dims!r}: expected 1 or 2")
    if not length_s > 0:
        raise ValueError(f"length_s={length_s!r}: expected a positive duration in s")
    c1, c2, dt_rec = _components(rsn, catalogue_nc)
    x = resample(c1, dt_rec, dt_s)
    y = resample(c2, dt_rec, dt_s)
    k = min(x.size, y.size)
    x, y = x[:k], y[:k]
    n = int(round(length_s / dt_s)) + 1
    record_s = (k - 1) * dt_s
    return Excitation(
        rsn=int(rsn),
        dims=dims,
        length_s=float(length_s),
        dt_s=dt_s,
        ag_x_g=fit_length(x, n),
        ag_y_g=fit_length(y, n) if dims == 2 else None,
        record_s=record_s,
        padded_s=max(0.0, (n - k) * dt_s),
        cut_s=max(0.0, (k - n) * dt_s),
    )


def nrmse(a_x, b_x, a_y=None, b_y=None) -> float:
    """RMS of the (vector) difference a - b divided by the peak magnitude of b (the reference)."""
    dx = np.asarray(a_x) - np.asarray(b_x)
    sq = dx * dx
    mag = np.abs(np.asarray(b_x))
    if a_y is not None:
        dy = np.asarray(a_y) - np.asarray(b_y)
        sq = sq + dy * dy
        mag = np.hypot(b_x, b_y)
    peak = float(np.max(mag))
    return float(math.sqrt(np.mean(sq)) / peak) if peak > 0 else float("nan")


def rise_rel_err(t_a_c: float, t_b_c: float, t0_c: float = 20.0) -> float:
    """Relative difference of two temperature *rises* above t0_c (a vs reference b)."""
    rb = t_b_c - t0_c
    return (t_a_c - t_b_c) / rb if rb > 0 else float("nan")


def run_dcfpb(ex: Excitation, model: BearingModel) -> xr.Dataset:
    """dcfpb simulate_sdof on the excitation (already on the analysis grid)."""
    return simulate_sdof(ex.ag_x_g, ex.ag_y_g, ex.dt_s, model, ex.dt_s)


def run_opensees(ex: Excitation, model: BearingModel, skip_heat: bool = False) -> xr.Dataset:
    """FPBearingPTV on the excitation (already on the analysis grid)."""
    from .opensees import run_fpbearingptv

    return run_fpbearingptv(ex.ag_x_g, ex.ag_y_g, ex.dt_s, model, ex.dt_s, skip_heat=skip_heat)


def agreement(dc: xr.Dataset, os_: xr.Dataset, t0_c: float) -> dict:
    """Peaks and history errors of a dcfpb run against an OpenSees run of the same case."""
    two_d = dc.attrs["dims"] == 2
    d_dc, d_os = dc.attrs["d_max_mm"], os_.attrs["d_max_mm"]
    t_dc, t_os = dc.attrs["T_max_C"], os_.attrs["T_max_C"]
    fy = (dc.Fy.values, os_.Fy.values) if two_d else (None, None)
    uy = (dc.uy.values, os_.uy.values) if two_d else (None, None)
    return dict(
        d_dcfpb_mm=d_dc,
        d_opensees_mm=d_os,
        d_rel_err=(d_dc - d_os) / d_os,
        T_dcfpb_C=t_dc,
        T_opensees_C=t_os,
        T_rise_rel_err=rise_rel_err(t_dc, t_os, t0_c),
        F_nrmse=nrmse(dc.Fx.values, os_.Fx.values, fy[0], fy[1]),
        u_nrmse=nrmse(dc.ux.values, os_.ux.values, uy[0], uy[1]),
    )


def compare_case(
    ex: Excitation,
    model: BearingModel | None = None,
    repeats: int = 3,
    time_noheat: bool = True,
    dcfpb_runs_per_repeat: int = 5,
) -> tuple[dict, xr.Dataset, xr.Dataset]:
    """One row of the comparison table plus the two last runs (dcfpb, OpenSees).

    Times are medians in this process: dcfpb = ``runtime_s`` (kernel solve, compilation
    excluded: call ``dcfpb.bearing.simulate.warm_up`` first) over repeats x dcfpb_runs_per_repeat
    runs, OpenSees = wall time of the analysis loop over ``repeats`` runs.  The programs
    take turns within each repeat so that both see the same machine load.
    ``time_noheat`` also times FPBearingPTV with its heat sum skipped.
    """
    model = model or comparison_model()
    t_dc, t_os, t_nh = [], [], []
    dc = os_ = None
    for _ in range(max(1, repeats)):
        for _ in range(max(1, dcfpb_runs_per_repeat)):
            dc = run_dcfpb(ex, model)
            t_dc.append(dc.attrs["runtime_s"])
        os_ = run_opensees(ex, model)
        t_os.append(os_.attrs["runtime_s"])
        if time_noheat:
            t_nh.append(run_opensees(ex, model, skip_heat=True).attrs["runtime_s"])
    row = dict(record=ex.rsn, dims=ex.dims, length_s=ex.length_s)
    row.update(agreement(dc, os_, model.T0_c))
    t_dcfpb, t_opensees = statistics.median(t_dc), statistics.median(t_os)
    row.update(
        t_dcfpb_s=t_dcfpb, t_opensees_s=t_opensees, speedup=t_opensees / t_dcfpb if t_dcfpb > 0 else float("nan")
    )
    if time_noheat:
        row["t_opensees_noheat_s"] = statistics.median(t_nh)
    row.update(
        record_s=ex.record_s,
        padded_s=ex.padded_s,
        cut_s=ex.cut_s,
        opensees_retried_steps=os_.attrs["retried_steps"],
        n_steps=dc.attrs["n_steps"],
    )
    return row, dc, os_


CUMULATIVE = (
    ("dcfpb", ()),
    ("+pi_22_7", ("pi_22_7",)),
    ("+kT_0789", ("pi_22_7", "kT_0789")),
    ("+quadrature", ("pi_22_7", "kT_0789", "quadrature")),
    ("+heat_sticking", ("pi_22_7", "kT_0789", "quadrature", "heat_sticking")),
    ("+velocity_lag", ("pi_22_7", "kT_0789", "quadrature", "heat_sticking", "velocity_lag")),
    ("+sphere_speed", emulate.SWITCHES),
)
"""Switch sets, each adding one FPBearingPTV feature to the previous (the last one = all)."""


def explain_case(ex: Excitation, os_: xr.Dataset, model: BearingModel | None = None) -> list[dict]:
    """Gap to OpenSees as FPBearingPTV's features are switched on in dcfpb, cumulatively and one at a time.

    One row per switch set: its peak displacement and the peak temperature that entered mu,
    their gaps to OpenSees, and the force-history NRMSE.  ``mode`` is ``cumulative`` (the
    set adds one switch to the row above) or ``alone`` (only that switch on).
    """
    model = model or comparison_model()
    rows = []
    sets = [("cumulative", name, sw) for name, sw in CUMULATIVE]
    sets += [("alone", s, (s,)) for s in emulate.SWITCHES]
    base_d = None
    for mode, name, sw in sets:
        ds = emulate.run_emulating(ex.ag_x_g, ex.ag_y_g, ex.dt_s, model, sw)
        two_d = ex.dims == 2
        d = ds.attrs["d_max_mm"]
        t = ds.attrs["T_emulated_max_C"]
        if base_d is None:
            base_d = d
        rows.append(
            dict(
                record=ex.rsn,
                dims=ex.dims,
                length_s=ex.length_s,
                mode=mode,
                switches=name,
                d_mm=d,
                d_change_vs_dcfpb=(d - base_d) / base_d,
                d_gap_to_opensees=(d - os_.attrs["d_max_mm"]) / os_.attrs["d_max_mm"],
                T_mu_max_C=t,
                T_rise_gap_to_opensees=rise_rel_err(t, os_.attrs["T_max_C"], model.T0_c),
                F_nrmse=nrmse(
                    ds.Fx.values, os_.Fx.values, ds.Fy.values if two_d else None, os_.Fy.values if two_d else None
                ),
                runs=ds.attrs["runs"],
                converged=ds.attrs["converged"],
                d_spread=ds.attrs["d_spread"],
            )
        )
    return rows


def timestep_check(ex: Excitation, model: BearingModel | None = None, refine: int = 4) -> dict:
    """Peak displacement of plain dcfpb at dt and at dt/refine: its own time-integration error."""
    model = model or comparison_model()
    fine_dt = ex.dt_s / refine
    n_fine = (ex.ag_x_g.size - 1) * refine + 1
    fx = resample(ex.ag_x_g, ex.dt_s, fine_dt)[:n_fine]
    fy = resample(ex.ag_y_g, ex.dt_s, fine_dt)[:n_fine] if ex.ag_y_g is not None else None
    coarse = simulate_sdof(ex.ag_x_g, ex.ag_y_g, ex.dt_s, model, ex.dt_s)
    fine = simulate_sdof(fx, fy, fine_dt, model, fine_dt)
    return dict(
        record=ex.rsn,
        dims=ex.dims,
        length_s=ex.length_s,
        dt_s=ex.dt_s,
        d_mm=coarse.attrs["d_max_mm"],
        dt_fine_s=fine_dt,
        d_fine_mm=fine.attrs["d_max_mm"],
        d_change=(fine.attrs["d_max_mm"] - coarse.attrs["d_max_mm"]) / coarse.attrs["d_max_mm"],
    )


def pendulum_bound(d_mm: float, model: BearingModel) -> float:
    """Relative excess of FPBearingPTV's restoring force at d over dcfpb's at the peak.

    Pendulum part N d / sqrt(R^2 - d^2) vs N d / R, as a fraction of dcfpb's total force
    N d / R + mu N (mu at its reference value): an upper bound of that effect on the force.
    """
    r = model.Rs_mm
    if d_mm >= r:
        return float("nan")
    extra = d_mm / math.sqrt(r * r - d_mm * d_mm) - d_mm / r
    return extra / (d_mm / r + model.mu0)


def kinematics_contrast(ex: Excitation, model: BearingModel | None = None) -> dict:
    """dcfpb with DCFP kinematics of the same stiffness (two plates of Rs/2): why the comparison uses 'single'.

    A DCFP bearing with plates of radius Rs/2 has the pendulum stiffness N/Rs of the single
    surface, but its slider sits at d/2 on each plate and slides at v/2, so each plate is
    heated at half the flux along half the path.
    """
    model = model or comparison_model()
    dcfp = model.replace(kinematics="double", Rs_mm=model.Rs_mm / 2.0)
    ds = simulate_sdof(ex.ag_x_g, ex.ag_y_g, ex.dt_s, dcfp, ex.dt_s)
    return dict(d_dcfpb_double_mm=ds.attrs["d_max_mm"], T_dcfpb_double_C=ds.attrs["T_max_C"])


def pendulum_force_nrmse(os_: xr.Dataset, model: BearingModel | None = None) -> float:
    """Force-history NRMSE that FPBearingPTV's pendulum term alone puts between the two programs.

    On OpenSees's own displacement history: dF = N u (1/sqrt(R^2 - u^2) - 1/R) per axis
    (FPBearingPTV's k2 = N/sqrt(R^2 - u^2) vs dcfpb's N/R), RMS over the run divided by the
    peak OpenSees force, like ``nrmse``.
    """
    model = model or comparison_model()
    r, n_load = model.Rs_mm, model.vertical_load_n

    def extra(u):
        return n_load * u * (1.0 / np.sqrt(r * r - u * u) - 1.0 / r)

    ux, uy = os_.ux.values, os_.uy.values
    return _rms_over_peak(np.hypot(extra(ux), extra(uy)), np.hypot(os_.Fx.values, os_.Fy.values))


def _rms_over_peak(diff_mag, ref_mag) -> float:
    peak = float(np.max(ref_mag))
    return float(math.sqrt(np.mean(np.asarray(diff_mag) ** 2)) / peak) if peak > 0 else float("nan")
