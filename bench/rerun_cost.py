"""What a small change costs after a complete run: the job-seconds it reruns, as a share of a full run's.

    python bench/rerun_cost.py [--run DIR] [--out bench/rerun_cost.md]

DIR (default: the checkout) must hold a complete, up-to-date default run with its ``benchmarks/`` files.
Each change is made in a copy of DIR (results, benchmarks and Snakemake's metadata included), then
``snakemake --cores 2`` runs there; the cost is the CPU seconds (``cpu_time``) of the benchmark files the
run rewrote, against the CPU seconds of every benchmark file of the full run. The changes:

- ``record``: one sample of one shipped NGA-West2 record (RSN 1044, the first value, times 1.01);
- ``period``: one more isolation period in ``spectra.Tb_s`` (4.5 s);
- ``mu_n``: one more friction coefficient in ``spectra.mu_n`` (0.0375, between two of the grid's);
- ``plot key``: ``spectra.plot_Tb_s`` (the lines of the class figures).

Each change runs twice, with the spectra cell store (``dcfpb.spectra.cell_store``, the default: the copy
holds the full run's store) and with it off (``DCFPB_CELL_STORE=off``: every cell of a rerun job runs), so
the table shows what the store saves, measured in one run of this script.
"""

from __future__ import annotations

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
RECORD = "data/raw/nga_west2/RSN1044_NORTHR_NWH090.AT2"


def cpu_seconds(path: Path) -> float:
    """CPU seconds of the last row of a Snakemake benchmark file."""
    rows = list(csv.DictReader(open(path, encoding="utf-8"), delimiter="\t"))
    return float(rows[-1]["cpu_time"]) if rows and rows[-1]["cpu_time"] not in ("", "-", "NA") else 0.0


def benchmark_files(run: Path) -> list[Path]:
    return sorted((run / "benchmarks").rglob("*.tsv"))


def edit_record(wd: Path) -> list[str]:
    path = wd / RECORD
    lines = path.read_text(encoding="utf-8").split("\n")
    values = lines[4].split()
    values[0] = f"{float(values[0]) * 1.01:.7E}"
    lines[4] = "  " + "  ".join(values)
    path.write_text("\n".join(lines), encoding="utf-8")
    return []


def add_period(wd: Path) -> list[str]:
    periods = [float(p.name[len("Tb_") : -1]) for p in (wd / "results/spectra/periods").glob("Tb_*s") if p.is_dir()]
    (wd / "config/o_period.yaml").write_text(f"spectra: {{Tb_s: {sorted([*periods, 4.5])}}}\n", encoding="utf-8")
    return ["--configfile", "config/config.yaml", "config/o_period.yaml"]


def add_mu_n(wd: Path) -> list[str]:
    from dcfpb.audit.config_schema import defaults_of

    mu_n = sorted({*map(float, defaults_of("spectra")["mu_n"]), 0.0375})
    (wd / "config/o_mu_n.yaml").write_text(f"spectra: {{mu_n: {mu_n}}}\n", encoding="utf-8")
    return ["--configfile", "config/config.yaml", "config/o_mu_n.yaml"]


def plot_key(wd: Path) -> list[str]:
    (wd / "config/o_plot.yaml").write_text("spectra: {plot_Tb_s: [3, 9]}\n", encoding="utf-8")
    return ["--configfile", "config/config.yaml", "config/o_plot.yaml"]


CHANGES = {"record": edit_record, "period": add_period, "mu_n": add_mu_n, "plot key": plot_key}


def _env(wd: Path, store: bool) -> dict:
    """The copy's own package first (an editable install would point the jobs at the checkout's files), the
    checkout's numba cache, and the copy's cell store (or none)."""
    from dcfpb.audit.numba_cache import cache_root

    env = dict(os.environ)
    env.pop("DCFPB_CELL_STORE", None)
    if not store:
        env["DCFPB_CELL_STORE"] = "off"
    env["PYTHONPATH"] = os.pathsep.join([str(wd / "src"), *filter(None, [env.get("PYTHONPATH")])])
    env["DCFPB_NUMBA_CACHE_DIR"] = str(cache_root())
    return env


