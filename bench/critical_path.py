"""Critical path of a finished pipeline run: the chain of jobs no number of cores can shorten.

    python bench/critical_path.py [--run DIR] [--configfile FILE ...] [--out FILE.md]

The job graph is the forced dry run's (``snakemake --forceall --dry-run`` in DIR with its config files:
every job, its inputs, outputs and benchmark file).  A forced checkpoint hides the jobs that follow it, so
those come from a second dry run that forces only their rules (the checkpoint's output from the last run is
there; its gathers then list their real inputs); each job's seconds are the wall ``s`` of its
``benchmarks/`` file from the last run.  Job-seconds = the sum over jobs; the critical path = the longest
chain of dependent jobs; ideal speedup = job-seconds / critical path (what unlimited cores, with no
start-up or scheduling cost, could reach).  A job without a benchmark file counts 0 s and is listed.
"""

from __future__ import annotations

import argparse
import csv
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _dry_run(run: Path, configfiles, targets, force: list[str]) -> str:
    cmd = [sys.executable, "-m", "snakemake", *targets, *force, "--dry-run", "--nolock", "--cores", "2"]
    if configfiles:  # last: --configfile takes every value after it
        cmd += ["--configfile", *map(str, configfiles)]
    proc = subprocess.run(cmd, cwd=run, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed in {run}:\n{proc.stderr[-3000:]}")
    return proc.stdout


def _parse_jobs(text: str) -> list[dict]:
    jobs, job = [], None
    for line in text.splitlines():
        m = re.match(r"^(?:local)?(rule|checkpoint) (\w+):\s*$", line)
        if m:
            job = {"rule": m.group(2), "kind": m.group(1), "input": [], "output": [], "benchmark": "", "wildcards": ""}
            jobs.append(job)
            continue
        m = re.match(r"^\s+(input|output|benchmark|wildcards): (.*)$", line)
        if m and job is not None:
            key, value = m.groups()
            if key in ("input", "output"):
                job[key] = [v.strip() for v in value.split(",") if v.strip()]
            else:
                job[key] = value.strip()
    return jobs


def dry_run_jobs(run: Path, configfiles=(), targets=()) -> list[dict]:
    """Every job of a forced dry run of ``targets`` (default: all) in ``run``: rule, inputs, outputs, benchmark;
    with the jobs a forced checkpoint hides, from a dry run that forces every other rule."""
    jobs = _parse_jobs(_dry_run(run, configfiles, targets, ["--forceall"]))
    if any(j["kind"] == "checkpoint" for j in jobs):
        # rules no job of the forced run belongs to follow a checkpoint: force only them (and their gathers)
        # one rule name a line; other lines (Snakemake's notes on the config files) are no rule
        listed = _dry_run(run, configfiles, (), ["--list-rules"]).splitlines()
        names = {line.strip() for line in listed if re.fullmatch(r"[A-Za-z_]\w*", line.strip())}
        hidden = names - {j["rule"] for j in jobs}
        if hidden:
            more = {
                (j["rule"], j["wildcards"]): j
                # mtime only: a completed run's checkpoints count as done even if a param or the code of the
                # checkpoint changed since, so their jobs show
                for j in _parse_jobs(
                    _dry_run(run, configfiles, targets, ["--rerun-triggers", "mtime", "--forcerun", *sorted(hidden)])
                )
            }
            jobs = [more.pop((j["rule"], j["wildcards"]), j) for j in jobs] + list(more.values())
    return jobs


def wall_s(run: Path, benchmark: str) -> float | None:
    """Wall seconds of the last row of a Snakemake benchmark file (None when there is none)."""
    path = run / benchmark if benchmark else None
    if path is None or not path.is_file():
        return None
    rows = list(csv.DictReader(open(path, encoding="utf-8"), delimiter="\t"))
    return float(rows[-1]["s"]) if rows else None


def critical_path(jobs: list[dict], seconds: list[float]) -> tuple[float, list[int]]:
    """(length in s, job indices) of the longest chain, a job depending on every job that writes one of its
    inputs (a directory output covers the files under it)."""
    producer = {}
    for k, j in enumerate(jobs):
        for out in j["output"]:
            producer[out.rstrip("/")] = k

    def deps(k):
        out = set()
        for path in jobs[k]["input"]:
            p = path.rstrip("/")
            while p:
                if p in producer and producer[p] != k:
                    out.add(producer[p])
                    break
                p = p.rpartition("/")[0]
        return out

    finish: dict[int, tuple[float, int | None]] = {}

    def done(k):  # memoised longest finish time; the graph is a DAG
        if k not in finish:
            best, via = 0.0, None
            for d in deps(k):
                t = done(d)[0]
                if t > best:
                    best, via = t, d
            finish[k] = (best + seconds[k], via)
        return finish[k]

    sys.setrecursionlimit(max(10_000, 4 * len(jobs)))
    end = max(range(len(jobs)), key=lambda k: done(k)[0])
    chain, k = [], end
    while k is not None:
        chain.append(k)
        k = finish[k][1]
    return finish[end][0], chain[::-1]


def report(run: Path, configfiles=()) -> str:
    jobs = dry_run_jobs(run, configfiles)
    secs = [wall_s(run, j["benchmark"]) for j in jobs]
    missing = [j["rule"] for j, s in zip(jobs, secs, strict=True) if s is None and j["rule"] != "all"]
    seconds = [s or 0.0 for s in secs]
    length, chain = critical_path(jobs, seconds)
    total = sum(seconds)
    lines = [
        f"# Critical path of the run in {run}",
        "",
        f"{len(jobs)} jobs, {total:.0f} job-seconds; critical path {length:.0f} s; "
        f"ideal speedup {total / length:.1f}x (job-seconds / critical path).",
        "",
        "| job | wall s |",
        "|---|---|",
    ]
    for k in chain:
        name = jobs[k]["rule"] + (f" ({jobs[k]['wildcards']})" if jobs[k]["wildcards"] else "")
        lines.append(f"| {name} | {seconds[k]:.1f} |")
    if missing:
        lines += ["", f"Without a benchmark file (0 s): {', '.join(sorted(set(missing)))}."]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", type=Path, default=REPO, help="folder of a finished run (default: the checkout)")
    ap.add_argument("--configfile", action="append", default=[], help="config files of that run")
    ap.add_argument("--out", type=Path, help="write the Markdown here (default: print)")
    args = ap.parse_args(argv)
    text = report(args.run.resolve(), args.configfile)
    if args.out:
        args.out.write_text(text, encoding="utf-8")
    else:
        print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
