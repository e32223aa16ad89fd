"""`dcfpb fit`: a bearing's friction law (eq 2-7) from its own tests, written as a law file.

stdout: a short summary, or with --json exactly one JSON object {"mu0", "law", "heldout_nrmse",
"uncertainty", "warnings", ...}; logs on stderr.  The law file (--out) is accepted wherever a law
is: model.law in the config, --law FILE on simulate, calibrate, decompose and design.
"""

from __future__ import annotations

import json
import logging
import math
import sys

from ..thesis import SPECIMEN
from . import (
    UserError,
    measured_test_files,
    measured_test_inputs,
    require_bound,
    require_distinct,
    require_output,
    require_positive,
)


def register(sub) -> None:
    p = sub.add_parser(
        "fit",
        help="identify a bearing's friction law from its tests (mu0, pressure/velocity/temperature factors)",
        description="Fits mu0 and the shape coefficients of the pressure, velocity and temperature factors "
        "(eq 2-7) of a base law to displacement-controlled tests (the measured-test format of dcfpb diagnose), "
        "with the library's simplified model; reports the leave-one-test-out error, jackknife standard errors "
        "and the parameters the tests cannot separate, and writes a law file.",
    )
    p.add_argument("tests", nargs="+", metavar="TESTS", help="test files (.nc, .csv + .json) or directories of them")
    p.add_argument("--out", required=True, metavar="LAW.yaml", help="law file to write (missing folders are created)")
    p.add_argument(
        "--law",
        default="thesis",
        choices=("thesis", "kumar2015"),
        help="base law whose forms are fitted (thesis: eqs 2-4..2-6)",
    )
    p.add_argument(
        "--free",
        metavar="NAME,...",
        help="parameters to fit, e.g. mu0,velocity.c0,velocity.c1,temperature.c1,heat_partition "
        "(default: mu0 and each factor's shape coefficients; the pressure factor only when the "
        "tests span >= 1.3x in pressure)",
    )
    p.add_argument(
        "--mu0-start", type=float, default=SPECIMEN.mu0, metavar="X", help=f"starting mu0 ({SPECIMEN.mu0:g})"
    )
    p.add_argument("--phi", type=float, metavar="MM", help="slider diameter, mm, if the files lack slider_diameter_mm")
    p.add_argument("--Rs", type=float, metavar="MM", help="plate radius, mm, if the files lack Rs_mm")
    p.add_argument("--name", metavar="NAME", help="name of the law (default: the --out file name)")
    p.add_argument(
        "--allow-implausible",
        action="store_true",
        help="run even if --phi or --Rs lie outside their plausible range (dcfpb.bearing.bounds; refused by "
        "default as a likely unit error)",
    )
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from pathlib import Path

    from ..audit.code_hash import code_version
    from ..bearing.law_file import LawFileError, file_sha256, write_law_file
    from ..identify.law_fit import FitInputError, fit_law
    from ..testing_format.measured import MeasuredTestError, load_tests

    logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="dcfpb fit: %(message)s")
    log = logging.getLogger("dcfpb.fit")
    out = require_output("--out", args.out)
    require_distinct([("--out", args.out)], measured_test_inputs("TESTS", args.tests))
    for flag, value in (("--mu0-start", args.mu0_start), ("--phi", args.phi), ("--Rs", args.Rs)):
        require_positive(flag, value)
    require_bound("--phi", "phi_mm", args.phi, args.allow_implausible)
    require_bound("--Rs", "Rs_mm", args.Rs, args.allow_implausible)
    if not args.mu0_start < 1:
        raise UserError(f"--mu0-start must be a friction coefficient below 1, got {args.mu0_start}")
    free = [n.strip() for n in args.free.split(",") if n.strip()] if args.free else None
    try:
        tests = load_tests(args.tests)
    except MeasuredTestError as exc:
        raise UserError(str(exc)) from None
    log.info("%d tests%s, base law %s", len(tests), " (EMULATED)" if any(t.emulated for t in tests) else "", args.law)
    name = args.name or Path(args.out).stem
    try:
        res = fit_law(
            tests, args.law, free=free, mu0_start=args.mu0_start, phi_mm=args.phi, Rs_mm=args.Rs, name=name, log=log
        )
    except FitInputError as exc:
        raise UserError(str(exc)) from None
    sources = measured_test_files(tests)  # each test and the sidecar its reader took
    fit_block = {
        "base_law": args.law,
        "free": res.free,
        "heldout_nrmse": res.heldout_nrmse,
        "heldout_nrmse_base_law": res.heldout_nrmse_base,
        "fit_nrmse": res.fit_nrmse,
        "uncertainty": {
            k: {"value": v["value"], "se": v["se"], "se_local": v["se_local"]} for k, v in res.uncertainty.items()
        },
        "warnings": res.warnings,
        "emulated": any(t.emulated for t in tests),
        "tests": [{"file": p, "sha256": file_sha256(p)} for p in sources if p and Path(p).is_file()],
        "code_version": code_version("dcfpb.identify.law_fit"),
    }
    header = (
        f"dcfpb law file: {name}, fitted by `dcfpb fit` to {len(tests)} tests "
        f"({'EMULATED' if fit_block['emulated'] else 'measured'}); held-out NRMSE {res.heldout_nrmse:.4f} "
        f"(base law with mu0 alone: {res.heldout_nrmse_base:.4f}).\n"
        "mu = mu0 gamma(sigma MPa) alpha(v mm/s) beta(T degC), eq 2-7; forms in dcfpb.bearing.friction."
    )
    try:
        write_law_file(
            out,
            res.law,
            mu0=res.mu0,
            heat_partition=res.heat_partition,
            fit=fit_block,
            header=header,
            model="simplified",
        )
    except LawFileError as exc:
        raise UserError(
            f"--out {args.out}: the fitted law is not physical ({exc}); fix parameters with --free"
        ) from None
    summary = res.summary()
    summary["out"] = str(out)
    if args.json:
        print(json.dumps(summary, indent=1, allow_nan=False, default=lambda v: None if not math.isfinite(v) else v))
        return 0
    print(("EMULATED data - " if fit_block["emulated"] else "") + f"law {name} ({args.law} forms), {len(tests)} tests")
    for p, u in res.uncertainty.items():
        local = f"; local SE {u['se_local']:.2g}" if u["se_local"] > u["se"] else ""
        print(f"  {p:16s} {u['value']:12.6g}  +- {u['se']:.2g} (jackknife SE{local})")
    print(f"held-out NRMSE {res.heldout_nrmse:.4f} (base law, mu0 alone fitted: {res.heldout_nrmse_base:.4f})")
    for w in res.warnings:
        print(f"warning: {w}")
    print(f"law file: {out}")
    return 0
