"""The test tiers: a test that spawns snakemake or runs dcfpb in a fresh interpreter is marked integration.

(A fresh interpreter that only runs a few lines, e.g. a writer killed by a signal, stays in the unit tier.)
"""

import ast
from pathlib import Path

TESTS = Path(__file__).resolve().parent
HELPERS = {"smk", "planned_jobs", "planned_wildcards", "rule_graph"}  # test_workflow.py's snakemake runners
PROCESSES = {"Popen", "run", "check_output", "check_call", "call"}


def _marked(decorators) -> bool:
    return any("integration" in ast.unparse(d) for d in decorators)


def _spawns(fn: ast.FunctionDef) -> bool:
    for node in ast.walk(fn):
        if isinstance(node, ast.Call):
            name = node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, "id", "")
            text = ast.unparse(node)
            if name in HELPERS or (name in PROCESSES and any(w in text for w in ("SNAKEMAKE", "snakemake", "dcfpb"))):
                return True
        if isinstance(node, ast.Name) and node.id == "SNAKEMAKE":
            return True
    return False


def test_every_test_that_spawns_a_process_is_in_the_integration_tier():
    unmarked = []
    for path in sorted(TESTS.glob("test_*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        whole = any(
            isinstance(n, ast.Assign)
            and any(getattr(t, "id", "") == "pytestmark" for t in n.targets)
            and "integration" in ast.unparse(n.value)
            for n in tree.body
        )
        if whole:
            continue
        for fn in tree.body:
            if isinstance(fn, ast.FunctionDef) and fn.name.startswith("test_") and _spawns(fn):
                if not _marked(fn.decorator_list):
                    unmarked.append(f"{path.name}::{fn.name}")
    assert not unmarked, f"spawn a process but are not marked @pytest.mark.integration: {unmarked}"
