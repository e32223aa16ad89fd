"""Atomic writes: a temporary file or directory next to the output, renamed onto it when complete."""

from __future__ import annotations

import contextlib
import errno
import os
import socket
import tempfile
from pathlib import Path

from .paths import OutputPathError, _name_max, _shown, check_output_path
from .record import _CHUNK
from .signals import _removed_on_signal


class OutputSpaceError(OSError):
    """The disk filled up while an output was written (nothing of it is left behind)."""


_TEMP_TAIL = 24  # what mkstemp and _temp_head add after the head: pid (<= 7 digits), ".", 8 random, ".tmp"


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
