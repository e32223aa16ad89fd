"""`dcfpb` command line: one sub-command per module in this package.

Each module ``dcfpb.cli.<name>`` defines ``register(subparsers)`` which adds
its sub-parser and sets ``func`` (callable taking the parsed args, returning
an exit code).  Modules are discovered automatically so stages can add their
commands without touching this file.  Errors in user input are reported as a
single line on stderr with exit code 2.
"""

from __future__ import annotations

import math
import os
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import argparse
    from pathlib import Path

# This module imports nothing heavy at the top (dcfpb.bearing.bounds is read on first use): the console
# script imports it before ``main`` runs, and a Ctrl-C is handled from the first line of ``main`` on.

MIN_ANALYSIS_STEPS = 10
"""Fewest analysis steps a response analysis may have."""

MAX_ANALYSIS_STEPS = 4_000_000
"""Most analysis steps one command runs (10 000 s at 0.0025 s; about 0.6 GB of histories)."""


def _plausible_max(quantity: str) -> float:
    """Upper end of the plausible range of ``quantity`` (``dcfpb.bearing.bounds.BOUNDS``), read on first use."""
    from ..bearing.bounds import BOUNDS

    return BOUNDS[quantity].plausible[1]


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
    from ..bearing.constants import ABSOLUTE_ZERO_C

    if not math.isfinite(value):
        raise UserError(f"{flag} must be a finite temperature in degC, got {value}")
    if value <= ABSOLUTE_ZERO_C:
        raise UserError(f"{flag} must be a temperature above absolute zero ({ABSOLUTE_ZERO_C} degC), got {value}")


def require_bound(flag: str, quantity: str, value, allow_implausible: bool = False) -> None:
    """UserError unless ``value`` lies within the bounds of ``quantity`` (``dcfpb.bearing.bounds.BOUNDS``).

    Outside the hard limits: refused; outside the plausible range: refused naming the likely unit
    mistake unless ``allow_implausible`` (``--allow-implausible``).
    """
    from ..bearing.bounds import BoundError
    from ..bearing.bounds import check as _check_bound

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
    """(flag, path) of every file a list of measured-test arguments reads (each JSON sidecar name a CSV's
    reader accepts too; a directory stands for every file below it)."""
    from ..testing_format.measured import sidecar_paths

    out = []
    for spec in specs or []:
        out.append((flag, spec))
        if str(spec).lower().endswith(".csv"):
            out += [(flag, str(side)) for side in sidecar_paths(spec)]
    return out


def measured_test_files(tests) -> list[str]:
    """The files a list of read measured tests came from: each test's file and, for a CSV, the sidecar read."""
    from ..testing_format.measured import sidecar_paths

    files = []
    for t in tests:
        if not t.source_path:
            continue
        files.append(str(t.source_path))
        if str(t.source_path).lower().endswith(".csv"):
            side = next((p for p in sidecar_paths(t.source_path) if p.exists()), None)
            if side is not None:
                files.append(str(side))
    return sorted(set(files))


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
    ratio = duration / dt_s
    if not math.isfinite(ratio):  # a step of a few 1e-324 s: too many steps to count (no integer)
        raise UserError(
            f"{dt_flag} {dt_s:g} s gives more analysis steps over the {duration:g} s of {source} than a number "
            f"can hold; expected at most {MAX_ANALYSIS_STEPS} steps (a step of at least "
            f"{duration / (MAX_ANALYSIS_STEPS - 1):.4g} s)"
        )
    n_steps = int(math.floor(ratio + 1e-9)) + 1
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
            f"{source}: {n_values} values at {dt_input_s:g} s last {duration:g} s, "
            f"{n_steps if n_steps < 10**12 else f'{float(n_steps):.4g}'} analysis "
            f"steps at {dt_flag} {dt_s:g} s; expected at most {MAX_ANALYSIS_STEPS} steps "
            f"({MAX_ANALYSIS_STEPS * dt_s:g} s at this step): check the record step (s)"
        )
    return n_steps


