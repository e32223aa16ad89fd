"""Published = computed: compare the committed tables under ``reports/`` with a fresh run's.

After ``snakemake --cores 2 --forceall`` has rewritten ``reports/`` in a checkout, every CSV and
Markdown file that git tracks there is compared with its committed version (``git show REF:path``),
or with the same file under another run's folder (``--against DIR``), ignoring only the provenance
footer lines (``<!-- dcfpb ... -->``; sidecars are not compared).

The comparison is of what is published, not of bytes. Each line is split into cells (a CSV row, a
Markdown table row; a JSON line ``"key": value`` names its key; any other line is one cell of free
text) and each cell into its text and its numbers:

* text (names, verdicts, statuses, units, identifiers such as ``phi100``) must be the same;
* a number agrees within the tolerance of its column (``dcfpb.audit.precision``: one unit of the last digit
  the column's precision keeps, an optimiser's stated tolerance, or none for counts and grid cells
  such as an optimum's mu_n and Tb); in free text, an integer must be the same and a decimal agrees
  within one unit of its last printed digit.

A table whose text or line count changed, or with a number beyond its tolerance, fails, and the
largest deviation is printed with its line and column. A tracked table the run did not rewrite
(older than ``--since``) counts as stale, a table the run wrote that is not committed counts as
unpublished: a number in ``reports/`` is either what the committed code computes, to the precision
the quantity carries, or the check fails naming the file.

``reports/opensees/`` is made by the optional opensees stage (needs openseespy; skipped where it is
not installed) and holds wall-clock timings, which no rerun reproduces: it is listed as skipped, and
the lines that name it (the index row, which says whether this installation runs the stage) are
left out of the comparison.  Usage (``make check-reports``)::

    START=$(date +%s); snakemake --cores 2 --forceall && python -m dcfpb.audit.report_check --since $START
"""

from __future__ import annotations

import argparse
import csv
import difflib
import io
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

from .precision import Precision, cell_columns, free_text_precision, precision_for

SUFFIXES = (".csv", ".md")
NOT_PIPELINE = ("reports/opensees/",)  # optional stage (openseespy), timings differ from run to run
_PROVENANCE_LINE = re.compile(r"^<!-- dcfpb .*-->\s*$")
# A number standing on its own: not part of a word (phi100, T05, fig_4-11, a hex commit).
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")
_JSON_LINE = re.compile(r'^\s*"(?P<key>[^"]+)"\s*:')
_MD_SEPARATOR = re.compile(r"^\|(\s*:?-{3,}:?\s*\|)+\s*$")
HEADER = "\0header"  # the column of a header cell: compared as exact text


@dataclass
class Deviation:
    """One number that moved: where, by how much, and what its column allows."""

    line: int
    column: str | None
    old: str
    new: str
    deviation: float
    tolerance: float

    @property
    def ratio(self) -> float:
        """Deviation in units of the tolerance (inf for an exact quantity that changed)."""
        return self.deviation / self.tolerance if self.tolerance > 0 else (float("inf") if self.deviation else 0.0)

    def __str__(self) -> str:
        col = f", column {self.column}" if self.column else ""
        rel = self.deviation / max(abs(float(self.old)), abs(float(self.new)), 1e-300)
        return (
            f"line {self.line}{col}: committed {self.old} vs fresh {self.new} "
            f"(|diff| {self.deviation:.3g}, relative {rel:.2g}; tolerance {self.tolerance:.3g})"
        )


@dataclass
class Finding:
    path: str
    kind: str  # "differs", "stale", "unpublished", "missing"
    detail: str = ""

    def __str__(self) -> str:
        return f"{self.kind}: {self.path}" + (f" ({self.detail})" if self.detail else "")


@dataclass
class Comparison:
    """The outcome for one table: the first text difference, or the numbers that moved."""

    text_difference: str | None = None
    moved: list[Deviation] = field(default_factory=list)  # every number that differs at all

    @property
    def beyond(self) -> list[Deviation]:
        return [d for d in self.moved if d.deviation > d.tolerance]

    @property
    def ok(self) -> bool:
        return self.text_difference is None and not self.beyond

    def largest(self, among: list[Deviation] | None = None) -> Deviation | None:
        devs = self.moved if among is None else among
        return max(devs, key=lambda d: (d.ratio, d.deviation), default=None)


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=repo, capture_output=True, text=True, check=True).stdout


