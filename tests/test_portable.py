"""Another machine gives the published tables: generic x86-64 kernels, numpy without SIMD, records
moved by one unit in the last place.

A copy of the workflow ingests the records with ``dcfpb.audit.machine.portable_env`` (no FMA, no AVX in
the kernels; numpy's loops without the SIMD extensions this CPU adds to its baseline), moves every
acceleration by one ulp (``perturb_records``: what another libm or SIMD path does to a result),
and regenerates Tables A-1, B-1 (both heat models, 1D and 2D) and 3-3 from them; each table must
agree with the committed one within the tolerances of ``dcfpb.audit.precision``. ``make check-portable``
does the same for the whole study.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from dcfpb.audit.machine import disabled_simd, perturb_records, portable_env
from dcfpb.audit.report_check import compare_text

REPO = Path(__file__).resolve().parents[1]
COPY = ("Snakefile", "workflow", "profiles", "config", "data", "src")
CATALOGUES = ("results/ground_motions/catalogue.nc", "results/ground_motions/catalogue_nga_west2.nc")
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
    # the generic kernels' cache of `make check-portable`: keyed by the code and, in numba's index,
    # by the target CPU, so this copy (the checkout's code, generic CPU) loads only generic machine code
    env.update(portable_env(REPO / ".numba-generic"))
    env["PYTHONPATH"] = str(wd / "src")

    def smk(*targets: str) -> None:
        proc = subprocess.run(
            [sys.executable, "-m", "snakemake", "--cores", "2", *targets],
            cwd=wd,
            env=env,
            capture_output=True,
            text=True,
            timeout=1200,
        )
        assert proc.returncode == 0, proc.stderr[-6000:]

    smk(*CATALOGUES)
    moved = [perturb_records(wd / c) for c in CATALOGUES]
    assert all(1e-16 < m < 1e-15 for m in moved), moved
    smk(*TABLES)  # each writes its Markdown twin beside it
    return wd


def test_the_settings_switch_off_this_machines_code():
    env = portable_env("/tmp/x")
    assert env["NUMBA_CPU_NAME"] == "generic"
    assert env["NPY_DISABLE_CPU_FEATURES"].split() == disabled_simd()


def test_the_perturbation_moves_each_acceleration_by_one_ulp(tmp_path):
    import netCDF4
    import numpy as np

    acc = np.array([[0.1, -0.25, 0.0, 3e-5]])
    with netCDF4.Dataset(tmp_path / "c.nc", "w") as nc:
        nc.createDimension("t", 4)
        nc.createDimension("r", 1)
        nc.createVariable("acc", "f8", ("r", "t"))[:] = acc
    assert perturb_records(tmp_path / "c.nc") == pytest.approx(2.0**-52, rel=0.5)
    with netCDF4.Dataset(tmp_path / "c.nc") as nc:
        new = nc["acc"][:]
    assert np.all(new[acc != 0] != acc[acc != 0]) and new[0, 2] == 0.0
    assert np.all(np.abs(new - acc) <= 2 * np.spacing(np.abs(acc)))


@pytest.mark.integration
def test_the_run_recorded_the_generic_machine(generic_run):
    rec = json.loads((generic_run / (TABLES[0] + ".provenance.json")).read_text())
    assert rec["machine"]["numba_cpu_name"] == "generic"
    assert (rec["machine"]["npy_disable_cpu_features"] or "") == " ".join(disabled_simd())


@pytest.mark.integration
@pytest.mark.parametrize("path", [*TABLES, *(t.replace(".csv", ".md") for t in TABLES)])
def test_tables_from_generic_code_agree_with_the_published_ones(generic_run, path):
    fresh = (generic_run / path).read_text(encoding="utf-8")
    res = compare_text(_committed(path), fresh, Path(path).suffix, Path(path).stem)
    assert res.text_difference is None, res.text_difference
    assert not res.beyond, "\n".join(str(d) for d in res.beyond[:5])
