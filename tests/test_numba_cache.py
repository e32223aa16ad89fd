"""Numba's cache follows the code: an edit in any module a cached kernel is compiled from recompiles it.

Each check runs a copy of the package in a fresh interpreter (as a CLI call or a pipeline job
would), edits one module the kernels call, runs again in a new interpreter and asserts that the
result moved — and that going back to the original code gives the original numbers from cache.
"""

from __future__ import annotations

import ast
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import dcfpb
from dcfpb.audit import numba_cache
from dcfpb.audit.code_hash import code_version

PKG = Path(dcfpb.__file__).resolve().parent

PROBE = textwrap.dedent(
    """
    import json, sys
    import numpy as np
    t = np.arange(0.0, 6.0, 0.01)
    ag = 0.5 * np.sin(2 * np.pi * t / 1.2) * np.exp(-((t - 2.5) / 1.0) ** 2)
    out = {}
    want = sys.argv[1].split(",")
    if "sdof" in want:
        from dcfpb.bearing.model import BearingModel
        from dcfpb.bearing.simulate import simulate_sdof
        ds = simulate_sdof(ag, None, 0.01, BearingModel(phi_mm=100.0, mu0=0.05))
        out["sdof"] = [float(ds.attrs["d_max_mm"]), float(ds.attrs["T_max_C"])]
        from dcfpb.bearing import kernels
        out["sdof_cache_hits"] = int(sum(kernels.sdof_kernel.stats.cache_hits.values()))
    if "batch" in want:
        from dcfpb.bearing.model import BearingModel
        from dcfpb.spectra import batch as B
        packed = B.pack_records([(ag, 0.6 * ag, 0.01)], 0.0025)
        res = B.run_batch(packed, [0], [BearingModel(phi_mm=100.0, mu0=0.05)], 0.0025, B.RUN_1D)
        out["batch"] = float(res[0, B.OUT_D1])
    if "lab" in want:
        from dcfpb.lab.rig import run_rig
        tt = np.arange(0.0, 4.0, 0.005)
        test = run_rig(tt, 100.0 * np.sin(2 * np.pi * tt / 2.0), seed=0)
        out["lab"] = float(np.abs(test.Fx_kN).max())
    print(json.dumps(out))
    """
)


def _run(root: Path, what: str) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_CACHE", "DCFPB_NUMBA"))}
    env["PYTHONPATH"] = str(root)
    proc = subprocess.run(
        [sys.executable, "-c", PROBE, what], cwd=root, env=env, capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _edit(path: Path, old: str, new: str) -> str:
    text = path.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{path.name}: expected the line {old!r} once"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return text


@pytest.fixture(scope="module")
def copy(tmp_path_factory):
    # the repository's layout: the package under src/ (its config schema is package data)
    root = tmp_path_factory.mktemp("pkg")
    shutil.copytree(PKG, root / "src" / "dcfpb", ignore=shutil.ignore_patterns("__pycache__"))
    # The checkout's machine code for this very code (same sources, same modification times, which
    # numba's index checks): the baseline loads it, and only an edited module's kernels compile.
    cache = root / "src" / "dcfpb" / "__pycache__" / "numba"
    for module, key in numba_cache.kernel_keys().items():
        src = numba_cache.cache_root() / f"{module}-{key}"
        if src.is_dir():
            shutil.copytree(src, cache / src.name)
    return root / "src"


@pytest.fixture(scope="module")
def baseline(copy):
    return _run(copy, "sdof,batch,lab")


def _changed_then_restored(copy, baseline, rel, old, new, what):
    path = copy / "dcfpb" / rel
    original = _edit(path, old, new)
    try:
        edited = _run(copy, what)
    finally:
        path.write_text(original, encoding="utf-8")
    restored = _run(copy, what)
    for key in what.split(","):
        assert edited[key] != baseline[key], f"{key}: result unchanged after editing {rel} (stale machine code)"
        assert restored[key] == baseline[key], f"{key}: original code no longer gives the original result"
    return edited, restored


@pytest.mark.integration
def test_friction_law_edit_recompiles_the_design_and_lab_kernels(copy, baseline):
    _, restored = _changed_then_restored(
        copy, baseline, "bearing/friction.py", "    return mu\n", "    return 0.5 * mu\n", "sdof,lab"
    )
    assert restored["sdof_cache_hits"] > 0  # back on the old code, the old machine code is reused


@pytest.mark.integration
def test_heat_kernel_edit_recompiles_the_driver(copy, baseline):
    edited, _ = _changed_then_restored(
        copy,
        baseline,
        "bearing/heat.py",
        "    gain = w * (1.0 - decay) / s\n",
        "    gain = 2.0 * w * (1.0 - decay) / s\n",
        "sdof",
    )
    assert edited["sdof"][1] > baseline["sdof"][1]  # twice the heat gain: hotter plate


@pytest.mark.integration
def test_driver_edit_recompiles_the_spectra_batch_kernel(copy, baseline):
    _changed_then_restored(
        copy,
        baseline,
        "bearing/kernels.py",
        "        speed_mu = v_override[i] if use_vo else speed\n",
        "        speed_mu = v_override[i] if use_vo else 0.0\n",
        "batch",
    )


def test_kernel_modules_list_every_module_that_compiles_kernels():
    compiled, direct, fast = set(), [], []
    for f in PKG.rglob("*.py"):
        mod = ".".join(("dcfpb", *f.relative_to(PKG).with_suffix("").parts))
        tree = ast.parse(f.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.ImportFrom)
                and node.module == "numba"
                and any(a.name in ("njit", "jit", "vectorize", "guvectorize", "stencil") for a in node.names)
            ):
                direct.append(mod)
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "njit":
                if any(k.arg == "cache" for k in node.keywords):
                    compiled.add(mod)
                # results must not depend on the order floating-point operations are reassociated in
                fast.extend(mod for k in node.keywords if k.arg in ("fastmath", "error_model"))
    assert not direct, f"modules compiling with numba's own cache (stale across modules): {direct}"
    assert not fast, f"fastmath / error_model options in {fast}"
    assert compiled == set(numba_cache.KERNEL_MODULES)


