"""Pure-Python twin of ``dcfpb.lab.kernels.rig_kernel``, written independently for tests.

Plain lists and loops; the through-thickness step is solved by Gaussian
elimination of the full (small) matrix instead of the factorised Thomas
sweep.  Same step order as the kernel, so both agree to round-off on a tiny
grid and a few hundred steps.
"""

from __future__ import annotations

import math

from ..bearing.reference import _factor as _law_factor
from . import kernels as RK


def _factor(row, x):
    """One friction factor of the law array row (form + coefficients), the library twin's own."""
    return _law_factor(int(row[0]), list(row[1:]), x)


def _overlap(centre, half, first, spacing, count):
    out = []
    for i in range(count):
        a = first + (i - 0.5) * spacing
        b = a + spacing
        out.append(max(0.0, min(b, centre + half) - max(a, centre - half)) / spacing)
    return out


def _disc(cx, cy, radius, x0, hx, nx, y0, hy, ny, m=RK.DISC_SUBSAMPLES):
    out = [[0.0] * nx for _ in range(ny)]
    for b in range(ny):
        for a in range(nx):
            pts = [
                (x0 + a * hx + ((i + 0.5) / m - 0.5) * hx, y0 + b * hy + ((j + 0.5) / m - 0.5) * hy)
                for i in range(m)
                for j in range(m)
            ]
            out[b][a] = sum((px - cx) ** 2 + (py - cy) ** 2 <= radius**2 for px, py in pts) / (m * m)
    return out


def _solve(mat, rhs):
    n = len(rhs)
    a = [row[:] + [rhs[i]] for i, row in enumerate(mat)]
    for p in range(n):
        for r in range(p + 1, n):
            f = a[r][p] / a[p][p]
            for c in range(p, n + 1):
                a[r][c] -= f * a[p][c]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (a[r][n] - sum(a[r][c] * x[c] for c in range(r + 1, n))) / a[r][r]
    return x


def _unmodelled(par, sx, u, d, step, speed, s_test, t_f, n_rev):
    """Factor of the mechanisms outside the catalogue, from their definitions in the rig docstrings."""
    f = 1.0
    if par[RK.R_PATCH]:
        f *= 1 + par[RK.R_PATCH] * math.exp(-0.5 * ((sx - par[RK.R_PATCH_X]) / par[RK.R_PATCH_W]) ** 2)
    if par[RK.R_DIR] and step > 0:
        f *= 1 + par[RK.R_DIR] * d[0] / step
    if par[RK.R_OUT] and step > 0 and math.hypot(*u) > 0:
        cos = (u[0] * d[0] + u[1] * d[1]) / (math.hypot(*u) * step)
        f *= 1 + par[RK.R_OUT] * cos
    if par[RK.R_LOWV]:
        f *= 1 + par[RK.R_LOWV] * math.exp(-speed / par[RK.R_LOWV_MM_S])
    if par[RK.R_RUNIN]:
        f *= 1 + par[RK.R_RUNIN] * math.exp(-s_test / par[RK.R_RUNIN_MM])
    if par[RK.R_HOT]:
        f *= 1 - par[RK.R_HOT] / (1 + math.exp(-(t_f - par[RK.R_HOT_C]) / par[RK.R_HOT_W]))
    if par[RK.R_CYC]:
        f *= 1 + par[RK.R_CYC] * (1 - math.exp(-n_rev / par[RK.R_CYC_N]))
    if par[RK.R_WAVE]:
        f *= 1 + par[RK.R_WAVE] * math.sin(2 * math.pi * sx / par[RK.R_WAVE_MM])
    if par[RK.R_EDGE]:
        f *= 1 + par[RK.R_EDGE] * (abs(sx) / par[RK.R_EDGE_MM]) ** 4
    if par[RK.R_COLD]:
        f *= 1 + par[RK.R_COLD] * math.exp(-max(t_f - par[RK.R_T0], 0) / par[RK.R_COLD_C])
    if par[RK.R_LONG]:
        f *= 1 + par[RK.R_LONG] * max(s_test - par[RK.R_LONG_MM], 0) / 1000
    if par[RK.R_BAND]:
        f *= 1 + par[RK.R_BAND] / (1 + math.exp((par[RK.R_BAND_MM] - abs(sx)) / par[RK.R_BAND_W]))
    if par[RK.R_ONE_WAY] and step > 0:
        f *= 1 + par[RK.R_ONE_WAY] * max(d[0] / step, 0)
    return f


def _through_thickness(hz, k, rho_c, dt):
    """The implicit through-thickness conduction matrix of one column of cells (layers ``hz`` mm)."""
    nz = len(hz)
    g = [0.0] + [k / (0.5 * (hz[j - 1] + hz[j])) for j in range(1, nz)] + [0.0]
    mat = [[0.0] * nz for _ in range(nz)]
    for j in range(nz):
        mat[j][j] = rho_c * hz[j] / dt + g[j] + g[j + 1]
        if j > 0:
            mat[j][j - 1] = -g[j]
        if j < nz - 1:
            mat[j][j + 1] = -g[j + 1]
    return mat


