"""Cost of a pipeline run, per rule: wall and CPU seconds, start-up, first kernel calls, kernels.

    python bench/profile_run.py [--execute test|default] [--run DIR] [--cores 2] [--out bench/profile_run.md]

Reads ``DIR/benchmarks/<stage>/<rule>.tsv`` (Snakemake's benchmark of every job: wall ``s`` and
``cpu_time``) and, where the run was profiled, ``DIR/logs/job_profile/<rule>.json``
(``dcfpb.audit.job_profile``: start-up, first kernel calls, time in kernels).  ``--execute test`` first
runs the ``config/test.yaml`` DAG with ``--forceall`` in a temporary copy of the workflow (the
checkout's results/ stay untouched) and profiles that; ``--execute default`` runs the full default
DAG in place, as ``make check`` does (~9 min of both cores).  Then it measures the start-up of a
job in fresh interpreters (median of 3): Python alone, Snakemake's script module, each stage's
``stage`` module, and the first call of every driver kernel from a warm numba cache.

Shares are of the job's wall seconds: start-up (process start to the rule's work), first kernel
calls (cache load or compile plus one run), all kernel calls, the rest of the rule's work.
Jobs that run worker processes report the parent's CPU only in the job profile; Snakemake's
``cpu_time`` includes the workers.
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

REPO = Path(__file__).resolve().parents[1]
COPY = ("Snakefile", "workflow", "profiles", "config", "data", "src")
PROFILE_DIR = Path("logs") / "job_profile"


def run_dag(which: str, cores: int) -> Path:
    """Run the test or default DAG with --forceall and job profiles; return the run's folder."""
    if which == "default":
        wd, extra, env = REPO, [], dict(os.environ)
    else:
        wd = Path(tempfile.mkdtemp(prefix="dcfpb-profile-")) / "dcfpb"
        wd.mkdir()
        ignore = shutil.ignore_patterns(".snakemake", "*.pyc", "*.egg-info")  # keep numba's cache
        for name in COPY:
            src = REPO / name
            (shutil.copytree(src, wd / name, ignore=ignore) if src.is_dir() else shutil.copy2(src, wd / name))
        extra = ["--configfile", "config/test.yaml"]
        env = dict(
            os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(wd / "src"), os.environ.get("PYTHONPATH")]))
        )
    shutil.rmtree(wd / PROFILE_DIR, ignore_errors=True)
    env["DCFPB_JOB_PROFILE"] = str(wd / PROFILE_DIR)
    cmd = [sys.executable, "-m", "snakemake", "--cores", str(cores), "--forceall", *extra]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=wd, env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed in {wd}:\n{proc.stderr[-4000:]}")
    print(f"ran {which} DAG in {wd}: {time.perf_counter() - t0:.0f} s wall", file=sys.stderr)
    return wd


def read_jobs(run: Path) -> list[dict]:
    """One row per job: benchmark wall/CPU seconds and, if profiled, the job profile.

    A rule over items (a wildcard) benchmarks each job to ``benchmarks/<stage>/<rule>/<item>.tsv``: its rows
    are named ``<rule>/<item>``.
    """
    rows = []
    tsvs = [(t, t.parent.name, t.stem) for t in run.glob("benchmarks/*/*.tsv")]
    tsvs += [(t, t.parent.parent.name, f"{t.parent.name}/{t.stem}") for t in run.glob("benchmarks/*/*/*.tsv")]
    for tsv, stage, job in sorted(tsvs):
        with open(tsv, encoding="utf-8") as f:
            bench = list(csv.DictReader(f, delimiter="\t"))
        if not bench:
            continue
        row = {
            "stage": stage,
            "rule": job,
            "wall_s": float(bench[-1]["s"]),
            "cpu_s": float(bench[-1].get("cpu_time") or "nan"),
        }
        prof = run / PROFILE_DIR / f"{tsv.stem}.json"
        if prof.is_file():
            p = json.loads(prof.read_text(encoding="utf-8"))
            row.update({k: p[k] for k in ("startup_s", "first_calls_s", "kernel_s", "work_s")})
        rows.append(row)
    return rows


