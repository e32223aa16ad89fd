"""``dcfpb provenance [--verify [--config FILE ...]] [--json] FILE``: show or check an output's provenance.

``--verify`` checks the file's own hash, its inputs, its config subset against the config
files and, recursively, every input that carries provenance itself; one line per problem
(``upstream ...: A <- B`` names the chain, changed file first).  Lines starting ``note:`` are
informational (e.g. kernel code that differs from the current tree) and do not fail.

Exit codes: 0 ok; 1 ``--verify`` found a problem; 2 bad input (no such file, file without
provenance, config file not found).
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
    p.add_argument(
        "--verify",
        action="store_true",
        help="re-hash the output, its inputs and everything upstream, compare the config; exit 1 on a problem",
    )
    p.add_argument(
        "--config",
        metavar="FILE",
        action="append",
        default=None,
        help="with --verify: compare with this config file instead of the recorded ones "
        "(repeat for several, in merge order)",
    )
    p.add_argument("--json", action="store_true", help="print the record (or the verify result) as JSON")
    p.set_defaults(func=run)


def _load(path: str) -> dict:
    from dcfpb.audit.provenance import read_provenance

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
        f"kernel hash:   {rec.get('kernel_hash', '(not recorded)')}",
        f"output sha256: {rec.get('output_sha256', '(not recorded)')}",
        f"config sha256: {rec.get('config_sha256')}",
        f"config:        {rec.get('config')}",
    ]
    if rec.get("config_files"):
        lines.append(
            f"config files:  {', '.join(rec['config_files'])} (sections: "
            f"{', '.join(rec.get('config_sections') or []) or 'none'})"
        )
    lines += [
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
    from pathlib import Path

    from dcfpb.audit.provenance import verify_report

    rec = _load(args.file)
    if not args.verify:
        if args.config:
            raise UserError("--config: only used with --verify")
        print(json.dumps(rec, indent=2, sort_keys=True) if args.json else _human(rec))
        return 0
    for f in args.config or []:
        if not Path(f).is_file():
            raise UserError(f"--config {f}: no such file")
    try:
        result = verify_report(args.file, args.config)
    except (FileNotFoundError, ValueError) as exc:
        raise UserError(f"FILE: {exc}") from None
    problems = result.problems
    if args.json:
        print(json.dumps({"file": args.file, "ok": result.ok, "problems": problems, "notes": result.notes}, indent=2))
    else:
        for line in problems:
            print(line)
        for line in result.notes:
            print(f"note: {line}")
        if result.ok:
            n = len(rec.get("inputs") or {})
            print(f"ok: output, {n} input(s) and config unchanged; {result.records} record(s) verified")
    if problems:
        print(f"dcfpb provenance: {args.file}: {len(problems)} problem(s)", file=sys.stderr)
        return 1
    return 0