def _surface(T, qc, hz, k, iy, ix):
    """Surface temperature (degC) of cell (iy, ix): its top layer plus half a layer of the flux in it."""
    return T[0][iy][ix] + qc[iy][ix] * hz[0] / (2 * k)


def _at_depth(T, qc, hz, k, iy, ix, z):
    """Temperature (degC) at depth ``z`` mm below cell (iy, ix), linear between layer centres."""
    nz = len(hz)
    zc = [sum(hz[:j]) + hz[j] / 2 for j in range(nz)]
    pts = [(0.0, _surface(T, qc, hz, k, iy, ix))] + [(zc[j], T[j][iy][ix]) for j in range(nz)]
    for (za, ta), (zb, tb) in zip(pts, pts[1:], strict=False):
        if z <= zb:
            return ta + (z - za) / (zb - za) * (tb - ta)
    return T[nz - 1][iy][ix]


def _coverage(par, sx, sy, frac_x, frac_y):
    """Share of each cell under the slider (a disc on a 2D grid, a strip on a 1D one)."""
    nx, ny = int(par[RK.R_NX]), int(par[RK.R_NY])
    x0, hx, y0, hy = par[RK.R_X0], par[RK.R_HX], par[RK.R_Y0], par[RK.R_HY]
    if ny > 1:
        return _disc(frac_x * sx, frac_y * sy, par[RK.R_RADIUS], x0, hx, nx, y0, hy, ny)
    return [_overlap(frac_x * sx, par[RK.R_HALF], x0, hx, nx)]


def _patch_temperature(T, qc, hz, k, cov, t_centre):
    """Mean surface temperature (degC) under the slider, weighted by coverage (``t_centre`` where none)."""
    ny, nx = len(cov), len(cov[0])
    ws = sum(cov[b][a] for b in range(ny) for a in range(nx))
    if ws <= 0:
        return t_centre
    return sum(cov[b][a] * _surface(T, qc, hz, k, b, a) for b in range(ny) for a in range(nx)) / ws


def _friction_factors(par, law, sigma, speed, t_f, travel, slip):
    """(mu of the law's enabled dependencies, wear factor, breakaway factor) of one step."""
    s_wear = par[RK.R_S0] if par[RK.R_WEAR_STEP] > 0.5 else travel
    wear = 1 + par[RK.R_WEAR] * par[RK.R_WEAR_M] * (1 - math.exp(-s_wear * 1e-3 / par[RK.R_WEAR_M]))
    brk = 1 + par[RK.R_BREAK] * math.exp(-slip / par[RK.R_BREAK_MM])
    brk += par[RK.R_BREAK_TAIL] * math.exp(-slip / par[RK.R_BREAK_TAIL_MM]) if par[RK.R_BREAK_TAIL] else 0.0
    mu = par[RK.R_MU0]
    for use, row, x in ((RK.R_USE_P, law[0], sigma), (RK.R_USE_V, law[1], speed), (RK.R_USE_T, law[2], t_f)):
        if par[use] > 0.5:
            mu *= _factor(row, x)
    return mu, wear, brk


def _slide(d, oc, ou, r, par, kf):
    """One step of the two friction surfaces (circular and per-axis yield, weighted by the coupling):
    (new circular origin, new per-axis origin, friction force N, sliding, slip increment mm)."""
    e = math.hypot(d[0] - oc[0], d[1] - oc[1])
    slid_c = e > r
    new_c = [d[a] - r * (d[a] - oc[a]) / e for a in range(2)] if slid_c else oc[:]
    new_u, slid_u = ou[:], False
    for a in range(2):
        if abs(d[a] - ou[a]) > r:
            new_u[a] = d[a] - math.copysign(r, d[a] - ou[a])
            slid_u = True
    w = par[RK.R_COUPLING]
    ff = [w * kf * (d[a] - new_c[a]) + (1 - w) * kf * (d[a] - new_u[a]) for a in range(2)]
    if w >= 0.5:
        sliding, ds = slid_c, math.hypot(new_c[0] - oc[0], new_c[1] - oc[1])
    else:
        sliding, ds = slid_u, math.hypot(new_u[0] - ou[0], new_u[1] - ou[1])
    return new_c, new_u, ff, sliding, ds


