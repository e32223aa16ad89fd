"""Another machine, simulated on this one: the settings that change the machine code of a run.

The last digits of a float64 result depend on the machine code that computed it: the CPU Numba
compiles the kernels for (fused multiply-add, vector width) and the SIMD loops numpy dispatches
to at run time. A published number must not depend on them (``dcfpb.audit.precision``), and
``make check-portable`` proves it: it reruns the study with

* ``NUMBA_CPU_NAME=generic``: Numba compiles for a generic x86-64 CPU, with no CPU features
  (no AVX, no FMA; numba then sets ``NUMBA_CPU_FEATURES`` to the empty string), and
* ``NPY_DISABLE_CPU_FEATURES``: every SIMD extension numpy could dispatch to on this CPU beyond
  the baseline it was built for (``disabled_simd()``),

and compares the tables with the published ones within their tolerances. The kernels compiled
that way go to their own cache (``NUMBA_CACHE_DIR``), never mixed with the native ones.

On a CPU without AVX-512 these switches change no result at all (no ``fastmath``: LLVM neither
fuses nor reassociates, and numpy's float64 transcendental loops differ only on AVX-512), so the
check also perturbs what the study computes from: ``perturb_records`` moves every acceleration of
the ingested catalogues by one unit in the last place, the size of the difference another libm or
SIMD path makes, and the study is rerun from them (``make check-portable``, ``tests/test_portable.py``).

``python -m dcfpb.audit.machine --disable-features`` prints the list for ``NPY_DISABLE_CPU_FEATURES``;
``--env`` prints the whole setting as ``NAME=value`` lines; ``--perturb FILE...`` perturbs catalogues.
"""

from __future__ import annotations

import argparse
import os
import sys


def disabled_simd() -> list[str]:
    """numpy's dispatch targets this CPU supports beyond numpy's build baseline (e.g. ``X86_V3``)."""
    try:
        from numpy._core import _multiarray_umath as mu
    except ImportError:  # numpy < 2
        from numpy.core import _multiarray_umath as mu
    features = mu.__cpu_features__
    return [f for f in mu.__cpu_dispatch__ if features.get(f)]


def portable_env(cache_dir: str | os.PathLike) -> dict[str, str]:
    """Environment variables that make this machine compute like a generic one.

    ``cache_dir``: Numba's cache for the generic kernels (kept apart from the native cache).
    """
    return {
        "NUMBA_CPU_NAME": "generic",
        "NUMBA_CACHE_DIR": os.fspath(cache_dir),
        "NPY_DISABLE_CPU_FEATURES": " ".join(disabled_simd()),
    }


def perturb_records(path: str | os.PathLike, ulps: int = 1) -> float:
    """Multiply the accelerations (``acc``, g) of an ingested catalogue by 1 + ulps * 2**-52, in place.

    Returns the largest relative change made (about 2.2e-16 per ulp). The file keeps its attributes;
    its modification time makes Snakemake rerun everything computed from it.
    """
    import netCDF4
    import numpy as np

    with netCDF4.Dataset(path, "a") as nc:
        if "acc" not in nc.variables:
            raise ValueError(f"{path}: no variable 'acc' (expected an ingested catalogue)")
        acc = np.asarray(nc["acc"][:].filled(np.nan), dtype=np.float64)
        new = acc * (1.0 + ulps * 2.0**-52)
        nc["acc"][:] = new
    ok = np.isfinite(acc) & (acc != 0)
    return float(np.max(np.abs(new[ok] - acc[ok]) / np.abs(acc[ok]))) if ok.any() else 0.0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m dcfpb.audit.machine", description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--disable-features", action="store_true", help="the value for NPY_DISABLE_CPU_FEATURES")
    g.add_argument("--env", metavar="CACHE_DIR", help="the whole setting, NAME=value per line")
    g.add_argument("--perturb", metavar="CATALOGUE", nargs="+", help="move every acceleration by one ulp")
    args = ap.parse_args(argv)
    if args.perturb:
        for f in args.perturb:
            print(f"{f}: accelerations moved by up to {perturb_records(f):.2e} (relative)")
    elif args.disable_features:
        print(" ".join(disabled_simd()))
    else:
        for k, v in portable_env(args.env).items():
            print(f"{k}={v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
