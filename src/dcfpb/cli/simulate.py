"""`dcfpb simulate`: one response analysis of a rigid mass on a DCFP bearing.

stdout is exactly one JSON object; logs go to stderr.
"""

from __future__ import annotations

import os
import sys
import time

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
    require_distinct,
    require_finite_bearing,
    require_finite_histories,
    require_finite_result,
    require_output,
    require_plausible_pga,
    require_plausible_pgv,
    require_plausible_step,
    require_positive,
    require_representable_pga,
    require_temperature,
)


def register(sub) -> None:
    p = sub.add_parser(
        "simulate",
        help="one SDOF response analysis (prints one JSON object)",
        description="Rigid mass on one DCFP bearing under ground acceleration (eqs 2-22, 3-11..3-16). "
        "stdout: one JSON object with d_max_mm, a_max_g, T_max_C, n_steps, runtime_s; logs on stderr. "
        "Bad input is refused before the run with one line on stderr and exit code 2.",
    )
    src = p.add_argument_group("ground motion (one of --accel-x or --record)")
    src.add_argument("--accel-x", metavar="FILE", help="x (C1) acceleration, one value per line, in g")
    src.add_argument(
        "--accel-y",
        metavar="FILE",
        help="y (C2) acceleration, one value per line, in g (2D run; as many values as --accel-x)",
    )
    src.add_argument("--dt-input", type=float, metavar="S", help="time step of the --accel files, s")
    src.add_argument("--record", type=int, metavar="RSN", help="embedded/ingested PEER record by RSN")
    src.add_argument(
        "--component",
        choices=("C1", "C2", "both"),
        help="with --record only: C1 (larger PGV), C2, or both (2D); default C1",
    )
    src.add_argument(
        "--pgv",
        type=float,
        metavar="MM_S",
        help="with --record only: scale so C1 reaches this PGV (mm/s, at most 5000)",
    )
    src.add_argument("--catalogue", metavar="NC", help="with --record only: catalogue netCDF (default: embedded set)")
    src.add_argument(
        "--allow-implausible",
        action="store_true",
        help="run even if the ground motion has a PGA above 5 g, --pgv is above 5000 mm/s or "
        "--dt-input is coarser than 0.05 s (refused by default as a likely unit error)",
    )
    b = p.add_argument_group("bearing")
    b.add_argument(
        "--phi", type=float, default=SPECIMEN.phi_mm, metavar="MM", help=f"slider diameter, mm ({SPECIMEN.phi_mm:g})"
    )
    r = b.add_mutually_exclusive_group()
    r.add_argument("--Rs", type=float, metavar="MM", help=f"plate radius, mm (default {SPECIMEN.Rs_mm:g})")
    r.add_argument("--Tb", type=float, metavar="S", help="isolation period, s (Rs by eq 4-2)")
    f = b.add_mutually_exclusive_group()
    f.add_argument("--mu0", type=float, metavar="X", help=f"reference friction coefficient (default {SPECIMEN.mu0:g})")
    f.add_argument(
        "--mu-n", type=float, metavar="X", help="nominal friction coefficient (eq 4-1); mu0 from --mu0-source"
    )
    b.add_argument(
        "--mu0-source",
        choices=("thesis", "calibrated"),
        help="with --mu-n only: mu0 from the thesis's published points (Table 4-9 for phi 100, "
        "section 2.4.4 for phi 200-600; default) or from our T05 calibration (section 2.4.4)",
    )
    b.add_argument(
        "--model",
        choices=("simplified", "precise", "constant"),
        default="simplified",
        help="friction/heat model (simplified)",
    )
    b.add_argument(
        "--law",
        default="thesis",
        metavar="NAME|FILE",
        help=LAW_HELP + "; with a law file and neither --mu0 nor --mu-n its fitted mu0 is used",
    )
    b.add_argument("--no-temperature", action="store_true", help="ignore temperature dependency (eq 2-24)")
    b.add_argument("--no-velocity", action="store_true", help="ignore velocity dependency (eq 2-23)")
    b.add_argument("--no-pressure", action="store_true", help="ignore pressure dependency")
    b.add_argument("--no-coupling", action="store_true", help="2D: independent axes (Fig 3-10b)")
    b.add_argument("--pressure", type=float, default=60.0, metavar="MPA", help="contact pressure, MPa (60)")
    b.add_argument("--T0", type=float, default=20.0, metavar="C", help="initial plate temperature, degC (20)")
    b.add_argument("--grid-spacing", type=float, metavar="MM", help="precise model monitor spacing, mm")
    add_analysis_step(p)
    p.add_argument(
        "--out", metavar="FILE.nc", help="also write the time histories to netCDF (missing parent folders are created)"
    )
    p.set_defaults(func=run)


