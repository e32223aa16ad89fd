"""Frictional heating of the concave plates (eqs 2-18/2-19, 3-5/3-6).

Surface temperature rise of a semi-infinite steel half-space under a surface
heat flux q(t) (eq 2-18):

    dT(t) = sqrt(D) / (k sqrt(pi)) * int_0^t q(t - tau) / sqrt(tau) dtau

with k = 0.016 W/(mm degC), D = 4.07 mm^2/s.  The flux at a monitor point is
q = mu * p * v / 2 while the equal-area square contact patch (side
sqrt(pi) * phi / 2) covers the point, 0 otherwise (eq 2-19 / 3-6).  Flux is
piecewise constant over each time step [t_{n-1}, t_n].

Two evaluators share one interface (flux history in, temperature rise out):

* ``temperature_rise_exact``: the convolution integrated exactly for
  piecewise-constant flux, O(N^2) -- the reference, for tests only;
* ``temperature_rise_fast``: the most recent step integrated exactly
  (2 q sqrt(dt)) and the history through a sum-of-exponentials (SOE)
  approximation of 1/sqrt(tau) on [dt, t_max], integrated exactly over each
  step, O(K) work per step.  ``soe_kernel`` builds the SOE.

Units: q in W/mm^2, t in s, temperatures in degC.
"""

from __future__ import annotations

import math

import numpy as np

from ..audit.numba_cache import njit
from .constants import STEEL_CONDUCTIVITY_W_MM_C, STEEL_DIFFUSIVITY_MM2_S


def heat_gain(k_w_mm_c: float = STEEL_CONDUCTIVITY_W_MM_C, d_mm2_s: float = STEEL_DIFFUSIVITY_MM2_S) -> float:
    """sqrt(D) / (k sqrt(pi)) of eq 2-18, in degC mm^2 / (W s^0.5)."""
    return math.sqrt(d_mm2_s) / (k_w_mm_c * math.sqrt(math.pi))


def contact_side_mm(phi_mm: float) -> float:
    """Side of the square with the slider's contact area: sqrt(pi) * phi / 2 (eq 2-19)."""
    return math.sqrt(math.pi) * phi_mm / 2.0


def flux_w_mm2(mu: float, p_mpa: float, v_mm_s: float) -> float:
    """Heat flux into each plate, q = mu p v / 2, in W/mm^2 (eq 2-19); p*v is in mW/mm^2."""
    return mu * p_mpa * abs(v_mm_s) / 2.0 * 1e-3


def soe_kernel(dt_s: float, t_max_s: float, tol: float = 1e-6, h: float = 0.75):
    """Sum-of-exponentials 1/sqrt(tau) ~ sum_k w_k exp(-s_k tau) for dt <= tau <= t_max.

    Trapezoidal rule in x = ln(s) applied to 1/sqrt(tau) = pi^-1/2 int e^{x/2} exp(-e^x tau) dx,
    which converges exponentially in 1/h; the range of x is cut where the
    neglected parts fall below ``tol`` relative to 1/sqrt(t_max).
    Returns (s [1/s], w [1/s^0.5]) float64 arrays.
    """
    if dt_s <= 0 or t_max_s < dt_s:
        raise ValueError(f"soe_kernel needs 0 < dt_s <= t_max_s, got dt_s={dt_s}, t_max_s={t_max_s}")
    x_hi = math.log(60.0 / dt_s)  # exp(-60) negligible at tau = dt
    x_lo = 2.0 * math.log(tol * math.sqrt(math.pi) / (2.0 * math.sqrt(t_max_s)))
    n = int(math.ceil((x_hi - x_lo) / h)) + 1
    x = x_lo + h * np.arange(n)
    s = np.exp(x)
    w = h * np.exp(0.5 * x) / math.sqrt(math.pi)
    return s, w


@njit(cache=True)
def soe_tables(s, w, dt):
    """Per-mode one-step decay exp(-s dt) and the state gain of one step of unit flux.

    gain_k = w_k int_{t_{n-1}}^{t_n} exp(-s_k (t_n - t')) dt' = w_k (1 - exp(-s_k dt)) / s_k.
    """
    decay = np.exp(-s * dt)
    gain = w * (1.0 - decay) / s
    return decay, gain


@njit(cache=True)
def temperature_rise_exact(q_w_mm2, dt_s, c_gain):
    """Exact piecewise-constant convolution of eq 2-18, O(N^2).

    dT(t_n) = c * sum_{j<=n} q_j * 2 (sqrt(t_n - t_{j-1}) - sqrt(t_n - t_j)); q_j acts on [t_{j-1}, t_j],
    index 0 is t = 0 with dT = 0 (q[0] unused).
    """
    n = q_w_mm2.shape[0]
    out = np.zeros(n)
    for i in range(1, n):
        acc = 0.0
        for j in range(1, i + 1):
            if q_w_mm2[j] != 0.0:
                a = (i - j + 1) * dt_s
                b = (i - j) * dt_s
                acc += q_w_mm2[j] * 2.0 * (math.sqrt(a) - math.sqrt(b))
        out[i] = c_gain * acc
    return out


@njit(cache=True)
def temperature_rise_fast(q_w_mm2, dt_s, c_gain, s, w):
    """Fast SOE evaluation of eq 2-18 with the latest step exact, O(K) per step.

    Same indexing as ``temperature_rise_exact``.  State V_k = sum_{j<=m} q_j w_k
    int_{t_{j-1}}^{t_j} exp(-s_k (t_m - t')) dt' is kept "as of" the last step m, so
    dT_n = c (2 q_n sqrt(dt) + sum_k decay_k V_k) and then V_k <- decay_k V_k + gain_k q_n.
    """
    n = q_w_mm2.shape[0]
    K = s.shape[0]
    decay, step_gain = soe_tables(s, w, dt_s)
    V = np.zeros(K)
    out = np.zeros(n)
    sq = 2.0 * math.sqrt(dt_s)
    for i in range(1, n):
        hist = 0.0
        for k in range(K):
            hist += decay[k] * V[k]
        out[i] = c_gain * (q_w_mm2[i] * sq + hist)
        qi = q_w_mm2[i]
        for k in range(K):
            V[k] = decay[k] * V[k] + qi * step_gain[k]
    return out
