"""Numba kernels of the virtual test rig (emulated laboratory).

The rig deliberately avoids the design model's shortcuts (``dcfpb.bearing.kernels``):

* heat conduction is solved by finite volumes in a finite-thickness steel plate
  (x-y-z grid; ny = 1 gives the x-z strip of a 1D test) with lateral
  conduction, an adiabatic back face and the frictional flux spread over the
  cells the contact covers (partial cover by area): in 2D the true circular
  slider of diameter phi, in the 1D strip the equal-area square's side
  sqrt(pi) phi / 2 (eq 2-19), instead of the semi-infinite formula eq 2-18 at
  isolated monitor points;
* friction uses the thesis law families (eq 2-7) with the rig's own contact
  temperature, a breakaway (static) peak after every stick, wear with
  accumulated travel and a yield surface blended between the circle
  (coupled, Fig 3-10a) and the per-axis square (Fig 3-10b);
* mechanisms the diagnosis catalogue does not hold (``unmodelled_factor``:
  a plate patch, direction and outward/return asymmetry, a low-speed rise,
  a run-in of each test; softening above a friction temperature, hardening
  with the reversals of a test, waviness of the plate) can be planted to test
  the diagnosis on the unknown; three more imitate a catalogue effect on part of the data
  (friction rising toward the plate edge or higher on its outer band, higher while the plate is cold,
  rising late in long tests, higher sliding one way only);
* other forms of catalogue mechanisms (``dcfpb.lab.variants``): wear stepping
  between tests, a two-stage breakaway, a heat partition falling with the
  friction temperature.

Time stepping: per step, friction from the plate state at the start of the
step, return map, flux, then lateral conduction (explicit) and through-
thickness conduction (backward Euler, tridiagonal, factorised once).
Units: mm, s, N, MPa, degC, W/mm^2 (heat capacity per volume k/D in J/(mm^3 degC)).
"""

from __future__ import annotations

import math

import numpy as np

from ..audit.numba_cache import njit
from ..bearing.friction import friction_coefficient

