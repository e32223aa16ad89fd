"""Frozen copy of ``dcfpb.bearing.kernels`` as it was before the step loop was tuned (for bench_library.py).

Self-contained (friction factors and SOE tables copied in) so later edits of the package do not
move this baseline; plain ``numba.njit`` without the on-disk cache.  Not used by the study.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# --- indices into the parameter vector ---------------------------------------------------------
P_MU0 = 0  # reference friction coefficient (or mu_n for the constant model)
P_SIGMA = 1  # contact pressure, MPa
P_N = 2  # vertical load, N
P_KP = 3  # pendulum stiffness N/(2 Rs), N/mm
P_KF = 4  # elastic stiffness kf, N/mm
P_USE_P = 5  # 1: pressure dependency on
P_USE_V = 6  # 1: velocity dependency on
P_USE_T = 7  # 1: temperature dependency on
P_COUPLED = 8  # 1: circular yield surface (coupling), 0: per-axis
P_HEAT_PART = 9  # fraction of frictional heat entering the plate
P_HALF = 10  # half side of the equal-area square contact, mm
P_X0 = 11  # monitor grid: first x, mm
P_HX = 12  # monitor grid: x spacing, mm
P_NX = 13  # monitor grid: number of x points
P_Y0 = 14  # monitor grid: first y, mm
P_HY = 15  # monitor grid: y spacing, mm
P_NY = 16  # monitor grid: number of y points
P_PRECISE = 17  # 0: simplified (centre point), 1: precise (mean over covered points)
P_EXACT = 18  # 0: fast SOE heat, 1: exact O(N^2) heat
P_CGAIN = 19  # sqrt(D)/(k sqrt(pi))
P_DT = 20  # time step, s
P_T0 = 21  # initial plate temperature, degC
P_MASS = 22  # mass, N s^2/mm
P_BETA = 23  # Newmark beta_c
P_DAMP = 24  # damping coefficient c, N s/mm
P_SLIDER_FRAC = 25  # slider position on the heated plate per unit bearing displacement (0.5 DCFP, 1 single)
P_SLIP_FRAC = 26  # sliding speed on that plate per unit bearing speed (0.5 DCFP, 1 single)
N_PAR = 27

# --- columns of the history array ---------------------------------------------------------------
H_UX, H_UY, H_VX, H_VY, H_FX, H_FY, H_FFX, H_FFY, H_MU, H_T, H_SLIDING = range(11)
H_EIN, H_EDISS, H_EKIN, H_EPEND, H_EEL, H_AX, H_AY, H_Q = range(11, 19)
N_HIST = 19


@njit
def factor_value(row, x):
    """Evaluate one dependency factor (form + coefficients in ``row``) at x."""
    form = int(row[0])
    c0, c1, c2, c3 = row[1], row[2], row[3], row[4]
    if form == 0:
        return 1.0
    if form == 1:
        return c0 * x**c1 + c2
    if form == 2:
        return 1.0 - c0 * np.exp(-c1 * x)
    if form == 3:
        return c0 * np.exp(-c1 * x)
    if form == 4:
        return c0 ** (c1 * (x - c2))
    if form == 5:
        return c0 * (c1 ** (c2 * x) + c3)
    return np.nan


@njit
def friction_coefficient(mu0, law, sigma_mpa, v_mm_s, t_c, use_p, use_v, use_t):
    """mu = mu0 * gamma(sigma) * alpha(v) * beta(T) with each factor switchable (eq 2-7)."""
    mu = mu0
    if use_p:
        mu *= factor_value(law[0], sigma_mpa)
    if use_v:
        mu *= factor_value(law[1], v_mm_s)
    if use_t:
        mu *= factor_value(law[2], t_c)
    return mu


@njit
def soe_tables(s, w, dt):
    """Per-mode one-step decay exp(-s dt) and the state gain of one step of unit flux."""
    decay = np.exp(-s * dt)
    gain = w * (1.0 - decay) / s
    return decay, gain


@njit
def return_map_coupled(dx, dy, ox, oy, r_f, kf):
    """Radial return on the circular yield surface of radius r_f (Fig 3-10a / 3-21).

    Returns (Ffx, Ffy, Ox, Oy, sliding): friction force (N), new plastic
    displacement (mm) and 1.0 if the trial state left the surface.
    """
    ex = dx - ox
    ey = dy - oy
    e = math.sqrt(ex * ex + ey * ey)
    if e <= r_f:
        return kf * ex, kf * ey, ox, oy, 0.0
    nx = ex / e
    ny = ey / e
    ox = dx - r_f * nx
    oy = dy - r_f * ny
    return kf * r_f * nx, kf * r_f * ny, ox, oy, 1.0


@njit
def return_map_axis(d, o, r_f, kf):
    """One-axis elastic-perfectly-plastic return (uncoupled model, Fig 3-10b): (Ff, O, sliding)."""
    e = d - o
    if abs(e) <= r_f:
        return kf * e, o, 0.0
    sgn = 1.0 if e > 0.0 else -1.0
    o = d - r_f * sgn
    return kf * r_f * sgn, o, 1.0


@njit
def _bring_point_to(p, i, V, last, s, decay, dt):
    """Decay point p's SOE state lazily from its last update to 'as of step i-1'."""
    gap = (i - 1) - last[p]
    K = s.shape[0]
    if gap == 1:
        for k in range(K):
            V[p, k] *= decay[k]
    elif gap > 1:
        tg = gap * dt
        for k in range(K):
            V[p, k] *= math.exp(-s[k] * tg)


