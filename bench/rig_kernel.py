"""Speed of the virtual rig's kernel (``dcfpb.lab.kernels.rig_kernel``), against another code version.

    python bench/rig_kernel.py [--against REV] [--rounds 3] [--repeat 5]

Two tests a diagnosis run is made of: a 1D sinusoid on the x-z strip and a 2D circular orbit on the
x-y-z plate, every rig effect on (breakaway, wear, blended yield surface, patch temperature, sensor lag).
Each code version (this checkout, and ``REV`` in a temporary git worktree) runs in its own interpreter
with its own numba cache; versions alternate for ``--rounds`` rounds, each timing ``--repeat`` calls after a
warm-up call.  Prints the median seconds per call of each version, the ratio this / REV (below 1: this
checkout is faster) and the largest difference between the two versions' outputs (0 when an edit only
moved code into helpers).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]

CHILD = r"""
import json, math, sys, time
import numpy as np
from dcfpb.lab import kernels as RK
from dcfpb.lab.rig import RigConfig, kernel_inputs

repeat, out = int(sys.argv[1]), sys.argv[2]
cfg = RigConfig(breakaway=0.3, wear_per_m=-0.05, coupling=0.6, heat_resolution=0.5, sensor_tau_s=0.05)
cases = {}
t = np.arange(0.0, 20.0, 0.002)
ux = 300.0 * np.sin(2 * math.pi * t / 4.0)
cases["1d_strip"] = (t, ux, np.zeros_like(ux), False)
t = np.arange(0.0, 20.0, 0.004)
cases["2d_orbit"] = (t, 200.0 * np.cos(2 * math.pi * t / 4.0), 200.0 * np.sin(2 * math.pi * t / 4.0), True)
result, hists = {}, {}
for name, (t, ux, uy, two_d) in cases.items():
    n_load = np.full(ux.size, 20.0 * math.pi * cfg.phi_mm**2 / 4.0)
    par, law, hz = kernel_inputs(cfg.replace(dt_s=float(t[1] - t[0])), ux, uy, n_load, 20.0, 0.0, two_d)
    hist, _ = RK.rig_kernel(ux, uy, n_load, par, law, hz)  # warm-up: compile or load the cache
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        hist, _ = RK.rig_kernel(ux, uy, n_load, par, law, hz)
        times.append(time.perf_counter() - t0)
    result[name] = {"s": times, "steps": int(ux.size), "cells": int(par[RK.R_NX] * par[RK.R_NY] * hz.size)}
    hists[name] = hist
np.savez(out, **hists)
print(json.dumps(result))
"""


def run_version(src: Path, cache: Path, repeat: int, out: Path) -> dict:
    env = {**os.environ, "PYTHONPATH": str(src), "DCFPB_NUMBA_CACHE_DIR": str(cache)}
    done = subprocess.run(
        [sys.executable, "-c", CHILD, str(repeat), str(out)], env=env, check=True, capture_output=True, text=True
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--against", default="HEAD", help="git revision to compare with (default HEAD)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="dcfpb-rig-") as tmp:
        tmp = Path(tmp)
        rev_dir = str(tmp / "rev")
        subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", rev_dir, args.against], check=True)
        try:
            versions = {"this": REPO / "src", args.against: tmp / "rev" / "src"}
            times = {v: {} for v in versions}
            for _ in range(args.rounds):
                for v, src in versions.items():
                    res = run_version(src, tmp / f"cache-{v}", args.repeat, tmp / f"{v}.npz".replace("/", "_"))
                    for case, r in res.items():
                        times[v].setdefault(case, []).extend(r["s"])
                        times[v].setdefault("_size", {})[case] = (r["steps"], r["cells"])
            this, rev = (np.load(tmp / f"{v}.npz".replace("/", "_")) for v in versions)
            print(f"rig_kernel: this checkout against {args.against}; median of {args.rounds} x {args.repeat} calls")
            print("| test | steps | plate cells | this s | rev s | ratio this / rev | max abs difference |")
            print("|---|---|---|---|---|---|---|")
            for case in this.files:
                a = statistics.median(times["this"][case])
                b = statistics.median(times[args.against][case])
                diff = float(np.nanmax(np.abs(this[case] - rev[case])))
                steps, cells = times["this"]["_size"][case]
                print(f"| {case} | {steps} | {cells} | {a:.4f} | {b:.4f} | {a / b:.3f} | {diff:.3g} |")
        finally:
            subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(tmp / "rev")], check=True)


if __name__ == "__main__":
    main()
