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
import pkgutil
import sys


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
    """UserError unless ``value`` is a finite temperature (degC)."""
    if not math.isfinite(value):
        raise UserError(f"{flag} must be a finite temperature in degC, got {value}")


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
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except UserError as exc:
        print(f"dcfpb {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
