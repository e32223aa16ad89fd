"""`dcfpb` command line: one sub-command per module in this package.

Each module ``dcfpb.cli.<name>`` defines ``register(subparsers)`` which adds
its sub-parser and sets ``func`` (callable taking the parsed args, returning
an exit code).  Modules are discovered automatically so stages can add their
commands without touching this file.  Errors in user input are reported as a
single line on stderr with exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import pkgutil
import sys
from pathlib import Path

from ..bearing.bounds import BOUNDS, BoundError
from ..bearing.bounds import check as _check_bound
from ..bearing.constants import ABSOLUTE_ZERO_C

MIN_ANALYSIS_STEPS = 10
"""Fewest analysis steps a response analysis may have."""

MAX_ANALYSIS_STEPS = 4_000_000
"""Most analysis steps one command runs (10 000 s at 0.0025 s; about 0.6 GB of histories)."""

MAX_PGA_G = BOUNDS["pga_g"].plausible[1]
"""Largest plausible peak ground acceleration, g (recorded ground motions stay below about 4 g)."""

MAX_PGV_MM_S = BOUNDS["pgv_mm_s"].plausible[1]
"""Largest plausible peak ground velocity, mm/s (recorded ground motions stay below about 3000 mm/s)."""

MAX_RECORD_STEP_S = BOUNDS["dt_s"].plausible[1]
"""Coarsest plausible sampling step of an accelerogram, s (PEER and K-NET records: 0.005-0.02 s)."""


class UserError(Exception):
    """Bad input from the user: printed as one line, exit code 2."""


def require_positive(flag: str, value, allow_zero: bool = False) -> None:
    """UserError unless ``value`` is None or a finite number > 0 (>= 0 with ``allow_zero``)."""
    if value is None:
        return
    if not (math.isfinite(value) and (value >= 0 if allow_zero else value > 0)):
        kind = "non-negative" if allow_zero else "positive"
        raise UserError(f"{flag} must be a {kind} number, got {value}")


def require_temperature(flag: str, value) -> None:
    """UserError unless ``value`` is a finite temperature above absolute zero (degC)."""
    if not math.isfinite(value):
        raise UserError(f"{flag} must be a finite temperature in degC, got {value}")
    if value <= ABSOLUTE_ZERO_C:
        raise UserError(f"{flag} must be a temperature above absolute zero ({ABSOLUTE_ZERO_C} degC), got {value}")


def require_bound(flag: str, quantity: str, value, allow_implausible: bool = False) -> None:
    """UserError unless ``value`` lies within the bounds of ``quantity`` (``dcfpb.bearing.bounds.BOUNDS``).

    Outside the hard limits: refused; outside the plausible range: refused naming the likely unit
    mistake unless ``allow_implausible`` (``--allow-implausible``).
    """
    try:
        _check_bound(flag, quantity, value, allow_implausible)
    except BoundError as exc:
        raise UserError(str(exc)) from None


def require_output(flag: str, path, kind: str = "file") -> Path:
    """``path`` as a Path; UserError unless a new ``kind`` ("file" or "dir") can be written there.

    Missing parent folders are fine (the writers create them); refused are an empty name, a
    directory where a file is expected, an existing file that is no regular file (a device such
    as /dev/null, a pipe), a file where a directory is expected, a parent that is a file and a
    parent folder without write permission.
    """
    from ..audit.provenance import OutputPathError, check_output_path

    try:
        p = check_output_path(path, flag, kind)
    except OutputPathError as exc:
        raise UserError(str(exc)) from None
    folder = p if kind == "dir" and p.is_dir() else p.parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise UserError(f"{flag} {path}: {folder} is a file, not a directory")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise UserError(f"{flag} {path}: no permission to write in {folder}")
    return p


def require_distinct(outputs, inputs=()) -> None:
    """UserError unless the outputs are different files and none of them is an input.

    ``outputs`` / ``inputs``: (option, path) pairs; an input directory stands for the files below it.
    Run before any work, so that a mistyped option never destroys a file.
    """
    from ..audit.provenance import OutputPathError, check_distinct

    try:
        check_distinct(outputs, inputs)
    except OutputPathError as exc:
        raise UserError(str(exc)) from None


def measured_test_inputs(flag: str, specs) -> list[tuple[str, str]]:
    """(flag, path) of every file a list of measured-test arguments reads (a CSV's JSON sidecar too)."""
    out = []
    for spec in specs or []:
        out.append((flag, spec))
        if str(spec).lower().endswith(".csv"):
            out.append((flag, str(Path(spec).with_suffix(".json"))))
    return out


def require_unique(flag: str, values) -> None:
    """UserError if one file is given twice to a repeatable option (its records would count twice)."""
    from ..audit.provenance import same_file

    seen = []
    for v in values or []:
        if v is None:
            continue
        for w in seen:
            if same_file(v, w):
                raise UserError(f"{flag} {v}: given twice (also as {w}); expected each file once")
        seen.append(v)


def require_analysis_steps(dt_flag: str, dt_s: float, n_values: int, dt_input_s: float, source: str) -> int:
    """Number of analysis steps of a record of ``n_values`` samples at ``dt_input_s`` run at ``dt_s`` (s).

    UserError if that is fewer than MIN_ANALYSIS_STEPS or more than MAX_ANALYSIS_STEPS, or if
    ``dt_s`` is coarser than the record step (resampling without a low-pass filter aliases).
    ``source`` names the record in the message.
    """
    duration = (n_values - 1) * dt_input_s
    n_steps = int(math.floor(duration / dt_s + 1e-9)) + 1
    if n_steps < MIN_ANALYSIS_STEPS:
        raise UserError(
            f"{dt_flag} {dt_s:g} s gives {n_steps} analysis step(s) over the {duration:g} s of "
            f"{source}; expected at least {MIN_ANALYSIS_STEPS} (a step of at most "
            f"{duration / (MIN_ANALYSIS_STEPS - 1):.4g} s)"
        )
    if dt_s > dt_input_s * (1 + 1e-9):
        raise UserError(
            f"{dt_flag} {dt_s:g} s is coarser than the {dt_input_s:g} s step of {source}; expected "
            "an analysis step no coarser than the record step (coarsening without a low-pass "
            "filter aliases the record)"
        )
    if n_steps > MAX_ANALYSIS_STEPS:
        raise UserError(
            f"{source}: {n_values} values at {dt_input_s:g} s last {duration:g} s, {n_steps} analysis "
            f"steps at {dt_flag} {dt_s:g} s; expected at most {MAX_ANALYSIS_STEPS} steps "
            f"({MAX_ANALYSIS_STEPS * dt_s:g} s at this step): check the record step (s)"
        )
    return n_steps


def require_plausible_pga(source: str, pga_g: float, allow: bool) -> None:
    """UserError if the peak ground acceleration ``pga_g`` (g) exceeds MAX_PGA_G, unless ``allow``."""
    if pga_g > MAX_PGA_G and not allow:
        raise UserError(
            f"{source}: PGA {pga_g:.4g} g is above {MAX_PGA_G:g} g (recorded ground motions stay "
            "below about 4 g); expected accelerations in g (check the units), or pass "
            "--allow-implausible"
        )


def require_plausible_step(flag: str, dt_s: float, allow: bool) -> None:
    """UserError if a record's sampling step ``dt_s`` (s) exceeds MAX_RECORD_STEP_S, unless ``allow``."""
    if dt_s > MAX_RECORD_STEP_S and not allow:
        raise UserError(
            f"{flag} {dt_s:g} s is coarser than {MAX_RECORD_STEP_S:g} s (accelerograms are sampled at "
            "0.005-0.02 s); expected the record's sampling step in s, or pass --allow-implausible"
        )


def require_plausible_pgv(flag: str, pgv_mm_s, allow: bool) -> None:
    """UserError if the target PGV ``pgv_mm_s`` (mm/s) exceeds MAX_PGV_MM_S, unless ``allow`` or None."""
    if pgv_mm_s is not None and pgv_mm_s > MAX_PGV_MM_S and not allow:
        raise UserError(
            f"{flag} {pgv_mm_s:g} mm/s is above {MAX_PGV_MM_S:g} mm/s (recorded ground motions "
            "stay below about 3000 mm/s); expected a PGV in mm/s, or pass --allow-implausible"
        )


def add_analysis_step(parser) -> None:
    """The ``--dt`` option of the response commands: the analysis step, s (default ``constants.DT_S``)."""
    from ..bearing.constants import DT_S

    parser.add_argument(
        "--dt",
        type=float,
        default=DT_S,
        metavar="S",
        help=f"analysis time step, s ({DT_S:g}); refused if coarser than the record step or if it "
        f"gives fewer than {MIN_ANALYSIS_STEPS} steps",
    )


LAW_HELP = (
    "friction law: thesis (eqs 2-4..2-6; default), kumar2015, or a law file written by dcfpb fit "
    "(its heat_partition, if any, is used too)"
)


def read_law_arg(flag: str, spec: str, model: str | None = None):
    """(law, law file or None) of a ``--law`` value: a law name or a law file (UserError naming the file).

    With ``model`` (the ``--model`` heat model), a law file fitted with another heat model is refused.
    """
    from ..bearing.law_file import LawFileError, open_law

    try:
        return open_law(spec, () if model is None else (model,), "--model")
    except LawFileError as exc:
        raise UserError(f"{flag} {exc}") from None


def _non_finite(obj, where: str = ""):
    """(dotted key, value) of the first number in ``obj`` that is NaN or infinite, or None."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return where or "result", obj
    if isinstance(obj, dict):
        items = obj.items()
    elif isinstance(obj, (list, tuple)):
        items = enumerate(obj)
    else:
        return None
    for k, v in items:
        hit = _non_finite(v, f"{where}.{k}" if where else str(k))
        if hit is not None:
            return hit
    return None


def emit_json(obj, indent: int | None = None) -> None:
    """Print a result as JSON; UserError instead when a number in it is not finite (NaN or infinite is no
    valid JSON, and no result: the inputs led outside the model's range)."""
    import json

    hit = _non_finite(obj)
    if hit is not None:
        key, value = hit
        raise UserError(
            f"the result {key} is {value}: not a finite number (the inputs lead outside the model's range; "
            "nothing printed)"
        )
    print(json.dumps(obj, indent=indent, allow_nan=False))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="dcfpb", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(mod, "register"):
            mod.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    from ..audit.provenance import OutputPathError, OutputSpaceError, exit_on_signal
    from ..audit.provenance.attributes import MissingAttributeError
    from ..bearing.bounds import BoundError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with exit_on_signal():  # Ctrl-C/SIGTERM: unfinished outputs removed, exit 130/143 at once
            return int(args.func(args) or 0)
    except (UserError, OutputPathError, MissingAttributeError, BoundError) as exc:
        print(f"dcfpb {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OutputSpaceError as exc:  # not the user's input, but no traceback either: one line
        print(f"dcfpb {args.command}: error: {exc.strerror}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
