"""Output-path checks: whether a path may be written, and whether a step's outputs and inputs are distinct files."""

from __future__ import annotations

import os
import stat
from collections.abc import Iterable
from pathlib import Path


class OutputPathError(ValueError):
    """An output that must not be written: an input of the same step, a device, a directory, ..."""


NAME_MAX = 255
"""Longest file name (bytes) most file systems take (``os.pathconf(folder, "PC_NAME_MAX")`` where it answers)."""

_FS_IOC_GETFLAGS = 0x80086601  # Linux ioctl: the inode flags chattr sets
_FS_IMMUTABLE_FL, _FS_APPEND_FL = 0x10, 0x20


def _shown(path: str | os.PathLike) -> str:
    """``path`` as printable text: bytes that are no UTF-8 (surrogate escapes) shown as ``\\xNN``."""
    raw = os.fspath(path)
    if isinstance(raw, bytes):
        raw = os.fsdecode(raw)
    return raw.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")


def _name_max(folder: str | os.PathLike) -> int:
    """NAME_MAX of the file system ``folder`` (or its nearest existing ancestor) lies on."""
    f = Path(folder)
    while True:
        try:
            return int(os.pathconf(f, "PC_NAME_MAX")) or NAME_MAX
        except (OSError, ValueError, AttributeError):
            if f == f.parent:
                return NAME_MAX
            f = f.parent


def _chattr_flags(path: Path) -> int:
    """The immutable/append-only flags (``chattr +i`` / ``+a``) of an existing regular file; 0 if unknown."""
    import sys

    if not sys.platform.startswith("linux"):
        return 0
    try:
        import fcntl
        import struct

        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOFOLLOW", 0))
    except (OSError, ImportError):
        return 0
    try:
        buf = fcntl.ioctl(fd, _FS_IOC_GETFLAGS, struct.pack("l", 0))
        return struct.unpack("l", buf)[0] & (_FS_IMMUTABLE_FL | _FS_APPEND_FL)
    except OSError:  # a file system without inode flags
        return 0
    finally:
        os.close(fd)


def check_output_path(path: str | os.PathLike, label: str = "output", kind: str = "file") -> Path:
    """``path`` as a Path; OutputPathError (naming ``label`` and the file) unless it may be written.

    Refused, before any work: an empty name; a name that is no UTF-8 (the netCDF and YAML writers
    could not store it); for ``kind="file"`` a name ending in a separator, ``.`` or ``..`` (a folder),
    a file name longer than the file system's NAME_MAX (255 bytes); an existing path that is a
    symbolic link (the temp-and-rename writers would replace the link by a regular file; give
    the link's target instead); for ``kind="file"`` an existing directory or any existing file that
    is not a regular file (``/dev/null``, a FIFO, a socket) or that is immutable or append-only
    (``chattr +i`` / ``+a``: it cannot be replaced); for ``kind="dir"`` an existing path that is not
    a directory; a parent that is a file; a folder this process may not write in (``os.access``).
    Missing parent folders are fine (the writers create them).
    """
    raw = os.fspath(path)
    if isinstance(raw, bytes):
        raw = os.fsdecode(raw)
    if raw == "":
        raise OutputPathError(f"{label}: empty file name; expected the path of the {kind} to write")
    shown = _shown(raw)
    try:
        raw.encode("utf-8")
    except UnicodeEncodeError:
        raise OutputPathError(
            f"{label} {shown}: the name is not valid UTF-8; expected a file name in UTF-8 (the outputs record "
            "their own name)"
        ) from None
    if "\0" in raw:
        raise OutputPathError(f"{label} {shown}: the name contains a NUL byte; expected a file name")
    last = raw.replace(os.altsep or os.sep, os.sep).rsplit(os.sep, 1)[-1]
    if kind == "file" and last in ("", ".", ".."):
        end = "a separator" if last == "" else repr(last)
        raise OutputPathError(f"{label} {shown}: ends in {end}; expected a file name, got a folder")
    p = Path(raw)
    folder = p.parent
    while not os.path.lexists(folder) and folder != folder.parent:
        folder = folder.parent
    longest = _name_max(folder)
    for part in p.parts:
        size = len(os.fsencode(part))
        if size > longest:
            what = "the file name" if part == p.name and kind == "file" else f"the folder name {_shown(part)[:40]}..."
            raise OutputPathError(
                f"{label} {shown[:80]}...: {what} is {size} bytes long; expected at most {longest} bytes (the "
                "file system's limit on one name)"
            )
    try:
        lst = os.lstat(p)
    except (FileNotFoundError, NotADirectoryError):
        lst = None
    except OSError as exc:
        raise OutputPathError(f"{label} {shown}: cannot check it ({exc.strerror or exc})") from None
    if lst is not None and stat.S_ISLNK(lst.st_mode):
        raise OutputPathError(
            f"{label} {shown}: is a symbolic link (to {_shown(os.readlink(p))}); expected a file name that is no "
            "link (writing would replace the link by a file): give the link's target"
        )
    if lst is not None:
        if kind == "dir":
            if not stat.S_ISDIR(lst.st_mode):
                raise OutputPathError(f"{label} {shown}: exists and is not a directory; expected an output directory")
        elif stat.S_ISDIR(lst.st_mode):
            raise OutputPathError(f"{label} {shown}: is a directory; expected the name of a file to write")
        elif not stat.S_ISREG(lst.st_mode):
            raise OutputPathError(
                f"{label} {shown}: exists and is not a regular file (a device, pipe or socket); expected a file "
                "the output may replace"
            )
        elif _chattr_flags(p):
            raise OutputPathError(
                f"{label} {shown}: is immutable or append-only (chattr +i/+a); expected a file the output may "
                "replace (chattr -i/-a it, or write another file)"
            )
    if not os.path.isdir(folder):
        raise OutputPathError(f"{label} {shown}: {_shown(folder)} is a file, not a directory")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputPathError(f"{label} {shown}: no permission to write in {_shown(folder)}")
    return p