def _fresh(code: str, repeat: int = 3) -> float:
    """Median wall seconds of ``python -c code`` in a fresh interpreter (the last line it prints, if any)."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
        wall = time.perf_counter() - t0
        times.append(float(out.strip().splitlines()[-1]) if out.strip() else wall)
    return statistics.median(times)


def startup_probes() -> list[tuple[str, float]]:
    """Seconds a job spends before its work: interpreter, Snakemake's script module, stage imports, kernel loads."""
    probes = [("python -c pass", _fresh("pass")), ("import snakemake.script", _fresh("import snakemake.script"))]
    for stage in sorted((REPO / "src" / "dcfpb").glob("*/stage.py")):
        mod = f"dcfpb.{stage.parent.name}.stage"
        probes.append((f"import {mod}", _fresh(f"import {mod}")))
    warm = (
        "import time; from dcfpb.bearing.simulate import warm_up; t = time.perf_counter(); warm_up(); "
        "print(time.perf_counter() - t)"
    )
    _fresh(warm, 1)  # fill the cache if this code version has none yet
    probes.append(("first calls of the drivers, warm cache (simulate.warm_up)", _fresh(warm)))
    return probes


def _pct(part, whole) -> str:
    return "" if part is None or not whole else f"{100.0 * part / whole:.0f}"


def _s(x) -> str:
    return "" if x is None else f"{x:.1f}"


def markdown(rows: list[dict], probes: list[tuple[str, float]], source: str, note: str = "") -> str:
    load = os.getloadavg()
    lines = [
        "# Cost of a pipeline run",
        "",
        f"Measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} by `python bench/profile_run.py {source}` "
        f"on {os.cpu_count()} cores; load average at the end {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} "
        "(1/5/15 min; the machine is shared, so compare shares and ratios more than seconds).",
        *([note] if note else []),
        "",
        "## Jobs",
        "",
        "| stage | rule | wall_s | cpu_s | startup_s | startup_pct | first_kernel_calls_s | kernel_s | kernel_pct |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in sorted(rows, key=lambda r: -r["wall_s"]):
        lines.append(
            f"| {r['stage']} | {r['rule']} | {_s(r['wall_s'])} | {_s(r['cpu_s'])} | {_s(r.get('startup_s'))} | "
            f"{_pct(r.get('startup_s'), r['wall_s'])} | {_s(r.get('first_calls_s'))} | {_s(r.get('kernel_s'))} | "
            f"{_pct(r.get('kernel_s'), r['wall_s'])} |"
        )
    lines += [
        "",
        "## Stages",
        "",
        "| stage | jobs | wall_s | cpu_s | startup_s | kernel_s |",
        "|---|---|---|---|---|---|",
    ]
    stages: dict[str, list[dict]] = {}
    for r in rows:
        stages.setdefault(r["stage"], []).append(r)
    total = {"wall_s": 0.0, "cpu_s": 0.0, "startup_s": 0.0, "kernel_s": 0.0}
    for stage, rs in sorted(stages.items(), key=lambda kv: -sum(r["wall_s"] for r in kv[1])):
        sums = {k: sum(r.get(k) or 0.0 for r in rs) for k in total}
        for k in total:
            total[k] += sums[k]
        lines.append(
            f"| {stage} | {len(rs)} | {sums['wall_s']:.0f} | {sums['cpu_s']:.0f} | {sums['startup_s']:.0f} | "
            f"{sums['kernel_s']:.0f} |"
        )
    lines.append(
        f"| all | {len(rows)} | {total['wall_s']:.0f} | {total['cpu_s']:.0f} | {total['startup_s']:.0f} | "
        f"{total['kernel_s']:.0f} |"
    )
    lines += [
        "",
        "## Start-up of a job (fresh interpreter, median of 3)",
        "",
        "| what | wall_s |",
        "|---|---|",
        *(f"| {what} | {sec:.2f} |" for what, sec in probes),
        "",
    ]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--execute", choices=("test", "default"), help="run this DAG with --forceall first")
    ap.add_argument("--run", type=Path, default=REPO, help="folder of an existing run (default: the checkout)")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--out", type=Path, help="also write the Markdown here")
    ap.add_argument("--note", default="", help="a sentence on the run (cache state, what else ran) for the Markdown")
    args = ap.parse_args(argv)
    run = run_dag(args.execute, args.cores) if args.execute else args.run
    rows = read_jobs(run)
    if not rows:
        print(f"{run}/benchmarks/<stage>/<rule>.tsv: no benchmark found; expected a finished run", file=sys.stderr)
        return 2
    source = f"--execute {args.execute}" if args.execute else f"--run {args.run}"
    text = markdown(rows, startup_probes(), source, args.note)
    print(text)
    if args.out:
        args.out.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
