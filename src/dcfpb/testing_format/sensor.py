"""Thermocouple response: temperature at depth z below a surface heated by a flux history (sensor_lag).

Step response of a solid to a unit surface flux switched on at t = 0
(Carslaw & Jaeger): at depth z in a semi-infinite solid

    R(z, t) = (2 / k) sqrt(D t) ierfc(z / (2 sqrt(D t))),   ierfc(x) = exp(-x^2)/sqrt(pi) - x erfc(x);

in a plate of thickness H with an insulated back face the images at
2 m H +- z are added.  At z = 0 this is the surface response of eq 2-18
(R = 2 sqrt(D t / pi) / k).  A piecewise-constant flux q_j on (t_{j-1}, t_j]
gives T(t_i) = T0 + sum_j q_j [R(t_i - t_{j-1}) - R(t_i - t_j)] (a convolution).
Units: mm, s, W/mm^2, degC.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy import fft as sp_fft
from scipy.special import erfc

from ..bearing.constants import STEEL_CONDUCTIVITY_W_MM_C, STEEL_DIFFUSIVITY_MM2_S


def ierfc(x):
    """First integral of the complementary error function."""
    x = np.asarray(x, dtype=float)
    return np.exp(-x * x) / math.sqrt(math.pi) - x * erfc(x)


def step_response(
    z_mm: float,
    t_s,
    plate_mm: float | None = None,
    k: float = STEEL_CONDUCTIVITY_W_MM_C,
    d: float = STEEL_DIFFUSIVITY_MM2_S,
) -> np.ndarray:
    """Temperature rise (degC) at depth z_mm for a unit flux (1 W/mm^2) on since t = 0 (image series if plate_mm)."""
    t = np.asarray(t_s, dtype=float)
    out = np.zeros_like(t)
    pos = t > 0
    root = np.sqrt(d * t[pos])
    if plate_mm is None:
        depths = [z_mm]
    else:
        if not 0 <= z_mm <= plate_mm:
            raise ValueError(f"sensor depth {z_mm} mm outside the plate thickness {plate_mm} mm")
        reach = 6.0 * math.sqrt(d * float(t.max())) if t.size else 0.0
        m_max = int(math.ceil(reach / (2 * plate_mm))) + 1
        depths = [z_mm, 2 * plate_mm - z_mm]
        for m in range(1, m_max + 1):
            depths += [2 * (m + 1) * plate_mm - z_mm, 2 * m * plate_mm + z_mm]
    acc = np.zeros_like(root)
    for zz in depths:
        acc += ierfc(zz / (2.0 * root))
    out[pos] = 2.0 / k * root * acc
    return out


def sensor_rise_rows(q_rows_w_mm2, dt_s: float, z_mm: float, plate_mm: float | None = None) -> np.ndarray:
    """``sensor_temperature_rise`` of every row of a (rows, n) flux array in one batched convolution."""
    q = np.array(q_rows_w_mm2, dtype=float, ndmin=2)
    n = q.shape[1]
    q[:, 0] = 0.0
    nfft, spec = _impulse_spectrum(n, float(dt_s), float(z_mm), None if plate_mm is None else float(plate_mm))
    return sp_fft.irfftn(sp_fft.rfftn(q, [nfft], axes=[1]) * spec[None, :], [nfft], axes=[1])[:, :n]


@lru_cache(maxsize=64)
def _impulse(n: int, dt_s: float, z_mm: float, plate_mm: float | None) -> np.ndarray:
    """h[m] = R((m+1) dt) - R(m dt) (degC per W/mm^2), m < n: the kernel of the sensor convolution (read-only).

    A fit evaluates many flux histories of the same test at the same depth: the kernel is kept.
    """
    h = np.diff(step_response(z_mm, np.arange(n + 1) * dt_s, plate_mm))
    h.setflags(write=False)
    return h


@lru_cache(maxsize=64)
def _impulse_spectrum(n: int, dt_s: float, z_mm: float, plate_mm: float | None) -> tuple[int, np.ndarray]:
    """(FFT length, spectrum of ``_impulse``) for a full linear convolution of n samples (read-only).

    The length and transforms are those of ``scipy.signal.fftconvolve``, so a convolution with the kept
    spectrum gives its numbers to the last bit while transforming only the flux (and scipy.signal, a
    second of import, is not needed).
    """
    nfft = sp_fft.next_fast_len(2 * n - 1, True)
    spec = sp_fft.rfftn(_impulse(n, dt_s, z_mm, plate_mm), [nfft], axes=[0])
    spec.setflags(write=False)
    return nfft, spec


def sensor_temperature_rise(q_w_mm2, dt_s: float, z_mm: float, plate_mm: float | None = None) -> np.ndarray:
    """Rise (degC) at depth z_mm under the flux history q[i] on (t_{i-1}, t_i] (q[0] unused), same length as q."""
    q = np.asarray(q_w_mm2, dtype=float)
    n = q.size
    qq = q.copy()
    qq[0] = 0.0
    if not np.any(qq):
        return np.zeros(n)
    nfft, spec = _impulse_spectrum(n, float(dt_s), float(z_mm), None if plate_mm is None else float(plate_mm))
    # T[i] = sum_{j=1..i} q[j] h[i-j]; the one-axis transforms are rfftn/irfftn along axis 0 to the last bit
    # (the same pocketfft calls) with less argument handling, which a fit's many short calls notice
    return sp_fft.irfft(sp_fft.rfft(qq, nfft) * spec, nfft)[:n]