def _read_series(flag: str, path: str) -> np.ndarray:
    """Acceleration values (g) of a file with one number per line (blank lines and '#' comments skipped)."""
    if os.path.isdir(path):
        raise UserError(f"{flag} {path}: is a directory; expected a file with one acceleration in g per line")
    if not os.path.isfile(path):
        raise UserError(f"{flag} {path}: file not found")
    values = []
    try:
        with open(path, encoding="utf-8") as fh:
            for line_no, line in enumerate(fh, 1):
                text = line.split("#", 1)[0].strip()
                if not text:
                    continue
                fields = text.replace(",", " ").split()
                if len(fields) != 1:
                    raise UserError(
                        f"{flag} {path}: line {line_no} has {len(fields)} values; expected one "
                        "acceleration in g per line (a single column)"
                    )
                try:
                    value = float(fields[0])
                except ValueError:
                    raise UserError(
                        f"{flag} {path}: line {line_no}: {fields[0]!r} is not a number; expected one "
                        "acceleration in g per line"
                    ) from None
                if not np.isfinite(value):
                    raise UserError(f"{flag} {path}: value on line {line_no} is not finite ({value})")
                values.append(value)
    except UnicodeDecodeError:
        raise UserError(f"{flag} {path}: not a text file; expected one acceleration in g per line") from None
    if len(values) < 2:
        raise UserError(f"{flag} {path}: found {len(values)} value(s); expected at least 2, one per line")
    return np.asarray(values, dtype=np.float64)


def _ground_motion(args):
    """(ax, ay or None, dt_input_s, source) of the run; every option checked before anything is computed."""
    if args.record is not None:
        if args.accel_x or args.accel_y:
            raise UserError("--record cannot be combined with --accel-x/--accel-y")
        if args.dt_input is not None:
            raise UserError("--dt-input applies to --accel-x files only; a --record carries its own time step")
        require_positive("--pgv", args.pgv)
        require_plausible_pgv("--pgv", args.pgv, args.allow_implausible)
        require_bound("--pgv", "pgv_mm_s", args.pgv, args.allow_implausible)
        from ..ground_motions import load_record, scale_to_pgv

        try:
            rec = load_record(args.record, args.catalogue)
        except (ValueError, KeyError, FileNotFoundError) as exc:
            raise UserError(f"--record {args.record}: {exc}") from None
        c1, c2 = np.asarray(rec.acc_c1_g), np.asarray(rec.acc_c2_g)
        source = f"--record {rec.rsn}"
        if args.pgv is not None:
            _, c1, c2 = scale_to_pgv(rec, args.pgv)
        component = args.component or "C1"
        if component == "C1":
            return c1, None, rec.dt_s, source
        if component == "C2":
            return c2, None, rec.dt_s, source
        return c1, c2, rec.dt_s, source
    given = [
        flag
        for flag, value in (("--pgv", args.pgv), ("--component", args.component), ("--catalogue", args.catalogue))
        if value is not None
    ]
    if given:
        raise UserError(
            f"{', '.join(given)} appl{'ies' if len(given) == 1 else 'y'} to --record only, not to --accel-x files"
        )
    if not args.accel_x:
        raise UserError("give --accel-x FILE (with --dt-input) or --record RSN")
    if args.dt_input is None:
        raise UserError("--dt-input S is required with --accel-x")
    require_positive("--dt-input", args.dt_input)
    require_plausible_step("--dt-input", args.dt_input, args.allow_implausible)
    ax = _read_series("--accel-x", args.accel_x)
    ay = _read_series("--accel-y", args.accel_y) if args.accel_y else None
    if ay is not None and ay.size != ax.size:
        raise UserError(
            f"--accel-y {args.accel_y}: {ay.size} values, but --accel-x {args.accel_x} has {ax.size}; "
            "expected the same number of values (both components sampled at --dt-input)"
        )
    return ax, ay, args.dt_input, f"--accel-x {args.accel_x}"


