"""Which code the Numba kernels are compiled from: a key per kernel module, and their combined hash.

A kernel module's key is a hash of the code of the module *and* of everything it imports inside
``dcfpb`` (``dcfpb.audit.code_hash.module_closure``; comments and docstrings do not count) and of
the numba and numpy versions.  ``dcfpb.audit.numba_cache`` names its cache directories after it;
provenance records carry ``kernel_hash()``.  This module does not import numba (a record is made
by every job, most of which run no kernel); the numba version comes from the package metadata.
"""

from __future__ import annotations

import functools
import hashlib
from importlib import metadata

import numpy as np

from . import code_hash

__all__ = ["KERNEL_MODULES", "kernel_hash", "kernel_keys", "module_key"]

KERNEL_MODULES = (
    "dcfpb.bearing.friction",
    "dcfpb.bearing.heat",
    "dcfpb.bearing.kernels",
    "dcfpb.spectra.batch",
    "dcfpb.lab.kernels",
    "dcfpb.code_check.rotd",
)


def module_key(module: str) -> str:
    """16-hex hash of the code ``module`` is compiled from (its dcfpb closure) and numba/numpy versions."""
    return _module_manifest(module)[0]


@functools.cache
def _module_manifest(module: str) -> tuple[str, dict[str, str]]:
    # Computed once per process: the machine code loaded is the one of the code at first use,
    # and provenance must name that one even if the files change during a run.
    files, missing = code_hash.module_closure(module)
    if missing:
        raise ModuleNotFoundError(f"kernel module {module} not found under {code_hash._package_dir()}")
    root = code_hash._package_dir()
    # code_hash.py only computes closures; it puts nothing into machine code
    sources = {
        f.relative_to(root).as_posix(): code_hash.source_digest(f)
        for f in files
        if f.name != "code_hash.py" or f.parent != root
    }
    h = hashlib.sha256(f"numba {metadata.version('numba')} numpy {np.__version__}\0".encode())
    for rel, digest in sorted(sources.items()):
        h.update(f"{rel}\0{digest}\0".encode())
    return h.hexdigest()[:16], sources


def kernel_keys() -> dict[str, str]:
    """``{kernel module: key}`` for every module in ``KERNEL_MODULES``."""
    return {m: module_key(m) for m in KERNEL_MODULES}


def kernel_hash() -> str:
    """16-hex hash over the keys of all kernel modules: which machine code computed a result."""
    h = hashlib.sha256()
    for m, k in sorted(kernel_keys().items()):
        h.update(f"{m}\0{k}\0".encode())
    return h.hexdigest()[:16]
