"""lambda_test the code's way from EMULATED measured tests of the same bearing, beside the model's.

The prototype sequence runs on the virtual test rig (``dcfpb.lab``: finite-volume plate conduction,
sensor noise; nothing planted), each test is written in the measured-test format and read back
(``dcfpb.testing_format.measured``), and mu per cycle is read from the recorded force and displacement
exactly as from a laboratory's files (``prototype.mu_per_cycle``).  What this checks: that lambda_test
from the model is what a laboratory would measure on a bearing that behaves like the model, through
the whole measured-test path; not that the model is right for a real bearing.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from ..bearing.model import BearingModel
from ..bearing.protocols import sine_protocol
from ..lab.rig import RigConfig, run_rig
from ..testing_format.measured import load_tests, write_test
from .prototype import mu_per_cycle, nominal_and_lambdas

RIG_DT_S = 0.002  # the rig's step for a 1D test


def emulated_results(bearing: BearingModel, tests, ambient_c: float, seed: int = 0) -> list[dict]:
    """mu per cycle of every test, read from EMULATED measured-test files written and read back."""
    cfg = RigConfig(phi_mm=bearing.phi_mm, Rs_mm=bearing.Rs_mm, mu0=bearing.mu0, law=bearing.law)
    out = []
    with tempfile.TemporaryDirectory(prefix="dcfpb-code-check-lab-") as tmp:
        for k, test in enumerate(tests):
            steps = int(round(test.period_s / RIG_DT_S))
            dt = test.period_s / steps
            t, u = sine_protocol(test.amplitude_mm, test.period_s, test.cycles, dt)
            measured = run_rig(
                t,
                u,
                None,
                cfg.replace(dt_s=dt),
                pressure_mpa=bearing.pressure_mpa,
                T0_recorded_c=ambient_c,
                test_id=f"P{k:02d}",
                specimen="code-check",
                order=k,
                seed=seed + k,
            )
            write_test(measured, Path(tmp) / f"P{k:02d}.nc")
        back = sorted(load_tests([tmp]), key=lambda m: m.test_id)
    for test, m in zip(tests, back, strict=True):
        steps = int(round(test.period_s / float(np.median(np.diff(m.time_s)))))
        N = float(np.median(m.N_kN)) * 1e3
        out.append(
            {"test": test.name, "mu_cycle": mu_per_cycle(m.ux_mm, m.Fx_kN * 1e3, N, test.amplitude_mm, steps).tolist()}
        )
    return out


def compare(model_lambdas: dict, bearing: BearingModel, tests, ambient_c: float) -> dict:
    """The emulated lab's nominal mu and lambda_test, and their relative differences from the model's."""
    lab = nominal_and_lambdas(emulated_results(bearing, tests, ambient_c))
    rel = {k: lab[k] / model_lambdas[k] - 1.0 for k in ("mu_nominal", "lambda_test_max", "lambda_test_min")}
    return {"lab": lab, "relative_difference": rel}