@njit
def point_temperature(p, i, q, V, last, qh, s, decay, gain, par):
    """Temperature of monitor point p at step i when it receives flux q over step i (eq 2-18).

    Fast path: latest step exact + SOE history (state advanced lazily, so a
    point that receives no flux costs nothing until it is read again).
    Exact path: full convolution of the stored flux history of the point.
    """
    dt = par[P_DT]
    c = par[P_CGAIN]
    if par[P_EXACT] > 0.5:
        qh[p, i] = q
        acc = 0.0
        for j in range(1, i + 1):
            qj = qh[p, j]
            if qj != 0.0:
                acc += qj * 2.0 * (math.sqrt((i - j + 1) * dt) - math.sqrt((i - j) * dt))
        return par[P_T0] + c * acc
    _bring_point_to(p, i, V, last, s, decay, dt)
    hist = 0.0
    K = s.shape[0]
    for k in range(K):
        hist += decay[k] * V[p, k]
        V[p, k] = decay[k] * V[p, k] + q * gain[k]
    last[p] = i
    return par[P_T0] + c * (2.0 * q * math.sqrt(dt) + hist)


@njit
def covered_range(centre, first, spacing, count, half):
    """Index range [lo, hi] of grid points within +-half of centre (empty when lo > hi)."""
    if count == 1:
        if abs(centre - first) <= half:
            return 0, 0
        return 1, 0
    lo = int(math.ceil((centre - half - first) / spacing - 1e-9))
    hi = int(math.floor((centre + half - first) / spacing + 1e-9))
    if lo < 0:
        lo = 0
    if hi > count - 1:
        hi = count - 1
    return lo, hi


@njit
def heat_step(i, dx, dy, q, V, last, qh, s, decay, gain, par):
    """Apply flux q (W/mm^2) under the slider (at d/2 for a DCFP bearing) and return the effective temperature.

    A monitor point is heated while its distance to the slider centre is at
    most half the side of the equal-area square, sqrt(pi) phi / 4 (eq 2-19 /
    3-6; the 0.886 r of Kumar et al.): a circle, so the model does not depend
    on how the record's axes are oriented.  Simplified model: the plate-centre
    point.  Precise model: mean temperature of the heated grid points (eq 2-19
    note 4); NaN when the slider is off the grid.
    """
    half = par[P_HALF]
    sx = par[P_SLIDER_FRAC] * dx
    sy = par[P_SLIDER_FRAC] * dy
    if par[P_PRECISE] < 0.5:
        qc = q if sx * sx + sy * sy <= half * half * (1.0 + 1e-12) else 0.0
        return point_temperature(0, i, qc, V, last, qh, s, decay, gain, par)
    nx = int(par[P_NX])
    ny = int(par[P_NY])
    x0 = par[P_X0]
    hx = par[P_HX]
    y0 = par[P_Y0]
    hy = par[P_HY]
    ix0, ix1 = covered_range(sx, x0, hx, nx, half)
    iy0, iy1 = covered_range(sy, y0, hy, ny, half)
    r2 = half * half * (1.0 + 1e-12)
    tsum = 0.0
    cnt = 0
    for iy in range(iy0, iy1 + 1):
        ey = y0 + iy * hy - sy
        for ix in range(ix0, ix1 + 1):
            ex = x0 + ix * hx - sx
            if ex * ex + ey * ey <= r2:
                tsum += point_temperature(iy * nx + ix, i, q, V, last, qh, s, decay, gain, par)
                cnt += 1
    if cnt == 0:
        return np.nan
    return tsum / cnt


