"""The code check of one bearing, step by step (each step one function; ``run`` strings them together).

1. ``prototype_lambdas``: the design displacement by the equivalent lateral force procedure at the nominal
   friction, the prototype test sequence at it through the P-V-T model, the nominal mu and lambda_test,
   repeated until D_M moves by less than 1 % (the nominal mu depends on the test amplitude); the same
   sequence without the temperature dependence gives the heating share.
2. ``bounds``: lambda_max, lambda_min (Eqs 17.2-1/-2) and the upper- and lower-bound mu.
3. ``scaled_suite``: the scaling range from T_M at both bounds and the selected, scaled suite.
4. ``response``: the three response cases on it, D_TM of each (Eq 17.5-3).
5. ``checks``: clause by clause.
"""

from __future__ import annotations

import logging
import math

from ..bearing.model import BearingModel
from . import checks as CK
from . import constants as C
from .elf import design_displacement
from .lambdas import CodeInputError, bound_factors, torsion_displacement
from .prototype import heating_share, long_test_cycles, nominal_and_lambdas, run_sequence, test_sequence
from .response import governing, run_cases
from .suite import scaling_periods, select

LOG = logging.getLogger(__name__)
D_M_TOL = 0.01  # the design displacement of the prototype tests is iterated to 1 %
MAX_ROUNDS = 6


def r_eff_mm(bearing: BearingModel) -> float:
    """Effective radius of the pendulum (mm): 2 Rs for a DCFP bearing, Rs for a single surface."""
    return bearing.Rs_mm * bearing.surfaces


def torsion_of(D_M: float, t: dict) -> tuple[float, float]:
    """(D_TM, factor) with the configured plan geometry; e = actual + accidental eccentricity (mm)."""
    e = t["e_mm"] + C.value("accidental_eccentricity") * t["b_mm"]
    return torsion_displacement(D_M, t["y_mm"], e, t["b_mm"], t["d_mm"], t["P_T"])


def prototype_lambdas(bearing: BearingModel, mu_start: float, target, opts: dict, log=LOG) -> dict:
    """Step 1 (see the module docstring): the tests, their mu per cycle, the nominal mu and lambda_test."""
    R = r_eff_mm(bearing)
    p = opts["prototype"]
    model = bearing.replace(T0_c=float(p["ambient_c"]))
    mu = mu_start
    elf = None
    for k in range(MAX_ROUNDS):
        elf = design_displacement(target, mu, R)
        D_TM, _ = torsion_of(elf["D_M_mm"], opts["torsion"])
        n_long = long_test_cycles(target_S(target, "S_MS"), target_S(target, "S_M1"), elf["B_M"])
        tests = test_sequence(elf["D_M_mm"], D_TM, elf["T_M_s"], n_long, p["wind_amplitude_mm"])
        results = run_sequence(model, tests, float(p["dt_s"]))
        lam = nominal_and_lambdas(results)
        log.info(
            "prototype round %d: D_M %.1f mm, T_M %.2f s, nominal mu %.4f",
            k + 1,
            elf["D_M_mm"],
            elf["T_M_s"],
            lam["mu_nominal"],
        )
        moved = abs(design_displacement(target, lam["mu_nominal"], R)["D_M_mm"] - elf["D_M_mm"]) / elf["D_M_mm"]
        mu = lam["mu_nominal"]
        if moved < D_M_TOL:
            break
    cold = nominal_and_lambdas(run_sequence(model.replace(temperature_dep=False), tests, float(p["dt_s"])))
    return {
        "elf_nominal": elf,
        "tests": tests,
        "results": results,
        **lam,
        "without_heating": cold,
        "heating_share_max": heating_share(lam["lambda_test_max"], cold["lambda_test_max"]),
        "heating_share_min": heating_share(lam["lambda_test_min"], cold["lambda_test_min"]),
        "ambient_c": float(p["ambient_c"]),
    }


def target_S(target, name: str) -> float:
    """S_MS or S_M1 of the target: the site's, or read off a user spectrum at 0.2 s and 1 s."""
    if target.kind == "asce7":
        return float(getattr(target, name))
    return float(target.sa_g(C.value("short_period_s" if name == "S_MS" else "one_second_s")))


