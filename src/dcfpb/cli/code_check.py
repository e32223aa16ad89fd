"""`dcfpb code-check`: a bearing's law turned into a code-format design check (ASCE 7-16/22 ch. 17, EN 15129,
EN 1998-2): lambda_test from the P-V-T model, bounds, a scaled record suite, bound analyses, the checks.

stdout: one JSON object (headline numbers and every check); with --out the Markdown report and its
figures.  Exit code 0 when the check ran (whatever it found), 2 on bad input: the options, the site and
the law before any work; a suite that cannot reach the target within the allowed scale factors after the
prototype tests (its period range needs the bounds, 0.5 s of work) and before the response histories;
nothing is written then.
"""

from __future__ import annotations

import math
from pathlib import Path

from . import LAW_HELP, UserError, emit_json, read_law_arg, require_bound, require_output

DEFAULT_NGA = "results/ground_motions/catalogue_nga_west2.nc"
FLAGS = {  # config key of the code_check section -> the option that sets it (for the refusals)
    "site.S_MS": "--S-MS",
    "site.S_M1": "--S-M1",
    "site.T_L": "--T-L",
    "suite.pairs": "--pairs",
    "suite.scale_factor_min": "--sf-min",
    "suite.scale_factor_max": "--sf-max",
    "lambda.ae_max": "--lambda-ae MAX",
    "lambda.ae_min": "--lambda-ae MIN",
    "lambda.spec_max": "--lambda-spec MAX",
    "lambda.spec_min": "--lambda-spec MIN",
    "bearing.capacity_mm": "--capacity",
    "bearing.pressure_allowable_mpa": "--pressure-allowable",
    "torsion.y_mm": "--y",
    "torsion.b_mm": "--plan B",
    "torsion.d_mm": "--plan D",
    "prototype.ambient_c": "--ambient",
}


def register(sub) -> None:
    p = sub.add_parser(
        "code-check",
        help="code-format design check: lambda factors from the P-V-T model, bound analyses on a scaled suite",
        description=__doc__.splitlines()[0],
    )
    g = p.add_argument_group("bearing")
    g.add_argument("--law", default="thesis", metavar="NAME|FILE", help=LAW_HELP)
    g.add_argument("--phi", type=float, default=100.0, metavar="MM", help="slider diameter, mm (100)")
    g.add_argument("--Tb", type=float, metavar="S", help="isolation period, s (eq 4-2 gives Rs); or --Rs")
    g.add_argument("--Rs", type=float, metavar="MM", help="radius of each concave plate, mm")
    g.add_argument("--mu0", type=float, metavar="X", help="mu0 of the law (default: the law file's fitted mu0)")
    g.add_argument("--mu-n", type=float, required=True, metavar="X", help="nominal mu_n the bearing is designed for")
    g.add_argument("--pressure", type=float, default=60.0, metavar="MPA", help="contact pressure, MPa (60)")
    g.add_argument("--capacity", type=float, metavar="MM", help="displacement capacity of the bearing, mm")
    g.add_argument("--pressure-allowable", type=float, metavar="MPA", help="allowable contact pressure, MPa")
    s = p.add_argument_group("site and records")
    s.add_argument("--S-MS", dest="S_MS", type=float, metavar="G", help="MCE_R short-period acceleration, g")
    s.add_argument("--S-M1", dest="S_M1", type=float, metavar="G", help="MCE_R 1-s acceleration, g")
    s.add_argument("--T-L", dest="T_L", type=float, default=8.0, metavar="S", help="long-period transition, s (8)")
    s.add_argument("--target", metavar="CSV", help="target spectrum CSV (period_s, sa_g) instead of S_MS/S_M1")
    s.add_argument(
        "--catalogue",
        action="append",
        metavar="NC",
        help=f"record catalogue (repeatable; default: the embedded FEMA P695 set and {DEFAULT_NGA} if present)",
    )
    s.add_argument("--pairs", type=int, default=11, metavar="N", help="record pairs of the suite (>= 7; 11)")
    s.add_argument("--sf-max", type=float, default=4.0, metavar="X", help="largest scale factor (4)")
    s.add_argument("--sf-min", type=float, default=0.25, metavar="X", help="smallest scale factor (0.25)")
    c = p.add_argument_group("code factors and geometry")
    c.add_argument("--lambda-ae", nargs=2, type=float, metavar=("MAX", "MIN"), help="lambda_ae,max and ,min")
    c.add_argument("--lambda-spec", nargs=2, type=float, metavar=("MAX", "MIN"), help="lambda_spec,max and ,min")
    c.add_argument("--ambient", type=float, default=20.0, metavar="C", help="test start temperature, degC (20)")
    c.add_argument("--plan", nargs=2, type=float, metavar=("B", "D"), help="plan dimensions b, d of Eq 17.5-3, mm")
    c.add_argument("--y", type=float, metavar="MM", help="bearing distance from the centre of rigidity, mm")
    c.add_argument("--no-lab-check", action="store_true", help="skip lambda_test from EMULATED measured tests")
    c.add_argument(
        "--constant",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a code constant in place of the table's (dcfpb/data/codes/code_constants.csv; repeatable; "
        "lists as a;b, the damping table as x:y;x:y)",
    )
    p.add_argument("--out", metavar="MD", help="write the Markdown report here (figures beside it)")
    p.add_argument("--allow-implausible", action="store_true", help="accept values outside the plausible ranges")
    p.set_defaults(func=run)


