"""A PEER NGA-West2 download as the on-line tool delivers it: AT2 files plus ``_SearchResults.csv``.

``_SearchResults.csv`` is PEER's report layout: a block of search criteria, then the section
``-- Summary of Metadata of Selected Records --`` whose table lists one record per line
(``Record Sequence Number``, ``Scale Factor``, ``Tp-Pulse Period (sec)``, ``Earthquake Name``,
``Year``, ``Station Name``, ``Magnitude``, ``Mechanism``, ``Rjb (km)``, ``Rrup (km)``,
``Vs30 (m/sec)``, ``Horizontal-1 Acc. Filename``, ``Horizontal-2 Acc. Filename``,
``Vertical Acc. Filename``, ...), then notes and spectra sections, which are ignored.

PEER's quirks are normal input: names in doubled quotes inside a quoted cell (``""Landers""``), stray spaces around
values and file names, ``-`` for a record without a velocity pulse, vertical files listed but not
downloaded (only the two horizontal components are read), several downloads in one folder (each
``_SearchResults.csv`` below it, and every ``.zip`` as downloaded), and the same record in two
downloads (kept once, from the first download in path order, with a warning).

A row becomes the dict of ``metadata.csv`` columns (see ``dcfpb.ground_motions.peer``), so both
inputs share one validation; messages name the download, its line and PEER's column.
"""

from __future__ import annotations

import csv
import logging
import re
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from dcfpb.ground_motions.errors import GroundMotionInputError

log = logging.getLogger(__name__)

SEARCH_RESULTS = "_SearchResults.csv"
SECTION = "-- Summary of Metadata of Selected Records --"

# PEER column -> metadata.csv column
COLUMNS = {
    "Record Sequence Number": "RSN",
    "Horizontal-1 Acc. Filename": "file_c1",
    "Horizontal-2 Acc. Filename": "file_c2",
    "Magnitude": "M",
    "Mechanism": "mechanism",
    "Rjb (km)": "Rjb_km",
    "Vs30 (m/sec)": "Vs30_m_s",
    "Tp-Pulse Period (sec)": "Tp_s",
    "Earthquake Name": "event",
    "Station Name": "station",
    "Year": "year",
    "Rrup (km)": "Rrup_km",
    "Scale Factor": "scale_factor",
}
REQUIRED = (
    "Record Sequence Number",
    "Horizontal-1 Acc. Filename",
    "Horizontal-2 Acc. Filename",
    "Magnitude",
    "Mechanism",
    "Rjb (km)",
    "Vs30 (m/sec)",
    "Earthquake Name",
    "Station Name",
)
LABELS = {ours: theirs for theirs, ours in COLUMNS.items()}


MAX_AT2_BYTES = 64 * 2**20
"""Largest AT2 file read (an NGA-West2 record is well below 5 MB)."""
MAX_SEARCH_RESULTS_BYTES = 16 * 2**20
"""Largest ``_SearchResults.csv`` read, on disk or unpacked from a zip (PEER's report of a download of 100
records, spectra included, is well below 1 MB): checked before it is read or inflated."""


def _too_large(label: str, size: int, is_: str = ":") -> GroundMotionInputError:
    return GroundMotionInputError(
        f"{label}{is_} {size / 2**20:.0f} MB, above {MAX_SEARCH_RESULTS_BYTES // 2**20} MB: not PEER's "
        f"{SEARCH_RESULTS} of a download"
    )


def _read_search_results(path: Path) -> str:
    """Text of a ``_SearchResults.csv`` on disk: a regular file of at most MAX_SEARCH_RESULTS_BYTES."""
    import stat

    st = path.stat()
    if not stat.S_ISREG(st.st_mode):
        raise GroundMotionInputError(f"{path}: not a regular file: expected PEER's {SEARCH_RESULTS}")
    if st.st_size > MAX_SEARCH_RESULTS_BYTES:
        raise _too_large(str(path), st.st_size)
    return path.read_text(encoding="utf-8-sig", errors="replace")