# --- parameter vector ----------------------------------------------------------------------------
R_MU0 = 0  # reference friction coefficient (60 MPa, 400 mm/s, 20 degC)
R_N_REF = 1  # reference vertical load, N (pressure R_SIGMA_REF)
R_SIGMA_REF = 2  # contact pressure at R_N_REF, MPa
R_RS = 3  # plate radius Rs, mm
R_KF = 4  # elastic stiffness kf, N/mm
R_USE_P = 5  # pressure factor on (its strength is inside the law array)
R_USE_V = 6  # velocity factor on
R_USE_T = 7  # temperature factor on
R_COUPLING = 8  # weight of the circular (coupled) yield surface, 0..1
R_HEAT_RES = 9  # weight of the patch-mean surface temperature in the friction temperature, 0..1
R_HEAT_PART = 10  # fraction of the frictional heat entering the plate
R_HALF = 11  # half side of the equal-area square contact patch, mm
R_BREAK = 12  # breakaway: static / kinetic friction - 1 right after a stick
R_BREAK_MM = 13  # travel over which the breakaway excess decays (e-fold), mm
R_WEAR = 14  # wear: relative change of mu per metre of accumulated travel (at small travel)
R_WEAR_M = 15  # wear saturation travel, m
R_S0 = 16  # accumulated travel before this test, mm
R_DT = 17  # time step, s
R_T0 = 18  # initial plate temperature, degC
R_K = 19  # conductivity, W/(mm degC)
R_D = 20  # diffusivity, mm^2/s
R_SLIDER_FRAC = 21  # slider position on the plate per unit bearing displacement (1/2 for DCFP)
R_SENSOR_Z = 22  # thermocouple depth below the sliding surface, mm (at the plate centre)
R_SENSOR_TAU = 23  # thermocouple time constant, s
R_X0 = 24  # first cell centre x, mm
R_HX = 25  # cell size x, mm
R_NX = 26
R_Y0 = 27
R_HY = 28
R_NY = 29  # 1: strip (1D test, patch covers the full width)
R_RADIUS = 30  # slider radius phi / 2, mm (2D contact disc)
# mechanisms outside the diagnosis catalogue (dcfpb.lab.unmodelled); 0 = absent
R_PATCH = 31  # plate patch: relative mu excess at the patch centre
R_PATCH_X = 32  # patch centre: slider position x on the plate, mm
R_PATCH_W = 33  # patch width (Gaussian standard deviation in x), mm
R_DIR = 34  # direction asymmetry: mu x (1 + a vx/|v|)
R_OUT = 35  # outward/return asymmetry: mu x (1 + b (u . v)/(|u| |v|))
R_LOWV = 36  # low-speed rise: mu x (1 + c exp(-|v| / v_s))
R_LOWV_MM_S = 37  # v_s of the low-speed rise, mm/s
R_RUNIN = 38  # run-in of each test: mu x (1 + r exp(-s_test / L)), s_test the travel in this test
R_RUNIN_MM = 39  # L of the run-in, mm
R_HOT = 40  # hot softening: mu x (1 - d / (1 + exp(-(T_f - T_h) / w))), T_f the friction temperature
R_HOT_C = 41  # T_h of the hot softening, degC
R_HOT_W = 42  # w of the hot softening, degC
R_CYC = 43  # cycle hardening: mu x (1 + h (1 - exp(-n_rev / n_h))), n_rev the reversals in this test
R_CYC_N = 44  # n_h of the cycle hardening, reversals
R_WAVE = 45  # waviness: mu x (1 + w sin(2 pi x / lambda)), x the slider position on the plate
R_WAVE_MM = 46  # lambda of the waviness, mm
# other forms of catalogue mechanisms (dcfpb.lab.variants); 0 = the catalogue-like form
R_WEAR_STEP = 47  # 1: wear steps between tests (travel before the test), constant within a test
R_BREAK_TAIL = 48  # second, slower stage of the breakaway excess (static / kinetic - 1 at the stick)
R_BREAK_TAIL_MM = 49  # e-fold travel of that second stage, mm
R_HEAT_PART_T = 50  # heat partition falling with the friction temperature: f / (1 + c (T_f - T0) / 100 degC)
# mechanisms outside the catalogue that imitate a catalogue effect on part of the data; 0 = absent
R_EDGE = 51  # edge rise: mu x (1 + e (|x| / x_e)^4), x the slider position on the plate
R_EDGE_MM = 52  # x_e of the edge rise, mm
R_COLD = 53  # cold start: mu x (1 + c exp(-max(T_f - T0, 0) / dT)), T0 the plate's initial temperature
R_COLD_C = 54  # dT of the cold start, degC
R_LONG = 55  # long-test rise: mu x (1 + g max(s_test - s_l, 0) / 1 m), s_test the travel in this test
R_LONG_MM = 56  # s_l of the long-test rise, mm
R_BAND = 57  # edge band: mu x (1 + e / (1 + exp(-(|x| - x_b) / w))), x the slider position on the plate
R_BAND_MM = 58  # x_b of the edge band, mm
R_BAND_W = 59  # w of the edge band, mm
R_ONE_WAY = 60  # one-way rise: mu x (1 + a max(vx / |v|, 0)), higher sliding in +x only
N_RPAR = 61
DISC_SUBSAMPLES = 5  # per cell side, for the area of a cell inside the contact disc

# --- history columns -----------------------------------------------------------------------------
C_FX, C_FY, C_MU, C_TF, C_TC, C_TS, C_Q, C_SLIDE, C_SLIP, C_WEAR, C_BREAK, C_TPATCH, C_EXTRA = range(13)
N_RCOL = 13


