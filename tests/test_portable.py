"""Another machine's code gives the published tables: Numba for a generic x86-64, numpy without SIMD.

A copy of the workflow regenerates Tables A-1, B-1 (both heat models, 1D and 2D) and 3-3 from
scratch with ``dcfpb.machine.portable_env`` (no FMA, no AVX in the kernels; numpy's loops
without the SIMD extensions this CPU adds to its baseline), and each table must agree with the
committed one within the tolerances of ``dcfpb.precision``. ``make check-portable`` does the same
for the whole study.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from dcfpb.machine import disabled_simd, portable_env
from dcfpb.report_check import compare_text

REPO = Path(__file__).resolve().parents[1]
COPY = ("Snakefile", "workflow", "profiles", "config", "data", "src")
TABLES = (
    "reports/tables/table_A-1.csv",
    "reports/tables/table_B-1.csv",
    "reports/tables/table_3-3.csv",
)

pytestmark = pytest.mark.portable


def _committed(path: str) -> str:
    return subprocess.run(["git", "show", f"HEAD:{path}"], cwd=REPO, capture_output=True, text=True, check=True).stdout


@pytest.fixture(scope="module")
def generic_run(tmp_path_factory):
    wd = tmp_path_factory.mktemp("generic") / "dcfpb"
    wd.mkdir()
    ignore = shutil.ignore_patterns(".snakemake", "__pycache__", "*.egg-info")  # no native kernels
    for name in COPY:
        src = REPO / name
        (shutil.copytree(src, wd / name, ignore=ignore) if src.is_dir() else shutil.copy2(src, wd / name))
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "NPY_", "DCFPB_NUMBA"))}
    env.update(portable_env(wd / ".numba-generic"))
    env["PYTHONPATH"] = str(wd / "src")
    targets = list(TABLES)  # each writes its Markdown twin beside it
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "2", *targets],
        cwd=wd,
        env=env,
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert proc.returncode == 0, proc.stderr[-6000:]
    return wd


def test_the_settings_switch_off_this_machines_code():
    env = portable_env("/tmp/x")
    assert env["NUMBA_CPU_NAME"] == "generic"
    assert env["NPY_DISABLE_CPU_FEATURES"].split() == disabled_simd()


def test_the_run_recorded_the_generic_machine(generic_run):
    rec = json.loads((generic_run / (TABLES[0] + ".provenance.json")).read_text())
    assert rec["machine"]["numba_cpu_name"] == "generic"
    assert (rec["machine"]["npy_disable_cpu_features"] or "") == " ".join(disabled_simd())


@pytest.mark.parametrize("path", [*TABLES, *(t.replace(".csv", ".md") for t in TABLES)])
def test_tables_from_generic_code_agree_with_the_published_ones(generic_run, path):
    fresh = (generic_run / path).read_text(encoding="utf-8")
    res = compare_text(_committed(path), fresh, Path(path).suffix, Path(path).stem)
    assert res.text_difference is None, res.text_difference
    assert not res.beyond, "\n".join(str(d) for d in res.beyond[:5])
