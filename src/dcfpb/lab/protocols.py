"""Displacement protocols the emulated laboratory runs: the thesis tables and a short benchmark set.

Thesis protocols come from the transcribed tables in ``data/raw`` through
the validation stage's loaders and generators (``dcfpb.validation``):
Table 2-2 (dependency tests; the velocity series T01-T07 and the pressure
series T08-T11 ran on two different specimens of each size, section 2.2.4),
Table 2-3 (ASCE tests, one specimen per size, in order), Tables 3-1/3-2
(circle, ellipse and the response orbits of the records present in the
embedded FEMA P695 set; the JMA/K-NET records TSD and TIM are reported as
unavailable, never invented).

``bench_protocols`` is a short set (about 50 s of testing) for the
confusion-matrix benchmark: the thesis sine family at reduced length plus a
low-velocity, two off-nominal-pressure tests and a 2D circle and ellipse.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..bearing.model import BearingModel
from ..bearing.protocols import sine_protocol
from ..thesis import SPECIMEN, value


@dataclass
class LabProtocol:
    """One test to run: imposed path (mm) on the rig step, pressure, recorded T0, sequence group."""

    test_id: str
    t_s: np.ndarray
    ux_mm: np.ndarray
    uy_mm: np.ndarray | None
    pressure_mpa: float
    T0_c: float
    group: str
    note: str = ""
    info: dict = field(default_factory=dict)


TABLES = ("2-2", "2-3", "3-1", "3-2", "bench")


def _sine(test_id, amp, v, cycles, p, T0, group, dt, note=""):
    period = 2.0 * math.pi * amp / v
    t, u = sine_protocol(amp, period, cycles, dt)
    return LabProtocol(
        test_id,
        t,
        u,
        None,
        p,
        T0,
        group,
        note,
        {"amplitude_mm": amp, "velocity_mm_s": v, "period_s": period, "cycles": cycles},
    )


def table_protocols(
    table: str, specimen: str = "phi400", dt_1d_s: float = 0.002, dt_2d_s: float = 0.004, data_dir=None, tests=None
) -> tuple[list[LabProtocol], list[dict]]:
    """(protocols, unavailable) of a thesis table for one specimen (phi200/phi300/phi400, or M/L for 3-1/3-2)."""
    from ..bearing.protocols import lab_protocol
    from ..thesis.lab_tests import initial_temperature, load_asce_tests, load_dependency_tests

    out, missing = [], []
    if table in ("2-2", "2-3"):
        rows = load_dependency_tests(data_dir) if table == "2-2" else load_asce_tests(data_dir)
        for r in rows:
            if tests and r.test not in tests:
                continue
            t, u = lab_protocol(r, dt_1d_s)
            T0, src = initial_temperature(r, specimen)
            group = f"{specimen} table {table}" + (f" {r.series}" if table == "2-2" else "")
            out.append(
                LabProtocol(
                    f"{table}_{r.test}",
                    t,
                    u,
                    None,
                    r.pressure_mpa,
                    T0,
                    group,
                    src,
                    {
                        "amplitude_mm": r.amplitude_mm,
                        "velocity_mm_s": r.velocity_mm_s,
                        "cycles": r.cycles,
                        "table": table,
                        "test": r.test,
                    },
                )
            )
        return out, missing
    if table in ("3-1", "3-2"):
        return _orbit_protocols("M" if table == "3-1" else "L", dt_2d_s, data_dir, tests)
    if table == "bench":
        return bench_protocols(dt_1d_s, dt_2d_s), missing
    raise ValueError(f"unknown protocol table {table!r}; expected one of {TABLES}")


def _orbit_protocols(spec: str, dt_s: float, data_dir, tests):
    from ..bearing.orbits import artificial_orbit, response_orbit
    from ..ground_motions import load_record
    from ..thesis.lab_tests import load_orbit_inputs

    # section 3.2.2: orbits from a constant-mu response analysis with the specimen's mu_n
    mu_n = SPECIMEN.mu_n if spec == "M" else value("validation", "mu_n_spec_l")
    out, missing = [], []
    for inp in load_orbit_inputs(spec, data_dir):
        if tests and inp.num not in tests:
            continue
        group = f"Spec. {spec} table {'3-1' if spec == 'M' else '3-2'}"
        if inp.kind == "artificial":
            t, x, y = artificial_orbit(inp.a_mm, inp.b_mm, inp.pgv_c1_mm_s, inp.duration_s, dt_s)
            out.append(
                LabProtocol(
                    inp.num,
                    t,
                    x,
                    y - y[0],
                    60.0,
                    20.0,
                    group,
                    f"{inp.geometry} orbit, start-up ramps of dcfpb.bearing.orbits",
                    {"geometry": inp.geometry},
                )
            )
            continue
        if inp.rsn is None:
            missing.append({"test": inp.num, "abv": inp.abv, "reason": "not a PEER record (JMA/K-NET): unavailable"})
            continue
        try:
            rec = load_record(inp.rsn)
        except ValueError as exc:
            missing.append({"test": inp.num, "abv": inp.abv, "reason": str(exc)})
            continue
        model = BearingModel(model="constant", mu0=mu_n, Rs_mm=SPECIMEN.Rs_mm)
        t, x, y, _ = response_orbit(rec.acc_c1_g, rec.acc_c2_g, rec.dt_s, inp.scale_factor, model, dt_s)
        out.append(
            LabProtocol(
                inp.num,
                t,
                x,
                y,
                60.0,
                20.0,
                group,
                f"response orbit of RSN {inp.rsn} x {inp.scale_factor} (constant mu {mu_n})",
                {"rsn": inp.rsn, "abv": inp.abv},
            )
        )
    return out, missing


def bench_protocols(dt_1d_s: float = 0.002, dt_2d_s: float = 0.004) -> list[LabProtocol]:
    """The short benchmark set (one specimen sequence, ~55 s of testing, 60/40/80 MPa, circle and ellipse)."""
    g = "bench"
    out = [
        _sine("B1_T05short", 200.0, 400.0, 3, 60.0, 22.0, g, dt_1d_s, "T05 family, 3 cycles"),
        _sine("B2_slow", 25.0, 25.0, 2, 60.0, 21.0, g, dt_1d_s, "low velocity, small amplitude"),
        _sine("B3_40MPa", 150.0, 300.0, 3, 40.0, 23.0, g, dt_1d_s, "40 MPa"),
        _sine("B4_80MPa", 100.0, 200.0, 3, 80.0, 22.5, g, dt_1d_s, "80 MPa"),
    ]
    out.append(_orbit("B5_circle", 150.0, 150.0, 300.0, 2.0, 22.0, g, dt_2d_s, "2D circle, half-cycle ramps"))
    out.append(_orbit("B6_ellipse", 150.0, 60.0, 300.0, 2.0, 21.5, g, dt_2d_s, "2D ellipse, half-cycle ramps"))
    return out


def _orbit(test_id, a, b, v, cycles, T0, group, dt, note):
    """Circle/ellipse x = e a sin(wt), y = e b cos(wt) - y(0) (mm); e ramps 0-1 in half a cycle and back."""
    w = v / a
    period = 2 * math.pi / w
    n = int(round(cycles * period / dt)) + 1
    t = np.arange(n) * dt
    env = np.clip(np.minimum(t / (0.5 * period), (t[-1] - t) / (0.5 * period)), 0.0, 1.0)
    x, y = a * env * np.sin(w * t), b * env * np.cos(w * t)
    return LabProtocol(test_id, t, x, y - y[0], 60.0, T0, group, note, {"a_mm": a, "b_mm": b, "velocity_mm_s": v})