@njit(cache=True)
def unmodelled_factor(par, sx, ux, uy, dx, dy, step, speed, travel_test, t_fric, n_rev):
    """Product of the rig's mechanisms outside the diagnosis catalogue (1 when none is planted).

    sx: slider position x on the plate (mm); (ux, uy) bearing displacement (mm); (dx, dy) its step
    (mm), ``step`` its length; ``speed`` mm/s; ``travel_test`` imposed travel since the test start (mm);
    ``t_fric`` the rig's friction temperature (degC); ``n_rev`` velocity reversals since the test start.
    """
    f = 1.0
    if par[R_PATCH] != 0.0:
        z = (sx - par[R_PATCH_X]) / par[R_PATCH_W]
        f *= 1.0 + par[R_PATCH] * math.exp(-0.5 * z * z)
    if par[R_DIR] != 0.0 and step > 0.0:
        f *= 1.0 + par[R_DIR] * dx / step
    if par[R_OUT] != 0.0 and step > 0.0:
        r = math.sqrt(ux * ux + uy * uy)
        if r > 0.0:
            f *= 1.0 + par[R_OUT] * (ux * dx + uy * dy) / (r * step)
    if par[R_LOWV] != 0.0:
        f *= 1.0 + par[R_LOWV] * math.exp(-speed / par[R_LOWV_MM_S])
    if par[R_RUNIN] != 0.0:
        f *= 1.0 + par[R_RUNIN] * math.exp(-travel_test / par[R_RUNIN_MM])
    if par[R_HOT] != 0.0:
        f *= 1.0 - par[R_HOT] / (1.0 + math.exp(-(t_fric - par[R_HOT_C]) / par[R_HOT_W]))
    if par[R_CYC] != 0.0:
        f *= 1.0 + par[R_CYC] * (1.0 - math.exp(-n_rev / par[R_CYC_N]))
    if par[R_WAVE] != 0.0:
        f *= 1.0 + par[R_WAVE] * math.sin(2.0 * math.pi * sx / par[R_WAVE_MM])
    if par[R_EDGE] != 0.0:
        f *= 1.0 + par[R_EDGE] * (abs(sx) / par[R_EDGE_MM]) ** 4
    if par[R_COLD] != 0.0:
        f *= 1.0 + par[R_COLD] * math.exp(-max(t_fric - par[R_T0], 0.0) / par[R_COLD_C])
    if par[R_LONG] != 0.0:
        f *= 1.0 + par[R_LONG] * max(travel_test - par[R_LONG_MM], 0.0) * 1e-3
    if par[R_BAND] != 0.0:
        f *= 1.0 + par[R_BAND] / (1.0 + math.exp(-(abs(sx) - par[R_BAND_MM]) / par[R_BAND_W]))
    if par[R_ONE_WAY] != 0.0 and step > 0.0:
        f *= 1.0 + par[R_ONE_WAY] * max(dx / step, 0.0)
    return f


@njit(cache=True)
def cover_fractions(centre, first, spacing, count, half, out):
    """Fraction of each cell [c - h/2, c + h/2] covered by the interval centre +- half (into ``out``)."""
    lo = centre - half
    hi = centre + half
    for i in range(count):
        a = first + i * spacing - 0.5 * spacing
        b = a + spacing
        ov = min(b, hi) - max(a, lo)
        out[i] = ov / spacing if ov > 0.0 else 0.0


@njit(cache=True)
def disc_cover(cx, cy, radius, x0, hx, nx, y0, hy, ny, out):
    """Fraction of each cell (into out[y, x]) inside the disc of ``radius`` centred at (cx, cy), by sub-sampling."""
    out[:, :] = 0.0
    m = DISC_SUBSAMPLES
    r2 = radius * radius
    ix0 = max(int(math.floor((cx - radius - x0) / hx)), 0)
    ix1 = min(int(math.ceil((cx + radius - x0) / hx)), nx - 1)
    iy0 = max(int(math.floor((cy - radius - y0) / hy)), 0)
    iy1 = min(int(math.ceil((cy + radius - y0) / hy)), ny - 1)
    for iy in range(iy0, iy1 + 1):
        for ix in range(ix0, ix1 + 1):
            inside = 0
            for a in range(m):
                px = x0 + ix * hx + ((a + 0.5) / m - 0.5) * hx - cx
                for b in range(m):
                    py = y0 + iy * hy + ((b + 0.5) / m - 0.5) * hy - cy
                    if px * px + py * py <= r2:
                        inside += 1
            out[iy, ix] = inside / (m * m)


