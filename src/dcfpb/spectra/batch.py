"""Many SDOF response analyses in one call: the spectra grid of chapter 4 (section 4.6).

One *job* is one bearing (parameter vector of ``dcfpb.bearing.kernels``) under one
record.  For every job the batch kernel runs, with ``dcfpb.bearing.kernels.sdof_kernel``:

* the 1D run under C1 -> d_1D (max |d|, mm), a_1D (max |F|/m, g), T (degC);
* the 2D run under the pair (C1, C2) -> d_2D, a_2D;
* the eta_T run (section 3.5.3, eq 3-18): C1 alone, mu from the 1D run's own
  speed and the 2D run's temperature history -> d_Txy, a_Txy.

The peaks are computed exactly as ``dcfpb.bearing.simulate.simulate_sdof`` computes
``d_max_mm`` / ``a_max_g``, so a batch row equals three ``simulate_sdof`` calls
bit for bit (``batch_reference`` is that serial twin, used by the tests).
Jobs run in parallel over ``numba.prange``; the thread count is set by the
caller (``numba.set_num_threads``), never above the cores Snakemake gave.
"""

from __future__ import annotations

import numpy as np
from numba import prange

from ..audit.numba_cache import njit
from ..bearing import kernels as K
from ..bearing.constants import DT_S, G_MM_S2
from ..bearing.heat import soe_kernel
from ..bearing.simulate import resample, simulate_sdof

# columns of the batch result
OUT_D1, OUT_A1, OUT_T1, OUT_D2, OUT_A2, OUT_T2, OUT_DT, OUT_AT, OUT_TT, OUT_OFF1, OUT_OFF2, OUT_OFFT = range(12)
N_OUT = 12
OUT_NAMES = (
    "d_1d_mm",
    "a_1d_g",
    "T_1d_max_c",
    "d_2d_mm",
    "a_2d_g",
    "T_2d_max_c",
    "d_txy_mm",
    "a_txy_g",
    "T_txy_max_c",
    "off_grid_1d",
    "off_grid_2d",
    "off_grid_txy",
)

RUN_1D, RUN_2D, RUN_TXY = 1, 2, 4
RUN_ALL = RUN_1D | RUN_2D | RUN_TXY


@njit(cache=True)
def _peaks(hist, mass_n_s2_mm, g_mm_s2):
    """(max |d| mm, max |F|/m in g, max T degC) of one history, as ``simulate._to_dataset``."""
    n = hist.shape[0]
    dmax = 0.0
    fmax = 0.0
    tmax = -np.inf
    for i in range(n):
        d = np.hypot(hist[i, K.H_UX], hist[i, K.H_UY])
        f = np.hypot(hist[i, K.H_FX], hist[i, K.H_FY])
        if d > dmax or i == 0:
            dmax = d
        if f > fmax or i == 0:
            fmax = f
        t = hist[i, K.H_T]
        if not np.isnan(t) and t > tmax:
            tmax = t
    return dmax, fmax / mass_n_s2_mm / g_mm_s2, tmax


