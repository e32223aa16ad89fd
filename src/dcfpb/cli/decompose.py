"""`dcfpb decompose`: the four analyses of Fig 3-25 for one record (section 3.5.3).

Prints d1D_mm, dVxy_mm, dTxy_mm, d2D_mm, etaV, etaT, eta0C, bT, bv, bmu (a table, or one
JSON object on stdout with --json); logs go to stderr.
"""

from __future__ import annotations

import sys

import numpy as np

from ..thesis import SPECIMEN
from . import (
    LAW_HELP,
    UserError,
    add_analysis_step,
    emit_json,
    implausible_inputs,
    overflow_error,
    read_law_arg,
    require_analysis_steps,
    require_bound,
    require_finite_bearing,
    require_finite_result,
    require_plausible_pga,
    require_plausible_pgv,
    require_positive,
    require_representable_pga,
)

MAIN_KEYS = ("d1D_mm", "dVxy_mm", "dTxy_mm", "d2D_mm", "etaV", "etaT", "eta0C", "bT", "bv", "bmu")
EXTRA_KEYS = ("ratio_2D_1D", "bT_rise", "T1D_max_c", "T2D_max_c", "t_dmax1D_s", "t_dmax2D_s", "orbit_C")


def register(sub) -> None:
    p = sub.add_parser(
        "decompose",
        help="d_1D, d_Vxy, d_Txy, d_2D and eta/b factors of one record (eqs 3-17..3-22)",
        description="Runs C1 alone, C1+C2, C1 with the 2D speed in mu and C1 with the 2D temperature in mu "
        "(section 3.5.3) and prints d1D_mm, dVxy_mm, dTxy_mm, d2D_mm, etaV, etaT, eta0C, bT, bv, bmu. "
        "C1 is scaled to --pgv, C2 by the same factor.",
    )
    p.add_argument("--record", type=int, required=True, metavar="RSN", help="record sequence number")
    p.add_argument("--pgv", type=float, required=True, metavar="MM_S", help="target PGV of C1, mm/s (at most 5000)")
    p.add_argument("--catalogue", metavar="NC", help="catalogue netCDF (default: embedded FEMA P695 set)")
    p.add_argument(
        "--phi", type=float, default=SPECIMEN.phi_mm, metavar="MM", help=f"slider diameter, mm ({SPECIMEN.phi_mm:g})"
    )
    p.add_argument(
        "--Rs", type=float, default=SPECIMEN.Rs_mm, metavar="MM", help=f"plate radius, mm ({SPECIMEN.Rs_mm:g})"
    )
    f = p.add_mutually_exclusive_group()
    f.add_argument("--mu0", type=float, metavar="X", help=f"reference friction coefficient (default {SPECIMEN.mu0:g})")
    f.add_argument(
        "--mu-n", type=float, metavar="X", help="nominal friction coefficient (eq 4-1); mu0 from --mu0-source"
    )
    p.add_argument(
        "--mu0-source",
        choices=("thesis", "calibrated"),
        help="with --mu-n only: mu0 from the thesis's published points (Table 4-9 for phi 100, "
        "section 2.4.4 for phi 200-600; default) or from our T05 calibration (section 2.4.4)",
    )
    p.add_argument(
        "--model",
        choices=("simplified", "precise"),
        default="simplified",
        help="friction/heat model (simplified); 'constant' has no velocity/temperature dependency",
    )
    add_analysis_step(p)
    p.add_argument(
        "--peak-window", type=float, default=0.5, metavar="TB", help="section 3.6 peak window, fraction of Tb (0.5)"
    )
    p.add_argument(
        "--allow-implausible",
        action="store_true",
        help="run even if --pgv is outside 10-5000 mm/s, the scaled record has a PGA above 5 g or --phi, --Rs, "
        "--mu0, --mu-n lie outside their plausible ranges (refused by default as a likely unit error)",
    )
    p.add_argument(
        "--law",
        default="thesis",
        metavar="NAME|FILE",
        help=LAW_HELP + "; with a law file and neither --mu0 nor --mu-n its fitted mu0 is used",
    )
    p.add_argument("--json", action="store_true", help="one JSON object on stdout instead of a table")
    p.set_defaults(func=run)


def _check_options(args) -> None:
    """Every option positive, plausible and a bearing that can be built, before any work."""
    for name, value in (
        ("--pgv", args.pgv),
        ("--phi", args.phi),
        ("--Rs", args.Rs),
        ("--dt", args.dt),
        ("--peak-window", args.peak_window),
    ):
        require_positive(name, value)
    require_positive("--mu0", args.mu0)
    require_positive("--mu-n", args.mu_n)
    if args.mu0_source is not None and args.mu_n is None:
        raise UserError("--mu0-source applies to --mu-n only (with --mu0 the reference mu0 is given)")
    require_plausible_pgv("--pgv", args.pgv, args.allow_implausible)
    for flag, quantity, value in (
        ("--pgv", "pgv_mm_s", args.pgv),
        ("--phi", "phi_mm", args.phi),
        ("--Rs", "Rs_mm", args.Rs),
        ("--mu0", "mu0", args.mu0),
        ("--mu-n", "mu_n", args.mu_n),
    ):
        require_bound(flag, quantity, value, args.allow_implausible)
    from ..bearing.bounds import BoundError, check_geometry

    try:
        check_geometry(args.phi, args.Rs, ("--phi", "--Rs"))
    except BoundError as exc:
        raise UserError(str(exc)) from None


