"""Every rule's `code=` parameter covers the dcfpb code its script runs.

A rule reruns when its `params: code=code_version(...)` changes; a module the script imports that
lies outside that closure could change a table without a rerun (stale results that look current).
The rule blocks are read from workflow/rules/*.smk as text: the script path and the `code=` value
(a `code_version(...)` call or a constant of the file bound to one).
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from dcfpb.audit.code_hash import module_closure

REPO = Path(__file__).resolve().parents[1]
RULES = sorted((REPO / "workflow/rules").glob("*.smk"))
ALWAYS = ("dcfpb.audit.provenance", "dcfpb.audit.pipeline")  # added by common.smk's code_version


def _declared(expr: str, constants: dict[str, str]) -> list[str] | None:
    expr = expr.strip().rstrip(",")
    expr = constants.get(expr, expr)
    m = re.match(r"code_version\((.*)\)\s*$", expr, re.S)
    return re.findall(r'"(dcfpb[\w.]*)"', m.group(1)) if m else None


def _script_imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("dcfpb"):
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("dcfpb")}
    return out


def _rules():
    for smk in RULES:
        text = smk.read_text(encoding="utf-8")
        constants = {
            m.group(1): m.group(2) for m in re.finditer(r"^([A-Z0-9_]+)\s*=\s*(code_version\([^\n]*\))", text, re.M)
        }
        for block in re.split(r"\n(?=\s*(?:rule|checkpoint) \w+:)", text):
            name = re.search(r"(?:rule|checkpoint) (\w+):", block)
            script = re.search(r'script:\s*\n\s*"([^"]+)"', block)
            if name and script:
                code = re.search(r"code=([^\n]+)", block)
                yield name.group(1), (smk.parent / script.group(1)).resolve(), code and code.group(1), constants


RULE_LIST = list(_rules())


def test_the_rule_files_are_read():
    assert len(RULE_LIST) > 30 and any(n == "simulate_spectra_chunk" for n, *_ in RULE_LIST)


@pytest.mark.parametrize("rule, script, code, constants", RULE_LIST, ids=[r[0] for r in RULE_LIST])
def test_rule_code_covers_its_script(rule, script, code, constants):
    assert code is not None, f"rule {rule}: no code= parameter"
    declared = _declared(code, constants)
    assert declared is not None, f"rule {rule}: code={code} is not a code_version(...) call"
    covered = set(module_closure(*declared, *ALWAYS)[0])
    for mod in sorted(_script_imports(script)):
        files, missing = module_closure(mod)
        if missing:
            continue  # an attribute (a function, a constant), not a module
        outside = [f for f in files if f not in covered]
        assert not outside, f"rule {rule}: {script.name} imports {mod}, whose {outside[0].name} is outside code={code}"


# --------------------------------------------------------------------------- the on-disk parse memo


def _fresh_memo(monkeypatch, tmp_path):
    from dcfpb.audit import code_hash

    memo = code_hash._Memo()
    memo.path = tmp_path / "memo.json"
    monkeypatch.setattr(code_hash, "_memo", lambda: memo)
    code_hash._digest_cached.cache_clear()
    code_hash._imports_cached.cache_clear()
    return code_hash, memo


def test_the_memo_gives_what_parsing_gives_and_follows_an_edit(monkeypatch, tmp_path):
    code_hash, memo = _fresh_memo(monkeypatch, tmp_path)
    src = tmp_path / "mod.py"
    src.write_text("from dcfpb.bearing import friction\n\ndef f(x):\n    return 2.0 * x\n")
    first = code_hash.source_digest(src)
    memo.save()
    assert memo.path.is_file()
    # a new process: an empty in-memory memo reads the file, and returns the same digest without parsing
    code_hash._digest_cached.cache_clear()
    reread = code_hash._Memo()
    reread.path = memo.path
    monkeypatch.setattr(code_hash, "_memo", lambda: reread)
    monkeypatch.setattr(code_hash, "_digest_cached", lambda source: pytest.fail("parsed despite the memo"))
    assert code_hash.source_digest(src) == first
    # an edit that changes the code is a new key: parsed again, another digest
    monkeypatch.undo()
    code_hash, _ = _fresh_memo(monkeypatch, tmp_path)
    src.write_text("from dcfpb.bearing import friction\n\ndef f(x):\n    return 3.0 * x\n")
    assert code_hash.source_digest(src) != first
    assert code_hash._imports_of(src, "dcfpb.mod") == {"dcfpb.bearing", "dcfpb.bearing.friction"}


def test_a_corrupt_or_unwritable_memo_only_means_parsing_again(monkeypatch, tmp_path):
    code_hash, memo = _fresh_memo(monkeypatch, tmp_path)
    memo.path.write_text("{not json")
    src = tmp_path / "mod.py"
    src.write_text("x = 1  # a comment does not count\n")
    digest = code_hash.source_digest(src)
    src.write_text("x = 1\n")
    assert code_hash.source_digest(src) == digest
    memo.path = tmp_path / "missing-dir" / "file" / "memo.json"
    (tmp_path / "missing-dir").write_text("a file where a directory is expected")
    memo.save()  # no exception, nothing written
    assert not memo.path.exists()
