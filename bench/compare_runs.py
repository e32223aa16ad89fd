"""How far two runs' full-precision results lie apart (e.g. native vs ``make check-portable``).

    python bench/compare_runs.py RESULTS_A RESULTS_B

For every netCDF present in both folders (same relative path), prints the largest relative
difference over its floating-point variables, |a - b| / max(|a|, |b|) where either is non-zero,
and the variable it occurs in; then the largest over all files. The published tables round these
numbers to the precision of their quantity (``dcfpb.audit.precision``); this shows how much room that
leaves.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr


def largest_relative_difference(a: xr.Dataset, b: xr.Dataset) -> tuple[float, str]:
    """(largest relative difference, variable) over the float variables both datasets hold."""
    worst, where = 0.0, ""
    for name in sorted(set(a.data_vars) & set(b.data_vars)):
        x, y = a[name], b[name]
        if x.dtype.kind != "f" or x.shape != y.shape:
            continue
        xv, yv = np.asarray(x.values, dtype=float), np.asarray(y.values, dtype=float)
        scale = np.maximum(np.abs(xv), np.abs(yv))
        ok = np.isfinite(xv) & np.isfinite(yv) & (scale > 0)
        if not ok.any():
            continue
        rel = float(np.max(np.abs(xv[ok] - yv[ok]) / scale[ok]))
        if rel > worst:
            worst, where = rel, name
    return worst, where


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root_a, root_b = map(Path, argv)
    overall = (0.0, "")
    for fa in sorted(root_a.rglob("*.nc")):
        fb = root_b / fa.relative_to(root_a)
        if not fb.is_file():
            continue
        with xr.open_dataset(fa) as a, xr.open_dataset(fb) as b:
            rel, var = largest_relative_difference(a, b)
        print(f"{fa.relative_to(root_a)}: largest relative difference {rel:.2e} ({var or '-'})")
        if rel > overall[0]:
            overall = (rel, f"{fa.relative_to(root_a)}:{var}")
    print(f"overall: {overall[0]:.2e} in {overall[1] or '-'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