def _finite(flag: str, v) -> None:
    if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v)):
        raise UserError(f"{flag} {v!r}: expected a finite number")


def _config(args) -> dict:
    """The code_check config section (schema defaults filled) from the options."""
    from ..audit.config_schema import fill_defaults

    site = {"T_L": args.T_L, "target_csv": args.target}
    site.update({k: v for k, v in (("S_MS", args.S_MS), ("S_M1", args.S_M1)) if v is not None})
    c = {
        "site": site,
        "suite": {"pairs": args.pairs, "scale_factor_min": args.sf_min, "scale_factor_max": args.sf_max},
        "prototype": {"ambient_c": args.ambient},
        "bearing": {"capacity_mm": args.capacity, "pressure_allowable_mpa": args.pressure_allowable},
        "lab_check": not args.no_lab_check,
        "constants": _constants(args.constant),
        "lambda": {},
        "torsion": {},
    }
    if args.lambda_ae:
        c["lambda"].update(ae_max=args.lambda_ae[0], ae_min=args.lambda_ae[1])
    if args.lambda_spec:
        c["lambda"].update(spec_max=args.lambda_spec[0], spec_min=args.lambda_spec[1])
    if args.plan:
        c["torsion"].update(b_mm=args.plan[0], d_mm=args.plan[1])
    if args.y is not None:
        c["torsion"]["y_mm"] = args.y
    try:
        return fill_defaults("code_check", c)
    except ValueError as exc:
        msg = str(exc).replace("config code_check.", "")
        for key, flag in FLAGS.items():
            if msg.startswith(key + ":"):
                msg = flag + msg[len(key) :]
                break
        raise UserError(msg) from None


def _constants(items) -> dict:
    out = {}
    for item in items:
        key, sep, val = item.partition("=")
        if not sep or not key.strip() or not val.strip():
            raise UserError(f"--constant {item!r}: expected KEY=VALUE")
        if key.strip() in out:
            raise UserError(f"--constant {key.strip()} given twice; expected each constant once")
        out[key.strip()] = val.strip()
    return out