def bounds(proto: dict, opts: dict) -> dict:
    """Step 2: lambda_max, lambda_min and the bound friction coefficients."""
    lam = opts["lambda"]
    ae_max = C.value("lambda_ae_max") if lam["ae_max"] is None else lam["ae_max"]
    ae_min = C.value("lambda_ae_min") if lam["ae_min"] is None else lam["ae_min"]
    sp_max = C.value("lambda_spec_max") if lam["spec_max"] is None else lam["spec_max"]
    sp_min = C.value("lambda_spec_min") if lam["spec_min"] is None else lam["spec_min"]
    lmax, lmin = bound_factors(
        ae_max, proto["lambda_test_max"], sp_max, ae_min, proto["lambda_test_min"], sp_min, lam["weight"]
    )
    mu = proto["mu_nominal"]
    return {
        "lambda_ae_max": ae_max,
        "lambda_ae_min": ae_min,
        "lambda_spec_max": sp_max,
        "lambda_spec_min": sp_min,
        "lambda_ae_weight": C.value("lambda_ae_weight") if lam["weight"] is None else lam["weight"],
        "lambda_max": lmax,
        "lambda_min": lmin,
        "mu_upper": mu * lmax,
        "mu_lower": mu * lmin,
    }


def scaled_suite(bearing: BearingModel, bnd: dict, target, cands, opts: dict) -> dict:
    """Step 3: T_M at both bounds, the scaling range and the suite."""
    R = r_eff_mm(bearing)
    s = opts["suite"]
    elf_u = design_displacement(target, bnd["mu_upper"], R)
    elf_l = design_displacement(target, bnd["mu_lower"], R)
    lo = C.value("scaling_period_low_TM") * elf_u["T_M_s"]
    hi = C.value("scaling_period_high_TM") * elf_l["T_M_s"]
    suite = select(
        cands,
        target,
        scaling_periods(lo, hi, int(s["periods"])),
        int(s["pairs"]),
        float(s["scale_factor_min"]),
        float(s["scale_factor_max"]),
        int(s["max_per_event"]),
    )
    return {**suite, "elf_upper": elf_u, "elf_lower": elf_l, "range_s": (lo, hi)}


def response(bearing: BearingModel, bnd: dict, suite: dict, opts: dict) -> dict:
    """Step 4: the three cases and D_TM of each."""
    a = opts["analysis"]
    cases = run_cases(bearing, suite, bnd["mu_upper"], bnd["mu_lower"], float(a["dt_s"]), float(a["tail_s"]))
    for c in cases.values():
        c["D_TM_mm"], c["torsion_factor"] = torsion_of(c["D_M_mm"], opts["torsion"])
    return {"cases": cases, "governs": governing(cases)}


def check_rows(bearing: BearingModel, mu_n: float, bnd: dict, resp: dict, opts: dict) -> list[dict]:
    """Step 5: the clause-by-clause rows."""
    R = r_eff_mm(bearing)
    cs = resp["cases"]
    D_lower = cs["lower"]["D_M_mm"]
    rows = [CK.restoring_force(D_lower, R)]
    rows += CK.recentring(cs["upper"]["D_M_mm"], bnd["mu_upper"], R)
    rows.append(CK.capacity(max(c["D_TM_mm"] for c in cs.values()), opts["bearing"]["capacity_mm"]))
    rows.append(CK.thesis_limit(cs["explicit"]["D_M_mm"], bearing.Rs_mm, mu_n, opts["vertical_limit_ratio"]))
    rows.append(CK.pressure(bearing.pressure_mpa, opts["bearing"]["pressure_allowable_mpa"]))
    return rows


def run(bearing: BearingModel, mu_n: float, target, cands, opts: dict, log=LOG) -> dict:
    """The whole check of ``bearing`` (its law, mu0, geometry, pressure) designed for ``mu_n``."""
    if not (math.isfinite(mu_n) and mu_n > 0):
        raise CodeInputError(f"mu_n {mu_n!r}: expected the bearing's positive nominal friction coefficient")
    proto = prototype_lambdas(bearing, mu_n, target, opts, log)
    bnd = bounds(proto, opts)
    log.info(
        "lambda_max %.3f, lambda_min %.3f: mu %.4f .. %.4f",
        bnd["lambda_max"],
        bnd["lambda_min"],
        bnd["mu_lower"],
        bnd["mu_upper"],
    )
    suite = scaled_suite(bearing, bnd, target, cands, opts)
    log.info("suite: %d pairs, amplification %.3f", len(suite["pairs"]), suite["amplification"])
    resp = response(bearing, bnd, suite, opts)
    return {
        "bearing": bearing.describe(),
        "mu_n": mu_n,
        "target": target.describe(),
        "prototype": proto,
        "bounds": bnd,
        "suite": suite,
        "response": resp,
        "checks": check_rows(bearing, mu_n, bnd, resp, opts),
    }