@njit(cache=True)
def tridiag_factors(hz, k, d, dt):
    """Backward-Euler through-thickness matrix (adiabatic back) factorised for the Thomas algorithm.

    Returns (cap, lower, cprime, inv): cap_j = (k/D) hz_j / dt, lower_j the
    sub-diagonal, cprime_j the modified super-diagonal and inv_j the inverse pivots.
    """
    nz = hz.shape[0]
    cap = (k / d) * hz / dt
    g = np.zeros(nz + 1)  # interface conductances; g[0] (surface) and g[nz] (back) are 0
    for j in range(1, nz):
        g[j] = k / (0.5 * (hz[j - 1] + hz[j]))
    lower = np.zeros(nz)
    cprime = np.zeros(nz)
    inv = np.zeros(nz)
    for j in range(nz):
        diag = cap[j] + g[j] + g[j + 1]
        lower[j] = -g[j]
        upper = -g[j + 1]
        piv = diag - (lower[j] * cprime[j - 1] if j > 0 else 0.0)
        inv[j] = 1.0 / piv
        cprime[j] = upper * inv[j]
    return cap, lower, cprime, inv


@njit(cache=True)
def conduct_column(col, q, cap, lower, cprime, inv, work):
    """One backward-Euler step of a column (in place) with surface flux q (W/mm^2) into the top cell."""
    nz = col.shape[0]
    for j in range(nz):
        rhs = cap[j] * col[j] + (q if j == 0 else 0.0)
        if j > 0:
            rhs -= lower[j] * work[j - 1]
        work[j] = rhs * inv[j]
    col[nz - 1] = work[nz - 1]
    for j in range(nz - 2, -1, -1):
        col[j] = work[j] - cprime[j] * col[j + 1]


@njit(cache=True)
def plate_step(T, out, qcell, cap, lower, cprime, inv, rx, ry, work, col):
    """Advance the plate temperature T[z, y, x] one step into ``out`` under cell fluxes qcell[y, x] (W/mm^2).

    Lateral conduction explicit (insulated edges; rx = D dt / hx^2), then the
    through-thickness backward-Euler solve of every column with the surface flux.
    """
    nz, ny, nx = T.shape
    for iy in range(ny):
        for ix in range(nx):
            for j in range(nz):
                c = T[j, iy, ix]
                lap = 0.0
                if nx > 1:
                    left = T[j, iy, ix - 1] if ix > 0 else c
                    right = T[j, iy, ix + 1] if ix < nx - 1 else c
                    lap += rx * (left - 2.0 * c + right)
                if ny > 1:
                    down = T[j, iy - 1, ix] if iy > 0 else c
                    up = T[j, iy + 1, ix] if iy < ny - 1 else c
                    lap += ry * (down - 2.0 * c + up)
                col[j] = c + lap
            conduct_column(col, qcell[iy, ix], cap, lower, cprime, inv, work)
            for j in range(nz):
                out[j, iy, ix] = col[j]


@njit(cache=True)
def plate_step_rows(T, out, qcell, cap, lower, cprime, inv, rx, ry, work, col):
    """``plate_step`` with the columns of each row y solved side by side; work, col: (nz, nx) buffers.

    Every column goes through the same operations in the same order as in ``plate_step``, so the
    temperatures are the same to the last bit; solving a row's independent columns together lets the
    compiler vectorise across x instead of waiting on one column's Thomas recurrence at a time.
    """
    nz, ny, nx = T.shape
    for iy in range(ny):
        # insulated edges: a missing neighbour reads as the cell itself
        jd = iy - 1 if iy > 0 else iy
        ju = iy + 1 if iy < ny - 1 else iy
        for j in range(nz):
            row = T[j, iy]
            for ix in range(nx):
                c = row[ix]
                lap = 0.0
                if nx > 1:
                    left = row[ix - 1] if ix > 0 else c
                    right = row[ix + 1] if ix < nx - 1 else c
                    lap += rx * (left - 2.0 * c + right)
                if ny > 1:
                    lap += ry * (T[j, jd, ix] - 2.0 * c + T[j, ju, ix])
                col[j, ix] = c + lap
        # forward sweep of conduct_column, every column of the row at once
        for ix in range(nx):
            work[0, ix] = (cap[0] * col[0, ix] + qcell[iy, ix]) * inv[0]
        for j in range(1, nz):
            for ix in range(nx):
                rhs = cap[j] * col[j, ix] + 0.0
                rhs -= lower[j] * work[j - 1, ix]
                work[j, ix] = rhs * inv[j]
        # back substitution
        for ix in range(nx):
            out[nz - 1, iy, ix] = work[nz - 1, ix]
        for j in range(nz - 2, -1, -1):
            for ix in range(nx):
                out[j, iy, ix] = work[j, ix] - cprime[j] * out[j + 1, iy, ix]


