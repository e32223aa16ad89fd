"""Numba's on-disk cache, keyed by every source file a kernel is compiled from.

``numba.njit(cache=True)`` checks only the file of the cached function itself.  A kernel in
``kernels.py`` that calls ``friction.friction_coefficient`` holds a compiled copy of it, and
numba would keep loading that copy after ``friction.py`` changed.  Here every kernel module's
cache lives in a directory named after a hash of the code of the module *and* of everything it
imports inside ``dcfpb`` (``dcfpb.audit.code_hash.module_closure``; comments and docstrings do not
count): an edit anywhere in that closure lands in a new, empty directory and the kernels are
compiled again; going back to the old code finds the old directory.  Different code versions
never share a file, so checkouts on nodes that share a file system cannot mix machine code.

Use ``from dcfpb.audit.numba_cache import njit`` in place of ``from numba import njit`` in every module
that defines a kernel (``KERNEL_MODULES``; a test checks the list against the package).

Where the cache goes (first that applies): ``$DCFPB_NUMBA_CACHE_DIR``; ``$NUMBA_CACHE_DIR/dcfpb``;
``<package>/__pycache__/numba`` if writable; ``$XDG_CACHE_HOME/dcfpb/numba`` (``~/.cache``).
Per kernel module the ``KEEP`` most recently used versions are kept; older ones are deleted
when a new version is created.  ``kernel_hash()`` is the short hash of all kernel sources that
provenance records carry, so an auditor can tell which machine code made a number.
"""

from __future__ import annotations

import functools
import json
import os
import shutil
import tempfile
import warnings
from pathlib import Path

import numba
import numpy as np

from . import code_hash, job_profile
from .kernel_key import KERNEL_MODULES, _module_manifest, kernel_hash, kernel_keys, module_key

KEEP = 4
MANIFEST = "sources.json"

__all__ = ["njit", "kernel_hash", "kernel_keys", "cache_root", "KERNEL_MODULES"]


def _writable(path: Path) -> bool:
    try:
        path.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError:
        return False
    return True


@functools.cache
def cache_root() -> Path:
    """Directory holding one sub-directory per kernel module and code version (see module doc)."""
    if os.environ.get("DCFPB_NUMBA_CACHE_DIR"):
        return Path(os.environ["DCFPB_NUMBA_CACHE_DIR"]).expanduser().resolve()
    candidates = []
    if numba.config.CACHE_DIR:
        candidates.append(Path(numba.config.CACHE_DIR).expanduser().resolve() / "dcfpb")
    candidates.append(code_hash._package_dir() / "__pycache__" / "numba")
    xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    candidates.append(Path(xdg) / "dcfpb" / "numba")
    for c in candidates:
        if _writable(c):
            return c
    return candidates[-1]


@functools.cache
def module_cache_dir(module: str) -> Path:
    """Cache directory of ``module`` at its current code; created, recorded and pruned on first use."""
    key, sources = _module_manifest(module)
    root = cache_root()
    path = root / f"{module}-{key}"
    fresh = not path.is_dir()
    path.mkdir(parents=True, exist_ok=True)
    os.utime(path)  # most recently used: pruning goes by this time
    if fresh:
        manifest = {
            "module": module,
            "key": key,
            "numba": numba.__version__,
            "numpy": np.__version__,
            "sources": sources,
        }
        tmp = path / f".{MANIFEST}.{os.getpid()}"
        tmp.write_text(json.dumps(manifest, indent=1, sort_keys=True), encoding="utf-8")
        os.replace(tmp, path / MANIFEST)
        _prune(root, module, keep=KEEP)
    return path


def _prune(root: Path, module: str, keep: int) -> list[Path]:
    """Delete all but the ``keep`` most recently used cache versions of ``module``; return those removed."""
    versions = []
    for d in root.glob(f"{module}-*"):
        rest = d.name[len(module) + 1 :]
        if d.is_dir() and len(rest) == 16 and all(c in "0123456789abcdef" for c in rest):
            try:
                versions.append((d.stat().st_mtime, d))
            except FileNotFoundError:  # pruned meanwhile by another process
                continue
    versions.sort(reverse=True)
    removed = [d for _, d in versions[keep:]]
    for d in removed:
        shutil.rmtree(d, ignore_errors=True)
    return removed


# --------------------------------------------------------------------------- numba hook
try:
    from numba.core.caching import (
        CompileResultCacheImpl,
        FunctionCache,
        _CacheLocator,
        _SourceFileBackedLocatorMixin,
    )
except ImportError:  # pragma: no cover - numba reorganised its cache internals
    FunctionCache = None
else:

    class KernelCacheLocator(_SourceFileBackedLocatorMixin, _CacheLocator):
        """numba cache locator: the kernel module's directory for its current code version."""

        def __init__(self, py_func, py_file):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            self._key = module_key(py_func.__module__)
            self._cache_path = str(module_cache_dir(py_func.__module__))

        def get_cache_path(self):
            return self._cache_path

        def get_source_stamp(self):
            # The file's own hash (numba's stamp) and the closure key: an index written for other
            # code is discarded even if it were found in this directory.
            return (super().get_source_stamp(), self._key)

        @classmethod
        def from_function(cls, py_func, py_file):
            if py_func.__module__ not in KERNEL_MODULES:
                return None
            return super().from_function(py_func, py_file)

    class _KernelCacheImpl(CompileResultCacheImpl):
        _locator_classes = [KernelCacheLocator]

    class KernelFunctionCache(FunctionCache):
        _impl_class = _KernelCacheImpl


def _attach_cache(dispatcher) -> None:
    if FunctionCache is None:  # pragma: no cover
        warnings.warn(
            "numba's cache internals changed: dcfpb kernels run uncached (correct, but compiled on every run)",
            RuntimeWarning,
            stacklevel=3,
        )
        return
    if dispatcher.py_func.__module__ not in KERNEL_MODULES:
        raise RuntimeError(
            f"{dispatcher.py_func.__module__}.{dispatcher.py_func.__name__}: a cached kernel's "
            "module must be listed in dcfpb.audit.numba_cache.KERNEL_MODULES"
        )
    dispatcher._cache = KernelFunctionCache(dispatcher.py_func)


def njit(*args, cache: bool = False, **options):
    """``numba.njit`` whose ``cache=True`` uses the closure-keyed cache of this module."""

    def wrap(fn):
        dispatcher = numba.njit(**options)(fn)
        if cache:
            _attach_cache(dispatcher)
        if job_profile.enabled():
            dispatcher = job_profile.timed(dispatcher)
        return dispatcher

    if args and callable(args[0]) and len(args) == 1 and not options:
        return wrap(args[0])
    if args:
        raise TypeError("dcfpb.audit.numba_cache.njit takes keyword options only (cache=True, parallel=True, ...)")
    return wrap
