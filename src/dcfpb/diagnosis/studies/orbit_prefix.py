"""The first steps of a displacement-controlled run, the same bit for bit as in the whole run.

A study that reads a protocol's zero points up to some step need not run the rest: the orbit
kernel (eq 2-22 orbit run, ``dcfpb.bearing.kernels.orbit_kernel``) is causal, and its only dependence on
the run's length is the heat kernel's sum-of-exponentials table (``dcfpb.bearing.heat.soe_kernel``, fitted
over the whole duration).  Given the table of the whole protocol, the first n steps are those of
``dcfpb.bearing.simulate.orbit_history`` on the whole protocol.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ...bearing import kernels as K
from ...bearing.heat import soe_kernel
from ...bearing.model import BearingModel

_EMPTY = np.zeros(0)
_NO_SNAP = np.zeros(0, dtype=np.int64)


@lru_cache(maxsize=16)
def whole_run_soe(dt_s: float, n_whole: int):
    """(s, w) heat-kernel table of a run of ``n_whole`` steps at dt_s (s), as ``orbit_history`` builds it."""
    return soe_kernel(dt_s, max(n_whole * dt_s, 2 * dt_s))


def orbit_prefix(u_mm, n_steps: int, dt_s: float, model: BearingModel, mu_factor=None) -> np.ndarray:
    """hist (``dcfpb.bearing.kernels.H_*`` columns) of the first ``n_steps`` steps of the 1D run on all of ``u_mm``.

    ``mu_factor``: None or one multiplier on mu per step of ``u_mm``.
    """
    u = np.asarray(u_mm, dtype=np.float64)
    if not 1 <= n_steps <= u.size:
        raise ValueError(f"n_steps: expected 1..{u.size} (the protocol's steps), got {n_steps}")
    s, w = whole_run_soe(float(dt_s), int(u.size))
    # writeable copies: a read-only input would make numba compile another specialisation of the kernel
    ux = np.array(u[:n_steps], dtype=np.float64)
    mf = _EMPTY if mu_factor is None else np.array(np.asarray(mu_factor, dtype=np.float64)[:n_steps])
    hist, _, _ = K.orbit_kernel(
        ux, np.zeros_like(ux), _EMPTY, model.kernel_params(dt_s, False), model.law_array(), s, w, mf, _NO_SNAP
    )
    return hist