@njit(parallel=True, cache=True)
def spectra_batch_kernel(
    ag_x, ag_y, rec_start, rec_len, s_all, w_all, k_len, job_rec, job_par_1d, job_par_2d, law, runs
):
    """Peak responses of many bearings under many records (section 4.6; eqs 2-22, 3-11..3-16, 3-18).

    ag_x, ag_y: every record's C1 / C2 ground acceleration (mm/s^2, analysis
    step) concatenated; record r occupies [rec_start[r], rec_start[r] + rec_len[r]).
    s_all, w_all, k_len: per-record sum-of-exponentials heat tables (row r, first
    k_len[r] entries).  job_rec[j]: record of job j; job_par_1d[j] /
    job_par_2d[j]: its kernel parameter vectors for 1D (and eta_T) / 2D runs
    (they differ only in the precise model's monitor grid); law: friction law array;
    runs: bit mask RUN_1D | RUN_2D | RUN_TXY
    (RUN_TXY needs RUN_2D).  Returns (n_jobs, N_OUT), NaN where a run was skipped.
    """
    n_jobs = job_rec.shape[0]
    out = np.full((n_jobs, N_OUT), np.nan)
    empty = np.zeros(0)
    g = G_MM_S2
    for j in prange(n_jobs):
        r = job_rec[j]
        a0 = rec_start[r]
        n = rec_len[r]
        agx = np.ascontiguousarray(ag_x[a0 : a0 + n])
        agy = np.ascontiguousarray(ag_y[a0 : a0 + n])
        zeros = np.zeros(n)
        s = np.ascontiguousarray(s_all[r, : k_len[r]])
        w = np.ascontiguousarray(w_all[r, : k_len[r]])
        par = np.ascontiguousarray(job_par_1d[j])
        par2 = np.ascontiguousarray(job_par_2d[j])
        mass = par[K.P_MASS]
        t_xy = empty
        # One call site of sdof_kernel for the three runs: LLVM then inlines the driver once, not
        # three times: its cold compile takes ~5 CPU-s instead of ~26 (same run time, same numbers).
        # The 2D run goes first because the eta_T run reads its temperature history.
        for kind in range(3):
            if kind == 0:
                bit, two_d, p, t_o, col, col_off = RUN_2D, True, par2, empty, OUT_D2, OUT_OFF2
            elif kind == 1:
                bit, two_d, p, t_o, col, col_off = RUN_1D, False, par, empty, OUT_D1, OUT_OFF1
            else:
                bit, two_d, p, t_o, col, col_off = RUN_TXY, False, par, t_xy, OUT_DT, OUT_OFFT
            if not runs & bit or (kind == 2 and not runs & RUN_2D):
                continue
            h, off = K.sdof_kernel(agx, agy if two_d else zeros, two_d, p, law, s, w, empty, t_o, empty)
            if two_d:
                t_xy = np.ascontiguousarray(h[:, K.H_T])
            d, a, t = _peaks(h, mass, g)
            out[j, col] = d
            out[j, col + 1] = a
            out[j, col + 2] = t
            out[j, col_off] = off
    return out


def pack_records(records, dt_s: float = DT_S):
    """Concatenate records for the batch kernel.

    records: sequence of (acc_c1_g, acc_c2_g, dt_input_s).  Each pair is
    resampled to dt_s like ``simulate_sdof`` and cut to the shorter component.
    Returns dict(ag_x, ag_y [mm/s^2], rec_start, rec_len, s_all, w_all, k_len).
    """
    xs, ys, tables = [], [], []
    for c1, c2, dt_in in records:
        ax = resample(np.asarray(c1, dtype=np.float64), dt_in, dt_s) * G_MM_S2
        ay = resample(np.asarray(c2, dtype=np.float64), dt_in, dt_s) * G_MM_S2
        n = min(ax.size, ay.size)
        if n < 2:
            raise ValueError(f"record of {n} analysis steps: expected at least 2")
        xs.append(ax[:n])
        ys.append(ay[:n])
        tables.append(soe_kernel(dt_s, max(n * dt_s, 2 * dt_s)))
    lens = np.array([x.size for x in xs], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(lens)[:-1]]).astype(np.int64)
    kmax = max(s.size for s, _ in tables)
    s_all = np.ones((len(xs), kmax))
    w_all = np.zeros((len(xs), kmax))
    k_len = np.zeros(len(xs), dtype=np.int64)
    for r, (s, w) in enumerate(tables):
        s_all[r, : s.size] = s
        w_all[r, : w.size] = w
        k_len[r] = s.size
    return {
        "ag_x": np.concatenate(xs),
        "ag_y": np.concatenate(ys),
        "rec_start": starts,
        "rec_len": lens,
        "s_all": s_all,
        "w_all": w_all,
        "k_len": k_len,
    }


def run_batch(packed: dict, job_rec, models, dt_s: float = DT_S, runs: int = RUN_ALL, models_2d=None) -> np.ndarray:
    """Peaks (n_jobs, N_OUT) of ``models[j]`` under record ``job_rec[j]`` of ``packed`` (``pack_records``).

    models_2d: optional bearings for the 2D runs (default ``models``), e.g. the
    precise model on its 25 mm square grid while the 1D runs use 10 mm.
    All models must share one friction law (one law array per batch).
    """
    inputs = kernel_inputs(packed, job_rec, models, dt_s, runs, models_2d)
    return np.zeros((0, N_OUT)) if inputs is None else run_kernel(packed, *inputs, runs)


