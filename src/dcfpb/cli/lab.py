"""`dcfpb lab`: emulated laboratory -- run thesis protocols on the virtual test rig, write measured-test files.

Every file is labelled EMULATED (attributes emulated=1, source, title); what was planted goes to
truth.json in the output directory.  stdout: one JSON object (files, planted, unavailable); logs on stderr.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import math
import re
import sys

from ..thesis import SPECIMEN, value
from . import UserError, require_bound, require_output

SPECIMENS = ("phi200", "phi300", "phi400")
"""The specimens of Tables 2-2/2-3 (and the benchmark set)."""


def register(sub) -> None:
    p = sub.add_parser(
        "lab",
        help="emulated laboratory: thesis protocols on the virtual test rig (EMULATED test files)",
        description="Runs the protocols of Table 2-2, 2-3, 3-1 or 3-2 (or the short benchmark set) on the "
        "virtual rig (finite-volume plate conduction, breakaway, wear, platen inertia + machine friction, "
        "thermocouple under the plate, noise) and writes one netCDF per test in the measured-test format.",
    )
    p.add_argument(
        "--table",
        required=True,
        choices=("2-2", "2-3", "3-1", "3-2", "bench"),
        help="protocol set (3-1: Spec. M orbits, 3-2: Spec. L orbits)",
    )
    p.add_argument(
        "--specimen",
        default="phi400",
        metavar="NAME",
        help="phi200 | phi300 | phi400 for Tables 2-2/2-3/bench (default phi400)",
    )
    p.add_argument("--phi", type=float, metavar="MM", help="slider diameter (default from --specimen, 400 for 3-1/3-2)")
    p.add_argument("--mu0", type=float, metavar="X", help="rig mu0 (default 0.075; 0.013 for Table 3-2)")
    p.add_argument("--tests", metavar="T01,T05", help="only these tests of the table")
    p.add_argument(
        "--plant",
        action="append",
        default=[],
        metavar="EFFECT[=STRENGTH]",
        help="plant a catalogue effect: weak|medium|strong (default medium) or a rig value; repeatable",
    )
    p.add_argument(
        "--rig",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="set any RigConfig field directly (e.g. force_noise_kN=0.5); repeatable",
    )
    p.add_argument("--seed", type=int, default=0, help="noise seed (0)")
    p.add_argument("--record-dt", type=float, default=0.004, metavar="S", help="recording step, s (0.004)")
    p.add_argument("--record-sensor-depth", action="store_true", help="write sensor_depth_mm into the files")
    p.add_argument(
        "--allow-implausible",
        action="store_true",
        help="run even if --record-dt is coarser than 0.05 s, --mu0 outside 0.005-0.3 or --phi outside 20-2000 mm "
        "(refused by default as a likely unit error)",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created if missing)")
    p.set_defaults(func=run)


def _plants(items) -> dict:
    out = {}
    for item in items:
        name, _, val = item.partition("=")
        name = name.strip()
        if name in out:  # the last of two values would win in silence
            raise UserError(f"--plant {name} given twice; expected each effect once")
        val = val or "medium"
        try:
            val = float(val)
        except ValueError:
            pass
        out[name] = val
    return out


RIG_BOUNDS = {"mu0": "mu0", "phi_mm": "phi_mm", "Rs_mm": "Rs_mm", "dt_s": "dt_s"}  # rig field -> dcfpb.bearing.bounds


def _rig_overrides(items, fields, allow_implausible: bool = False) -> dict:
    out = {}
    for item in items:
        name, sep, val = item.partition("=")
        if not sep or name not in fields:
            raise UserError(f"--rig {item!r}: expected FIELD=VALUE with FIELD one of {sorted(fields)}")
        try:
            out[name] = float(val) if name != "law" else val
        except ValueError:
            raise UserError(f"--rig {item!r}: value must be a number") from None
        if name != "law" and not math.isfinite(out[name]):
            raise UserError(f"--rig {item!r}: value must be a finite number")
        if name in RIG_BOUNDS:
            require_bound(f"--rig {name}", RIG_BOUNDS[name], out[name], allow_implausible)
    return out


def run(args) -> int:
    from ..lab.generate import PLANTS, plant_config, run_protocols, write_lab
    from ..lab.protocols import table_protocols
    from ..lab.rig import RigConfig
    from ..thesis.lab_tests import ValidationInputError

    logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="dcfpb lab: %(message)s")
    log = logging.getLogger("dcfpb.lab")
    require_output("--out", args.out, kind="dir")
    if args.seed < 0:
        raise UserError(f"--seed {args.seed}: expected a non-negative integer")
    require_bound("--record-dt", "dt_s", args.record_dt, args.allow_implausible)
    require_bound("--mu0", "mu0", args.mu0, args.allow_implausible)
    require_bound("--phi", "phi_mm", args.phi, args.allow_implausible)
    if args.table in ("3-1", "3-2"):
        specimen = "SpecM" if args.table == "3-1" else "SpecL"
        phi = args.phi or 400.0
        mu0 = (
            args.mu0
            if args.mu0 is not None
            else (SPECIMEN.mu0 if args.table == "3-1" else value("validation", "mu0_spec_l"))
        )
    else:
        m = re.fullmatch(r"phi(\d+(?:\.\d+)?)", args.specimen)
        if args.specimen not in SPECIMENS:
            raise UserError(
                f"--specimen {args.specimen!r}: expected phi200, phi300 or phi400 (the specimens of Tables "
                "2-2/2-3; another slider diameter with --phi MM)"
            )
        specimen = args.specimen
        phi = args.phi or float(m.group(1))
        mu0 = args.mu0 if args.mu0 is not None else SPECIMEN.mu0
    plant = _plants(args.plant)
    bad = sorted(set(plant) - set(PLANTS))
    if bad:
        raise UserError(f"--plant: unknown effect(s) {bad}; expected names from {list(PLANTS)}")
    fields = {f.name for f in dataclasses.fields(RigConfig)}
    try:
        rig = plant_config(RigConfig(phi_mm=phi, mu0=mu0), plant).replace(
            **_rig_overrides(args.rig, fields, args.allow_implausible)
        )
    except ValueError as exc:
        msg = str(exc)
        raise UserError(f"--{msg}" if msg.startswith("plant ") else msg) from None
    if args.tests is not None and not [t for t in args.tests.split(",") if t.strip()]:
        raise UserError("--tests '': expected test names separated by commas (leave --tests out for the whole table)")
    wanted = [t.strip() for t in args.tests.split(",") if t.strip()] if args.tests else None
    try:
        protocols, missing = table_protocols(args.table, specimen, tests=wanted)
    except ValidationInputError as exc:
        raise UserError(str(exc)) from None
    if not protocols:
        raise UserError(f"no protocol selected from table {args.table} (--tests {args.tests!r})")
    for m in missing:
        log.info("unavailable: %s (%s): %s", m["test"], m["abv"], m["reason"])
    try:
        tests = run_protocols(
            protocols,
            rig,
            specimen,
            seed=args.seed,
            record_dt_s=args.record_dt,
            record_sensor_depth=args.record_sensor_depth,
            log=log,
        )
    except ValueError as exc:
        raise UserError(f"--record-dt {args.record_dt:g}: {exc}") from None
    manifest = write_lab(
        tests,
        args.out,
        rig,
        plant,
        {"table": args.table, "specimen": specimen, "unavailable": missing, "seed": args.seed},
    )
    print(
        json.dumps(
            {"emulated": True, "out": args.out, "files": manifest["files"], "planted": plant, "unavailable": missing},
            indent=1,
        )
    )
    return 0
