"""Atomic writers of every output, each with its provenance (netCDF attributes or a JSON sidecar)."""

from __future__ import annotations

import contextlib
import errno
import json
import os
import signal
import socket
import stat
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from .record import _CHUNK, PREFIX, SIDECAR_SUFFIX, netcdf_content_sha256, provenance_record, sha256_file


# --------------------------------------------------------------------------- atomic writing
class OutputPathError(ValueError):
    """An output that must not be written: an input of the same step, a device, a directory, ..."""


class OutputSpaceError(OSError):
    """The disk filled up while an output was written (nothing of it is left behind)."""


NAME_MAX = 255
"""Longest file name (bytes) most file systems take (``os.pathconf(folder, "PC_NAME_MAX")`` where it answers)."""

_TEMP_TAIL = 24  # what mkstemp and _temp_head add after the head: pid (<= 7 digits), ".", 8 random, ".tmp"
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


_LIVE: dict[str, bool] = {}  # temporary paths being written by this process -> is a directory
_SIGNALS = ("SIGINT", "SIGTERM")  # always handled
_SIGNALS_UNLESS_IGNORED = ("SIGHUP", "SIGQUIT", "SIGUSR1", "SIGUSR2")  # handled unless ignored (nohup)
_SAVED_HANDLERS: dict[int, Any] = {}
_DEPTH = [0]  # nesting of exit_on_signal blocks in the main thread


def _on_signal(signum, frame) -> None:  # noqa: ARG001 - signal handler signature
    """Remove every temporary output of this process and exit 128 + signum at once.

    No unwinding: an exception raised inside the netCDF/HDF5 writer can leave its lock held (the
    cleanup would wait for it for ever), and one raised inside a Numba kernel surfaces as a
    SystemError traceback.
    """
    import shutil

    removed = bool(_LIVE)
    for tmp, is_dir in list(_LIVE.items()):
        with contextlib.suppress(OSError):
            shutil.rmtree(tmp, ignore_errors=True) if is_dir else os.unlink(tmp)
    try:
        name = signal.Signals(signum).name
    except ValueError:
        name = str(signum)
    note = "; the unfinished output was removed" if removed else ""
    with contextlib.suppress(OSError):
        os.write(2, f"dcfpb: interrupted ({name}){note}\n".encode())
    os._exit(128 + signum)


@contextlib.contextmanager
def exit_on_signal():
    """While the block runs, a terminating signal removes this process's unfinished outputs and exits 128 + signum.

    SIGINT and SIGTERM (130/143) always; SIGHUP, SIGQUIT, SIGUSR1 and SIGUSR2 (129/131/138/140) unless
    they are ignored when the block starts (``nohup`` ignores SIGHUP: the run then survives a hang-up
    as it would without dcfpb).

    Installed by the ``dcfpb`` command for its whole run and by every atomic writer while it writes
    (main thread only: signals are delivered there); the previous handlers come back afterwards.
    """
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if _DEPTH[0] == 0:
        for sig_name in (*_SIGNALS, *_SIGNALS_UNLESS_IGNORED):
            sig = getattr(signal, sig_name, None)
            if sig is None:  # not on this platform
                continue
            with contextlib.suppress(ValueError, OSError):
                if sig_name in _SIGNALS_UNLESS_IGNORED and signal.getsignal(sig) == signal.SIG_IGN:
                    continue
                _SAVED_HANDLERS[sig] = signal.signal(sig, _on_signal)
    _DEPTH[0] += 1
    try:
        yield
    finally:
        _DEPTH[0] -= 1
        if _DEPTH[0] == 0:
            for sig, handler in list(_SAVED_HANDLERS.items()):
                with contextlib.suppress(ValueError, OSError, TypeError):
                    signal.signal(sig, handler)
                _SAVED_HANDLERS.pop(sig, None)


@contextlib.contextmanager
def _removed_on_signal(tmp: str | os.PathLike, is_dir: bool = False):
    """While the block runs, a terminating signal removes ``tmp`` (and any other unfinished output) and exits."""
    key = os.fspath(tmp)
    with exit_on_signal():
        _LIVE[key] = is_dir
        try:
            yield
        finally:
            _LIVE.pop(key, None)


def _temp_head(path: Path) -> str:
    """``.<name>.<host>-``, the start of every temporary name of ``path`` on this host.

    Kept within NAME_MAX with what follows (pid, mkstemp's random part, ``.tmp``): a name or host too
    long for that is cut and its sha256 (first 12 hex digits) appended, the same in every process.
    """
    import hashlib

    host = socket.gethostname().replace(".", "_") or "host"
    room = _name_max(path.parent) - _TEMP_TAIL
    head = f".{path.name}.{host}-"
    if len(os.fsencode(head)) <= room:
        return head
    host = host[:32]
    name = os.fsencode(path.name)
    digest = hashlib.sha256(name).hexdigest()[:12]
    keep = max(room - len(os.fsencode(f"..{host}-~{digest}")), 0)
    short = name[:keep].decode("utf-8", "ignore")  # whole characters only
    return f".{short}~{digest}.{host}-"


