"""Pure-Python twins of the kernels, written independently for tests.

Plain loops over Python floats, the exact O(N^2) heat convolution (eq 2-18)
and the same step order as the kernels, so a twin and its kernel agree to
round-off on short inputs.  Slow: use only on a few hundred steps.
"""

from __future__ import annotations

import math

import numpy as np

from .constants import G_MM_S2, NEWMARK_BETA
from .friction import get_law
from .heat import contact_side_mm, heat_gain
from .model import BearingModel


def _factor(form, c, x):
    if form == 0:
        return 1.0
    if form == 1:
        return c[0] * x ** c[1] + c[2]
    if form == 2:
        return 1.0 - c[0] * math.exp(-c[1] * x)
    if form == 3:
        return c[0] * math.exp(-c[1] * x)
    if form == 4:
        return c[0] ** (c[1] * (x - c[2]))
    if form == 5:
        return c[0] * (c[1] ** (c[2] * x) + c[3])
    raise ValueError(form)


def friction_coefficient(model: BearingModel, sigma, v, t):
    """mu of eq 2-7 for one state, plain Python."""
    law = get_law(model.law).as_array()
    if model.model == "constant":
        return model.mu0
    mu = model.mu0
    for use, row, x in (
        (model.pressure_dep, law[0], sigma),
        (model.velocity_dep, law[1], v),
        (model.temperature_dep, law[2], t),
    ):
        if use:
            mu *= _factor(int(row[0]), list(row[1:]), x)
    return mu


def temperature_rise(q, dt):
    """Exact eq 2-18 for piecewise-constant flux q[j] on [t_{j-1}, t_j] (q[0] unused)."""
    c = heat_gain()
    out = [0.0] * len(q)
    for i in range(1, len(q)):
        out[i] = c * sum(q[j] * 2.0 * (math.sqrt((i - j + 1) * dt) - math.sqrt((i - j) * dt)) for j in range(1, i + 1))
    return np.array(out)


class _Plate:
    """Monitor points with their full flux histories (exact heat)."""

    def __init__(self, model: BearingModel, two_d: bool, n: int, dt: float):
        self.model, self.dt = model, dt
        self.half = contact_side_mm(model.phi_mm) / 2.0
        self.px, self.py = model.monitor_points(two_d)
        self.flux = [dict() for _ in self.px]  # step -> q
        self.c = heat_gain()

    def _temp(self, p, i):
        acc = 0.0
        for j, q in self.flux[p].items():
            acc += q * 2.0 * (math.sqrt((i - j + 1) * self.dt) - math.sqrt((i - j) * self.dt))
        return self.model.T0_c + self.c * acc

    def step(self, i, dx, dy, q):
        sx, sy = dx / self.model.surfaces, dy / self.model.surfaces
        # heated while within sqrt(pi) phi / 4 of the slider centre (eq 3-6, a distance)
        r2 = self.half**2 * (1 + 1e-12)
        if self.model.model != "precise":
            if sx**2 + sy**2 <= r2:
                self.flux[0][i] = q
            return self._temp(0, i)
        covered = [p for p in range(len(self.px)) if (self.px[p] - sx) ** 2 + (self.py[p] - sy) ** 2 <= r2]
        if not covered:
            return math.nan
        for p in covered:
            self.flux[p][i] = q
        return sum(self._temp(p, i) for p in covered) / len(covered)


def _bearing(model, st, dx, dy, mu):
    """Friction force by return mapping; st = [Ox, Oy]. Returns (ffx, ffy, sliding)."""
    kf = model.kf_n_mm
    r = mu * model.vertical_load_n / kf
    if model.coupling:
        ex, ey = dx - st[0], dy - st[1]
        e = math.hypot(ex, ey)
        if e <= r:
            return kf * ex, kf * ey, False
        st[0], st[1] = dx - r * ex / e, dy - r * ey / e
        return kf * r * ex / e, kf * r * ey / e, True
    out, slid = [], False
    for a, d in ((0, dx), (1, dy)):
        e = d - st[a]
        if abs(e) > r:
            st[a] = d - math.copysign(r, e)
            slid = True
        out.append(kf * (d - st[a]))
    return out[0], out[1], slid