def _bearing(args):
    """(BearingModel, how its mu0 was found): --mu0, the law file's mu0, or mu0 from --mu-n (eq 4-1)."""
    from ..bearing.law_file import heat_partition_override
    from ..bearing.model import BearingModel

    law, law_file = read_law_arg("--law", args.law, args.model)
    extra = heat_partition_override(law_file)
    from_file = args.mu0 is None and law_file is not None and law_file.mu0 is not None
    mu0 = args.mu0 if args.mu0 is not None else (law_file.mu0 if from_file else SPECIMEN.mu0)
    model = BearingModel(phi_mm=args.phi, Rs_mm=args.Rs, mu0=mu0, model=args.model, law=law, **extra)
    mu0_info = {"mu0_source": "given" if args.mu0 is not None else ("law file" if from_file else "default")}
    if law_file is not None:
        mu0_info.update(law=law.name, law_file=law_file.path, law_sha256=law_file.sha256)
    if args.mu_n is not None:
        from ..bearing.mu0_source import mu0_for_mu_n

        source = args.mu0_source or "thesis"
        try:
            r = mu0_for_mu_n(args.mu_n, args.phi, source, model=model)
        except ValueError as exc:
            raise UserError(f"--mu-n {args.mu_n:g} (--mu0-source {source}): {exc}") from None
        model = model.replace(mu0=r.mu0)
        mu0_info = {"mu0_source": source, "mu_n": args.mu_n, "mu0_extrapolated": r.extrapolated, "mu0_basis": r.basis}
    return model, mu0_info


def _print_result(rec, args, factor: float, model, out: dict) -> None:
    print(
        f"RSN {rec.rsn} {rec.metadata.get('event', '')} / {rec.metadata.get('station', '')}, "
        f"C1 PGV {args.pgv:g} mm/s (x{factor:.4g}), {model.model}, mu0 {model.mu0:g}, Rs {model.Rs_mm:g} mm, "
        f"phi {model.phi_mm:g} mm"
    )
    for k in MAIN_KEYS + EXTRA_KEYS:
        print(f"  {k:<12} {out[k]:10.4f}")


def run(args) -> int:
    _check_options(args)
    from ..decomposition.runs import decompose
    from ..ground_motions import load_record, scale_to_pgv

    try:
        rec = load_record(args.record, args.catalogue)
    except (ValueError, KeyError, FileNotFoundError, OSError) as exc:
        raise UserError(f"--record {args.record}: {exc}") from None
    try:
        model, mu0_info = _bearing(args)
    except ArithmeticError as exc:  # OverflowError: e.g. the contact area of --phi 1e300
        raise overflow_error(exc, _implausible(args)) from None
    require_finite_bearing(model, _implausible(args))
    factor, c1, c2 = scale_to_pgv(rec, args.pgv)
    require_analysis_steps("--dt", args.dt, len(c1), rec.dt_s, f"--record {rec.rsn}")
    pga_g = max(float(np.max(np.abs(c))) for c in (c1, c2))
    scaled = f"--record {rec.rsn} scaled to --pgv {args.pgv:g} mm/s"
    require_plausible_pga(scaled, pga_g, args.allow_implausible)
    require_representable_pga(f"{scaled} (x{factor:.4g})", pga_g)
    print(
        f"dcfpb decompose: RSN {rec.rsn} scaled x{factor:.4g} (C1 PGV {args.pgv:g} mm/s), four runs ...",
        file=sys.stderr,
    )
    try:
        with np.errstate(over="ignore", invalid="ignore"):  # a result that is not finite is refused below
            res = decompose(c1, c2, rec.dt_s, model, args.dt, args.peak_window)
    except ArithmeticError as exc:
        raise overflow_error(exc, _implausible(args)) from None
    out = {
        "record": rec.rsn,
        "pgv_mm_s": args.pgv,
        "scale_factor": factor,
        **{k: res.values[k] for k in MAIN_KEYS},
        **{k: res.values[k] for k in EXTRA_KEYS},
        "model": model.model,
        "mu0": model.mu0,
        **mu0_info,
        "Rs_mm": model.Rs_mm,
        "Tb_s": model.Tb_s,
        "phi_mm": model.phi_mm,
        "dt_s": args.dt,
    }
    # no NaN or infinity printed, as a table or as JSON: refused naming the inputs that led there
    require_finite_result(out, _implausible(args))
    if args.json:
        emit_json(out)
        return 0
    _print_result(rec, args, factor, model, out)
    return 0


def _implausible(args) -> list[str]:
    """The options outside their plausible range (let through by --allow-implausible)."""
    return implausible_inputs(
        (
            ("--pgv", "pgv_mm_s", args.pgv),
            ("--phi", "phi_mm", args.phi),
            ("--Rs", "Rs_mm", args.Rs),
            ("--mu0", "mu0", args.mu0),
            ("--mu-n", "mu_n", args.mu_n),
        )
    )
