"""Signal handling for writers: a terminating signal removes this process's unfinished outputs and exits."""

from __future__ import annotations

import contextlib
import os
import signal
from typing import Any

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