def run(args) -> int:

    # the options with a quantity of dcfpb.bearing.bounds are refused there when not finite; these have none
    for flag in ("capacity", "pressure_allowable", "S_MS", "S_M1"):
        _finite(f"--{flag.replace('_', '-')}", getattr(args, flag))
    allow = args.allow_implausible
    for flag, q, v in (
        ("--phi", "phi_mm", args.phi),
        ("--Tb", "Tb_s", args.Tb),
        ("--Rs", "Rs_mm", args.Rs),
        ("--mu0", "mu0", args.mu0),
        ("--mu-n", "mu_n", args.mu_n),
        ("--pressure", "pressure_mpa", args.pressure),
        ("--ambient", "T0_c", args.ambient),
    ):
        require_bound(flag, q, v, allow)
    if (args.Tb is None) == (args.Rs is None):
        raise UserError("give the isolation period --Tb or the plate radius --Rs (one of them)")
    if args.target is None and (args.S_MS is None or args.S_M1 is None):
        raise UserError("give the site's --S-MS and --S-M1 (g), or a target spectrum --target CSV")
    out = require_output("--out", args.out) if args.out else None
    law, lf = read_law_arg("--law", args.law)
    mu0 = args.mu0 if args.mu0 is not None else (lf.mu0 if lf is not None else None)
    if mu0 is None:
        raise UserError("--mu0 is needed: the law has no fitted mu0 (a law name, or a law file without mu0)")
    cfg = _config(args)
    from ..code_check import constants as C

    try:
        overrides = C.check_overrides(cfg["constants"])
    except ValueError as exc:
        raise UserError(f"--constant: {exc}") from None
    with C.overridden(overrides):
        return _run_checked(args, cfg, law, mu0, out)


def _run_checked(args, cfg, law, mu0, out) -> int:
    from ..bearing.model import BearingModel, radius_from_period
    from ..code_check.lambdas import CodeInputError
    from ..code_check.stage import check_bearing, options, target_of
    from ..code_check.suite import candidates

    try:
        target = target_of(cfg["site"])  # a site that is not a site is refused before the records are read
    except CodeInputError as exc:
        raise UserError(str(exc)) from None
    catalogues = _catalogues(args.catalogue)
    try:
        bearing = BearingModel(
            phi_mm=args.phi,
            Rs_mm=args.Rs if args.Rs is not None else radius_from_period(args.Tb),
            mu0=mu0,
            pressure_mpa=args.pressure,
            T0_c=args.ambient,
            law=law,
        )
        opts = options({"code_check": cfg, "spectra": _spectra()})
        res = check_bearing(bearing, args.mu_n, target, candidates(catalogues), opts, cfg["lab_check"])
    except CodeInputError as exc:
        raise UserError(str(exc)) from None
    if out is not None:
        _write(res, out, cfg)
    emit_json(_summary(res), indent=1)
    return 0


def _spectra() -> dict:
    from ..audit.config_schema import fill_defaults

    return fill_defaults("spectra", {})


def _catalogues(paths):
    """Catalogue datasets: the given files, or the embedded FEMA set and the NGA-West2 catalogue if built."""
    from ..ground_motions.catalogue import open_catalogue
    from ..ground_motions.errors import GroundMotionInputError
    from ..ground_motions.record import embedded_catalogue

    try:
        if paths:
            return [open_catalogue(p) for p in paths]
        out = [embedded_catalogue()]
        if Path(DEFAULT_NGA).is_file():
            out.append(open_catalogue(DEFAULT_NGA))
        return out
    except GroundMotionInputError as exc:
        raise UserError(str(exc)) from None


def _write(res, out: Path, cfg) -> None:
    import matplotlib.pyplot as plt

    from ..audit.provenance import save_figure, write_text
    from ..code_check.report import figures, markdown

    names = {}
    for key, fig in figures(res).items():
        path = out.with_name(f"{out.stem}_{key}.png")
        save_figure(fig, path, "dcfpb code-check", cfg, [])
        plt.close(fig)
        names[key] = path.name
    write_text(markdown(res, names), out, "dcfpb code-check", cfg, [])


def _summary(res) -> dict:
    from ..code_check.stage import summary_rows

    return {
        "numbers": {r["quantity"]: r["value"] for r in summary_rows(res)},
        "suite": [p["rsn"] for p in res["suite"]["pairs"]],
        "checks": [{k: c[k] for k in ("clause", "check", "value", "limit", "passed")} for c in res["checks"]],
    }
