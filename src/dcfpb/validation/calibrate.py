"""mu_n <-> mu0 on the T05 dependency protocol (section 2.4.4, eq 4-1), for any slider diameter.

T05: 60 MPa, +-200 mm, peak velocity 400 mm/s, 4 cycles, T = 2 pi 200 / 400
= 3.1416 s.  mu_n is the mean model friction coefficient at the
zero-displacement points e and f, the two zero crossings of the third cycle:
e at t = 5T/2 = 7.854 s (moving in the negative direction) and f at t = 3T
= 9.425 s (moving in the positive direction); points a, b, c, d are
T/2, T, 3T/2, 2T (``dcfpb.bearing.protocols.zero_points``).  The work is done by
``dcfpb.bearing.calibration`` (``mu_n_from_mu0``, ``mu0_from_mu_n``).
"""

from __future__ import annotations

import math

from ..bearing.calibration import mu0_from_mu_n, mu_at_points, mu_n_from_mu0
from ..bearing.constants import ABSOLUTE_ZERO_C, T0_C
from ..bearing.model import BearingModel
from ..thesis import SPECIMEN

CALIBRATION_MODELS = ("simplified", "precise")


def calibrate(
    phi_mm: float,
    mu_n: float | None = None,
    mu0: float | None = None,
    model: str = "simplified",
    T0_c: float = T0_C,
    Rs_mm: float = SPECIMEN.Rs_mm,
    law="thesis",
    heat_partition: float = 1.0,
) -> dict[str, float]:
    """{"mu0", "mu_n", "mu_e", "mu_f"} for a slider of diameter phi_mm, given exactly one of mu_n / mu0.

    law: a law name or ``FrictionLaw`` (eq 2-7); heat_partition: fraction of the heat entering the plates.
    """
    if (mu_n is None) == (mu0 is None):
        raise ValueError("give exactly one of mu_n and mu0")
    if model not in CALIBRATION_MODELS:
        raise ValueError(f"model {model!r}: expected one of {CALIBRATION_MODELS}")
    for name, v in (("phi", phi_mm), ("mu_n", mu_n), ("mu0", mu0)):
        if v is not None and not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a positive number, got {v}")
    if not math.isfinite(T0_c):
        raise ValueError(f"T0 must be a finite temperature in degC, got {T0_c}")
    if T0_c <= ABSOLUTE_ZERO_C:
        raise ValueError(f"T0 must be a temperature above absolute zero ({ABSOLUTE_ZERO_C} degC), got {T0_c}")
    base = BearingModel(
        phi_mm=phi_mm,
        Rs_mm=Rs_mm,
        model=model,
        T0_c=T0_c,
        mu0=mu0 if mu0 is not None else mu_n,
        law=law,
        heat_partition=heat_partition,
    )
    if mu0 is None:
        base = base.replace(mu0=mu0_from_mu_n(mu_n, base))
    pts = mu_at_points(base, ("e", "f"))
    return {"mu0": base.mu0, "mu_n": mu_n_from_mu0(base) if mu_n is None else mu_n, "mu_e": pts["e"], "mu_f": pts["f"]}