@njit
def bearing_step(i, dx, dy, speed_mu, speed_heat, t_prev, mu_factor, st, law, V, last, qh, s, decay, gain, par):
    """State determination of the bearing at step i for imposed displacement (dx, dy).

    ``speed_mu`` enters the velocity factor (override hook), ``speed_heat`` the
    heat flux; ``t_prev`` is the temperature entering beta (previous step or
    override).  ``st`` holds the plastic displacement (Ox, Oy).  Returns
    (Fx, Fy, Ffx, Ffy, mu, sliding, T, q, dOx, dOy).
    """
    mu = (
        friction_coefficient(
            par[P_MU0], law, par[P_SIGMA], speed_mu, t_prev, par[P_USE_P] > 0.5, par[P_USE_V] > 0.5, par[P_USE_T] > 0.5
        )
        * mu_factor
    )
    n_load = par[P_N]
    kf = par[P_KF]
    r_f = mu * n_load / kf
    ox0 = st[0]
    oy0 = st[1]
    if par[P_COUPLED] > 0.5:
        ffx, ffy, ox, oy, sl = return_map_coupled(dx, dy, ox0, oy0, r_f, kf)
    else:
        ffx, ox, slx = return_map_axis(dx, ox0, r_f, kf)
        ffy, oy, sly = return_map_axis(dy, oy0, r_f, kf)
        sl = 1.0 if (slx > 0.5 or sly > 0.5) else 0.0
    st[0] = ox
    st[1] = oy
    q = 0.0
    if sl > 0.5:
        q = par[P_HEAT_PART] * mu * par[P_SIGMA] * speed_heat * par[P_SLIP_FRAC] * 1e-3
    t_eff = heat_step(i, dx, dy, q, V, last, qh, s, decay, gain, par)
    kp = par[P_KP]
    return kp * dx + ffx, kp * dy + ffy, ffx, ffy, mu, sl, t_eff, q, ox - ox0, oy - oy0


@njit
def _record_state(hist, i, ux, uy, vx, vy, fx, fy, ffx, ffy, mu, t_eff, sl, q, m, kp, kf):
    """Store step i and its kinetic, pendulum and elastic-spring energies (N mm)."""
    hist[i, H_UX] = ux
    hist[i, H_UY] = uy
    hist[i, H_VX] = vx
    hist[i, H_VY] = vy
    hist[i, H_FX] = fx
    hist[i, H_FY] = fy
    hist[i, H_FFX] = ffx
    hist[i, H_FFY] = ffy
    hist[i, H_MU] = mu
    hist[i, H_T] = t_eff
    hist[i, H_SLIDING] = sl
    hist[i, H_Q] = q
    hist[i, H_EKIN] = 0.5 * m * (vx * vx + vy * vy)
    hist[i, H_EPEND] = 0.5 * kp * (ux * ux + uy * uy)
    hist[i, H_EEL] = 0.5 * (ffx * ffx + ffy * ffy) / kf


@njit
def _alloc_heat(par, n, K):
    npts = int(par[P_NX]) * int(par[P_NY])
    V = np.zeros((npts, K))
    last = np.zeros(npts, dtype=np.int64)
    if par[P_EXACT] > 0.5:
        qh = np.zeros((npts, n))
    else:
        qh = np.zeros((1, 1))
    return V, last, qh