def comparable(text: str) -> list[str]:
    """Lines of a table or report without its provenance footer lines and lines naming an optional stage."""
    return [
        line.rstrip("\n")
        for line in text.splitlines()
        if not _PROVENANCE_LINE.match(line) and not any(p in line for p in NOT_PIPELINE)
    ]


def _md_cells(line: str) -> list[str]:
    """Cells of a Markdown table row (``\\|`` is a literal bar inside a cell)."""
    inner = line.strip()[1:]
    inner = inner[:-1] if inner.endswith("|") and not inner.endswith("\\|") else inner
    return [c.strip() for c in re.split(r"(?<!\\)\|", inner)]


def cells(lines: list[str], suffix: str) -> list[list[tuple[str | None, str]]]:
    """Per line, its cells as (column name or None, text): CSV rows, Markdown table rows, JSON keys."""
    out: list[list[tuple[str | None, str]]] = []
    if suffix == ".csv":
        rows = list(csv.reader(io.StringIO("\n".join(lines) + "\n")))
        header = rows[0] if rows else []
        for i, row in enumerate(rows):
            if i == 0:
                out.append([(HEADER, c) for c in row])
            else:
                names = cell_columns(header, row)
                out.append([(names[j] if j < len(names) else None, c) for j, c in enumerate(row)])
        return out
    header: list[str] | None = None
    for i, line in enumerate(lines):
        if line.lstrip().startswith("|"):
            row = _md_cells(line)
            nxt = lines[i + 1] if i + 1 < len(lines) else ""
            if _MD_SEPARATOR.match(nxt.strip()):  # a header row
                header = row
                out.append([(HEADER, c) for c in row])
            elif _MD_SEPARATOR.match(line.strip()):
                out.append([(None, line)])
            else:
                cols = header or []
                cols = cell_columns(cols, row)
                out.append([(cols[j] if j < len(cols) else None, c) for j, c in enumerate(row)])
            continue
        header = None
        m = _JSON_LINE.match(line)
        out.append([(m.group("key") if m else None, line)])
    return out


def _skeleton(text: str) -> tuple[str, list[str]]:
    """(text with each number replaced by #, the numbers)."""
    return NUMBER.sub("#", text), NUMBER.findall(text)


def _free_text_tolerance(old: str, new: str, prec: Precision | None = None) -> float:
    """A number of free text: integers exact; a decimal within one unit of its last printed digit
    or, in a report of optimiser outputs (``prec``), within their stated tolerance."""

    def unit(tok: str) -> float | None:
        mant, _, exp = tok.lower().partition("e")
        if "." not in mant:
            return None if not exp else 10.0 ** int(exp)
        return 10.0 ** (-len(mant.split(".")[1]) + (int(exp) if exp else 0))

    units = [u for u in (unit(old), unit(new)) if u is not None]
    if not units:
        return 0.0
    x = max(abs(float(old)), abs(float(new)))
    extra = max(prec.rel_tol * x, prec.abs_tol) if prec is not None else 0.0
    return max(max(units), extra) * (1 + 1e-9)


def compare_text(old_text: str, new_text: str, suffix: str, table: str | None = None) -> Comparison:
    """Compare a committed table (``old_text``) with a fresh one, cell by cell, number by number."""
    old, new = comparable(old_text), comparable(new_text)
    result = Comparison()
    if len(old) != len(new):
        result.text_difference = _first_difference(old, new)
        return result
    old_cells, new_cells = cells(old, suffix), cells(new, suffix)
    text_prec = free_text_precision(table)
    for lineno, (oc, nc) in enumerate(zip(old_cells, new_cells, strict=True), start=1):
        if len(oc) != len(nc):
            result.text_difference = (
                f"line {lineno}: committed {old[lineno - 1][:120]!r} vs fresh {new[lineno - 1][:120]!r}"
            )
            return result
        for (col, otext), (_, ntext) in zip(oc, nc, strict=True):
            (oskel, onums), (nskel, nnums) = _skeleton(otext), _skeleton(ntext)
            if (col == HEADER and otext != ntext) or oskel != nskel or len(onums) != len(nnums):
                where = f"line {lineno}" + (f", column {col}" if col and col != HEADER else "")
                result.text_difference = f"{where}: committed {otext[:120]!r} vs fresh {ntext[:120]!r}"
                return result
            prec = precision_for(col, table) if col is not None else None
            for a, b in zip(onums, nnums, strict=True):
                if a == b:
                    continue
                fa, fb = float(a), float(b)
                tol = prec.tolerance(fa, fb) if prec is not None else _free_text_tolerance(a, b, text_prec)
                result.moved.append(Deviation(lineno, col, a, b, abs(fa - fb), tol))
    return result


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


