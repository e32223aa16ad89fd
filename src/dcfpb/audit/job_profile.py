"""Where a pipeline job's time goes: start-up, first kernel calls, kernels and the rest (seconds).

Off unless ``DCFPB_JOB_PROFILE`` names a folder (``bench/profile_run.py`` sets it); then every
``dcfpb.audit.numba_cache.njit`` kernel counts the calls made into it from Python (calls between kernels
are compiled code and stay uncounted), and ``dcfpb.audit.pipeline.script_logging`` writes
``<folder>/<rule>.json`` when the job's work ends:

- ``startup_s``: process start to the rule's work (interpreter, Snakemake's script preamble, the
  script's imports);
- ``first_calls_s``: the first call of each kernel (loading its machine code from numba's cache,
  or compiling it, plus one run);
- ``kernel_s``: all calls into kernels, first calls included;
- ``work_s``: the rule's work (``script_logging`` block) in wall seconds; ``cpu_s``: the
  process's CPU seconds (user + system), worker processes not included.
"""

from __future__ import annotations

import functools
import json
import os
import resource
import time
from pathlib import Path

ENV = "DCFPB_JOB_PROFILE"

# kernel name -> [calls, total_s, first_s]
_KERNELS: dict[str, list] = {}


def enabled() -> bool:
    return bool(os.environ.get(ENV))


@functools.cache
def _timed_class(cls):
    def __call__(self, *args, **kwargs):
        rec = _KERNELS.setdefault(f"{self.py_func.__module__}.{self.py_func.__qualname__}", [0, 0.0, 0.0])
        t0 = time.perf_counter()
        try:
            return cls.__call__(self, *args, **kwargs)
        finally:
            dt = time.perf_counter() - t0
            if rec[0] == 0:
                rec[2] = dt
            rec[0] += 1
            rec[1] += dt

    def _reduce_class(self):
        # pickled (for a worker process) as the plain dispatcher: a worker's calls are not counted
        return cls

    return type(f"Timed{cls.__name__}", (cls,), {"__call__": __call__, "_reduce_class": _reduce_class, "counted": True})


def timed(dispatcher):
    """The same numba dispatcher, its calls from Python counted in this job's kernel time (once)."""
    if not getattr(dispatcher, "counted", False):
        dispatcher.__class__ = _timed_class(type(dispatcher))
    return dispatcher


def process_age_s() -> float:
    """Seconds since this process started (psutil: Linux, macOS, Windows)."""
    import psutil

    return time.time() - psutil.Process().create_time()


def write(rule: str, startup_s: float, work_s: float) -> Path:
    """Write ``<DCFPB_JOB_PROFILE>/<rule>.json`` (see the module docstring for its fields)."""
    ru = resource.getrusage(resource.RUSAGE_SELF)
    kernels = {name: {"calls": c, "total_s": t, "first_s": f} for name, (c, t, f) in sorted(_KERNELS.items())}
    rec = {
        "rule": rule,
        "startup_s": startup_s,
        "work_s": work_s,
        "cpu_s": ru.ru_utime + ru.ru_stime,
        "kernel_s": sum(k["total_s"] for k in kernels.values()),
        "first_calls_s": sum(k["first_s"] for k in kernels.values()),
        "kernels": kernels,
    }
    out = Path(os.environ[ENV]) / f"{rule}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(rec, indent=1) + "\n", encoding="utf-8")
    return out