def require_plausible_pga(source: str, pga_g: float, allow: bool) -> None:
    """UserError if the peak ground acceleration ``pga_g`` (g) exceeds the plausible ``pga_g`` of the bounds (recorded
    ground motions stay below about 4 g), unless ``allow``."""
    max_pga_g = _plausible_max("pga_g")
    if pga_g > max_pga_g and not allow:
        raise UserError(
            f"{source}: PGA {pga_g:.4g} g is above {max_pga_g:g} g (recorded ground motions stay "
            "below about 4 g); expected accelerations in g (check the units), or pass "
            "--allow-implausible"
        )


def require_representable_pga(source: str, pga_g: float) -> None:
    """UserError if a record of peak acceleration ``pga_g`` (g) has accelerations no float holds in mm/s2
    (the kernels' unit): checked before any run, also with --allow-implausible. ``source`` names the record
    (and the --pgv it was scaled to)."""
    from ..bearing.constants import G_MM_S2

    if not math.isfinite(pga_g * G_MM_S2):
        raise UserError(
            f"{source}: PGA {pga_g:.4g} g is not a finite number in mm/s2 (beyond the floating-point range); "
            "expected accelerations in g (a PGV in mm/s)"
        )


def require_plausible_step(flag: str, dt_s: float, allow: bool) -> None:
    """UserError if a record's sampling step ``dt_s`` (s) exceeds the plausible ``dt_s`` of the bounds (PEER and
    K-NET records: 0.005-0.02 s), unless ``allow``."""
    max_step_s = _plausible_max("dt_s")
    if dt_s > max_step_s and not allow:
        raise UserError(
            f"{flag} {dt_s:g} s is coarser than {max_step_s:g} s (accelerograms are sampled at "
            "0.005-0.02 s); expected the record's sampling step in s, or pass --allow-implausible"
        )