def _read_inside(folder: Path, name: str, label: str) -> str:
    """Text of the regular file ``name`` inside ``folder`` (see ``Download.read``)."""
    import stat

    if "\x00" in name:  # no file system takes it (os.stat raises ValueError)
        raise GroundMotionInputError(f"{label}: AT2 file name {name!r} holds a NUL byte: expected a file name")
    root = folder.resolve()
    path = folder / name
    if Path(name).is_absolute() or root not in (path.resolve(), *path.resolve().parents):
        raise GroundMotionInputError(
            f"{label}: AT2 file {name!r} lies outside {folder}: expected a file name inside the download's folder"
        )
    try:
        st = path.stat()
    except OSError:
        raise FileNotFoundError(name) from None
    if not stat.S_ISREG(st.st_mode):
        raise GroundMotionInputError(f"{label}: AT2 file {name!r} in {folder} is not a regular file")
    if st.st_size > MAX_AT2_BYTES:
        raise GroundMotionInputError(
            f"{label}: AT2 file {name!r} is {st.st_size / 2**20:.0f} MB, above {MAX_AT2_BYTES // 2**20} MB: "
            "not a record"
        )
    return path.read_text(encoding="utf-8", errors="replace")


@dataclass
class Download:
    """One ``_SearchResults.csv`` and the folder (or zip) whose files it lists."""

    label: str  # for messages: the csv path, or "archive.zip:path/_SearchResults.csv"
    text: str
    folder: Path | None = None  # files next to the csv on disk
    archive: Path | None = None  # or inside this zip, under ``prefix``
    prefix: str = ""
    _names: dict[str, str] = field(default_factory=dict, repr=False)

    def read(self, name: str) -> str:
        """Text of a listed file (AT2), looked up next to the csv: a regular file inside the folder only.

        A name that leaves the folder (an absolute path, ``..``, a link pointing out) or is no regular file
        (a pipe, a device, a folder) is refused without reading it; so is a file above ``MAX_AT2_BYTES``.
        """
        if self.folder is not None:
            return _read_inside(self.folder, name, self.label)
        try:
            with zipfile.ZipFile(self.archive) as zf:
                if not self._names:
                    self._names = {PurePosixPath(n).as_posix(): n for n in zf.namelist()}
                key = (PurePosixPath(self.prefix) / name).as_posix() if self.prefix else name
                if key not in self._names:
                    data = None
                elif zf.getinfo(self._names[key]).file_size > MAX_AT2_BYTES:
                    raise GroundMotionInputError(
                        f"{self.label}: AT2 file {name!r} in {self.archive} unpacks to "
                        f"{zf.getinfo(self._names[key]).file_size / 2**20:.0f} MB, above "
                        f"{MAX_AT2_BYTES // 2**20} MB: not a record"
                    )
                else:
                    data = zf.read(self._names[key])
        except GroundMotionInputError:
            raise
        except ZIP_ERRORS as exc:
            raise GroundMotionInputError(
                f"{self.archive}: AT2 file {name!r} cannot be unpacked ({_reason(exc)}): expected a PEER download "
                "as delivered (download it again)"
            ) from None
        if data is None:
            raise FileNotFoundError(name)
        return data.decode("utf-8", errors="replace")

    @property
    def where(self) -> str:
        """Where the listed files are looked for (for messages)."""
        return str(self.folder) if self.folder is not None else f"{self.archive}:{self.prefix or '/'}"

    @property
    def name(self) -> str:
        """Short name of the download: its folder, or the zip (and folder inside it)."""
        if self.folder is not None:
            return self.folder.name
        return self.archive.name + (f"/{self.prefix}" if self.prefix else "")


def find_downloads(path: str | Path) -> list[Download]:
    """Every PEER download at ``path``: a folder (searched recursively, zips included) or one ``.zip``."""
    path = Path(path)
    if path.is_file() and path.suffix.lower() == ".zip":
        return _zip_downloads(path)
    if not path.is_dir():
        raise GroundMotionInputError(f"{path}: not found: expected a folder of PEER downloads or a PEER .zip")
    found: list[Download] = []
    for f in sorted(path.rglob("*")):
        if f.is_file() and f.name == SEARCH_RESULTS:
            found.append(Download(label=str(f), text=_read_search_results(f), folder=f.parent))
        elif f.is_file() and f.suffix.lower() == ".zip":
            found.extend(_zip_downloads(f))
    return found


ZIP_ERRORS = (zipfile.BadZipFile, zlib.error, EOFError, OSError, NotImplementedError, RuntimeError, ValueError)
"""What a damaged or unusual zip raises (bad headers or CRC, a cut archive, an unknown compression method,
encryption) besides BadZipFile."""