@njit(cache=True)
def surface_temperature(T, qcell, iy, ix, hz0, k):
    """Surface temperature of cell (iy, ix): top-cell mean + the half-cell flux gradient q hz0 / (2k)."""
    return T[0, iy, ix] + qcell[iy, ix] * hz0 / (2.0 * k)


@njit(cache=True)
def depth_temperature(T, qcell, iy, ix, hz, k, z):
    """Temperature at depth z (mm) of column (iy, ix), linear between cell centres."""
    zc_prev = 0.0
    t_prev = surface_temperature(T, qcell, iy, ix, hz[0], k)
    top = 0.0
    for j in range(hz.shape[0]):
        zc = top + 0.5 * hz[j]
        if z <= zc:
            w = (z - zc_prev) / (zc - zc_prev)
            return t_prev + w * (T[j, iy, ix] - t_prev)
        zc_prev = zc
        t_prev = T[j, iy, ix]
        top += hz[j]
    return T[hz.shape[0] - 1, iy, ix]


@njit(cache=True)
def contact_cover(sx, sy, par, x0, hx, nx, y0, hy, ny, fx_cov, cov):
    """Fraction of each plate cell under the slider centred at (sx, sy) mm, into ``cov[y, x]``.

    2D: the circular slider; the 1D strip: the equal-area square's side sqrt(pi) phi / 2 (eq 2-19).
    """
    if ny > 1:
        disc_cover(sx, sy, par[R_RADIUS], x0, hx, nx, y0, hy, ny, cov)
    else:
        cover_fractions(sx, x0, hx, nx, par[R_HALF], fx_cov)
        for ix in range(nx):
            cov[0, ix] = fx_cov[ix]


@njit(cache=True)
def patch_temperature(T, qcell, cov, hz0, k, t_centre):
    """Cover-weighted mean surface temperature under the slider (degC); ``t_centre`` where nothing is covered."""
    ny, nx = cov.shape
    wsum = 0.0
    tsum = 0.0
    for iy in range(ny):
        for ix in range(nx):
            w = cov[iy, ix]
            if w > 0.0:
                wsum += w
                tsum += w * surface_temperature(T, qcell, iy, ix, hz0, k)
    return tsum / wsum if wsum > 0.0 else t_centre


@njit(cache=True)
def friction_factors(par, travel_mm, slip_mm):
    """(wear, breakaway) factors on mu.

    Wear saturates with the accumulated travel (mm; the travel before the test only, when wear steps
    between tests); the breakaway excess decays with the slip since the last stick (mm), in one or two stages.
    """
    s_wear = par[R_S0] if par[R_WEAR_STEP] > 0.5 else travel_mm
    wear = 1.0 + par[R_WEAR] * par[R_WEAR_M] * (1.0 - math.exp(-s_wear * 1e-3 / par[R_WEAR_M]))
    brk = 1.0 + par[R_BREAK] * math.exp(-slip_mm / par[R_BREAK_MM])
    if par[R_BREAK_TAIL] != 0.0:
        brk += par[R_BREAK_TAIL] * math.exp(-slip_mm / par[R_BREAK_TAIL_MM])
    return wear, brk


@njit(cache=True)
def return_map(ux, uy, ocx, ocy, oux, ouy, r_f, kf, wc):
    """Friction force of the blended yield surface at the displacement (ux, uy) mm.

    Coupled: radial return on the circle of radius ``r_f`` = mu N / kf (Fig 3-10a); uncoupled: one
    interval per axis (Fig 3-10b); the force (N) is ``wc`` times the first plus ``1 - wc`` times the
    second.  Returns the new plastic displacements (ocx, ocy, oux, ouy), the force (ffx, ffy), the
    sliding flag and the slip of this step (mm) of the dominant surface.
    """
    ex = ux - ocx
    ey = uy - ocy
    e = math.sqrt(ex * ex + ey * ey)
    slid_c = e > r_f
    ocx_old, ocy_old = ocx, ocy
    if slid_c:
        ocx = ux - r_f * ex / e
        ocy = uy - r_f * ey / e
    oux_old, ouy_old = oux, ouy
    ex = ux - oux
    slid_u = False
    if abs(ex) > r_f:
        oux = ux - (r_f if ex > 0 else -r_f)
        slid_u = True
    ey = uy - ouy
    if abs(ey) > r_f:
        ouy = uy - (r_f if ey > 0 else -r_f)
        slid_u = True
    ffx = wc * (kf * (ux - ocx)) + (1.0 - wc) * (kf * (ux - oux))
    ffy = wc * (kf * (uy - ocy)) + (1.0 - wc) * (kf * (uy - ouy))
    if wc >= 0.5:
        sliding = slid_c
        dslip = math.sqrt((ocx - ocx_old) ** 2 + (ocy - ocy_old) ** 2)
    else:
        sliding = slid_u
        dslip = math.sqrt((oux - oux_old) ** 2 + (ouy - ouy_old) ** 2)
    return ocx, ocy, oux, ouy, ffx, ffy, sliding, dslip


