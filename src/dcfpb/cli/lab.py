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
    p.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="output directory (created if missing), written whole: filled in a hidden temporary folder that "
        "takes its place when complete, so a failed run leaves the previous folder as it was. The folder of an "
        "earlier dcfpb lab run (truth.json and the files it lists, nothing else) is replaced as a whole; any "
        "other non-empty folder is refused",
    )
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
TRUE, FALSE = ("true", "1", "yes", "on"), ("false", "0", "no", "off")


def _rig_value(name: str, text: str, default, allow_implausible: bool):
    """The value of ``--rig NAME=TEXT`` for the RigConfig field ``name`` (its default gives the kind)."""
    from ..bearing.friction import LAWS

    item = f"--rig {name}={text}"
    if name == "law":  # the rig's friction law set, by name (scaled by the temperature/velocity/pressure fields)
        if text not in LAWS:
            raise UserError(f"{item}: unknown friction law; expected one of {sorted(LAWS)}")
        return text
    if isinstance(default, bool):
        if text.lower() not in (*TRUE, *FALSE):
            raise UserError(f"{item}: expected true or false")
        return text.lower() in TRUE
    try:
        value = float(text)
    except ValueError:
        raise UserError(f"{item}: value must be a number") from None
    if not math.isfinite(value):
        raise UserError(f"{item}: value must be a finite number")
    if name in RIG_BOUNDS:
        require_bound(f"--rig {name}", RIG_BOUNDS[name], value, allow_implausible)
    if default is None and not value > 0:  # hx_mm, dt_s: a cell size or step, absent = the rig's own
        raise UserError(f"{item}: expected a positive value")
    limits = _plant_limits().get(name)
    if limits is not None and not limits[0] <= value <= limits[1]:
        lo, hi, what = limits
        raise UserError(f"{item}: expected {what} within {lo:g} to {hi:g}")
    return value


def _plant_limits() -> dict:
    """Rig field -> (lo, hi, what) of the fields a catalogue effect plants (``dcfpb.lab.generate.PLANT_LIMITS``):
    outside them the rig computes nonsense (a negative mu, NaN forces)."""
    from ..lab.generate import PLANT_LIMITS, PLANTS

    return {PLANTS[e][0]: lim for e, lim in PLANT_LIMITS.items()}


def _rig_overrides(items, fields, allow_implausible: bool = False) -> dict:
    """{field: value} of the ``--rig FIELD=VALUE`` items; ``fields``: {name: default} of RigConfig.

    Each value is checked here, naming ``--rig FIELD``; a field given twice is refused (the last value
    would win in silence)."""
    out, given = {}, {}
    for item in items:
        name, sep, val = item.partition("=")
        name = name.strip()
        if not sep or name not in fields:
            raise UserError(f"--rig {item!r}: expected FIELD=VALUE with FIELD one of {sorted(fields)}")
        if name in out:
            raise UserError(f"--rig {name} given twice ({given[name]!r} and {item!r}); expected each field once")
        out[name] = _rig_value(name, val.strip(), fields[name], allow_implausible)
        given[name] = item
    return out


def _rig(base, overrides: dict):
    """``base`` with the --rig overrides; UserError naming ``--rig FIELD`` for a value the rig refuses."""
    try:
        return base.replace(**overrides)
    except ValueError as exc:  # RigConfig's checks: "RigConfig.FIELD=VALUE: expected ..."
        msg = str(exc)
        m = re.match(r"RigConfig\.(\w+)=[^:]*: (.*)", msg)
        if m and m.group(1) in overrides:
            value = overrides[m.group(1)]
            shown = f"{value:g}" if isinstance(value, float) else value
            raise UserError(f"--rig {m.group(1)}={shown}: {m.group(2)}") from None
        raise UserError(f"--rig: {msg}") from None


def _specimen(args) -> tuple[str, float, float]:
    """(specimen, slider diameter mm, mu0) of the table's tests: Spec. M / L for Tables 3-1 / 3-2, else
    ``--specimen`` (phi200..phi400); ``--phi`` and ``--mu0`` replace the specimen's own."""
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
    return specimen, phi, mu0


def run(args) -> int:
    from ..lab.generate import PLANTS, check_bench_folder, check_record_dt, plant_config, run_protocols, write_lab
    from ..lab.protocols import table_protocols
    from ..lab.rig import RigConfig
    from ..thesis.lab_tests import ValidationInputError

    logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="dcfpb lab: %(message)s")
    log = logging.getLogger("dcfpb.lab")
    require_output("--out", args.out, kind="dir")
    check_bench_folder(args.out, "--out")  # a folder of other files is refused before the rig runs
    if args.seed < 0:
        raise UserError(f"--seed {args.seed}: expected a non-negative integer")
    require_bound("--record-dt", "dt_s", args.record_dt, args.allow_implausible)
    require_bound("--mu0", "mu0", args.mu0, args.allow_implausible)
    require_bound("--phi", "phi_mm", args.phi, args.allow_implausible)
    specimen, phi, mu0 = _specimen(args)
    plant = _plants(args.plant)
    bad = sorted(set(plant) - set(PLANTS))
    if bad:
        raise UserError(f"--plant: unknown effect(s) {bad}; expected names from {list(PLANTS)}")
    fields = {f.name: f.default for f in dataclasses.fields(RigConfig)}
    overrides = _rig_overrides(args.rig, fields, args.allow_implausible)
    for effect in plant:  # one value per rig field: a --rig value would replace the planted one in silence
        if PLANTS[effect][0] in overrides:
            raise UserError(
                f"--rig {PLANTS[effect][0]}: also set by --plant {effect}; expected the field set once (drop one)"
            )
    try:
        base = plant_config(RigConfig(phi_mm=phi, mu0=mu0), plant)
    except ValueError as exc:
        msg = str(exc)
        raise UserError(f"--{msg}" if msg.startswith("plant ") else f"--plant: {msg}") from None
    rig = _rig(base, overrides)
    if args.tests is not None and not [t for t in args.tests.split(",") if t.strip()]:
        raise UserError("--tests '': expected test names separated by commas (leave --tests out for the whole table)")
    wanted = [t.strip() for t in args.tests.split(",") if t.strip()] if args.tests else None
    try:
        protocols, missing = table_protocols(args.table, specimen, tests=wanted)
    except ValidationInputError as exc:
        raise UserError(str(exc)) from None
    if not protocols:
        raise UserError(f"no protocol selected from table {args.table} (--tests {args.tests!r})")
    try:
        check_record_dt(protocols, args.record_dt)  # before the rig runs, not after the first tests
    except ValueError as exc:
        raise UserError(f"--record-dt {args.record_dt:g}: {exc}") from None
    for m in missing:
        log.info("unavailable: %s (%s): %s", m["test"], m["abv"], m["reason"])
    tests = run_protocols(
        protocols,
        rig,
        specimen,
        seed=args.seed,
        record_dt_s=args.record_dt,
        record_sensor_depth=args.record_sensor_depth,
        log=log,
    )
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
