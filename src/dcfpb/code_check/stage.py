"""Pipeline entry points of the code-check stage (one function per rule's work; the script stays thin).

``cfg`` holds the sections the rule reads: code_check, design, spectra, model (defaults filled by the
workflow schema).  The bearing is the study's design example (section 4.7.1, ``dcfpb design``): the
optimum (Tb, mu_n) of the configured class, its plate radius and the mu0 the spectra ran it with, on
the spectra's slider and the model's pressure and law.
"""

from __future__ import annotations

import logging

from ..bearing.model import BearingModel
from .lambdas import CodeInputError
from .spectrum import asce7_target, table_target

LOG = logging.getLogger(__name__)


def target_of(site: dict):
    """The target spectrum of the ``code_check.site`` block: a user CSV, or the ASCE 7 spectrum."""
    if site.get("target_csv"):
        return table_target(site["target_csv"])
    return asce7_target(site["S_MS"], site["S_M1"], site["T_L"])


def options(cfg: dict) -> dict:
    """The options of ``study.run`` from the config sections."""
    c = cfg["code_check"]
    return {
        "prototype": dict(c["prototype"]),
        "lambda": dict(c["lambda"]),
        "suite": dict(c["suite"]),
        "torsion": dict(c["torsion"]),
        "analysis": dict(c["analysis"]),
        "bearing": dict(c["bearing"]),
        "vertical_limit_ratio": float(cfg["spectra"]["vertical_limit_ratio"]),
    }


def design_example_bearing(cfg: dict, cube) -> tuple[BearingModel, float, dict]:
    """(bearing, mu_n, optimum cell) of the study's design example on the spectra cube."""
    from ..design.preliminary import preliminary_design
    from ..spectra.config import bearing_law
    from ..spectra.stats import class_spectra

    ex = cfg["design"]["example"]
    cs = class_spectra(cube, cfg["design"]["model"], record_set=cfg["spectra"]["record_set"])
    res = preliminary_design(cs, ex["class"], float(ex["d_max_mm"]), float(ex["Ts_s"]), float(ex["aspect"]))
    opt = res["optimum"]
    if opt is None or "mu0" not in opt:
        raise CodeInputError(f"design example {ex['class']}: no optimum bearing to check ({res.get('reason')})")
    law, heat_partition = bearing_law(cfg["model"])
    bearing = BearingModel(
        phi_mm=float(cfg["spectra"]["phi_mm"]),
        Rs_mm=float(opt["Rs_mm"]),
        mu0=float(opt["mu0"]),
        pressure_mpa=float(cfg["model"]["pressure_mpa"]),
        T0_c=float(cfg["code_check"]["prototype"]["ambient_c"]),
        law=law,
        heat_partition=heat_partition,
    )
    return bearing, float(opt["mu_n"]), opt


def check_design_example(cfg: dict, cube, catalogue_paths, log=LOG) -> dict:
    """The code check of the design example (rule check_design_code): the result dict of ``study.run``."""
    from ..ground_motions.catalogue import open_catalogue
    from . import constants as C
    from .suite import candidates

    try:
        overrides = C.check_overrides(cfg["code_check"]["constants"])
    except ValueError as exc:
        raise CodeInputError(f"code_check.constants: {exc}") from None
    with C.overridden(overrides):
        target = target_of(cfg["code_check"]["site"])  # refused before any work when the site is not a site
        bearing, mu_n, opt = design_example_bearing(cfg, cube)
        log.info(
            "design example: Tb %g s, mu_n %g, mu0 %.4g, Rs %.0f mm", opt["Tb_s"], mu_n, bearing.mu0, bearing.Rs_mm
        )
        cands = candidates([open_catalogue(p) for p in catalogue_paths])
        res = check_bearing(bearing, mu_n, target, cands, options(cfg), cfg["code_check"]["lab_check"], log)
        res["design_example"] = {k: opt[k] for k in ("Tb_s", "mu_n", "mu0", "Rs_mm", "d_1d_mm")}
    return res


def check_bearing(bearing: BearingModel, mu_n: float, target, cands, opts: dict, lab_check: bool, log=LOG) -> dict:
    """The code check of one bearing (``study.run``), with lambda_test from emulated measured tests when
    ``lab_check`` and the code constants it ran with (the table's or the overridden ones)."""
    from . import constants as C
    from .lab_check import compare
    from .study import run

    res = run(bearing, mu_n, target, cands, opts, log)
    if lab_check:
        p = res["prototype"]
        res["lab_check"] = compare(p, bearing, p["tests"], p["ambient_c"])
    res["constants_used"] = {k: C.row(k) for k in C.table()}
    return res


def summary_rows(res: dict) -> list[dict]:
    """reports/tables/code_check.csv: the headline numbers of the check, one row each, with their units."""
    p, b, r = res["prototype"], res["bounds"], res["response"]["cases"]
    rows = [
        ("mu_nominal", p["mu_nominal"], "1"),
        ("lambda_test_max", p["lambda_test_max"], "1"),
        ("lambda_test_min", p["lambda_test_min"], "1"),
        ("lambda_max", b["lambda_max"], "1"),
        ("lambda_min", b["lambda_min"], "1"),
        ("mu_upper", b["mu_upper"], "1"),
        ("mu_lower", b["mu_lower"], "1"),
    ]
    for case in ("upper", "lower", "explicit"):
        c = r[case]
        rows += [
            (f"D_M_{case}_mm", c["D_M_mm"], "mm"),
            (f"D_TM_{case}_mm", c["D_TM_mm"], "mm"),
            (f"force_max_W_{case}", c["force_max_W"], "1"),
            (f"residual_{case}_mm", c["residual_mm"], "mm"),
        ]
    return [{"quantity": q, "value": v, "unit": u} for q, v, u in rows]


def write_outputs(res: dict, output, rule: str, cfg: dict, inputs) -> None:
    """The report, its figures and the table of headline numbers (rule check_design_code's outputs)."""
    from pathlib import Path

    import matplotlib.pyplot as plt
    import pandas as pd

    from ..audit.provenance import save_figure, write_table, write_text
    from .report import figures, markdown

    figs = figures(res)
    names = {}
    for key, path in zip(("suite", "loops", "cycles"), output.figures, strict=True):
        save_figure(figs[key], path, rule, cfg, inputs)
        plt.close(figs[key])
        names[key] = Path(path).name
    write_table(pd.DataFrame(summary_rows(res)), output.table, rule, cfg, inputs, title="Code check: headline numbers")
    write_text(markdown(res, names), output.md, rule, cfg, inputs)