def same_file(a: str | os.PathLike, b: str | os.PathLike) -> bool:
    """Whether two paths name one file (existing: ``os.path.samefile``; else: the resolved paths)."""
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.realpath(a) == os.path.realpath(b)


def _inside(a: str | os.PathLike, b: str | os.PathLike) -> bool:
    """Whether path ``a`` lies below path ``b`` (resolved; neither needs to exist)."""
    ra, rb = Path(os.path.realpath(a)), Path(os.path.realpath(b))
    return ra != rb and ra.is_relative_to(rb)


def check_distinct(
    outputs: Iterable[tuple[str, str | os.PathLike]], inputs: Iterable[tuple[str, str | os.PathLike]] = ()
) -> None:
    """OutputPathError unless every output may be written, is a different file, lies inside no other
    output and none is an input.

    ``outputs`` / ``inputs``: (label, path) pairs, the label being what the user typed (an
    option name).  Every output passes ``check_output_path`` (so do the files a command derives
    from an option, e.g. its provenance sidecars).  An input directory stands for every file below it.
    """
    outs = [(label, p) for label, p in outputs if p is not None and os.fspath(p) != ""]
    for label, p in outs:
        check_output_path(p, label)
    for i, (label, p) in enumerate(outs):
        for other_label, q in outs[:i]:
            if same_file(p, q):
                raise OutputPathError(
                    f"{label} {p}: is also {other_label} {q}; expected two different files (one would be lost)"
                )
            for (a_label, a), (b_label, b) in (((label, p), (other_label, q)), ((other_label, q), (label, p))):
                if _inside(a, b):
                    raise OutputPathError(
                        f"{a_label} {_shown(a)}: lies inside {b_label} {_shown(b)}, another output of this step; "
                        "expected outputs of which none is the folder of another (one would be a file and a folder)"
                    )
    files: list[tuple[str, str | os.PathLike]] = []
    for label, q in inputs:
        if q is None or os.fspath(q) == "":
            continue
        if os.path.isdir(q):
            files += [(label, f) for f in Path(q).rglob("*") if f.is_file()]
        else:
            files.append((label, q))
    for label, p in outs:
        if not os.path.lexists(p):
            continue  # a new file cannot be an input
        for in_label, q in files:
            if os.path.exists(q) and same_file(p, q):
                raise OutputPathError(
                    f"{label} {p}: is the input {in_label} {q}; expected another file (writing it would "
                    "destroy the input)"
                )
