"""Parser for PEER NGA-West2 ``.AT2`` acceleration files.

Layout (4 header lines, then the samples, any count per line, whitespace-separated)::

    PEER NGA-West2 STRONG MOTION DATABASE RECORD            <- line 1: free text
    Kobe Japan, 1/16/1995, Nishi-Akashi, 0                   <- line 2: event, date, station, azimuth
    ACCELERATION TIME SERIES IN UNITS OF G                   <- line 3: must name ACCELERATION and G
    NPTS=  4096, DT=   .0100 SEC                             <- line 4: sample count and step (s)
      .1234567E-03  -.2345678E-03 ...

The older NGA-West1 line 4, ``4096    0.01000    NPTS, DT``, is also read.
Every error is an :class:`AT2FormatError` whose message starts ``<file>:<line>:``
and says what was expected (lines are counted as ended by LF or CR LF only).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dcfpb.ground_motions.errors import GroundMotionInputError

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?"
_NGA2 = re.compile(rf"NPTS\s*=\s*(\d+)\s*,?\s*DT\s*=\s*({_NUM})\s*([A-Za-z]+)?", re.IGNORECASE)
DT_UNITS = {"SEC": 1.0, "SECS": 1.0, "S": 1.0, "SECOND": 1.0, "SECONDS": 1.0, "MSEC": 1e-3, "MS": 1e-3}
"""Unit words of the header's DT and their factor to seconds (none given: seconds)."""
_NGA1 = re.compile(rf"^\s*(\d+)\s+({_NUM})\s+NPTS\s*,\s*DT", re.IGNORECASE)
N_HEADER = 4
MAX_NPTS_DIGITS = 12
"""Longest NPTS read (a record has thousands to a few hundred thousand samples)."""


class AT2FormatError(GroundMotionInputError):
    """A malformed AT2 file; the message names the file, the line and what was expected."""


@dataclass
class At2Record:
    """One parsed component: ``acc_g`` (g), ``dt_s`` (s), and the header text lines."""

    path: str
    acc_g: np.ndarray
    dt_s: float
    title: str
    event_line: str

    @property
    def npts(self) -> int:
        return int(self.acc_g.size)


def read_at2(path: str | Path) -> At2Record:
    """Read one AT2 file; raise AT2FormatError (file, line, expectation) on any defect."""
    import stat

    from dcfpb.ground_motions.peer_download import MAX_AT2_BYTES

    path = Path(path)
    try:
        st = path.stat()
        if not stat.S_ISREG(st.st_mode):  # a FIFO would block the read forever
            raise AT2FormatError(f"{path}: not a regular file: expected an AT2 file")
        if st.st_size > MAX_AT2_BYTES:
            raise AT2FormatError(
                f"{path}: {st.st_size / 2**20:.0f} MB, above {MAX_AT2_BYTES // 2**20} MB: not an AT2 record"
            )
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise AT2FormatError(f"{path}: cannot read AT2 file ({exc.strerror or exc})") from exc
    return parse_at2(text, str(path))


def split_lines(text: str) -> list[str]:
    """The lines of ``text`` as a file counts them: ended by LF or CR LF only.

    ``str.splitlines`` also ends a line at a form feed, a vertical tab, a lone CR, \\x1c-\\x1e, \\x85, \\u2028 or
    \\u2029, which would shift every line number after one; here they stay in their line (whitespace between values).
    """
    lines = text.split("\n")
    if lines[-1] == "":
        lines.pop()  # the text ends with its last line's LF
    return [line[:-1] if line.endswith("\r") else line for line in lines]


def parse_at2(text: str, name: str = "<string>") -> At2Record:
    """Parse AT2 text (see module doc); ``name`` is used in error messages (``name:line``, lines ended by LF)."""
    lines = split_lines(text)
    if len(lines) < N_HEADER:
        raise AT2FormatError(
            f"{name}:{len(lines)}: truncated file: expected {N_HEADER} header lines "
            f"(title, event, units, NPTS/DT), found {len(lines)}"
        )
    if not ("ACCEL" in lines[2].upper() and re.search(r"\bG\b", lines[2].upper())):
        raise AT2FormatError(
            f"{name}:3: bad header: expected 'ACCELERATION TIME SERIES IN UNITS OF G', got {lines[2].strip()!r}"
        )
    npts, dt = _parse_npts_dt(lines[3], name)
    values = _parse_values(lines[N_HEADER:], name)
    if values.size < npts:
        raise AT2FormatError(
            f"{name}:{len(lines)}: truncated file: header line 4 says NPTS={npts} but only {values.size} values follow"
        )
    if values.size > npts:
        raise AT2FormatError(
            f"{name}:4: NPTS mismatch: header says NPTS={npts} but {values.size} values "
            f"follow (expected exactly NPTS values)"
        )
    return At2Record(path=name, acc_g=values, dt_s=dt, title=lines[0].strip(), event_line=lines[1].strip())


def _parse_npts_dt(line: str, name: str) -> tuple[int, float]:
    m = _NGA2.search(line) or _NGA1.search(line)
    if not m:
        raise AT2FormatError(
            f"{name}:4: bad header: expected 'NPTS= <integer>, DT= <seconds> SEC', got {line.strip()!r}"
        )
    if len(m.group(1)) > MAX_NPTS_DIGITS:
        raise AT2FormatError(
            f"{name}:4: bad header: NPTS has {len(m.group(1))} digits: expected a sample count "
            f"(at most {MAX_NPTS_DIGITS} digits)"
        )
    npts, dt = int(m.group(1)), float(m.group(2).replace("D", "E").replace("d", "e"))
    unit = m.group(3) if m.re is _NGA2 else None
    if unit is not None:
        if unit.upper() not in DT_UNITS:
            raise AT2FormatError(
                f"{name}:4: bad header: DT unit {unit!r}: expected SEC (seconds) or MSEC (milliseconds)"
            )
        dt *= DT_UNITS[unit.upper()]
    if npts <= 0:
        raise AT2FormatError(f"{name}:4: bad header: expected NPTS > 0, got {npts}")
    if not dt > 0 or not np.isfinite(dt):
        raise AT2FormatError(f"{name}:4: bad header: expected DT > 0 s, got {m.group(2)}")
    return npts, dt


def _parse_values(lines: list[str], name: str) -> np.ndarray:
    out: list[float] = []
    for k, line in enumerate(lines, start=N_HEADER + 1):
        for token in line.split():
            try:
                val = float(token.replace("D", "E").replace("d", "e"))
            except ValueError:
                raise AT2FormatError(
                    f"{name}:{k}: non-numeric value {token!r}: expected a number (acceleration in g)"
                ) from None
            if not np.isfinite(val):
                raise AT2FormatError(f"{name}:{k}: non-finite value {token!r}: expected a finite number")
            out.append(val)
    return np.asarray(out, dtype=np.float64)


def format_at2(acc_g: np.ndarray, dt_s: float, title: str, event_line: str) -> str:
    """Write acc_g (g) as NGA-West2 AT2 text, 5 values per line (used for fixtures and exports).

    Each value takes PEER's 15 columns with a space before it; a negative value with a 3-digit
    exponent takes a 16th, so that it never runs into the value before it.
    """
    acc = np.asarray(acc_g, dtype=np.float64)
    rows = [title, event_line, "ACCELERATION TIME SERIES IN UNITS OF G", f"NPTS= {acc.size:6d}, DT= {dt_s:.4f} SEC"]
    for i in range(0, acc.size, 5):
        rows.append("".join(f" {v:14.7E}" for v in acc[i : i + 5]))
    return "\n".join(rows) + "\n"
