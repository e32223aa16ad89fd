"""Helpers of the workflow's scripts: logging to a rule's log, benchmark summaries, loading inputs.

* ``script_logging(snakemake)``: route ``logging`` (and warnings) of a rule's script to its
  ``log:`` file and stderr; use as a context manager so a traceback also lands in the log.
* ``summarize_benchmarks``: per-rule and per-stage run times of a run's ``benchmarks/``.

A rule's code version lives in ``dcfpb.audit.code_hash``, the thesis index in ``dcfpb.audit.thesis_index``.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
import time
from pathlib import Path
from typing import Any

from . import job_profile


# --------------------------------------------------------------------------- script logging
@contextlib.contextmanager
def script_logging(snakemake: Any = None, log_path: str | os.PathLike | None = None, level: int = logging.INFO):
    """Send ``logging`` records (all loggers) and warnings to the rule's log file and to stderr.

    Usage inside a ``script:``::

        with script_logging(snakemake) as log:
            log.info("step 1/3 ...")
            ...

    An exception escaping the block is logged with its traceback, then re-raised (so the job
    fails and the log says why).
    """
    if log_path is None and snakemake is not None and len(snakemake.log):
        log_path = snakemake.log[0]
    rule = getattr(snakemake, "rule", None) or "dcfpb"
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if log_path:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path, mode="w", encoding="utf-8"))
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s", "%Y-%m-%d %H:%M:%S")
    root = logging.getLogger()
    old_level = root.level
    for h in handlers:
        h.setFormatter(fmt)
        root.addHandler(h)
    root.setLevel(level)
    logging.captureWarnings(True)
    log = logging.getLogger(f"dcfpb.rule.{rule}")
    profile = job_profile.enabled() and snakemake is not None
    if profile:
        startup_s, t0 = job_profile.process_age_s(), time.perf_counter()
    try:
        yield log
        if profile:
            job_profile.write(rule, startup_s, time.perf_counter() - t0)
    except BaseException:
        log.exception("rule %s failed", rule)
        raise
    finally:
        for h in handlers:
            root.removeHandler(h)
            h.close()
        root.setLevel(old_level)
        logging.captureWarnings(False)


# --------------------------------------------------------------------------- benchmarks
def summarize_benchmarks(folder: str | os.PathLike = "benchmarks"):
    """Per-rule and per-stage run times from ``benchmarks/<stage>/<rule>.tsv`` (Snakemake ``benchmark:``).

    Returns ``(per_rule, per_stage)`` DataFrames: seconds, max RSS (MB) per rule; number of jobs,
    summed job seconds and the longest job per stage.  Example::

        python -c "from dcfpb.audit.pipeline import summarize_benchmarks as s; print(s()[1].to_markdown())"
    """
    import pandas as pd

    rows = []
    for f in sorted(Path(folder).glob("*/*.tsv")):
        df = pd.read_csv(f, sep="\t")
        if df.empty:
            continue
        rows.append(
            {
                "stage": f.parent.name,
                "rule": f.stem,
                "s": float(df["s"].iloc[-1]),
                "max_rss_MB": float(df["max_rss"].iloc[-1]) if "max_rss" in df else float("nan"),
            }
        )
    per_rule = pd.DataFrame(rows, columns=["stage", "rule", "s", "max_rss_MB"])
    per_stage = (
        (
            per_rule.groupby("stage", sort=False)
            .agg(jobs=("rule", "size"), job_s=("s", "sum"), longest_s=("s", "max"))
            .reset_index()
        )
        if rows
        else pd.DataFrame(columns=["stage", "jobs", "job_s", "longest_s"])
    )
    return per_rule, per_stage


def load_datasets(inputs: Any, *keys: str) -> list:
    """Open the named netCDF inputs of a rule fully into memory (files closed): one Dataset per key."""
    import xarray as xr

    out = []
    for key in keys:
        with xr.open_dataset(inputs[key]) as ds:
            out.append(ds.load())
    return out
