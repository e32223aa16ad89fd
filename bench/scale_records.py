"""How the study's cost grows with its number of records: job-seconds, memory, DAG build, critical path.

    python bench/scale_records.py [--n 67 130 250] [--cores 2] [--dag records|all] [--out bench/scale_records.md]

A study of N records is the shipped one (the embedded FEMA P695 pairs and the NGA-West2 thesis records)
plus N - N0 *labelled, scaled copies* of the shipped records, read through the user's PEER source
(``ground_motions.peer_dir``): copy k is record ``rows[k % len(rows)]`` (the shipped records with a fault mechanism,
FEMA P695 first; so N = m N0 is m replicas of the shipped mix) times a factor in [0.75, 1.25], RSN 900000 + k,
station "<station> (scaled copy k of RSN r x f)", so no copy can pass for a new record. Each N runs in a
fresh copy of the workflow (the checkout's numba cache, so kernels load rather than compile):

- chunks: ``spectra.record_chunks`` and ``decomposition.database.record_chunks`` grow with N (16 records a
  chunk, at least the default 4), so each job's work stays that of the default study and the jobs, not their
  size, grow with N;
- DAG build: wall seconds of ``snakemake --dry-run`` (median of 2) before the run (the checkpoints' jobs not yet
  known) and after it (the whole DAG);
- the run: ``--dag records`` (default) runs the jobs whose work grows with the records (catalogues,
  spectra cubes, fine selection grid, decomposition database); ``--dag all`` the whole study;
- job-seconds (sum of the ``benchmarks/`` wall seconds), the largest job's peak RSS (``max_rss``), the
  critical path and the ideal speedup (``bench/critical_path.py``), and the slope of job-seconds per record
  (least squares over the N run).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "bench"))
from critical_path import critical_path, dry_run_jobs, wall_s  # noqa: E402

COPY = ("Snakefile", "workflow", "profiles", "config", "data", "src")
RECORD_TARGETS = (
    "results/spectra/spectra.nc",
    "results/spectra/spectra_other_mu0.nc",
    "results/spectra/selection_grid.nc",
    "results/decomposition/database.nc",
)
COPY_RSN0 = 900_000
RECORDS_PER_CHUNK = 16
"""Records per chunk of the spectra, selection and decomposition-database jobs (``spectra.record_chunks`` and
``decomposition.database.record_chunks`` = N / 16, at least 4)."""


def _at2(header: list[str], acc_g: np.ndarray) -> str:
    values = [f"{v:15.7E}" for v in acc_g]
    body = ["".join(values[i : i + 5]) for i in range(0, len(values), 5)]
    return "\n".join([*header, *body]) + "\n"


SHIPPED = ("results/ground_motions/catalogue.nc", "results/ground_motions/catalogue_nga_west2.nc")


def shipped_rows() -> list[tuple[Path, int, dict]]:
    """(catalogue, position, metadata row) of every shipped record the PEER reader can take a copy of (a fault
    mechanism is known), the embedded FEMA P695 pairs and the NGA-West2 records, in catalogue and RSN order."""
    from dcfpb.ground_motions.catalogue import catalogue_rows, open_catalogue

    out = []
    for rel in SHIPPED:
        path = REPO / rel
        if not path.is_file():
            sys.exit(f"{path}: not found; run `snakemake --cores 2` once first (the copies take its records)")
        rows = catalogue_rows(open_catalogue(path, series=False))
        usable = [(path, i, r) for i, r in enumerate(rows) if str(r["mechanism"]).strip()]
        out += sorted(usable, key=lambda t: t[2]["rsn"])
    return out


def write_scaled_copies(folder: Path, n_copies: int) -> list[dict]:
    """``n_copies`` scaled copies of the shipped records as AT2 files + metadata.csv in ``folder``.

    Copy k is shipped record k mod len(``shipped_rows()``), so N = m x N0 records are m scaled replicas of the
    shipped study (every class, length and model in the shipped proportions): the work per record stays that of
    the shipped mix, and job-seconds measure the pipeline's growth, not the copies'."""
    from dcfpb.ground_motions.catalogue import read_series

    rows = shipped_rows()
    folder.mkdir(parents=True, exist_ok=True)
    meta = []
    for k in range(n_copies):
        path, index, src = rows[k % len(rows)]
        factor = round(0.75 + 0.5 * ((k * 0.6180339887) % 1.0), 3)
        rsn = COPY_RSN0 + k
        acc = read_series(path, index, int(src["npts"]))
        names = []
        for j, comp in enumerate(("c1", "c2")):
            header = [
                "PEER NGA STRONG MOTION DATABASE RECORD",
                f"{src['event']}, {src['year']}, {src['station']}, {src[f'component_name_{comp}']} "
                f"[scaled copy {k} x{factor}]",
                "ACCELERATION TIME SERIES IN UNITS OF G",
                f"NPTS= {acc.shape[1]:6d}, DT= {src['dt_s']:.4f} SEC",
            ]
            name = f"RSN{rsn}_COPY_{comp.upper()}.AT2"
            (folder / name).write_text(_at2(header, factor * acc[j]), encoding="utf-8")
            names.append(name)
        meta.append(
            {
                "RSN": rsn,
                "file_c1": names[0],
                "file_c2": names[1],
                "M": src["M"],
                "mechanism": src["mechanism"],
                "Rjb_km": src["Rjb_km"],
                "Vs30_m_s": src["Vs30_m_s"] if np.isfinite(src["Vs30_m_s"]) else 400.0,
                "Tp_s": src["Tp_s"] if src["pulse"] == 1 and np.isfinite(src["Tp_s"]) else "-",
                "event": src["event"],
                "station": f"{src['station']} (scaled copy {k} of RSN {src['rsn']} x{factor})",
            }
        )
    with open(folder / "metadata.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(meta[0]) if meta else ["RSN"])
        w.writeheader()
        w.writerows(meta)
    return meta


def _copy_workflow(dest: Path) -> Path:
    for name in COPY:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        else:
            shutil.copy2(src, dest / name)
    return dest


def _env(wd: Path) -> dict:
    from dcfpb.audit.numba_cache import cache_root

    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(wd / "src"), *filter(None, [env.get("PYTHONPATH")])])
    env["DCFPB_NUMBA_CACHE_DIR"] = str(cache_root())
    return env


def run_study(n: int, n0: int, cores: int, dag: str, keep: bool) -> dict:
    wd = _copy_workflow(Path(tempfile.mkdtemp(prefix=f"dcfpb-scale{n}-")))
    extra = []
    if n > n0:
        write_scaled_copies(wd / "data/raw/peer_scaled", n - n0)
        # chunks of about the default study's size (16 records), so a job's work does not grow with N
        chunks = max(4, -(-n // RECORDS_PER_CHUNK))
        (wd / "config/scale.yaml").write_text(
            "ground_motions:\n  sources: [fema_p695, nga_west2, peer]\n  peer_dir: data/raw/peer_scaled\n"
            f"  peer_chunks: {chunks}\nspectra:\n  record_chunks: {chunks}\n"
            f"decomposition:\n  database:\n    record_chunks: {chunks}\n",
            encoding="utf-8",
        )
        extra = ["--configfile", "config/config.yaml", "config/scale.yaml"]
    targets = list(RECORD_TARGETS) if dag == "records" else []
    # targets first: --configfile takes every value after it
    smk = [sys.executable, "-m", "snakemake", *targets, "--cores", str(cores)]
    env = _env(wd)
    dag_s = []
    for _ in range(2):
        t0 = time.perf_counter()
        subprocess.run([*smk, "--dry-run", *extra], cwd=wd, env=env, capture_output=True, check=True)
        dag_s.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    proc = subprocess.run([*smk, *extra], cwd=wd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(f"N={n}: the run failed in {wd}:\n{proc.stderr[-4000:]}")
    # the whole DAG, every checkpoint's jobs included, is known once the run is complete
    full_dag_s = []
    for _ in range(2):
        t0 = time.perf_counter()
        subprocess.run([*smk, "--dry-run", *extra], cwd=wd, env=env, capture_output=True, check=True)
        full_dag_s.append(time.perf_counter() - t0)
    cfgs = ["config/config.yaml", "config/scale.yaml"] if n > n0 else []
    # the jobs of the targets' DAG that ran (a forced dry run also lists rules the targets do not need)
    jobs = [j for j in dry_run_jobs(wd, cfgs, targets) if wall_s(wd, j["benchmark"]) is not None]
    secs = [wall_s(wd, j["benchmark"]) for j in jobs]
    length, chain = critical_path(jobs, secs)
    rss = []
    for j in jobs:
        path = wd / j["benchmark"] if j["benchmark"] else None
        if path and path.is_file():
            row = list(csv.DictReader(open(path, encoding="utf-8"), delimiter="\t"))[-1]
            rss.append((float(row["max_rss"]) if row["max_rss"] not in ("", "-") else 0.0, j["rule"]))
    split = kernel_split(wd)
    if not keep:
        shutil.rmtree(wd, ignore_errors=True)
    return {
        "n": n,
        "jobs": len(jobs),
        "job_s": sum(secs),
        "wall_s": wall,
        "dag_s": statistics.median(dag_s),
        "full_dag_s": statistics.median(full_dag_s),
        "critical_s": length,
        "critical": " > ".join(jobs[k]["rule"] for k in chain),
        "rss_mb": max(rss)[0] if rss else float("nan"),
        "rss_rule": max(rss)[1] if rss else "",
        **split,
    }


# the cell jobs, and where each one's output records the seconds its kernels ran (``runtime_s``)
CELL_OUTPUTS = {
    "simulate_spectra_chunk": "results/spectra/periods/{tb}/{chunk}.nc",
    "simulate_spectra_chunk_other_mu0": "results/spectra/periods_other_mu0/{tb}/{chunk}.nc",
    "simulate_selection_chunk": "results/spectra/selection/{chunk}_1d.nc",
    "complete_selection_chunk": "results/spectra/selection/{chunk}.nc",
}


def kernel_split(wd: Path) -> dict:
    """Job-seconds of the spectra cell jobs (``CELL_OUTPUTS``) in the kernels and outside them.

    The kernel seconds follow the records' work (their length, the models their classes run); the seconds
    outside are the pipeline's own cost, which must grow as the number of jobs does. A fine-grid chunk's
    output holds its 1D runs' seconds too, so those are taken off."""
    import xarray as xr

    def runtime(path: Path) -> float:
        with xr.open_dataset(path) as ds:
            return float(ds.attrs["runtime_s"])

    jobs, job_s, kernel_s = 0, 0.0, 0.0
    for rule, pattern in CELL_OUTPUTS.items():
        for bench in sorted((wd / "benchmarks/spectra" / rule).rglob("*.tsv")):
            tb = bench.parent.name if bench.parent.name.startswith("Tb_") else ""
            k = runtime(wd / pattern.format(tb=tb, chunk=bench.stem))
            if rule == "complete_selection_chunk":
                k -= runtime(wd / CELL_OUTPUTS["simulate_selection_chunk"].format(chunk=bench.stem))
            jobs += 1
            job_s += wall_s(wd, str(bench.relative_to(wd)))
            kernel_s += k
    return {"cell_jobs": jobs, "cell_job_s": job_s, "kernel_s": kernel_s}