def _reason(exc: Exception) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _zip_downloads(archive: Path) -> list[Download]:
    try:
        with zipfile.ZipFile(archive) as zf:
            names = sorted(n for n in zf.namelist() if PurePosixPath(n).name == SEARCH_RESULTS)
            for n in names:  # the sizes the archive declares: reading stops at them (a CRC error beyond)
                if zf.getinfo(n).file_size > MAX_SEARCH_RESULTS_BYTES:
                    raise _too_large(f"{archive}:{n}", zf.getinfo(n).file_size, " unpacks to")
            out = [
                Download(
                    label=f"{archive}:{n}",
                    text=zf.read(n).decode("utf-8-sig", errors="replace"),
                    archive=archive,
                    prefix=str(PurePosixPath(n).parent).strip("."),
                )
                for n in names
            ]
    except GroundMotionInputError:
        raise
    except ZIP_ERRORS as exc:
        raise GroundMotionInputError(
            f"{archive}: not a readable zip file ({_reason(exc)}): expected a PEER download"
        ) from None
    if not out:
        raise GroundMotionInputError(f"{archive}: no {SEARCH_RESULTS} inside: expected a PEER NGA-West2 download")
    return out


def _clean(text: str | None) -> str:
    """PEER cell -> plain text: outer spaces and the doubled quotes around names removed."""
    return (text or "").strip().strip('"').strip()


def parse_search_results(download: Download) -> list[tuple[int, dict[str, str]]]:
    """``(line, row)`` per record of the metadata section; ``row`` keyed like ``metadata.csv``."""
    # lines as a CSV reader counts them (LF, CR LF or CR): str.splitlines would also break at a form feed,
    # a vertical tab or \u2028 and shift the line numbers of the messages
    lines = re.split(r"\r\n|\r|\n", download.text)
    if lines[-1] == "":
        lines.pop()
    start = next((i for i, line in enumerate(lines) if line.strip().strip(",").strip() == SECTION), None)
    if start is None:
        raise GroundMotionInputError(
            f"{download.label}: no '{SECTION}' section: expected PEER's {SEARCH_RESULTS} report"
        )
    if start + 1 >= len(lines):
        raise GroundMotionInputError(f"{download.label}:{start + 1}: the metadata section has no header line")
    try:
        header = [_clean(h) for h in next(csv.reader([lines[start + 1]]))]
        table = list(_table(lines, start + 2))
    except csv.Error as exc:  # e.g. a cell above csv.field_size_limit() (128 KiB): no name is that long
        raise GroundMotionInputError(f"{download.label}: the metadata section is not CSV ({exc})") from None
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise GroundMotionInputError(
            f"{download.label}:{start + 2}: metadata table lacks column(s) "
            f"{', '.join(repr(c) for c in missing)}: expected PEER's NGA-West2 layout"
        )
    index = {name: header.index(name) for name in COLUMNS if name in header}
    rows = []
    for n, cells in table:
        row = {
            ours: _clean(cells[index[theirs]]) if index.get(theirs, len(cells)) < len(cells) else ""
            for theirs, ours in COLUMNS.items()
            if theirs in index
        }
        rows.append((n, row))
    if not rows:
        raise GroundMotionInputError(f"{download.label}:{start + 3}: the metadata section lists no record")
    return rows


def _table(lines: list[str], first: int):
    """``(line, cells)`` of the metadata table from ``lines[first]`` on, up to its first empty row."""
    for n, cells in enumerate(csv.reader(lines[first:]), start=first + 1):
        if not any(c.strip() for c in cells):
            return  # the table ends at the first empty row; notes and spectra follow
        yield n, cells


def download_rows(downloads: list[Download]) -> list[tuple[Download, int, dict[str, str]]]:
    """Rows of all downloads, each RSN once (the first download in path order wins, with a warning)."""
    seen: dict[str, str] = {}
    out = []
    for d in downloads:
        for line, row in parse_search_results(d):
            rsn = row.get("RSN", "")
            if rsn in seen:
                log.warning(
                    "RSN %s is listed in %s and in %s:%d: kept once, from the first", rsn, seen[rsn], d.label, line
                )
                continue
            seen[rsn] = f"{d.label}:{line}"
            out.append((d, line, row))
    return out
