"""`dcfpb design`: preliminary design of a DCFP system from the response spectra (section 4.7.1).

stdout is exactly one JSON object (or a short text summary with --text); logs go to stderr.
Exit code 0: an optimum was found; 1: no grid cell satisfies the limits; 2: bad input.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from ..audit.provenance.attributes import required_attr
from ..bearing.mu0_source import mu0_source_of
from . import UserError

DEFAULT_SPECTRA = "results/spectra/spectra.nc"


def register(sub) -> None:
    p = sub.add_parser(
        "design",
        help="preliminary design from the spectra: admissible Tb range and optimum (Tb, mu_n)",
        description="Section 4.7.1: Tb >= max(2.5 Ts, uplift limit of Fig 4-26), Tb upper limit from the class "
        "spectra (mu_n < d_1D/2Rs < the spectra's vertical_ratio, d_1D <= d-max), optimum mu_n by the "
        "utopia-distance rule, 2D ratios. "
        "Prints one JSON object.",
    )
    p.add_argument(
        "--class", dest="cls", required=True, metavar="CLASS", help="ground-motion class (NF65, NF70, NF75, SD, LD)"
    )
    p.add_argument("--d-max", type=float, required=True, metavar="MM", help="largest acceptable mean d_1D, mm")
    p.add_argument(
        "--Ts", type=float, required=True, metavar="S", help="primary elastic period of the superstructure, s"
    )
    p.add_argument("--aspect", type=float, required=True, metavar="H/B", help="aspect ratio H/B of the superstructure")
    p.add_argument(
        "--tb-min-uplift",
        type=float,
        metavar="S",
        help="minimum Tb against uplift read from Fig 4-26 (required for H/B > 2)",
    )
    p.add_argument("--spectra", default=DEFAULT_SPECTRA, metavar="NC", help=f"spectra cube (default {DEFAULT_SPECTRA})")
    p.add_argument("--model", default="simplified", choices=("simplified", "precise"), help="model of the spectra used")
    p.add_argument(
        "--record-set",
        default="classified",
        choices=("classified", "thesis_tables"),
        help="records of a class: every record our classifier puts in it (default), or the present records of "
        "its thesis table (Tables 4-2..4-6)",
    )
    p.add_argument(
        "--mu0-source",
        choices=("thesis", "calibrated"),
        help="refuse a cube whose mu0 per mu_n came from another source (the output always names the "
        "cube's mu0_source and each cell's mu0)",
    )
    p.add_argument(
        "--law",
        metavar="NAME|FILE",
        help="refuse a cube run with another friction law (a law name, or a law file compared by its "
        "SHA-256 with the one recorded in the cube)",
    )
    p.add_argument("--text", action="store_true", help="short text summary instead of JSON")
    p.set_defaults(func=run)


def _finite(name: str, v) -> None:
    if v is not None and not math.isfinite(v):
        raise UserError(f"{name}: expected a finite number, got {v}")


def load_class_spectra(path: str, model: str, record_set: str = "classified"):
    """Class-mean spectra of ``model`` from the cube at ``path`` (UserError if missing or malformed)."""
    import xarray as xr

    from ..spectra.stats import class_spectra

    p = Path(path)
    if not p.is_file():
        raise UserError(
            f"{path}: spectra cube not found (build it with 'snakemake results/spectra/spectra.nc' or pass --spectra)"
        )
    try:
        cube = xr.open_dataset(p, engine="netcdf4")
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc).splitlines()[0]
        raise UserError(
            f"{path}: cannot read as netCDF ({reason}); expected a spectra cube as written by "
            f"the pipeline ({DEFAULT_SPECTRA})"
        ) from None
    need = {"d_mm", "a_g", "d_txy_mm", "a_txy_g", "Rs_mm", "cls", "class_name"}
    missing = sorted(need - set(cube.variables))
    if missing:
        raise UserError(f"{path}: not a dcfpb spectra cube (missing {', '.join(missing)})")
    if model not in [str(m) for m in cube["model"].values]:
        raise UserError(
            f"{path}: model {model!r} not in the cube (models: {', '.join(map(str, cube['model'].values))})"
        )
    with cube:
        try:
            return class_spectra(cube.load(), model, record_set=record_set)
        except ValueError as exc:
            raise UserError(f"{path}: {exc}") from None


def check_cube_law(path: str, attrs: dict, spec: str, model: str | None = None) -> None:
    """UserError unless the cube at ``path`` was run with the law ``spec`` (name or law file)."""
    from . import read_law_arg

    law, law_file = read_law_arg("--law", spec, model)
    if "law" not in attrs:
        raise UserError(f"{path}: no attribute 'law' (expected the friction law the cube was run with)")
    cube_law, cube_sha = attrs["law"], attrs.get("law_sha256", "")  # a law file's digest; none for a named law
    if law_file is not None:
        if cube_sha != law_file.sha256:
            raise UserError(
                f"{path}: the spectra were run with law {cube_law!r}"
                f"{' (sha256 ' + cube_sha[:12] + ')' if cube_sha else ''}, not with {law_file.path} "
                f"(sha256 {law_file.sha256[:12]}); rebuild them with model.law: {law_file.path}"
            )
    elif cube_sha or cube_law != law:
        raise UserError(f"{path}: the spectra were run with law {cube_law!r}, not {law!r}")


def run(args) -> int:
    from ..design import design_summary, json_ready, preliminary_design

    for name in ("d_max", "Ts", "aspect", "tb_min_uplift"):
        _finite(f"--{name.replace('_', '-')}", getattr(args, name))
    cs = load_class_spectra(args.spectra, args.model, args.record_set)
    cube_source = mu0_source_of(cs)
    if args.mu0_source is not None and args.mu0_source != cube_source:
        raise UserError(
            f"{args.spectra}: the spectra were run with mu0_source {cube_source}, not {args.mu0_source} "
            f"(rebuild them with friction.mu0_source: {args.mu0_source} or pass another --spectra)"
        )
    if args.law is not None:
        check_cube_law(args.spectra, cs.attrs, args.law, args.model)
    try:
        res = preliminary_design(cs, args.cls, args.d_max, args.Ts, args.aspect, args.tb_min_uplift)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    res["spectra"] = str(args.spectra)
    res["record_set"] = args.record_set
    res["law"] = required_attr(cs, "law", "the friction law the cube was run with")
    if cs.attrs.get("law_sha256"):
        res["law_sha256"] = cs.attrs["law_sha256"]
    if args.text:
        print(design_summary(res))
    else:
        json.dump(json_ready(res), sys.stdout, indent=2, allow_nan=False)
        sys.stdout.write("\n")
    return 0 if res["optimum"] is not None else 1