def test_cache_key_and_code_version_follow_code_not_comments(tmp_path, monkeypatch):
    pkg = tmp_path / "dcfpb"
    shutil.copytree(PKG, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr("dcfpb.audit.code_hash._package_dir", lambda: pkg)
    numba_cache._module_manifest.cache_clear()
    try:
        before = numba_cache.module_key("dcfpb.bearing.kernels")
        lab_before = numba_cache.module_key("dcfpb.lab.kernels")
        version = code_version("dcfpb.bearing.kernels")
        f = pkg / "bearing" / "constants.py"
        f.write_text(f.read_text(encoding="utf-8") + "\n# a comment only\n", encoding="utf-8")
        numba_cache._module_manifest.cache_clear()
        assert numba_cache.module_key("dcfpb.bearing.kernels") == before
        assert code_version("dcfpb.bearing.kernels") == version  # a pipeline rule does not rerun either
        f.write_text(f.read_text(encoding="utf-8") + "EXTRA_CONSTANT = 1.0\n", encoding="utf-8")
        numba_cache._module_manifest.cache_clear()
        assert numba_cache.module_key("dcfpb.bearing.kernels") != before
        assert numba_cache.module_key("dcfpb.lab.kernels") != lab_before
        assert code_version("dcfpb.bearing.kernels") != version
    finally:
        numba_cache._module_manifest.cache_clear()


def test_old_cache_versions_are_pruned(tmp_path):
    for i in range(7):
        d = tmp_path / f"dcfpb.bearing.kernels-{i:016x}"
        d.mkdir()
        os.utime(d, (1_000_000 + i, 1_000_000 + i))
    other = tmp_path / "dcfpb.bearing.heat-0000000000000001"
    other.mkdir()
    removed = numba_cache._prune(tmp_path, "dcfpb.bearing.kernels", keep=3)
    assert len(removed) == 4
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == [other.name] + [f"dcfpb.bearing.kernels-{i:016x}" for i in (4, 5, 6)]


def test_kernel_hash_is_stable_within_a_process():
    assert numba_cache.kernel_hash() == numba_cache.kernel_hash()
    assert len(numba_cache.kernel_hash()) == 16
    assert set(numba_cache.kernel_keys()) == set(numba_cache.KERNEL_MODULES)