@njit
def sdof_kernel(agx, agy, two_d, par, law, s, w, v_override, t_override, mu_factor):
    """Rigid mass on one DCFP bearing under ground acceleration (eqs 2-22, 3-11..3-16).

    Newmark (beta_c) in the unbalanced-force-release form: the step is
    predicted with the previous tangent stiffness k(i-1) and the force error
    of the prediction is carried into the next step through QF(i-1).

    agx, agy: ground acceleration, mm/s^2, on the analysis grid (agy ignored
    unless two_d).  v_override / t_override: empty arrays, or per-step speed
    (mm/s) / temperature (degC) used in mu instead of the run's own.
    mu_factor: empty or per-step multiplier on mu.  Returns hist (n, N_HIST).
    """
    n = agx.shape[0]
    dt = par[P_DT]
    m = par[P_MASS]
    kp = par[P_KP]
    kf = par[P_KF]
    bc = par[P_BETA]
    c = par[P_DAMP]
    decay, gain = soe_tables(s, w, dt)
    V, last, qh = _alloc_heat(par, n, s.shape[0])
    hist = np.zeros((n, N_HIST))
    hist[0, H_T] = par[P_T0]
    hist[0, H_MU] = np.nan
    st = np.zeros(2)
    use_vo = v_override.shape[0] == n
    use_to = t_override.shape[0] == n
    use_mf = mu_factor.shape[0] == n
    ux = uy = vx = vy = ax = ay = 0.0
    fx = fy = 0.0
    k_prev = kp + kf
    t_used = par[P_T0]
    off_grid = 0
    for i in range(1, n):
        denom = 1.0 + 0.5 * c * dt / m + bc * k_prev * dt * dt / m
        gx = agx[i]
        gy = agy[i] if two_d else 0.0
        ax_new = (
            -(gx + fx / m + c / m * (vx + 0.5 * ax * dt) + k_prev / m * (vx * dt + (0.5 - bc) * ax * dt * dt)) / denom
        )
        ux_new = ux + vx * dt + (0.5 - bc) * ax * dt * dt + bc * ax_new * dt * dt
        vx_new = vx + 0.5 * (ax + ax_new) * dt
        if two_d:
            ay_new = (
                -(gy + fy / m + c / m * (vy + 0.5 * ay * dt) + k_prev / m * (vy * dt + (0.5 - bc) * ay * dt * dt))
                / denom
            )
            uy_new = uy + vy * dt + (0.5 - bc) * ay * dt * dt + bc * ay_new * dt * dt
            vy_new = vy + 0.5 * (ay + ay_new) * dt
        else:
            ay_new = uy_new = vy_new = 0.0
        speed = math.sqrt(vx_new * vx_new + vy_new * vy_new)
        speed_mu = v_override[i] if use_vo else speed
        mf = mu_factor[i] if use_mf else 1.0
        fx_new, fy_new, ffx, ffy, mu, sl, t_eff, q, dox, doy = bearing_step(
            i, ux_new, uy_new, speed_mu, speed, t_used, mf, st, law, V, last, qh, s, decay, gain, par
        )
        if math.isnan(t_eff):
            off_grid += 1
            t_eff = par[P_T0]
        t_used = t_override[i] if use_to else t_eff
        # energies (N mm): input = -m ag . du (relative frame), dissipated = Ff . dO
        ein = -m * (
            0.5 * (agx[i - 1] + gx) * (ux_new - ux) + (0.5 * (agy[i - 1] + gy) * (uy_new - uy) if two_d else 0.0)
        )
        hist[i, H_EIN] = hist[i - 1, H_EIN] + ein
        hist[i, H_EDISS] = hist[i - 1, H_EDISS] + ffx * dox + ffy * doy
        ux, uy, vx, vy, ax, ay = ux_new, uy_new, vx_new, vy_new, ax_new, ay_new
        fx, fy = fx_new, fy_new
        k_prev = kp if sl > 0.5 else kp + kf
        _record_state(hist, i, ux, uy, vx, vy, fx, fy, ffx, ffy, mu, t_eff, sl, q, m, kp, kf)
        hist[i, H_AX] = ax
        hist[i, H_AY] = ay
    return hist, off_grid