def _conduct(T, qc, mat, rho_c, hz, dt, rx, ry):
    """The plate temperatures (degC) one step on: explicit in-plane diffusion, implicit through the thickness."""
    nz, ny, nx = len(T), len(T[0]), len(T[0][0])
    new = [[[0.0] * nx for _ in range(ny)] for _ in range(nz)]
    for b in range(ny):
        for a in range(nx):
            col = []
            for j in range(nz):
                c = T[j][b][a]
                lap = 0.0
                if nx > 1:
                    lap += rx * ((T[j][b][a - 1] if a > 0 else c) - 2 * c + (T[j][b][a + 1] if a < nx - 1 else c))
                if ny > 1:
                    lap += ry * ((T[j][b - 1][a] if b > 0 else c) - 2 * c + (T[j][b + 1][a] if b < ny - 1 else c))
                col.append(c + lap)
            rhs = [rho_c * hz[j] / dt * col[j] + (qc[b][a] if j == 0 else 0.0) for j in range(nz)]
            sol = _solve(mat, rhs)
            for j in range(nz):
                new[j][b][a] = sol[j]
    return new


def rig_reference(ux, uy, n_load, par, law, hz):
    """Histories (list of rows, columns as ``kernels.C_*``) of the rig for the same inputs as the kernel."""
    n, dt, k, D = len(ux), par[RK.R_DT], par[RK.R_K], par[RK.R_D]
    nx, ny, nz = int(par[RK.R_NX]), int(par[RK.R_NY]), len(hz)
    frac, kf = par[RK.R_SLIDER_FRAC], par[RK.R_KF]
    T = [[[par[RK.R_T0]] * nx for _ in range(ny)] for _ in range(nz)]
    qc = [[0.0] * nx for _ in range(ny)]
    rho_c = k / D
    mat = _through_thickness(hz, k, rho_c, dt)
    rx = D * dt / par[RK.R_HX] ** 2 if nx > 1 else 0.0
    ry = D * dt / par[RK.R_HY] ** 2 if ny > 1 else 0.0
    icx, icy = nx // 2, ny // 2
    oc = [ux[0], uy[0]]
    ou = [ux[0], uy[0]]
    slip, travel, t_tc = 0.0, par[RK.R_S0], par[RK.R_T0]
    n_rev, last = 0, None  # reversals since the test start, last non-zero imposed step
    a_tc = 1 - math.exp(-dt / par[RK.R_SENSOR_TAU]) if par[RK.R_SENSOR_TAU] > 0 else 1.0
    rows = [[0.0] * RK.N_RCOL for _ in range(n)]
    rows[0][RK.C_FX] = n_load[0] / (2 * par[RK.R_RS]) * ux[0]
    rows[0][RK.C_FY] = n_load[0] / (2 * par[RK.R_RS]) * uy[0]
    for i in range(1, n):
        d, step_xy = (ux[i], uy[i]), (ux[i] - ux[i - 1], uy[i] - uy[i - 1])
        step = math.hypot(*step_xy)
        speed = step / dt
        travel += step
        if step > 0:
            n_rev += last is not None and step_xy[0] * last[0] + step_xy[1] * last[1] < 0
            last = step_xy
        cov = _coverage(par, ux[i], uy[i], frac, frac)
        t_c = _surface(T, qc, hz, k, icy, icx)
        t_p = _patch_temperature(T, qc, hz, k, cov, t_c)
        t_f = (1 - par[RK.R_HEAT_RES]) * t_c + par[RK.R_HEAT_RES] * t_p
        sigma = par[RK.R_SIGMA_REF] * n_load[i] / par[RK.R_N_REF]
        mu, wear, brk = _friction_factors(par, law, sigma, speed, t_f, travel, slip)
        extra = _unmodelled(par, frac * ux[i], d, step_xy, step, speed, travel - par[RK.R_S0], t_f, n_rev)
        mu *= wear * brk * extra
        oc, ou, ff, sliding, ds = _slide(d, oc, ou, mu * n_load[i] / kf, par, kf)
        slip = slip + ds if sliding else 0.0
        part = par[RK.R_HEAT_PART]
        if par[RK.R_HEAT_PART_T]:
            part /= max(1 + par[RK.R_HEAT_PART_T] * (t_f - par[RK.R_T0]) / 100, 0.05)
        q = part * mu * sigma * speed * frac * 1e-3 if sliding else 0.0
        qc = [[q * cov[b][a] for a in range(nx)] for b in range(ny)]
        T = _conduct(T, qc, mat, rho_c, hz, dt, rx, ry)
        kp = n_load[i] / (2 * par[RK.R_RS])
        t_tc += a_tc * (_at_depth(T, qc, hz, k, icy, icx, par[RK.R_SENSOR_Z]) - t_tc)
        row = rows[i]
        row[RK.C_FX], row[RK.C_FY] = kp * ux[i] + ff[0], kp * uy[i] + ff[1]
        row[RK.C_MU], row[RK.C_TF], row[RK.C_TC], row[RK.C_TS] = mu, t_f, _surface(T, qc, hz, k, icy, icx), t_tc
        row[RK.C_Q], row[RK.C_SLIDE], row[RK.C_SLIP] = q, float(sliding), slip
        row[RK.C_WEAR], row[RK.C_BREAK], row[RK.C_TPATCH], row[RK.C_EXTRA] = wear, brk, t_p, extra
    return rows