def _bounded(args) -> tuple:
    """(option, quantity of ``dcfpb.bearing.bounds``, value) of the bounded options of the bearing."""
    return (
        ("--phi", "phi_mm", args.phi),
        ("--Rs", "Rs_mm", args.Rs),
        ("--Tb", "Tb_s", args.Tb),
        ("--pressure", "pressure_mpa", args.pressure),
        ("--T0", "T0_c", args.T0),
        ("--grid-spacing", "grid_spacing_mm", args.grid_spacing),
        ("--mu0", "mu0", args.mu0),
        ("--mu-n", "mu_n", args.mu_n),
    )


def build_model(args):
    """(BearingModel, JSON fields saying where mu0 came from: --mu0, the default 0.075, or --mu-n via
    ``dcfpb.bearing.mu0_source.mu0_for_mu_n`` with --mu0-source, and whether the thesis value was extrapolated)."""
    from ..bearing.bounds import BoundError, check_geometry, check_monitor_points
    from ..bearing.model import BearingModel, radius_from_period

    require_positive("--phi", args.phi)
    require_positive("--Rs", args.Rs)
    require_positive("--Tb", args.Tb)
    require_positive("--pressure", args.pressure)
    require_positive("--grid-spacing", args.grid_spacing)
    require_positive("--mu0", args.mu0)
    require_positive("--mu-n", args.mu_n)
    require_temperature("--T0", args.T0)
    allow = args.allow_implausible
    for flag, quantity, value in _bounded(args):
        require_bound(flag, quantity, value, allow)
    rs = radius_from_period(args.Tb) if args.Tb else (args.Rs or SPECIMEN.Rs_mm)
    try:
        radius_from = f"--Tb {args.Tb:g} s, eq 4-2" if args.Tb else ("--Rs" if args.Rs else "the default")
        check_geometry(args.phi, rs, ("--phi", radius_from))
        if args.model == "precise":
            two_d = args.accel_y is not None or args.component == "both"
            spacing = args.grid_spacing or (25.0 if two_d else 5.0)
            check_monitor_points(spacing, BearingModel.grid_extent_mm, two_d)
    except BoundError as exc:
        raise UserError(str(exc)) from None
    law, law_file = read_law_arg("--law", args.law, args.model)
    from ..bearing.law_file import heat_partition_override

    extra = heat_partition_override(law_file)
    kw = dict(
        phi_mm=args.phi,
        Rs_mm=rs,
        model=args.model,
        pressure_mpa=args.pressure,
        T0_c=args.T0,
        law=law,
        **extra,
        pressure_dep=not args.no_pressure,
        velocity_dep=not args.no_velocity,
        temperature_dep=not args.no_temperature,
        coupling=not args.no_coupling,
        grid_spacing_mm=args.grid_spacing,
    )
    if args.mu_n is None:
        if args.mu0_source is not None:
            raise UserError("--mu0-source applies to --mu-n only (with --mu0 the reference mu0 is given)")
        if args.mu0 is None and law_file is not None and law_file.mu0 is not None:
            return BearingModel(mu0=law_file.mu0, **kw), {
                "mu0_source": "law file",
                "law_file": law_file.path,
                "law_sha256": law_file.sha256,
            }
        given = {"mu0_source": "given" if args.mu0 is not None else "default"}
        return BearingModel(mu0=SPECIMEN.mu0 if args.mu0 is None else args.mu0, **kw), given
    from ..bearing.mu0_source import mu0_for_mu_n

    source = args.mu0_source or "thesis"
    try:
        base = BearingModel(mu0=args.mu_n, **kw)
        res = mu0_for_mu_n(args.mu_n, args.phi, source, model=base)
    except ValueError as exc:
        raise UserError(f"--mu-n {args.mu_n:g} (--mu0-source {source}): {exc}") from None
    return base.replace(mu0=res.mu0), {
        "mu0_source": source,
        "mu_n": args.mu_n,
        "mu0_extrapolated": res.extrapolated,
        "mu0_basis": res.basis,
    }