@njit
def plate_temperature_field(V, last, i, s, par):
    """Temperature (degC) of every monitor point as of step i, fast-heat state only (Figs 3-7/3-8)."""
    npts = V.shape[0]
    out = np.empty(npts)
    dt = par[P_DT]
    for p in range(npts):
        tg = (i - last[p]) * dt
        acc = 0.0
        for k in range(s.shape[0]):
            acc += V[p, k] * math.exp(-s[k] * tg)
        out[p] = par[P_T0] + par[P_CGAIN] * acc
    return out


@njit
def orbit_kernel(ux, uy, n_load, par, law, s, w, mu_factor, snap_steps):
    """Displacement-controlled bearing (laboratory protocol): imposed ux(t), uy(t) in mm.

    Velocity is the backward difference over each step (the flux is constant
    over the same step).  n_load: empty, or per-step vertical load (N), which
    changes the pressure sigma = N / A and the yield radius.  Input energy is
    the work done on the bearing, int F . du.  snap_steps: steps at which the
    temperature of every monitor point is stored (fast heat only).
    Returns (hist, off_grid, field[len(snap_steps), n_points]).
    """
    n = ux.shape[0]
    dt = par[P_DT]
    kp0 = par[P_KP]
    kf = par[P_KF]
    decay, gain = soe_tables(s, w, dt)
    V, last, qh = _alloc_heat(par, n, s.shape[0])
    hist = np.zeros((n, N_HIST))
    hist[0, H_UX] = ux[0]
    hist[0, H_UY] = uy[0]
    hist[0, H_T] = par[P_T0]
    hist[0, H_MU] = np.nan
    st = np.zeros(2)
    st[0] = ux[0]
    st[1] = uy[0]
    use_n = n_load.shape[0] == n
    use_mf = mu_factor.shape[0] == n
    n_ref = par[P_N]
    sigma_ref = par[P_SIGMA]
    t_used = par[P_T0]
    off_grid = 0
    fx = kp0 * ux[0]
    fy = kp0 * uy[0]
    field = np.zeros((snap_steps.shape[0], V.shape[0]))
    isnap = 0
    for i in range(1, n):
        if use_n:
            # pressure and pendulum stiffness scale with the vertical load
            par[P_N] = n_load[i]
            par[P_SIGMA] = sigma_ref * n_load[i] / n_ref
            par[P_KP] = kp0 * n_load[i] / n_ref
        vx = (ux[i] - ux[i - 1]) / dt
        vy = (uy[i] - uy[i - 1]) / dt
        speed = math.sqrt(vx * vx + vy * vy)
        mf = mu_factor[i] if use_mf else 1.0
        fx_new, fy_new, ffx, ffy, mu, sl, t_eff, q, dox, doy = bearing_step(
            i, ux[i], uy[i], speed, speed, t_used, mf, st, law, V, last, qh, s, decay, gain, par
        )
        if math.isnan(t_eff):
            off_grid += 1
            t_eff = par[P_T0]
        t_used = t_eff
        hist[i, H_EIN] = (
            hist[i - 1, H_EIN] + 0.5 * (fx + fx_new) * (ux[i] - ux[i - 1]) + 0.5 * (fy + fy_new) * (uy[i] - uy[i - 1])
        )
        hist[i, H_EDISS] = hist[i - 1, H_EDISS] + ffx * dox + ffy * doy
        fx, fy = fx_new, fy_new
        _record_state(hist, i, ux[i], uy[i], vx, vy, fx, fy, ffx, ffy, mu, t_eff, sl, q, 0.0, par[P_KP], kf)
        while isnap < snap_steps.shape[0] and snap_steps[isnap] == i:
            field[isnap] = plate_temperature_field(V, last, i, s, par)
            isnap += 1
    if use_n:
        par[P_N] = n_ref
        par[P_SIGMA] = sigma_ref
        par[P_KP] = kp0
    return hist, off_grid, field
