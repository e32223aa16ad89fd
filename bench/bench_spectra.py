"""Spectra-grid benchmark: runs/s of the batch kernel on this machine.

    python bench/bench_spectra.py                 # whole default grid, all classes, simplified, 2 threads
    python bench/bench_spectra.py --precise       # + the precise model for NF65 (Figs 4-4/4-5)
    python bench/bench_spectra.py --quick         # 2 records per class, 3 x 3 grid
    python bench/bench_spectra.py --serial-check  # also time the serial twin (simulate_sdof) on 20 jobs

One run = one SDOF analysis (1D, 2D or eta_T) of one record on one bearing;
each grid cell of each record is 3 runs.  The kernel is compiled (or loaded
from numba's cache) before timing.  Records: the embedded FEMA P695 set, unscaled.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--precise", action="store_true", help="also run the precise model for NF65")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--serial-check", action="store_true")
    args = ap.parse_args()

    from dcfpb.spectra import batch as B
    from dcfpb.spectra.cube import compute_spectra
    from dcfpb.spectra.grid import SpectraGrid
    from dcfpb.spectra.records import class_records, load_pairs

    classes = ["NF65", "NF70", "NF75", "SD", "LD"]
    cr = class_records([None], classes, records_per_class=2 if args.quick else None)
    grid_kw = dict(mu_n=(0.03, 0.06, 0.09), Tb_s=(3, 6, 9)) if args.quick else {}
    n_rec = sum(len(v) for v in cr.members.values())
    print(
        f"records: {n_rec} ({', '.join(f'{k} {len(v)}' for k, v in cr.members.items())}; empty: "
        f"{', '.join(cr.empty) or 'none'})"
    )

    # compile / load the kernel outside the timing
    tiny = SpectraGrid(mu_n=(0.03,), Tb_s=(3,), models=("simplified", "precise"), grid_extent_mm=100.0)
    warm = class_records([None], ["NF65"], records_per_class=1)
    compute_spectra(warm, tiny, precise_classes=["NF65"], threads=args.threads)

    passes = [("simplified, all classes", SpectraGrid(models=("simplified",), **grid_kw), [])]
    if args.precise:
        nf = class_records([None], ["NF65"], records_per_class=2 if args.quick else None)
        passes.append(("precise, NF65", SpectraGrid(models=("precise",), **grid_kw), ["NF65"], nf))
    for item in passes:
        label, grid, precise = item[:3]
        recs = item[3] if len(item) > 3 else cr
        t0 = time.perf_counter()
        ds = compute_spectra(recs, grid, precise_classes=precise, threads=args.threads)
        wall = time.perf_counter() - t0
        print(
            f"{label}: {ds.attrs['n_runs']} runs ({len(grid.mu_n)} mu_n x {len(grid.Tb_s)} Tb x 1D/2D/eta_T) "
            f"in {ds.attrs['runtime_s']:.1f} s on {ds.attrs['threads']} thread(s): "
            f"{ds.attrs['runs_per_s']:.1f} runs/s, "
            f"{ds.attrs['steps_per_s'] / 1e6:.2f} M steps/s; wall incl. mu0 calibration {wall:.1f} s"
        )

    if args.serial_check:
        grid = SpectraGrid(models=("simplified",))
        pairs = load_pairs(cr)[:4]
        records = [(r.acc_c1_g, r.acc_c2_g, r.dt_s) for _, _, r in pairs]
        from dcfpb.bearing.model import BearingModel, radius_from_period

        models = [BearingModel(phi_mm=100, Rs_mm=radius_from_period(tb), mu0=0.1) for tb in (3, 4, 5, 6, 7)]
        job_rec = [j % len(records) for j in range(20)]
        models = [models[j % len(models)] for j in range(20)]
        t0 = time.perf_counter()
        ref = B.batch_reference(records, job_rec, models, grid.dt_s)
        t_ser = time.perf_counter() - t0
        packed = B.pack_records(records, grid.dt_s)
        t0 = time.perf_counter()
        got = B.run_batch(packed, job_rec, models, grid.dt_s)
        t_par = time.perf_counter() - t0
        same = np.array_equal(got, ref, equal_nan=True)
        print(
            f"serial twin (3 simulate_sdof per job): {60 / t_ser:.1f} runs/s; batch kernel: {60 / t_par:.1f} runs/s "
            f"(x{t_ser / t_par:.1f}); identical results: {same}"
        )


if __name__ == "__main__":
    main()