def base_records() -> int:
    """Records of the shipped study (embedded FEMA P695 + NGA-West2 thesis records), from the built catalogues."""
    from dcfpb.ground_motions.catalogue import catalogue_rows, open_catalogue

    return sum(len(catalogue_rows(open_catalogue(REPO / p, series=False))) for p in SHIPPED)


def _seconds(value) -> str:
    return "not measured" if value is None else f"{value:.1f}"


def markdown(rows: list[dict], cores: int, dag: str, n0: int) -> str:
    ns = np.array([r["n"] for r in rows], float)
    js = np.array([r["job_s"] for r in rows], float)
    slope = float(np.polyfit(ns, js, 1)[0]) if len(rows) > 1 else float("nan")
    what = "the jobs whose work grows with the records" if dag == "records" else "the whole study"
    lines = [
        "# Cost of the study against its number of records",
        "",
        f"Measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} by `python bench/scale_records.py` on "
        f"{cores} cores, DAG `{dag}` ({what}). "
        f"N0 = {n0} shipped records; the others are labelled scaled copies of the shipped records, FEMA P695 and "
        "NGA-West2 in turn (source record and factor in each copy's station name), never new records.",
        "",
        "| N records | jobs | job-seconds | wall s | DAG build s (before / after the run) | critical path s "
        "| ideal speedup | largest peak RSS (MB) | critical path |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['n']} | {r['jobs']} | {r['job_s']:.0f} | {r['wall_s']:.0f} | {_seconds(r['dag_s'])} / "
            f"{_seconds(r.get('full_dag_s'))} | "
            f"{r['critical_s']:.0f} | {r['job_s'] / r['critical_s']:.1f} | {r['rss_mb']:.0f} ({r['rss_rule']}) | "
            f"{r['critical']} |"
        )
    lines += ["", f"Slope: {slope:.2f} job-seconds per record (least squares over the N above)."]
    split = [r for r in rows if "kernel_s" in r]
    if split:
        lines += [
            "",
            "The spectra cell jobs (spectra, other-μ0 and fine-grid chunks) split into their kernels' seconds, which",
            "follow the records' work, and the seconds outside them, the pipeline's own cost:",
            "",
            "| N records | cell jobs | job-seconds | in kernels | kernel-s per record | outside kernels "
            "| outside per job |",
            "|---|---|---|---|---|---|---|",
        ]
        for r in split:
            outside = r["cell_job_s"] - r["kernel_s"]
            lines.append(
                f"| {r['n']} | {r['cell_jobs']} | {r['cell_job_s']:.0f} | {r['kernel_s']:.0f} | "
                f"{r['kernel_s'] / r['n']:.2f} | {outside:.0f} | {outside / r['cell_jobs']:.2f} |"
            )
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="*", help="study sizes (default: N0, 2 N0, 4 N0; none with --rows)")
    ap.add_argument("--split", type=Path, nargs="*", default=[], help="kept run folders: add their kernel split")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--dag", choices=("records", "all"), default="records")
    ap.add_argument("--keep", action="store_true", help="keep each run's folder")
    ap.add_argument("--out", type=Path, default=REPO / "bench/scale_records.md")
    ap.add_argument("--rows", type=Path, nargs="*", default=[], help="JSON rows of earlier sizes to report with these")
    args = ap.parse_args(argv)
    n0 = base_records()
    sizes = args.n if args.n is not None else ([] if args.rows else [n0, 2 * n0, 4 * n0])
    if sizes and min(sizes) < n0:
        sys.exit(f"--n: at least the {n0} shipped records")
    rows = [json.loads(p.read_text(encoding="utf-8")) for p in args.rows]
    for row, folder in zip(rows, args.split, strict=False):  # rows measured with --keep, in the same order
        row.update(kernel_split(folder))
    for n in sizes:
        rows.append(run_study(n, n0, args.cores, args.dag, args.keep))
        print(f"N={n}: {rows[-1]['job_s']:.0f} job-s, {rows[-1]['wall_s']:.0f} s wall", file=sys.stderr)
        print(json.dumps(rows[-1]), file=sys.stderr, flush=True)  # each size's row as soon as it is measured
    rows.sort(key=lambda r: r["n"])
    text = markdown(rows, args.cores, args.dag, n0)
    args.out.write_text(text, encoding="utf-8")
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