def _temp_prefix(path: Path) -> str:
    """``.<name>.<host>-<pid>.``: unique per writer with ``mkstemp``; host and pid let a later writer
    remove what a killed one (SIGKILL) left behind."""
    return f"{_temp_head(path)}{os.getpid()}."


def _remove_stale_temps(path: Path) -> None:
    """Remove temporary files of ``path`` left by writers on this host that no longer run."""
    import shutil

    head = _temp_head(path)
    with contextlib.suppress(OSError):
        for entry in os.scandir(path.parent):
            name = entry.name
            if not (name.startswith(head) and name.endswith((".tmp", ".old"))):
                continue
            pid = name[len(head) :].split(".", 1)[0]
            if not pid.isdigit() or int(pid) == os.getpid():
                continue
            try:
                os.kill(int(pid), 0)
                continue  # still running
            except ProcessLookupError:
                pass
            except OSError:
                continue  # exists, owned by someone else
            with contextlib.suppress(OSError):
                shutil.rmtree(entry.path) if entry.is_dir(follow_symlinks=False) else os.unlink(entry.path)


def _space_error(exc: BaseException, path: Path) -> OutputSpaceError | None:
    """An OutputSpaceError if ``exc`` (or what caused it) is a full disk, else None.

    The netCDF/HDF5 library reports a full disk as a bare ``RuntimeError: NetCDF: HDF error``:
    a failed write with less than 1 MiB free in the folder counts as a full disk too.
    """
    import shutil

    full = False
    seen: BaseException | None = exc
    while seen is not None and not full:
        full = isinstance(seen, OSError) and seen.errno in (errno.ENOSPC, errno.EDQUOT)
        seen = seen.__cause__ or seen.__context__
    if not full and isinstance(exc, Exception):
        with contextlib.suppress(OSError):
            full = shutil.disk_usage(path.parent).free < _CHUNK
    return OutputSpaceError(errno.ENOSPC, f"no space left on {path.parent} writing {path}") if full else None


