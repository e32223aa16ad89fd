"""The code version of a rule: a hash of the ``dcfpb`` code it runs.

``code_version(*modules)`` is a short hash of the code of the given ``dcfpb`` modules and of
everything they import inside ``dcfpb`` (static ``import`` scan, no import executed).  Rules pass
it as a ``params:`` entry so that editing the model library reruns exactly the rules whose scripts
depend on the edited module; ``dcfpb.audit.numba_cache`` keys each kernel module's machine code by the
same closure.  The code is hashed as its syntax tree without comments, docstrings or layout
(``source_digest``), so an edit that cannot change a number reruns nothing.
"""

from __future__ import annotations

import ast
import atexit
import functools
import hashlib
import json
import os
import sys
from collections.abc import Iterable
from pathlib import Path

PACKAGE = "dcfpb"
MEMO_ENTRIES = 4096  # kept in the on-disk memo; a package has a few hundred files


def _package_dir() -> Path:
    import dcfpb

    return Path(dcfpb.__file__).resolve().parent


def _module_file(name: str, root: Path) -> Path | None:
    """File of module ``dcfpb.a.b`` under ``root`` (= the dcfpb package dir), without importing it."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = root.joinpath(*parts[1:])
    for cand in (base.with_suffix(".py"), base / "__init__.py"):
        if cand.is_file():
            return cand
    if len(parts) == 1:
        return root / "__init__.py"
    return None


def _module_name(path: Path, root: Path) -> str:
    """``<root>/a/b.py`` -> ``dcfpb.a.b``; ``<root>/a/__init__.py`` -> ``dcfpb.a``."""
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join([PACKAGE, *parts])


def _parent_packages(name: str) -> list[str]:
    """``dcfpb.a.b`` -> ``["dcfpb", "dcfpb.a"]``: importing a module runs every parent ``__init__``."""
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


class _Memo:
    """Results of parsing a source file, keyed by the sha256 of its bytes, kept on disk between processes.

    Parsing is the cost of a code version (about 1 s for a stage's closure; every Snakemake job and
    every DAG build computes some), and its result is a function of the file's bytes and the
    Python version only (``ast`` output differs between versions: the file name carries the cache
    tag).  A missing, unreadable or unwritable memo only means parsing again.
    """

    def __init__(self) -> None:
        self.path = _package_dir() / "__pycache__" / f"dcfpb-code-hash.{sys.implementation.cache_tag}.json"
        self.entries: dict[str, object] | None = None
        self.dirty = False

    def _load(self) -> dict[str, object]:
        if self.entries is None:
            try:
                loaded = json.loads(self.path.read_text(encoding="utf-8"))
                self.entries = loaded if isinstance(loaded, dict) else {}
            except (OSError, ValueError):
                self.entries = {}
            atexit.register(self.save)
        return self.entries

    def get(self, key: str):
        return self._load().get(key)

    def put(self, key: str, value) -> None:
        self._load()[key] = value
        self.dirty = True

    def save(self) -> None:
        if not self.dirty or self.entries is None:
            return
        keep = dict(list(self.entries.items())[-MEMO_ENTRIES:])
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            tmp.write_text(json.dumps(keep), encoding="utf-8")
            os.replace(tmp, self.path)  # atomic: a reader sees the old memo or the new one
        except OSError:
            try:
                tmp.unlink(missing_ok=True)
            except OSError:
                pass
        self.dirty = False


@functools.cache
def _memo() -> _Memo:
    return _Memo()


def _memoised(kind: str, source: bytes, compute, *key_parts: str):
    key = "\0".join((kind, hashlib.sha256(source).hexdigest(), *key_parts))
    hit = _memo().get(key)
    if hit is not None:
        return hit
    value = compute()
    _memo().put(key, value)
    return value


def _imports_of(path: Path, modname: str) -> set[str]:
    """Absolute names of the dcfpb modules imported by ``path`` (candidates; may include attributes)."""
    source = path.read_bytes()
    found = _memoised(
        "imports", source, lambda: sorted(_imports_cached(path.name, modname, source)), path.name, modname
    )
    return set(found)


@functools.lru_cache(maxsize=4096)
def _imports_cached(filename: str, modname: str, source: bytes) -> frozenset[str]:
    try:
        tree = ast.parse(source.decode("utf-8"), filename=filename)
    except (SyntaxError, UnicodeDecodeError):
        return frozenset()
    is_pkg = filename == "__init__.py"
    package = modname if is_pkg else modname.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == PACKAGE:
                    found.add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base_parts = package.split(".")
                if node.level > 1:
                    base_parts = base_parts[: len(base_parts) - (node.level - 1)]
                base = ".".join(base_parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            if base.split(".")[0] != PACKAGE:
                continue
            found.add(base)
            for alias in node.names:
                if alias.name != "*":
                    found.add(f"{base}.{alias.name}")
    return frozenset(found)


def module_closure(*modules: str) -> tuple[list[Path], list[str]]:
    """Source files of ``modules`` and their transitive imports inside dcfpb; plus names not found.

    A requested package stands for every module in it (a stage's rules call into its stage.py,
    tables, plots, ... whatever the package ``__init__`` imports); a package reached only as the
    parent of an import contributes its ``__init__`` alone.
    """
    root = _package_dir()
    seen: dict[str, Path] = {}
    missing: list[str] = []
    todo = [m if m.startswith(PACKAGE) else f"{PACKAGE}.{m}" for m in modules]
    for name in list(todo):
        init = _module_file(name, root)
        if init is not None and init.name == "__init__.py":
            todo += [_module_name(f, root) for f in sorted(init.parent.rglob("*.py")) if f != init]
    requested = set(todo)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        f = _module_file(name, root)
        if f is None:
            if name in requested:
                missing.append(name)
            continue  # an attribute such as dcfpb.bearing.constants.G_MM_S2, not a module
        seen[name] = f
        todo.extend(p for p in _parent_packages(name) if p not in seen)
        todo.extend(_imports_of(f, name) - seen.keys())
    files = sorted(set(seen.values()))
    return files, sorted(missing)


def _strip_docstrings(tree: ast.AST) -> ast.AST:
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if (
                body
                and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)
            ):
                node.body = body[1:] or [ast.Pass()]
    return tree


def source_digest(path: str | os.PathLike) -> str:
    """sha256 of a Python file's code: its syntax tree without comments, layout or docstrings.

    Docstrings are kept where the file reads ``__doc__`` (there they are data).  A file that does
    not parse is hashed as bytes, so it still counts as changed.
    """
    source = Path(path).read_bytes()
    return _memoised("digest", source, lambda: _digest_cached(source))


@functools.lru_cache(maxsize=4096)
def _digest_cached(source: bytes) -> str:
    try:
        tree = ast.parse(source.decode("utf-8"))
    except (SyntaxError, UnicodeDecodeError, ValueError):
        return "bytes:" + hashlib.sha256(source).hexdigest()
    if b"__doc__" not in source:
        tree = _strip_docstrings(tree)
    return hashlib.sha256(ast.dump(tree, annotate_fields=False).encode()).hexdigest()


def data_files(files: Iterable[Path]) -> list[Path]:
    """Package data read by the code in ``files``: the thesis's published values (``dcfpb/data/thesis/*.csv``)
    when ``dcfpb.thesis`` is among them, so that editing a thesis value reruns the rules that read it."""
    root = _package_dir()
    if any(Path(f).parent == root / "thesis" for f in files):
        return sorted((root / "data" / "thesis").glob("*.csv"))
    return []


def code_version(*modules: str, extra: Iterable[str | os.PathLike] = ()) -> str:
    """Short sha256 (16 hex) of the code of ``modules`` + their dcfpb imports (+ ``extra`` files).

    Module code is hashed by ``source_digest`` (comments and docstrings do not count); the package
    data that code reads (``data_files``) and ``extra`` files by their bytes.  A module that does
    not exist (yet) enters the hash as ``missing:<name>``, so the rule reruns when it appears.
    Example: ``code_version("dcfpb.bearing.simulate", "dcfpb.ground_motions.stage")``.
    """
    files, missing = module_closure(*modules)
    root = _package_dir()
    h = hashlib.sha256()
    for f in files:
        h.update(f.relative_to(root).as_posix().encode() + b"\0" + source_digest(f).encode() + b"\0")
    for f in data_files(files):
        h.update(b"data:" + f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    for name in missing:
        h.update(f"missing:{name}\0".encode())
    for f in sorted(Path(p) for p in extra):
        h.update(f.as_posix().encode() + b"\0")
        h.update(f.read_bytes() if f.is_file() else b"<absent>")
    return h.hexdigest()[:16]
