"""Job profiles: calls into kernels are counted from Python only, and the profile tool reads a run."""

from __future__ import annotations

import importlib.util
import json
import types

import numba
import numpy as np

from dcfpb.audit import job_profile, pipeline
from dcfpb.audit.numba_cache import njit

REPO = pipeline.Path(__file__).resolve().parents[1]


def _profile_tool():
    spec = importlib.util.spec_from_file_location("profile_run", REPO / "bench" / "profile_run.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_a_timed_kernel_counts_python_calls_not_calls_from_other_kernels(monkeypatch):
    monkeypatch.setattr(job_profile, "_KERNELS", {})

    @numba.njit
    def inner(x):
        return 2.0 * x

    inner = job_profile.timed(inner)

    @numba.njit
    def outer(a):
        s = 0.0
        for v in a:
            s += inner(v)
        return s

    outer = job_profile.timed(outer)
    assert outer(np.arange(4.0)) == 12.0  # still the compiled kernel, called through numba from outer
    assert inner(1.5) == 3.0
    assert outer(np.arange(3.0)) == 6.0
    calls = {name.rsplit(".", 1)[-1]: rec[0] for name, rec in job_profile._KERNELS.items()}
    assert calls == {"outer": 2, "inner": 1}
    total, first = job_profile._KERNELS[next(k for k in job_profile._KERNELS if k.endswith("outer"))][1:]
    assert 0 < first <= total


def test_script_logging_writes_the_job_profile_only_when_asked(tmp_path, monkeypatch):
    monkeypatch.setattr(job_profile, "_KERNELS", {})
    job = types.SimpleNamespace(rule="probe_rule", log=[])
    monkeypatch.delenv(job_profile.ENV, raising=False)
    with pipeline.script_logging(job):
        pass
    assert not list(tmp_path.iterdir())
    monkeypatch.setenv(job_profile.ENV, str(tmp_path / "prof"))
    kernel = job_profile.timed(njit(lambda x: x + 1.0))
    with pipeline.script_logging(job):
        assert kernel(1.0) == 2.0
    rec = json.loads((tmp_path / "prof" / "probe_rule.json").read_text())
    assert rec["rule"] == "probe_rule" and rec["startup_s"] > 0 and rec["work_s"] >= rec["kernel_s"] > 0
    assert rec["first_calls_s"] == rec["kernel_s"]  # one call: the first


def test_the_profile_tool_reads_benchmarks_and_profiles_and_sums_stages(tmp_path):
    tool = _profile_tool()
    header = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
    for stage, rule, wall, cpu in (
        ("spectra", "simulate_spectra", 100.0, 190.0),
        ("ground_motions", "build_catalogue", 4.0, 3.0),
    ):
        (tmp_path / "benchmarks" / stage).mkdir(parents=True, exist_ok=True)
        (tmp_path / "benchmarks" / stage / f"{rule}.tsv").write_text(
            header + f"{wall}\t0:01:40\t1\t1\t1\t1\t0\t0\t90\t{cpu}\n"
        )
    (tmp_path / "logs" / "job_profile").mkdir(parents=True)
    prof = {"startup_s": 5.0, "first_calls_s": 2.0, "kernel_s": 60.0, "work_s": 95.0}
    (tmp_path / "logs" / "job_profile" / "simulate_spectra.json").write_text(json.dumps(prof))
    rows = {r["rule"]: r for r in tool.read_jobs(tmp_path)}
    assert rows["simulate_spectra"] == {
        "stage": "spectra",
        "rule": "simulate_spectra",
        "wall_s": 100.0,
        "cpu_s": 190.0,
        **prof,
    }
    assert "startup_s" not in rows["build_catalogue"]
    md = tool.markdown(list(rows.values()), [("python -c pass", 0.02)], "--run x")
    assert "| spectra | simulate_spectra | 100.0 | 190.0 | 5.0 | 5 | 2.0 | 60.0 | 60 |" in md
    assert "| all | 2 | 104 | 193 | 5 | 60 |" in md