def sdof_reference(ag_x_mm_s2, ag_y_mm_s2, model: BearingModel, dt: float):
    """Twin of ``kernels.sdof_kernel`` (exact heat): returns dict of histories ux, uy, Fx, Fy, mu, T."""
    two_d = ag_y_mm_s2 is not None
    n = len(ag_x_mm_s2)
    agy = ag_y_mm_s2 if two_d else [0.0] * n
    m, kp, kf, b = model.mass, model.pendulum_stiffness_n_mm, model.kf_n_mm, NEWMARK_BETA
    plate = _Plate(model, two_d, n, dt)
    st = [0.0, 0.0]
    u, v, a, f = [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]
    k_prev, t_prev = kp + kf, model.T0_c
    out = {key: [0.0] * n for key in ("ux", "uy", "Fx", "Fy", "mu", "T")}
    out["T"][0], out["mu"][0] = model.T0_c, math.nan
    for i in range(1, n):
        g = (ag_x_mm_s2[i], agy[i])
        for ax in range(2 if two_d else 1):
            a_new = -(g[ax] + f[ax] / m + k_prev / m * (v[ax] * dt + (0.5 - b) * a[ax] * dt**2)) / (
                1 + b * k_prev * dt**2 / m
            )
            u[ax] += v[ax] * dt + (0.5 - b) * a[ax] * dt**2 + b * a_new * dt**2
            v[ax] += 0.5 * (a[ax] + a_new) * dt
            a[ax] = a_new
        speed = math.hypot(v[0], v[1])
        mu = friction_coefficient(model, model.pressure_mpa, speed, t_prev)
        ffx, ffy, slid = _bearing(model, st, u[0], u[1], mu)
        q = _partition(model, t_prev) * mu * model.pressure_mpa * speed / model.surfaces / 1e3 if slid else 0.0
        t = plate.step(i, u[0], u[1], q)
        t_prev = model.T0_c if math.isnan(t) else t
        f = [kp * u[0] + ffx, kp * u[1] + ffy]
        k_prev = kp if slid else kp + kf
        for key, val in zip(("ux", "uy", "Fx", "Fy", "mu", "T"), (u[0], u[1], f[0], f[1], mu, t_prev), strict=False):
            out[key][i] = val
    return {k: np.array(v) for k, v in out.items()}


def _partition(model: BearingModel, t_c: float) -> float:
    """Twin of ``kernels.heat_partition``: the heat share entering the plate at contact temperature t_c (degC)."""
    k = model.heat_partition_per_100c
    if k == 0.0:
        return model.heat_partition
    return min(max(model.heat_partition * (1.0 + k * (t_c - model.T0_c) / 100.0), 0.0), 1.0)


def orbit_reference(ux, uy, model: BearingModel, dt: float):
    """Twin of ``kernels.orbit_kernel`` (exact heat, constant load)."""
    two_d = uy is not None
    n = len(ux)
    uy = uy if two_d else [0.0] * n
    kp = model.pendulum_stiffness_n_mm
    plate = _Plate(model, two_d, n, dt)
    st = [ux[0], uy[0]]
    t_prev = model.T0_c
    out = {key: [0.0] * n for key in ("Fx", "Fy", "mu", "T")}
    out["T"][0], out["mu"][0] = model.T0_c, math.nan
    out["Fx"][0], out["Fy"][0] = kp * ux[0], kp * uy[0]
    for i in range(1, n):
        speed = math.hypot(ux[i] - ux[i - 1], uy[i] - uy[i - 1]) / dt
        mu = friction_coefficient(model, model.pressure_mpa, speed, t_prev)
        ffx, ffy, slid = _bearing(model, st, ux[i], uy[i], mu)
        q = _partition(model, t_prev) * mu * model.pressure_mpa * speed / model.surfaces / 1e3 if slid else 0.0
        t = plate.step(i, ux[i], uy[i], q)
        t_prev = model.T0_c if math.isnan(t) else t
        for key, val in zip(("Fx", "Fy", "mu", "T"), (kp * ux[i] + ffx, kp * uy[i] + ffy, mu, t_prev), strict=False):
            out[key][i] = val
    return {k: np.array(v) for k, v in out.items()}


def g_to_mm_s2(ag_g):
    return [x * G_MM_S2 for x in ag_g]
