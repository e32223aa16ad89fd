"""No import cycle inside dcfpb: the graph of every ``import`` (module level and deferred, in functions)."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "src" / "dcfpb"


def _module_name(path: Path) -> str:
    parts = ["dcfpb", *path.relative_to(ROOT).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """dcfpb module -> the dcfpb modules it imports (``from pkg import name`` counts as pkg.name when
    that is a module, else as pkg); parent packages are not edges (importing a.b runs a/__init__)."""
    files = {_module_name(p): p for p in ROOT.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for mod, path in files.items():
        package = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        edges: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[: len(base) - (node.level - 1)] if node.level > 1 else base
                    base = ".".join(base + ([node.module] if node.module else []))
                else:
                    base = node.module or ""
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in files else base for a in node.names]
            else:
                continue
            edges |= {t for t in targets if t in files and t != mod}
        graph[mod] = edges
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as [a, b, ..., a], or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt) :] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def test_the_graph_sees_deferred_imports():
    graph = import_graph()
    assert "dcfpb.bearing.simulate" in graph and "dcfpb.bearing.model" in graph["dcfpb.bearing.simulate"]


def test_find_cycle_finds_one():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_cycle_inside_dcfpb():
    cycle = find_cycle(import_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_no_two_way_dependency_between_subpackages():
    """Collapsed to dcfpb.<first level> (lab, diagnosis, spectra, ...), the graph has no cycle either:
    importing dcfpb.a.x runs dcfpb/a/__init__.py, so a package cycle is an import cycle in waiting."""
    top = {}
    for mod, edges in import_graph().items():
        a = ".".join(mod.split(".")[:2])
        top.setdefault(a, set()).update(b for b in (".".join(e.split(".")[:2]) for e in edges) if b != a)
    cycle = find_cycle(top)
    assert cycle is None, "two-way package dependency: " + " -> ".join(cycle)


def _package_of(module: str) -> str:
    """dcfpb.spectra.cube -> "spectra", dcfpb.bearing.simulate -> "bearing"; dcfpb itself -> ""."""
    if module == "dcfpb.__main__":
        return "cli"  # python -m dcfpb runs the command
    parts = module.split(".")
    is_package = (ROOT.joinpath(*parts[1:]) / "__init__.py").is_file()
    if len(parts) > 2 or (len(parts) == 2 and is_package):
        return parts[1]
    return ""


def forbidden_imports(graph: dict[str, set[str]]) -> list[str]:
    """Every import between dcfpb packages that dcfpb.audit.stages does not allow, as "a -> b"."""
    from dcfpb.audit.stages import allowed_import

    out = []
    for mod, edges in sorted(graph.items()):
        for dep in sorted(edges):
            a, b = _package_of(mod), _package_of(dep)
            if a != b and not allowed_import(a, b):
                out.append(f"{mod} -> {dep}")
    return out


def test_stages_use_the_library_and_no_other_stage():
    """Stages import the library (dcfpb.bearing, dcfpb.audit, dcfpb.thesis, the measured-test format,
    the rig, the records), and another stage only where dcfpb.audit.stages declares it."""
    assert forbidden_imports(import_graph()) == []


def test_a_stage_importing_another_stage_is_caught():
    graph = {
        "dcfpb.validation.stage": {"dcfpb.bearing.simulate", "dcfpb.thesis.lab_tests", "dcfpb.ground_motions.record"},
        "dcfpb.design.stage": {"dcfpb.spectra.selection"},  # declared: design uses spectra
        "dcfpb.lab.protocols": {"dcfpb.validation.runs"},  # the rig must not need a stage
        "dcfpb.spectra.cube": {"dcfpb.decomposition.runs"},
        "dcfpb.bearing.simulate": {"dcfpb.spectra.cube"},  # the library must not need a stage
    }
    assert forbidden_imports(graph) == [
        "dcfpb.bearing.simulate -> dcfpb.spectra.cube",
        "dcfpb.lab.protocols -> dcfpb.validation.runs",
        "dcfpb.spectra.cube -> dcfpb.decomposition.runs",
    ]