def measure(run: Path, name: str, store: bool = True) -> dict:
    wd = Path(tempfile.mkdtemp(prefix="dcfpb-rerun-")) / "run"
    shutil.copytree(run, wd, symlinks=True, ignore=shutil.ignore_patterns(".git", ".venv", "__pycache__"))
    os.symlink(run / ".venv", wd / ".venv")
    extra = CHANGES[name](wd)
    since = time.time()
    time.sleep(0.05)
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", *extra]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=wd, env=_env(wd, store), capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(f"{name}: the run failed in {wd}:\n{proc.stderr[-3000:]}")
    rerun = [p for p in benchmark_files(wd) if p.stat().st_mtime > since]
    by_rule: dict[str, float] = {}
    for p in rerun:
        rule = p.relative_to(wd / "benchmarks").parts[1].removesuffix(".tsv")
        by_rule[rule] = by_rule.get(rule, 0.0) + cpu_seconds(p)
    rules = [f"{r} {s:.0f}" for r, s in sorted(by_rule.items(), key=lambda kv: -kv[1])]
    cpu = sum(map(cpu_seconds, rerun))
    out = {"change": name, "store": "on" if store else "off", "jobs": len(rerun), "cpu_s": cpu, "wall_s": wall}
    out["rules"] = rules
    shutil.rmtree(wd.parent, ignore_errors=True)
    return out


def _median_row(runs: list[dict]) -> dict:
    """The run of median CPU-seconds (of an even count, the lower middle one), with every run's CPU-seconds."""
    runs = sorted(runs, key=lambda r: r["cpu_s"])
    row = dict(runs[(len(runs) - 1) // 2])
    row["all_cpu_s"] = [r["cpu_s"] for r in runs]
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", type=Path, default=REPO)
    ap.add_argument("--out", type=Path, default=REPO / "bench/rerun_cost.md")
    ap.add_argument("--change", choices=list(CHANGES), action="append", help="only these changes (default: all)")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each change with the store on and off, alternating")
    args = ap.parse_args(argv)
    run = args.run.resolve()
    full = benchmark_files(run)
    total = sum(map(cpu_seconds, full))
    rows = []
    for name in args.change or CHANGES:
        runs: dict[bool, list[dict]] = {True: [], False: []}
        for k in range(args.repeat):
            for store in (True, False) if k % 2 == 0 else (False, True):  # neither setting always goes first
                runs[store].append(measure(run, name, store))
                print(runs[store][-1], file=sys.stderr)
        for store in (True, False):
            rows.append(_median_row(runs[store]))
    lines = [
        "# What a small change reruns after a complete default run",
        "",
        f"Measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} by `python bench/rerun_cost.py` on "
        f"{os.cpu_count()} cores. Full run: {len(full)} jobs, {total:.0f} CPU-seconds (its benchmark files). "
        f"Each change ran {args.repeat} time(s) with the cell store on and off, alternating; the row is the median "
        "run (of an even count the lower middle one), every run's CPU-seconds in brackets.",
        "",
        "| change | cell store | jobs rerun | CPU-seconds | share of a full run | wall s | rules rerun (CPU-seconds) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        each = ", ".join(f"{c:.0f}" for c in r["all_cpu_s"])
        lines.append(
            f"| {r['change']} | {r['store']} | {r['jobs']} | {r['cpu_s']:.0f} ({each}) | {r['cpu_s'] / total:.1%} | "
            f"{r['wall_s']:.0f} | "
            f"{', '.join(r['rules'])} |"
        )
    text = "\n".join(lines) + "\n"
    args.out.write_text(text, encoding="utf-8")
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
