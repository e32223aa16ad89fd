"""`dcfpb calibrate`: nominal mu_n <-> reference mu0 on the T05 protocol (section 2.4.4, eq 4-1).

mu_n = mean model mu at the zero-displacement points e (t = 5T/2) and f
(t = 3T) of the third cycle of T05 (60 MPa, +-200 mm, 400 mm/s, T = 3.14 s).
With --json stdout is exactly {"mu0": ..., "mu_n": ...}; errors exit 2.
"""

from __future__ import annotations

import numpy as np

from ..thesis import SPECIMEN
from . import (
    LAW_HELP,
    UserError,
    emit_json,
    implausible_inputs,
    overflow_error,
    read_law_arg,
    require_bound,
    require_finite_result,
    require_positive,
    require_temperature,
)


def register(sub) -> None:
    p = sub.add_parser(
        "calibrate",
        help="mu_n <-> mu0 on the T05 protocol (section 2.4.4)",
        description="Given mu_n, the mu0 whose model mu averages mu_n at points e (t = 5T/2) and f (t = 3T) "
        "of the T05 dependency test (60 MPa, +-200 mm, 400 mm/s, 4 cycles, T = 3.14 s); given mu0, that mu_n.",
    )
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--mu-n", type=float, metavar="X", help="nominal friction coefficient mu_n -> mu0")
    g.add_argument("--mu0", type=float, metavar="X", help="reference friction coefficient mu0 -> mu_n")
    p.add_argument("--phi", type=float, required=True, metavar="MM", help="slider diameter, mm (e.g. 100-600)")
    p.add_argument(
        "--model",
        choices=("simplified", "precise"),
        default="simplified",
        help="heat model of the calibration run (simplified)",
    )
    p.add_argument("--T0", type=float, default=20.0, metavar="C", help="initial plate temperature, degC (20)")
    p.add_argument(
        "--Rs",
        type=float,
        default=SPECIMEN.Rs_mm,
        metavar="MM",
        help=f"plate radius, mm ({SPECIMEN.Rs_mm:g}; does not change mu in a displacement-controlled run)",
    )
    p.add_argument("--law", default="thesis", metavar="NAME|FILE", help=LAW_HELP)
    p.add_argument(
        "--allow-implausible",
        action="store_true",
        help="run even if --mu-n, --mu0, --phi, --Rs or --T0 lie outside their plausible range (dcfpb.bearing.bounds; "
        "refused by default as a likely unit error)",
    )
    p.add_argument("--json", action="store_true", help='print {"mu0": ..., "mu_n": ...} only')
    p.set_defaults(func=run)


def run(args) -> int:
    for flag, value in (("--mu-n", args.mu_n), ("--mu0", args.mu0), ("--phi", args.phi), ("--Rs", args.Rs)):
        require_positive(flag, value)
    require_temperature("--T0", args.T0)
    for flag, quantity, value in (
        ("--mu-n", "mu_n", args.mu_n),
        ("--mu0", "mu0", args.mu0),
        ("--phi", "phi_mm", args.phi),
        ("--Rs", "Rs_mm", args.Rs),
        ("--T0", "T0_c", args.T0),
    ):
        require_bound(flag, quantity, value, args.allow_implausible)
    law, law_file = read_law_arg("--law", args.law, args.model)
    from ..audit.config_schema import defaults_of
    from ..bearing.law_file import heat_partition_override

    # the pipeline's model.heat_partition unless the law file fixes its own
    hp = {**defaults_of("model"), **heat_partition_override(law_file)}["heat_partition"]
    from ..validation.calibrate import calibrate

    culprits = implausible_inputs(
        (
            ("--mu-n", "mu_n", args.mu_n),
            ("--mu0", "mu0", args.mu0),
            ("--phi", "phi_mm", args.phi),
            ("--Rs", "Rs_mm", args.Rs),
            ("--T0", "T0_c", args.T0),
        )
    )
    try:
        with np.errstate(over="ignore", invalid="ignore"):  # a result that is not finite is refused below
            res = calibrate(
                args.phi,
                mu_n=args.mu_n,
                mu0=args.mu0,
                model=args.model,
                T0_c=args.T0,
                Rs_mm=args.Rs,
                law=law,
                heat_partition=hp,
            )
    except ArithmeticError as exc:  # OverflowError (e.g. the contact area of --phi 1e300), ZeroDivisionError
        raise overflow_error(exc, culprits) from None
    except ValueError as exc:
        raise UserError(str(exc)) from None
    # no NaN or infinity printed, as text or as JSON
    require_finite_result({k: res[k] for k in ("mu0", "mu_n", "mu_e", "mu_f")}, culprits)
    if args.json:
        emit_json({"mu0": res["mu0"], "mu_n": res["mu_n"]})
    else:
        print(
            f"phi {args.phi:g} mm, {args.model} model, T0 {args.T0:g} degC: mu0 = {res['mu0']:.6f}, "
            f"mu_n = {res['mu_n']:.6f} (mu(e) = {res['mu_e']:.6f} at t = 5T/2, mu(f) = {res['mu_f']:.6f} at t = 3T)"
        )
    return 0
