"""Switch FPBearingPTV's modelling choices on, one at a time, on the dcfpb side.

Each switch reproduces one thing the OpenSees element does differently (see
``dcfpb.opensees.opensees``) through dcfpb's existing hooks only (``law``, ``mu_factor``,
``heat_partition``, ``T_override_c``, ``v_override_mm_s``), so the share of each one in
a dcfpb-vs-OpenSees gap is measured, not guessed:

``pi_22_7``       p = N/(22/7 r^2) in kp and in the flux, heat gain sqrt(D 7/22)/k, heated while
                  |u| < r sqrt(22/28) (dcfpb: |u| <= r sqrt(pi/4); both test a circle on the
                  resultant displacement);
``kT_0789``       kT = 0.789 (0.7^(T/50) + 0.4) instead of 0.79 (...);
``quadrature``    rectangle rule sum_j q_{n-j} dt / sqrt((j+1) dt) for eq 2-18;
``heat_sticking`` flux mu p |v| whether sliding or not (dcfpb: only while sliding);
``sphere_speed``  speed sqrt((ux vx/Rx + uy vy/Ry)^2 + |v|^2) in flux and kv, Rx = sqrt(R^2-ux^2);
``velocity_lag``  kv from the previous step's speed (the Newmark predictor), not the current one.

The heat switches and ``velocity_lag`` change the temperature / speed that enters mu:
the run is repeated with ``T_override_c`` / ``v_override_mm_s`` built from the previous
run until the peak displacement settles (a causal fixed point, converges in a few runs).
Not emulated (no hook): FPBearingPTV's pendulum stiffness N/sqrt(R^2-u^2) and its
Newton-converged steps (dcfpb releases the unbalanced force into the next step).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from scipy.signal import fftconvolve

from ..bearing.friction import Factor, FrictionLaw, factor_value, get_law
from ..bearing.heat import heat_gain
from ..bearing.model import BearingModel
from ..bearing.simulate import simulate_sdof

PI_OPENSEES = 22.0 / 7.0
"""The value of pi in FPBearingPTV."""

KT_SCALE_OPENSEES = 0.789
"""Leading coefficient of kT in FPBearingPTV (Kumar et al. 2015 print 0.79)."""

HEAT_SWITCHES = ("pi_22_7", "quadrature", "heat_sticking", "sphere_speed")
SWITCHES = ("pi_22_7", "kT_0789", "quadrature", "heat_sticking", "sphere_speed", "velocity_lag")


def rectangle_rise(q_w_mm2, dt_s: float, c_gain: float) -> np.ndarray:
    """FPBearingPTV's quadrature of eq 2-18: dT_i = c sum_{k<=i} q_k dt / sqrt((i - k + 1) dt), degC.

    q_k (W/mm^2) is the flux computed from the state at the end of step k; dT_i is the rise
    that enters mu of step i+1 (OpenSees's "current" temperature).  The exact integral of a
    flux held over one step is 2 sqrt(dt); the rectangle rule gives sqrt(dt), so a constant
    flux reads low by about 1.46 / (2 sqrt(n)) after n steps (zeta(1/2) = -1.46).
    """
    q = np.asarray(q_w_mm2, dtype=np.float64)
    w = dt_s / np.sqrt(np.arange(1, q.size + 1) * dt_s)
    return c_gain * fftconvolve(q, w)[: q.size]


def exact_rise(q_w_mm2, dt_s: float, c_gain: float) -> np.ndarray:
    """Exact eq 2-18 for q_k held over step k (dcfpb's convention, q[0] unused), by FFT, degC.

    Same numbers as ``dcfpb.bearing.heat.temperature_rise_exact`` in O(N log N).
    """
    q = np.asarray(q_w_mm2, dtype=np.float64).copy()
    q[0] = 0.0
    m = np.arange(q.size, dtype=np.float64)
    w = 2.0 * (np.sqrt((m + 1.0) * dt_s) - np.sqrt(m * dt_s))
    # dT_i = c sum_{k=1..i} q_k w_{i-k}
    return c_gain * fftconvolve(q, w)[: q.size]


def sphere_speed(ux, uy, vx, vy, r_mm: float) -> np.ndarray:
    """FPBearingPTV's sliding speed on the sphere, sqrt((ux vx/Rx + uy vy/Ry)^2 + vx^2 + vy^2), mm/s."""
    rx = np.sqrt(r_mm**2 - ux**2)
    ry = np.sqrt(r_mm**2 - uy**2)
    return np.sqrt((vx * ux / rx + vy * uy / ry) ** 2 + vx**2 + vy**2)


def covered(
    ux, uy, r_contact_mm: float, region: str = "circle", pi_value: float = math.pi, strict: bool = False
) -> np.ndarray:
    """Whether the plate centre is heated (slider at d on a single surface), eq 2-19 / 3-6.

    ``circle``: |u| <= r sqrt(pi)/2 = 0.886 r (dcfpb's kernels, same round-off margin), or
    |u| < r sqrt(pi)/2 with ``strict`` (FPBearingPTV, with its pi); ``square``: |ux|, |uy|
    <= r sqrt(pi)/2 (an axis-aligned equal-area square, dcfpb before commit a1f70ed).
    """
    half = math.sqrt(pi_value) * r_contact_mm / 2.0
    if region == "square":
        return (np.abs(ux) <= half) & (np.abs(uy) <= half)
    if region == "circle":
        if strict:
            return np.hypot(ux, uy) < half
        return ux * ux + uy * uy <= half * half * (1.0 + 1e-12)
    raise ValueError(f"region={region!r}: expected 'circle' or 'square'")


def opensees_temperature(
    ds: xr.Dataset,
    model: BearingModel,
    quadrature: bool = True,
    while_sticking: bool = True,
    on_sphere: bool = True,
    pi_value: float = PI_OPENSEES,
    region: str = "circle",
    strict: bool | None = None,
) -> np.ndarray:
    """Plate-centre temperature (degC) that enters mu of the next step, computed FPBearingPTV's way (eqs 2-18/2-19).

    Uses the run's own histories (``ux, uy, vx, vy, mu, sliding``).  Element i is the
    temperature after step i, aligned with ``T_override_c`` (whose element i-1 enters mu_i).
    ``strict`` (default: pi_value != pi) selects FPBearingPTV's |u| < 0.886 r.  With
    quadrature=False, while_sticking=False, on_sphere=False and pi_value=pi it is dcfpb's
    own simplified-model temperature (single kinematics).
    """
    ux, uy, vx, vy = (ds[k].values for k in ("ux", "uy", "vx", "vy"))
    r = model.phi_mm / 2.0
    speed = sphere_speed(ux, uy, vx, vy, model.Rs_mm) if on_sphere else np.hypot(vx, vy)
    pressure = model.vertical_load_n / (pi_value * r * r)
    mu = np.nan_to_num(ds.mu.values, nan=0.0)
    q = mu * pressure * speed * 1e-3 * model.heat_partition
    if not while_sticking:
        q = q * ds.sliding.values
    if strict is None:
        strict = pi_value != math.pi
    q = q * covered(ux, uy, r, region, pi_value, strict)
    c = heat_gain() * math.sqrt(math.pi / pi_value)
    if quadrature:
        rise = rectangle_rise(q, ds.dt_s, c)
        rise[0] = 0.0
    else:
        rise = exact_rise(q, ds.dt_s, c)
    return model.T0_c + rise


def lagged_speed(ds: xr.Dataset, model: BearingModel, on_sphere: bool) -> np.ndarray:
    """Speed entering kv of step i = the speed at the end of step i-1 (mm/s), as FPBearingPTV does."""
    ux, uy, vx, vy = (ds[k].values for k in ("ux", "uy", "vx", "vy"))
    s = sphere_speed(ux, uy, vx, vy, model.Rs_mm) if on_sphere else np.hypot(vx, vy)
    out = np.empty_like(s)
    out[0] = 0.0
    out[1:] = s[:-1]
    return out


def with_kT_scale(law, scale: float) -> FrictionLaw:
    """The law set with the leading coefficient of the temperature factor replaced."""
    law = get_law(law)
    t = law.temperature
    if t.form != "scaled_base_power":
        raise ValueError(f"law {law.name!r}: kT_0789 needs the Kumar temperature form, got {t.form!r}")
    return FrictionLaw(
        name=f"{law.name}_kT{scale:g}",
        pressure=law.pressure,
        velocity=law.velocity,
        temperature=Factor(t.form, (scale,) + tuple(t.coeffs[1:]), t.source + f" (scale {scale:g})"),
        notes=law.notes,
    )


def _pressure_factor(model: BearingModel, p_mpa: float) -> float:
    return float(factor_value(get_law(model.law).pressure.row(), p_mpa))


def _emulated_bearing(model: BearingModel, switches: tuple, n: int):
    """(model, mu factor per step or None, pi) with FPBearingPTV's kT scale and pi = 22/7 where switched on."""
    m = model
    mu_factor = None
    if "kT_0789" in switches:
        m = m.replace(law=with_kT_scale(m.law, KT_SCALE_OPENSEES))
    pi_value = PI_OPENSEES if "pi_22_7" in switches else math.pi
    if "pi_22_7" in switches and m.pressure_dep:
        p_os = m.pressure_mpa * math.pi / PI_OPENSEES
        mu_factor = np.full(n, _pressure_factor(m, p_os) / _pressure_factor(m, m.pressure_mpa))
    return m, mu_factor, pi_value


def _opensees_overrides(ds: xr.Dataset, m: BearingModel, switches: tuple, heat_on: bool, speed_on: bool, pi_value):
    """(temperature, speed) overrides of the next run: FPBearingPTV's histories rebuilt from run ``ds``."""
    t_ov = v_ov = None
    if heat_on:
        t_ov = opensees_temperature(
            ds,
            m,
            quadrature="quadrature" in switches,
            while_sticking="heat_sticking" in switches,
            on_sphere="sphere_speed" in switches,
            pi_value=pi_value,
        )
    if speed_on:
        if "velocity_lag" in switches:
            v_ov = lagged_speed(ds, m, on_sphere="sphere_speed" in switches)
        else:
            v_ov = sphere_speed(ds.ux.values, ds.uy.values, ds.vx.values, ds.vy.values, m.Rs_mm)
    return t_ov, v_ov


def _iterate_overrides(run, overrides, ds: xr.Dataset, max_runs: int, rtol: float, t_tol_c: float):
    """The causal fixed point: rerun with the overrides of the previous run until they and the peak settle.

    Returns (last run, temperature that entered mu, peak of every run, converged, runs).
    """
    t_used = ds["T"].values
    peaks = [ds.attrs["d_max_mm"]]
    converged = False
    runs = 1
    t_ov, v_ov = overrides(ds)
    while runs < max_runs:
        ds = run(t_ov, v_ov)
        runs += 1
        peaks.append(ds.attrs["d_max_mm"])
        t_used = t_ov if t_ov is not None else ds["T"].values
        t_new, v_new = overrides(ds)
        change = max(_max_change(t_new, t_ov), _max_change(v_new, v_ov))
        t_ov, v_ov = t_new, v_new
        if change <= t_tol_c and abs(peaks[-1] - peaks[-2]) <= rtol * max(abs(peaks[-1]), 1.0):
            converged = True
            break
    return ds, t_used, peaks, converged, runs


def run_emulating(
    ag_x_g,
    ag_y_g,
    dt_s: float,
    model: BearingModel,
    switches=(),
    max_runs: int = 30,
    rtol: float = 1e-6,
    t_tol_c: float = 1e-3,
    spread_runs: int = 5,
) -> xr.Dataset:
    """dcfpb run (input already on the dt_s grid) with the given FPBearingPTV switches on.

    Overrides are rebuilt from the previous run until the temperature/speed histories change
    by less than t_tol_c (degC, mm/s) and the peak displacement by less than rtol, or
    max_runs is reached: stick-slip switching late in long records can keep a few steps
    flipping, so the peak's relative spread over the last ``spread_runs`` runs is returned
    as ``d_spread`` (its uncertainty).  Attrs: ``T_emulated_max_C`` (peak of the temperature
    that entered mu: the OpenSees-style one when a heat switch is on, else dcfpb's own),
    ``runs``, ``converged``, ``d_spread``, ``switches``.  ValueError for an unknown switch.
    """
    switches = tuple(switches)
    bad = [s for s in switches if s not in SWITCHES]
    if bad:
        raise ValueError(f"unknown switch(es) {bad}; expected any of {SWITCHES}")
    n = np.asarray(ag_x_g).size if ag_y_g is None else min(np.asarray(ag_x_g).size, np.asarray(ag_y_g).size)
    m, mu_factor, pi_value = _emulated_bearing(model, switches, n)
    heat_on = any(s in switches for s in HEAT_SWITCHES) and m.temperature_dep
    speed_on = "velocity_lag" in switches or ("sphere_speed" in switches and m.velocity_dep)

    def run(t_ov=None, v_ov=None):
        return simulate_sdof(
            ag_x_g, ag_y_g, dt_s, m, dt_s, v_override_mm_s=v_ov, T_override_c=t_ov, mu_factor=mu_factor
        )

    def overrides(ds):
        return _opensees_overrides(ds, m, switches, heat_on, speed_on, pi_value)

    ds = run()
    if heat_on or speed_on:
        ds, t_used, peaks, converged, runs = _iterate_overrides(run, overrides, ds, max_runs, rtol, t_tol_c)
    else:
        t_used, peaks, converged, runs = ds["T"].values, [ds.attrs["d_max_mm"]], True, 1
    tail = peaks[-spread_runs:] if not converged else peaks[-1:]
    spread = (max(tail) - min(tail)) / max(abs(peaks[-1]), 1e-12)
    ds.attrs.update(
        T_emulated_max_C=float(np.nanmax(t_used)),
        runs=runs,
        converged=int(converged),
        d_spread=float(spread),
        switches=",".join(switches) or "none",
    )
    return ds


def _max_change(a, b) -> float:
    if a is None or b is None:
        return 0.0
    return float(np.max(np.abs(a - b)))
