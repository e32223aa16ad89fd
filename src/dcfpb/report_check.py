"""Published = computed: compare the committed tables under ``reports/`` with a fresh run's.

After ``snakemake --cores 2 --forceall`` has rewritten ``reports/`` in a checkout, every CSV and
Markdown file that git tracks there is compared with its committed version (``git show REF:path``),
ignoring only the provenance footer lines (``<!-- dcfpb ... -->``; sidecars are not compared).
A tracked table the run did not rewrite (older than ``--since``) counts as stale, a table the run
wrote that is not committed counts as unpublished: a number in ``reports/`` is either what the
committed code computes or the check fails naming the file.

``reports/opensees/`` is made by the optional opensees stage (needs openseespy; skipped where it is
not installed) and holds wall-clock timings, which no rerun reproduces: it is listed as skipped, and
the lines that name it (the index row, which says whether this installation runs the stage) are
left out of the comparison.  Usage (``make check-reports``)::

    START=$(date +%s); snakemake --cores 2 --forceall && python -m dcfpb.report_check --since $START
"""

from __future__ import annotations

import argparse
import difflib
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

SUFFIXES = (".csv", ".md")
NOT_PIPELINE = ("reports/opensees/",)  # optional stage (openseespy), timings differ from run to run
_PROVENANCE_LINE = re.compile(r"^<!-- dcfpb .*-->\s*$")


@dataclass
class Finding:
    path: str
    kind: str  # "differs", "stale", "unpublished", "missing"
    detail: str = ""

    def __str__(self) -> str:
        return f"{self.kind}: {self.path}" + (f" ({self.detail})" if self.detail else "")


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=repo, capture_output=True, text=True, check=True).stdout


def comparable(text: str) -> list[str]:
    """Lines of a table or report without its provenance footer lines and lines naming an optional stage."""
    return [
        line.rstrip("\n")
        for line in text.splitlines()
        if not _PROVENANCE_LINE.match(line) and not any(p in line for p in NOT_PIPELINE)
    ]


def _first_difference(old: list[str], new: list[str]) -> str:
    """Where the first difference is, 1-based committed line: changed, added or missing text."""

    def first(lines: list[str]) -> str:  # a blank line says nothing: show the first with text
        return next((x for x in lines if x.strip()), lines[0] if lines else "")[:120]

    for tag, i1, i2, j1, j2 in difflib.SequenceMatcher(a=old, b=new, autojunk=False).get_opcodes():
        if tag == "replace":
            return f"line {i1 + 1}: committed {first(old[i1:i2])!r} vs fresh {first(new[j1:j2])!r}"
        if tag == "insert":
            return f"line {i1 + 1}: the fresh run adds {first(new[j1:j2])!r}"
        if tag == "delete":
            return f"line {i1 + 1}: the fresh run lacks {first(old[i1:i2])!r}"
    return "same lines"


def check(
    repo: str | Path = ".", ref: str = "HEAD", since: float | None = None, under: str = "reports"
) -> tuple[list[Finding], list[str], int]:
    """(problems, skipped paths, number of tables compared equal) for the tables under ``under``."""
    repo = Path(repo).resolve()
    tracked = [
        p for p in _git(repo, "ls-tree", "-r", "--name-only", ref, "--", under).splitlines() if p.endswith(SUFFIXES)
    ]
    present = sorted(
        str(p.relative_to(repo)) for p in (repo / under).rglob("*") if p.is_file() and p.suffix in SUFFIXES
    )
    problems: list[Finding] = []
    skipped = [p for p in tracked if p.startswith(NOT_PIPELINE)]
    equal = 0
    for path in tracked:
        if path in skipped:
            continue
        f = repo / path
        if not f.is_file():
            problems.append(Finding(path, "missing", "committed but not written by the run"))
            continue
        if since is not None and f.stat().st_mtime < since:
            problems.append(Finding(path, "stale", "no rule of the run rewrote it"))
            continue
        old = comparable(_git(repo, "show", f"{ref}:{path}"))
        new = comparable(f.read_text(encoding="utf-8"))
        if old != new:
            problems.append(Finding(path, "differs", _first_difference(old, new)))
        else:
            equal += 1
    for path in sorted(set(present) - set(tracked)):
        if not path.startswith(NOT_PIPELINE):
            problems.append(Finding(path, "unpublished", "written by the run, not committed"))
    return problems, skipped, equal


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m dcfpb.report_check", description=__doc__.splitlines()[0])
    ap.add_argument("--repo", default=".", help="checkout whose reports/ a run just rewrote (default: .)")
    ap.add_argument("--ref", default="HEAD", help="git revision holding the published tables (default: HEAD)")
    ap.add_argument(
        "--since",
        type=float,
        default=None,
        help="UNIX time the run started: a table older than this was not regenerated",
    )
    args = ap.parse_args(argv)
    try:
        problems, skipped, equal = check(args.repo, args.ref, args.since)
    except subprocess.CalledProcessError as exc:
        print(f"report check: git failed in {args.repo}: {exc.stderr.strip()}", file=sys.stderr)
        return 2
    for p in problems:
        print(p)
    for s in skipped:
        print(f"skipped: {s} (optional stage, run-dependent timings)")
    print(f"report tables: {equal} equal to the committed ones, {len(problems)} not; {len(skipped)} skipped")
    if problems:
        print(
            "Regenerate with `snakemake --cores 2` and commit reports/ with the code that made them.", file=sys.stderr
        )
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