@njit(cache=True)
def heat_flux(par, mu, sigma_mpa, speed_mm_s, frac, t_fric, sliding):
    """Frictional flux into the plate while sliding, W/mm^2: partition x mu sigma v x slider fraction.

    The partition may fall with the friction temperature (``R_HEAT_PART_T``, per 100 degC above T0).
    """
    if not sliding:
        return 0.0
    part = par[R_HEAT_PART]
    if par[R_HEAT_PART_T] != 0.0:
        part = part / max(1.0 + par[R_HEAT_PART_T] * (t_fric - par[R_T0]) / 100.0, 0.05)
    return part * mu * sigma_mpa * speed_mm_s * frac * 1e-3


@njit(cache=True)
def plate_state(par, hz):
    """The plate at T0 (degC, [z, y, x]) and the work arrays of one rig run: (T, buffer, two column
    buffers [z, x], cell flux [y, x], 1D cover [x], cover [y, x])."""
    nx = int(par[R_NX])
    ny = int(par[R_NY])
    nz = hz.shape[0]
    T = np.full((nz, ny, nx), par[R_T0])
    return (
        T,
        np.empty_like(T),
        np.empty((nz, nx)),
        np.empty((nz, nx)),
        np.zeros((ny, nx)),
        np.zeros(nx),
        np.zeros((ny, nx)),
    )


@njit(cache=True)
def imposed_step(ux, uy, i, pdx, pdy, n_rev):
    """Step i of the imposed displacement (mm): (dx, dy, length, reversals so far, last moving step dx, dy).

    A reversal is a step turning more than 90 degrees from the last step that moved.
    """
    dx = ux[i] - ux[i - 1]
    dy = uy[i] - uy[i - 1]
    step = math.sqrt(dx * dx + dy * dy)
    if step > 0.0:
        if dx * pdx + dy * pdy < 0.0:
            n_rev += 1
        pdx, pdy = dx, dy
    return dx, dy, step, n_rev, pdx, pdy


@njit(cache=True)
def first_row(hist, ux0, uy0, n0, par):
    """Row 0 of the rig output: the restoring force at rest, no friction yet, every temperature T0."""
    hist[0, C_FX] = n0 / (2.0 * par[R_RS]) * ux0
    hist[0, C_FY] = n0 / (2.0 * par[R_RS]) * uy0
    hist[0, C_MU] = np.nan
    for c in (C_TF, C_TC, C_TS, C_TPATCH):
        hist[0, c] = par[R_T0]
    hist[0, C_WEAR] = 1.0
    hist[0, C_BREAK] = 1.0 + par[R_BREAK]
    hist[0, C_EXTRA] = 1.0