def kernel_inputs(packed: dict, job_rec, models, dt_s: float = DT_S, runs: int = RUN_ALL, models_2d=None):
    """(job_rec, 1D parameter vectors, 2D parameter vectors, law array) of ``run_batch``'s jobs, checked; None
    for no jobs."""
    models_2d = models if models_2d is None else models_2d
    job_rec = np.asarray(job_rec, dtype=np.int64)
    if len(models) != job_rec.size or len(models_2d) != job_rec.size:
        raise ValueError(f"run_batch: {len(models)} models ({len(models_2d)} for 2D) for {job_rec.size} jobs")
    if job_rec.size == 0:
        return None
    if job_rec.min() < 0 or job_rec.max() >= packed["rec_len"].size:
        raise ValueError(f"run_batch: record index out of range 0..{packed['rec_len'].size - 1}")
    laws = {m.law_array().tobytes() for m in list(models) + list(models_2d)}
    if len(laws) != 1:
        raise ValueError("run_batch: all models of a batch must use the same friction law")
    if runs & RUN_TXY and not runs & RUN_2D:
        raise ValueError("run_batch: the eta_T run (RUN_TXY) needs the 2D run (RUN_2D)")
    par1 = np.stack([m.kernel_params(dt_s, False) for m in models])
    par2 = np.stack([m.kernel_params(dt_s, True) for m in models_2d])
    return job_rec, par1, par2, models[0].law_array()


def run_kernel(packed: dict, job_rec, par_1d, par_2d, law, runs: int = RUN_ALL) -> np.ndarray:
    """``spectra_batch_kernel`` over ``packed`` for checked ``kernel_inputs``."""
    return spectra_batch_kernel(
        packed["ag_x"],
        packed["ag_y"],
        packed["rec_start"],
        packed["rec_len"],
        packed["s_all"],
        packed["w_all"],
        packed["k_len"],
        job_rec,
        par_1d,
        par_2d,
        law,
        int(runs),
    )


def batch_reference(records, job_rec, models, dt_s: float = DT_S, runs: int = RUN_ALL, models_2d=None) -> np.ndarray:
    """Pure-Python twin of ``run_batch``: one ``simulate_sdof`` call per run, serially.

    records: sequence of (acc_c1_g, acc_c2_g, dt_input_s), as for ``pack_records``.
    """
    models_2d = models if models_2d is None else models_2d
    out = np.full((len(job_rec), N_OUT), np.nan)
    for j, (r, model, model_2d) in enumerate(zip(job_rec, models, models_2d, strict=False)):
        c1, c2, dt_in = records[int(r)]
        x = resample(np.asarray(c1, dtype=np.float64), dt_in, dt_s)
        y = resample(np.asarray(c2, dtype=np.float64), dt_in, dt_s)
        n = min(x.size, y.size)
        x, y = x[:n], y[:n]
        if runs & RUN_1D:
            ds = simulate_sdof(x, None, dt_s, model, dt_s)
            out[j, [OUT_D1, OUT_A1, OUT_T1, OUT_OFF1]] = (
                ds.attrs["d_max_mm"],
                ds.attrs["a_max_g"],
                ds.attrs["T_max_C"],
                ds.attrs["steps_off_monitor_grid"],
            )
        if runs & RUN_2D:
            ds2 = simulate_sdof(x, y, dt_s, model_2d, dt_s)
            out[j, [OUT_D2, OUT_A2, OUT_T2, OUT_OFF2]] = (
                ds2.attrs["d_max_mm"],
                ds2.attrs["a_max_g"],
                ds2.attrs["T_max_C"],
                ds2.attrs["steps_off_monitor_grid"],
            )
            if runs & RUN_TXY:
                dst = simulate_sdof(x, None, dt_s, model, dt_s, T_override_c=ds2["T"].values)
                out[j, [OUT_DT, OUT_AT, OUT_TT, OUT_OFFT]] = (
                    dst.attrs["d_max_mm"],
                    dst.attrs["a_max_g"],
                    dst.attrs["T_max_C"],
                    dst.attrs["steps_off_monitor_grid"],
                )
    return out
