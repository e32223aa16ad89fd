"""``dcfpb provenance FILE [--verify] [--json]``: show or check the provenance of a pipeline output.

Exit codes: 0 ok; 1 ``--verify`` found changed or missing inputs; 2 bad input (no such file,
file without provenance).
"""
from __future__ import annotations

import argparse
import json
import sys

from dcfpb.cli import UserError


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "provenance",
        help="print (or --verify) the provenance of a pipeline output (netCDF, table, figure, report)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("file", metavar="FILE", help="a pipeline output: .nc, or any file with a .provenance.json sidecar")
    p.add_argument("--verify", action="store_true",
                   help="re-hash the recorded inputs; exit 1 if any changed or is missing")
    p.add_argument("--json", action="store_true", help="print the record (or the verify result) as JSON")
    p.set_defaults(func=run)


def _load(path: str) -> dict:
    from dcfpb.provenance import read_provenance

    try:
        return read_provenance(path)
    except FileNotFoundError as exc:
        raise UserError(f"FILE: {exc}") from None
    except ValueError as exc:
        raise UserError(f"FILE: {exc}") from None


def _human(rec: dict) -> str:
    dirty = {True: " (dirty tree)", False: "", None: " (dirty: unknown)"}.get(rec.get("git_dirty"), "")
    lines = [
        f"rule:          {rec.get('rule')}",
        f"created:       {rec.get('created')}",
        f"dcfpb:         {rec.get('dcfpb_version')}",
        f"git commit:    {rec.get('git_commit')}{dirty}",
        f"config sha256: {rec.get('config_sha256')}",
        f"config:        {rec.get('config')}",
        "inputs:",
    ]
    inputs = rec.get("inputs") or {}
    lines += [f"  {digest}  {name}" for name, digest in inputs.items()] or ["  (none)"]
    libs = rec.get("libraries") or {}
    lines.append("libraries:     " + ", ".join(f"{k} {v}" for k, v in libs.items()))
    if rec.get("history"):
        lines.append("history:")
        lines += [f"  {h}" for h in str(rec["history"]).splitlines()]
    return "\n".join(lines)


def run(args) -> int:
    from dcfpb.provenance import verify

    rec = _load(args.file)
    if not args.verify:
        print(json.dumps(rec, indent=2, sort_keys=True) if args.json else _human(rec))
        return 0
    problems = verify(args.file)
    if args.json:
        print(json.dumps({"file": args.file, "ok": not problems, "problems": problems}, indent=2))
    elif problems:
        for line in problems:
            print(line)
    else:
        print(f"ok: {len(rec.get('inputs') or {})} input(s) unchanged")
    if problems:
        print(f"dcfpb provenance: {args.file}: {len(problems)} input(s) changed or missing", file=sys.stderr)
        return 1
    return 0