@njit(cache=True)
def rig_kernel(ux, uy, n_load, par, law, hz):
    """Virtual rig under an imposed bearing displacement (ux, uy) in mm, one row of output per step.

    n_load: vertical load per step (N).  Returns (hist[n, N_RCOL], T_final[z, y, x]);
    hist columns: bearing force Fx, Fy (N) = N d/(2 Rs) + Ff (eq 2-2), mu, friction temperature,
    plate-centre surface temperature, thermocouple reading (no noise), flux q (W/mm^2),
    sliding flag, slip travel since the last stick (mm), wear and breakaway factors,
    patch-mean surface temperature (degC), factor of the mechanisms outside the catalogue.
    """
    n = ux.shape[0]
    dt = par[R_DT]
    k = par[R_K]
    kf = par[R_KF]
    nx = int(par[R_NX])
    ny = int(par[R_NY])
    x0, hx, y0, hy = par[R_X0], par[R_HX], par[R_Y0], par[R_HY]
    frac = par[R_SLIDER_FRAC]
    wh = par[R_HEAT_RES]
    T, buf, work, col, qcell, fx_cov, cov = plate_state(par, hz)
    cap, lower, cprime, inv = tridiag_factors(hz, k, par[R_D], dt)
    rx = par[R_D] * dt / (hx * hx) if nx > 1 else 0.0
    ry = par[R_D] * dt / (hy * hy) if ny > 1 else 0.0
    icx = nx // 2
    icy = ny // 2
    hist = np.zeros((n, N_RCOL))
    # coupled (circle) and uncoupled (per-axis) plastic displacements
    ocx, ocy = ux[0], uy[0]
    oux, ouy = ux[0], uy[0]
    slip = 0.0
    travel = par[R_S0]
    n_rev = 0  # velocity reversals (imposed step direction turning > 90 deg) since the test start
    pdx, pdy = 0.0, 0.0
    t_tc = par[R_T0]
    a_tc = 1.0 - math.exp(-dt / par[R_SENSOR_TAU]) if par[R_SENSOR_TAU] > 0.0 else 1.0
    first_row(hist, ux[0], uy[0], n_load[0], par)
    for i in range(1, n):
        dx, dy, step, n_rev, pdx, pdy = imposed_step(ux, uy, i, pdx, pdy, n_rev)
        speed = step / dt
        travel += step
        sx = frac * ux[i]
        sy = frac * uy[i]
        # friction temperature from the plate state at the start of the step
        t_centre = surface_temperature(T, qcell, icy, icx, hz[0], k)
        contact_cover(sx, sy, par, x0, hx, nx, y0, hy, ny, fx_cov, cov)
        t_patch = patch_temperature(T, qcell, cov, hz[0], k, t_centre)
        t_fric = (1.0 - wh) * t_centre + wh * t_patch
        sigma = par[R_SIGMA_REF] * n_load[i] / par[R_N_REF]
        wear, brk = friction_factors(par, travel, slip)
        extra = unmodelled_factor(par, sx, ux[i], uy[i], dx, dy, step, speed, travel - par[R_S0], t_fric, n_rev)
        mu_law = friction_coefficient(
            par[R_MU0], law, sigma, speed, t_fric, par[R_USE_P] > 0.5, par[R_USE_V] > 0.5, par[R_USE_T] > 0.5
        )
        mu = mu_law * wear * brk * extra
        ocx, ocy, oux, ouy, ffx, ffy, sliding, dslip = return_map(
            ux[i], uy[i], ocx, ocy, oux, ouy, mu * n_load[i] / kf, kf, par[R_COUPLING]
        )
        slip = slip + dslip if sliding else 0.0
        q = heat_flux(par, mu, sigma, speed, frac, t_fric, sliding)
        for iy in range(ny):
            for ix in range(nx):
                qcell[iy, ix] = q * cov[iy, ix]
        plate_step_rows(T, buf, qcell, cap, lower, cprime, inv, rx, ry, work, col)
        T, buf = buf, T
        kp = n_load[i] / (2.0 * par[R_RS])
        t_tc += a_tc * (depth_temperature(T, qcell, icy, icx, hz, k, par[R_SENSOR_Z]) - t_tc)
        hist[i, C_FX] = kp * ux[i] + ffx
        hist[i, C_FY] = kp * uy[i] + ffy
        hist[i, C_MU] = mu
        hist[i, C_TF] = t_fric
        hist[i, C_TC] = surface_temperature(T, qcell, icy, icx, hz[0], k)
        hist[i, C_TS] = t_tc
        hist[i, C_Q] = q
        hist[i, C_SLIDE] = 1.0 if sliding else 0.0
        hist[i, C_SLIP] = slip
        hist[i, C_WEAR] = wear
        hist[i, C_BREAK] = brk
        hist[i, C_TPATCH] = t_patch
        hist[i, C_EXTRA] = extra
    return hist, T