def table_name(path: str) -> str:
    """The name the precision rules know a table by: its file name without suffix."""
    return Path(path).stem


def check(
    repo: str | Path = ".",
    ref: str = "HEAD",
    since: float | None = None,
    under: str = "reports",
    against: str | Path | None = None,
    moved: dict[str, Deviation] | None = None,
) -> tuple[list[Finding], list[str], int]:
    """(problems, skipped paths, number of tables that agree) for the tables under ``under``.

    The published tables are those git tracks at ``ref``, read from ``ref`` or, with ``against``,
    from that folder (another run's checkout). ``moved``, if given, receives for every table that
    agrees but whose numbers moved within tolerance its largest deviation.
    """
    repo = Path(repo).resolve()
    tracked = [
        p for p in _git(repo, "ls-tree", "-r", "--name-only", ref, "--", under).splitlines() if p.endswith(SUFFIXES)
    ]
    present = sorted(
        str(p.relative_to(repo)) for p in (repo / under).rglob("*") if p.is_file() and p.suffix in SUFFIXES
    )
    problems: list[Finding] = []
    skipped = [p for p in tracked if p.startswith(NOT_PIPELINE)]
    agree = 0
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
        if against is not None:
            ref_file = Path(against) / path
            if not ref_file.is_file():
                problems.append(Finding(path, "missing", f"not in {against}"))
                continue
            old_text = ref_file.read_text(encoding="utf-8")
        else:
            old_text = _git(repo, "show", f"{ref}:{path}")
        res = compare_text(old_text, f.read_text(encoding="utf-8"), Path(path).suffix, table_name(path))
        if res.text_difference is not None:
            problems.append(Finding(path, "differs", res.text_difference))
        elif res.beyond:
            worst = res.largest(res.beyond)
            problems.append(Finding(path, "differs", f"{len(res.beyond)} number(s) beyond tolerance; largest: {worst}"))
        else:
            agree += 1
            if moved is not None and res.moved:
                moved[path] = res.largest()
    for path in sorted(set(present) - set(tracked)):
        if not path.startswith(NOT_PIPELINE):
            problems.append(Finding(path, "unpublished", "written by the run, not committed"))
    return problems, skipped, agree


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m dcfpb.audit.report_check", description=__doc__.splitlines()[0])
    ap.add_argument("--repo", default=".", help="checkout whose reports/ a run just rewrote (default: .)")
    ap.add_argument("--ref", default="HEAD", help="git revision holding the published tables (default: HEAD)")
    ap.add_argument(
        "--against",
        default=None,
        help="compare with the tables of another run's checkout (a folder holding reports/) instead of REF",
    )
    ap.add_argument(
        "--since",
        type=float,
        default=None,
        help="UNIX time the run started: a table older than this was not regenerated",
    )
    ap.add_argument("--moved", action="store_true", help="also list the largest in-tolerance move of each table")
    args = ap.parse_args(argv)
    moved: dict[str, Deviation] = {}
    try:
        problems, skipped, agree = check(args.repo, args.ref, args.since, against=args.against, moved=moved)
    except subprocess.CalledProcessError as exc:
        print(f"report check: git failed in {args.repo}: {exc.stderr.strip()}", file=sys.stderr)
        return 2
    for p in problems:
        print(p)
    for s in skipped:
        print(f"skipped: {s} (optional stage, run-dependent timings)")
    if args.moved:
        for path, dev in sorted(moved.items(), key=lambda kv: -kv[1].ratio):
            print(f"within tolerance: {path} {dev}")
    largest = max(moved.items(), key=lambda kv: kv[1].ratio, default=None)
    print(
        f"report tables: {agree} agree with the committed ones, {len(problems)} do not; {len(skipped)} skipped"
        + (
            f"; {len(moved)} moved within tolerance, largest {largest[1].ratio:.2f} of its tolerance in {largest[0]}"
            if largest
            else ""
        )
    )
    if problems:
        print(
            "Regenerate with `snakemake --cores 2` and commit reports/ with the code that made them.", file=sys.stderr
        )
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