def _make_parent(path: Path) -> None:
    """Create the folders above ``path``; OutputPathError (one line) if one of them is a file or may not be made."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        blocker = path.parent
        while blocker != blocker.parent and not (os.path.lexists(blocker) and not os.path.isdir(blocker)):
            blocker = blocker.parent
        raise OutputPathError(
            f"output {_shown(path)}: {_shown(blocker)} is a file, not a directory; expected a folder to write in "
            "(is another output of this step a file of that name?)"
        ) from None
    except PermissionError as exc:
        raise OutputPathError(
            f"output {_shown(path)}: cannot create the folder {_shown(path.parent)} ({exc.strerror})"
        ) from None


def _not_permitted(exc: BaseException, path: Path) -> OutputPathError | None:
    """An OutputPathError if ``exc`` is a PermissionError (a folder or target this process may not change)."""
    if isinstance(exc, PermissionError):
        return OutputPathError(
            f"output {_shown(path)}: cannot write it ({exc.strerror}); expected a file this user may replace in a "
            "writable folder (check its permissions, or chattr -i/-a); nothing was written"
        )
    return None


@contextlib.contextmanager
def atomic_target(path: str | os.PathLike, mode: str | None = None, ready=None):
    """Yield a temporary path next to ``path``; on success ``os.replace`` it onto ``path``.

    On any exception the temporary file is removed and ``path`` is left untouched.
    With ``mode`` an open file object is yielded instead of a path.  ``ready(tmp)``, if
    given, runs on the complete temporary file just before the replace (to hash it).
    The temporary name is unique, so two jobs writing the same output never share it.
    ``path`` must be absent or a regular file (OutputPathError: a device such as ``/dev/null``
    would be replaced by a regular file).  SIGINT/SIGTERM while writing remove the temporary
    file and exit 130/143 (SIGHUP, SIGQUIT ... as ``exit_on_signal``); a full disk raises
    OutputSpaceError ("no space left on DIR writing FILE"); a folder or target this process may not
    change OutputPathError (the temporary file removed).
    """
    path = check_output_path(path)
    _make_parent(path)
    _remove_stale_temps(path)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=_temp_prefix(path), suffix=".tmp")
    except OSError as exc:
        raise (_space_error(exc, path) or _not_permitted(exc, path) or exc) from None
    os.close(fd)
    try:
        with _removed_on_signal(tmp):
            if mode is None:
                yield tmp
            else:
                with open(tmp, mode, encoding=None if "b" in mode else "utf-8", newline=None) as fh:
                    yield fh
                    fh.flush()
                    os.fsync(fh.fileno())
            if ready is not None:
                ready(tmp)
            os.chmod(tmp, 0o644)
            try:
                os.replace(tmp, path)
            except PermissionError as exc:  # a target made immutable meanwhile, a sticky folder ...
                raise _not_permitted(exc, path) from None
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        full = _space_error(exc, path)
        if full is not None:
            raise full from None
        raise


_atomic_target = atomic_target


def _replace_directory(tmp: Path, path: Path) -> None:
    """Put the finished directory ``tmp`` in the place of ``path`` (absent, empty, or a whole earlier output)."""
    import shutil

    try:
        os.replace(tmp, path)  # path absent or an empty directory
    except PermissionError:
        raise
    except OSError:  # a non-empty directory: moved aside, replaced, then removed
        trash = Path(tempfile.mkdtemp(dir=path.parent, prefix=_temp_prefix(path), suffix=".old"))
        os.replace(path, trash / path.name)
        os.replace(tmp, path)
        shutil.rmtree(trash, ignore_errors=True)


@contextlib.contextmanager
def atomic_directory(path: str | os.PathLike):
    """Yield a new empty directory next to ``path``; on success it takes the place of ``path``.

    For a directory output filled by several writers: a killed job leaves at most a hidden
    ``.<name>.*.tmp`` directory, never a half-filled ``path``.  An existing ``path`` is
    replaced as a whole; it must be a directory (OutputPathError otherwise).  Records written
    inside should name the final path as ``output``.  Signals and a full disk as ``atomic_target``.
    """
    import shutil

    path = check_output_path(path, kind="dir")
    _make_parent(path)
    _remove_stale_temps(path)
    try:
        tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=_temp_prefix(path), suffix=".tmp"))
    except OSError as exc:
        raise (_space_error(exc, path) or _not_permitted(exc, path) or exc) from None
    try:
        with _removed_on_signal(tmp, is_dir=True):
            yield tmp
            os.chmod(tmp, 0o755)
            try:
                _replace_directory(tmp, path)
            except PermissionError as exc:
                raise _not_permitted(exc, path) from None
    except BaseException as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        full = _space_error(exc, path)
        if full is not None:
            raise full from None
        raise


def _hash_into(rec: dict, key: str):
    """A ``ready`` callback storing the sha256 of the finished temporary file in ``rec[key]``."""

    def ready(tmp: str) -> None:
        rec[key] = sha256_file(tmp)

    return ready


def _write_sidecar(path: Path, rec: Mapping[str, Any]) -> None:
    with atomic_target(sidecar_path(path), "w") as fh:
        json.dump(rec, fh, indent=2, sort_keys=True)
        fh.write("\n")


def sidecar_path(path: str | os.PathLike) -> Path:
    """``<path>.provenance.json``."""
    p = Path(path)
    return p.with_name(p.name + SIDECAR_SUFFIX)


def write_netcdf(ds, path: str | os.PathLike, writer=None, **to_netcdf_kwargs) -> Path:
    """Write ``ds`` to ``path`` atomically (temporary file in the same directory + ``os.replace``).

    ``writer(ds, tmp_path)`` replaces ``ds.to_netcdf(tmp_path, **to_netcdf_kwargs)`` (e.g. a
    stage's own writer with its encodings).  A dataset stamped by ``stamp_dataset`` gets
    ``dcfpb_output_sha256`` (``netcdf_content_sha256`` of the written file) and, if it lacks
    one, ``dcfpb_output`` added to the temporary file before it replaces ``path``.
    """
    path = Path(path)
    stamped = PREFIX + "rule" in ds.attrs

    def ready(tmp: str) -> None:
        import netCDF4

        digest = netcdf_content_sha256(tmp)
        with netCDF4.Dataset(tmp, "a") as nc:
            nc.setncattr(PREFIX + "output_sha256", digest)
            if PREFIX + "output" not in nc.ncattrs():
                nc.setncattr(PREFIX + "output", os.fspath(path))

    with atomic_target(path, ready=ready if stamped else None) as tmp:
        if writer is not None:
            writer(ds, tmp)
        else:
            ds.to_netcdf(tmp, **to_netcdf_kwargs)
    return path


def _has_named_index(df) -> bool:
    return any(n is not None for n in df.index.names)


def markdown_table(df, table: str | None = None, float_format: str | None = None) -> str:
    """GitHub-flavoured Markdown table of a DataFrame (no extra dependency such as tabulate).

    Numbers are printed at their column's published precision (``dcfpb.audit.precision``; ``table`` is
    the name of the table the rules are looked up for); ``float_format`` overrides it for a view
    that is not a published table.
    """
    import math

    from ..precision import format_cell

    def fmt(v: Any, col: str) -> str:
        if float_format is not None and isinstance(v, float):
            return "" if math.isnan(v) else float_format.format(v)
        return format_cell(v, col, table).replace("|", "\\|").replace("\n", " ")

    frame = df.reset_index() if _has_named_index(df) else df
    cols = [str(c) for c in frame.columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    for row in frame.itertuples(index=False, name=None):
        lines.append("| " + " | ".join(fmt(v, c) for v, c in zip(row, cols, strict=True)) + " |")
    return "\n".join(lines) + "\n"


def write_table(
    df,
    path: str | os.PathLike,
    rule: str,
    config_subset: Any,
    inputs: Sequence[str | os.PathLike] | None,
    title: str | None = None,
    markdown: bool = True,
) -> dict:
    """Write a table as ``path`` (CSV) + ``path.with_suffix('.md')`` (Markdown) + a provenance sidecar.

    The Markdown twin ends with an HTML comment naming commit, rule and config hash (no timestamp,
    so reruns with identical inputs produce identical files); ``markdown=False`` skips the twin.
    The sidecar, written last, holds the sha256 of the CSV (``output_sha256``) and of the whole
    ``.md`` file, footer included (``markdown_sha256``).  Returns the provenance record.
    """
    path = Path(path)
    if path.suffix.lower() != ".csv":
        raise ValueError(f"write_table: {path} must end in .csv (the Markdown twin gets .md)")
    from ..precision import published_frame

    rec = provenance_record(rule, config_subset, inputs, output=path)
    text = published_frame(df, table=path.stem)
    with atomic_target(path, "w", ready=_hash_into(rec, "output_sha256")) as fh:
        text.to_csv(fh, index=False)
    if markdown:
        md = (f"# {title}\n\n" if title else "") + markdown_table(df, table=path.stem) + _md_footer(rec)
        with atomic_target(path.with_suffix(".md"), "w", ready=_hash_into(rec, "markdown_sha256")) as fh:
            fh.write(md)
    _write_sidecar(path, rec)
    return rec


def _md_footer(rec: Mapping[str, Any]) -> str:
    dirty = {True: "+dirty", False: "", None: ""}[rec.get("git_dirty")]
    return (
        f"\n<!-- dcfpb {rec['dcfpb_version']} commit {rec['git_commit']}{dirty} rule {rec['rule']} "
        f"config sha256 {rec['config_sha256'][:12]}; full provenance: dcfpb provenance FILE -->\n"
    )


def write_text(
    text: str, path: str | os.PathLike, rule: str, config_subset: Any, inputs: Sequence[str | os.PathLike] | None
) -> dict:
    """Write a text/Markdown report atomically with a provenance sidecar; returns the record."""
    path = Path(path)
    rec = provenance_record(rule, config_subset, inputs, output=path)
    with atomic_target(path, "w", ready=_hash_into(rec, "output_sha256")) as fh:
        fh.write(text)
    _write_sidecar(path, rec)
    return rec


def stamp_file(
    path: str | os.PathLike,
    rule: str,
    config_subset: Any,
    inputs: Sequence[str | os.PathLike] | None,
    output: str | os.PathLike | None = None,
) -> dict:
    """Write the provenance sidecar (with the file's sha256) of a file an atomic writer has produced.

    ``output``: the path to record if it differs from ``path`` (a file inside an
    ``atomic_directory`` records its final path).
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"stamp_file: {path} does not exist")
    rec = provenance_record(rule, config_subset, inputs, output=path if output is None else output)
    rec["output_sha256"] = sha256_file(path)
    _write_sidecar(path, rec)
    return rec


def save_figure(
    fig,
    path: str | os.PathLike,
    rule: str,
    config_subset: Any,
    inputs: Sequence[str | os.PathLike] | None,
    dpi: int = 150,
    **savefig_kwargs,
) -> dict:
    """Save a matplotlib figure atomically (PNG by default) with a provenance sidecar; returns the record.

    The PNG carries commit/rule/config hash as text metadata too; no timestamp is embedded, so an
    identical figure gives an identical file.
    """
    path = Path(path)
    rec = provenance_record(rule, config_subset, inputs, output=path)
    fmt = savefig_kwargs.pop("format", path.suffix.lstrip(".") or "png")
    meta = savefig_kwargs.pop("metadata", {})
    if fmt == "png":
        meta = {
            "Software": f"dcfpb {rec['dcfpb_version']}",
            "Comment": f"commit {rec['git_commit']} rule {rec['rule']} config sha256 {rec['config_sha256']}",
            **meta,
        }
    with atomic_target(path, ready=_hash_into(rec, "output_sha256")) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi, metadata=meta, **savefig_kwargs)
    _write_sidecar(path, rec)
    return rec