def require_plausible_pgv(flag: str, pgv_mm_s, allow: bool) -> None:
    """UserError if the target PGV ``pgv_mm_s`` (mm/s) exceeds the plausible ``pgv_mm_s`` of the bounds (recorded
    ground motions stay below about 3000 mm/s), unless ``allow`` or None."""
    max_pgv = _plausible_max("pgv_mm_s")
    if pgv_mm_s is not None and pgv_mm_s > max_pgv and not allow:
        raise UserError(
            f"{flag} {pgv_mm_s:g} mm/s is above {max_pgv:g} mm/s (recorded ground motions "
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


def implausible_inputs(values) -> list[str]:
    """``"FLAG VALUE"`` of each (flag, quantity, value) outside the plausible range of ``quantity``
    (``dcfpb.bearing.bounds``): the values ``--allow-implausible`` let through, the likely cause of a
    result that is not a finite number."""
    from ..bearing.bounds import BOUNDS, BoundError
    from ..bearing.bounds import check as _check_bound

    out = []
    for flag, quantity, value in values:
        if value is None:
            continue
        try:
            _check_bound(flag, quantity, value, False)
        except BoundError:
            unit = BOUNDS[quantity].unit
            out.append(f"{flag} {value:g}" + (f" {unit}" if unit else ""))
    return out


def overflow_error(exc: ArithmeticError, culprits=()) -> UserError:
    """The UserError of a computation that overflowed (OverflowError, ZeroDivisionError, ...): no result,
    naming ``culprits`` (the inputs that led there, e.g. ``implausible_inputs``) or the inputs."""
    reason = exc.args[-1] if exc.args and isinstance(exc.args[-1], str) else type(exc).__name__
    return UserError(
        f"the computation overflowed ({reason}): {_who(culprits)} outside the model's range; nothing printed"
    )


def require_finite_result(obj, culprits=(), what: str = "the result") -> None:
    """UserError when a number in the result ``obj`` is NaN or infinite (no result: the inputs led outside
    the model's range); ``culprits`` names the inputs that led there (e.g. ``implausible_inputs``)."""
    hit = _non_finite(obj)
    if hit is None:
        return
    key, value = hit
    raise UserError(
        f"{what} {key} is {value}: not a finite number ({_who(culprits)} outside the model's range; nothing printed)"
    )


def require_finite_bearing(model, culprits=()) -> None:
    """UserError, before any run, if a derived quantity of the bearing ``model`` (contact area, vertical
    load, mass, pendulum stiffness, period) overflows or is not a finite number (e.g. --phi 1e300 with
    --allow-implausible); ``culprits`` as ``require_finite_result``."""
    try:
        derived = {
            "contact area (mm2)": model.area_mm2,
            "vertical load (N)": model.vertical_load_n,
            "mass": model.mass,
            "pendulum stiffness (N/mm)": model.pendulum_stiffness_n_mm,
            "period Tb (s)": model.Tb_s,
        }
    except ArithmeticError as exc:
        raise overflow_error(exc, culprits) from None
    require_finite_result(derived, culprits, what="the bearing's")


def require_finite_histories(ds, culprits=()) -> None:
    """UserError when a float history of the dataset ``ds`` holds a NaN or infinite value after its first
    sample (a run that left the floating-point range: the first sample may be undefined, e.g. mu at rest);
    ``culprits`` as ``require_finite_result``."""
    import numpy as np

    for name, var in ds.data_vars.items():
        values = np.asarray(var.values)
        if values.dtype.kind != "f" or values.size < 2:
            continue
        bad = np.flatnonzero(~np.isfinite(values[1:]))
        if bad.size:
            raise UserError(
                f"the history {name} is {values[bad[0] + 1]} at sample {bad[0] + 1}: not a finite number "
                f"({_who(culprits)} outside the model's range; nothing printed or written)"
            )


def _who(culprits) -> str:
    """Subject of a sentence naming the inputs that led outside the model's range."""
    if not culprits:
        return "the inputs lead"
    verb = "leads" if len(culprits) == 1 else "lead"
    return f"{', '.join(culprits)} (let through by --allow-implausible) {verb}"


def emit_json(obj, indent: int | None = None, culprits=()) -> None:
    """Print a result as JSON; UserError instead when a number in it is not finite (NaN or infinite is no
    valid JSON, and no result: the inputs led outside the model's range; ``culprits`` as ``require_finite_result``)."""
    import json

    require_finite_result(obj, culprits)
    print(json.dumps(obj, indent=indent, allow_nan=False))


def build_parser() -> argparse.ArgumentParser:
    import argparse
    import importlib
    import pkgutil

    parser = argparse.ArgumentParser(prog="dcfpb", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(mod, "register"):
            mod.register(sub)
    return parser


INTERRUPTED = "dcfpb: interrupted (SIGINT)"
"""The one line of a Ctrl-C (exit 130), the same as the signal handler's once it is installed."""


def main(argv: list[str] | None = None) -> int:
    """Run one command; exit code 0, 2 (bad input, one line), 1 (a full disk, one line), 130/143 (Ctrl-C/SIGTERM).

    The signal handler (``exit_on_signal``: unfinished outputs removed, exit at once) covers the whole run,
    the imports of every command module and the argument parsing included; a Ctrl-C before it is
    installed (the first imports) ends the same way: one line, exit 130, no traceback.
    """
    try:
        from ..audit.provenance import exit_on_signal

        with exit_on_signal():
            return _run(argv)
    except KeyboardInterrupt:
        try:
            print(INTERRUPTED, file=sys.stderr, flush=True)
        except OSError:  # stderr closed
            pass
        # CPython marks a KeyboardInterrupt raised inside string-exec'd code (the dataclasses and namedtuples
        # built while modules import) as unhandled even when caught here, and ``python -m dcfpb`` would then
        # die by SIGINT instead of exiting 130; every string exec resets that mark when it starts.
        exec("")  # noqa: S102 - a constant empty string
        return 130


def _run(argv: list[str] | None) -> int:
    from ..audit.provenance import OutputPathError, OutputSpaceError
    from ..audit.provenance.attributes import MissingAttributeError
    from ..bearing.bounds import BoundError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (UserError, OutputPathError, MissingAttributeError, BoundError) as exc:
        print(f"dcfpb {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OutputSpaceError as exc:  # not the user's input, but no traceback either: one line
        print(f"dcfpb {args.command}: error: {exc.strerror}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
