"""The library stands alone: a wheel installed in a fresh environment outside the checkout imports every module
and runs `dcfpb gm list` and `dcfpb simulate` (the schema and the thesis tables are package data)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration

REPO = Path(__file__).resolve().parents[1]

IMPORT_ALL = """
import importlib, pkgutil, sys
import dcfpb
from dcfpb.audit.config_schema import schema_path
names = [m.name for m in pkgutil.walk_packages(dcfpb.__path__, "dcfpb.") if not m.name.endswith("__main__")]
for n in names:
    importlib.import_module(n)
print(len(names), dcfpb.__file__, schema_path())
"""


def _run(cmd, cwd, env):
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(python of a fresh environment with the wheel installed, a working directory outside the checkout, env)."""
    root = tmp_path_factory.mktemp("wheel")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["NUMBA_CACHE_DIR"] = str(root / "numba")
    # built from a copy of the sources: setuptools leaves a build/ folder beside what it builds
    src = root / "source"
    src.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(REPO / name, src / name)
    shutil.copytree(REPO / "src", src / "src", ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(root / "dist"), str(src)], root, env)
    wheel = next((root / "dist").glob("dcfpb-*.whl"))
    uv = shutil.which("uv", path=str(Path(sys.executable).parent))
    venv = root / "venv"
    lock = str(REPO / "requirements-lock.txt")
    if uv:  # the lock's versions, from uv's cache when make install has filled it
        _run([uv, "venv", "-q", str(venv), "--python", sys.executable], root, env)
        _run([uv, "pip", "install", "-q", "--python", str(venv / "bin" / "python"), "-c", lock, str(wheel)], root, env)
    else:
        _run([sys.executable, "-m", "venv", str(venv)], root, env)
        _run([str(venv / "bin" / "python"), "-m", "pip", "install", "-q", "-c", lock, str(wheel)], root, env)
    work = root / "work"
    work.mkdir()
    return venv / "bin" / "python", work, env


def test_every_module_imports_from_the_wheel_with_its_package_data(installed):
    python, work, env = installed
    n, where, schema = _run([str(python), "-c", IMPORT_ALL], work, env).split()
    assert int(n) > 100
    assert str(REPO) not in where and str(REPO) not in schema and Path(schema).is_file()


def test_gm_list_and_simulate_run_from_the_wheel(installed):
    python, work, env = installed
    dcfpb = [str(python), "-m", "dcfpb"]
    assert _run([*dcfpb, "gm", "list"], work, env).strip().endswith("50 records")
    (work / "acc.txt").write_text("\n".join(f"{0.3 * ((i % 100) - 50) / 50:.4f}" for i in range(400)) + "\n")
    out = json.loads(_run([*dcfpb, "simulate", "--accel-x", "acc.txt", "--dt-input", "0.01"], work, env))
    assert out["n_steps"] > 100 and 0 < out["d_max_mm"] < 1e4