def run(args) -> int:
    from ..bearing.law_file import is_law_file

    require_positive("--dt", args.dt)
    out_path = require_output("--out", args.out) if args.out is not None else None
    inputs = [("--accel-x", args.accel_x), ("--accel-y", args.accel_y), ("--catalogue", args.catalogue)]
    if is_law_file(args.law):
        inputs.append(("--law", args.law))
    require_distinct([("--out", args.out)], inputs)
    ax, ay, dt_in, source = _ground_motion(args)
    require_analysis_steps("--dt", args.dt, ax.size, dt_in, source)
    pga = max(float(np.max(np.abs(a))) for a in (ax, ay) if a is not None)
    scaled = f" scaled to --pgv {args.pgv:g} mm/s" if args.pgv is not None else ""
    require_plausible_pga(source + scaled, pga, args.allow_implausible)
    require_representable_pga(source + scaled, pga)
    # what --allow-implausible let through: named if the run overflows
    culprits = implausible_inputs((("--pgv", "pgv_mm_s", args.pgv), *_bounded(args)))
    try:
        model, mu0_info = build_model(args)
    except ArithmeticError as exc:  # OverflowError: e.g. the radius of --Tb 1e300
        raise overflow_error(exc, culprits) from None
    require_finite_bearing(model, culprits)  # e.g. the contact area of --phi 1e300: before the kernels load
    from ..bearing.law_file import law_name
    from ..bearing.simulate import simulate_sdof, warm_up

    t0 = time.perf_counter()
    warm_up()
    print(f"dcfpb simulate: kernels ready in {time.perf_counter() - t0:.2f} s", file=sys.stderr)
    try:
        with np.errstate(over="ignore", invalid="ignore"):  # a result that is not finite is refused below
            ds = simulate_sdof(ax, ay, dt_in, model, dt_s=args.dt)
    except ArithmeticError as exc:
        raise overflow_error(exc, culprits) from None
    out = {
        "d_max_mm": ds.attrs["d_max_mm"],
        "a_max_g": ds.attrs["a_max_g"],
        "T_max_C": ds.attrs["T_max_C"],
        "n_steps": int(ds.attrs["n_steps"]),
        "runtime_s": ds.attrs["runtime_s"],
        "dims": int(ds.attrs["dims"]),
        "model": model.model,
        "mu0": model.mu0,
        **mu0_info,
        "Rs_mm": model.Rs_mm,
        "Tb_s": model.Tb_s,
        "phi_mm": model.phi_mm,
        "law": law_name(model.law),
    }
    # nothing non-finite printed or written (--out): the summary and every history
    require_finite_result(out, culprits)
    require_finite_histories(ds, culprits)
    if out_path is not None:
        from ..audit.provenance import atomic_target

        with atomic_target(out_path) as tmp:  # unique temp name; removed on error, SIGINT, SIGTERM
            ds.to_netcdf(tmp)
        out["out"] = str(out_path)
    emit_json(out)
    return 0
