"""Helpers shared by the Snakemake workflow (``workflow/``) and its scripts.

* ``code_version(*modules)``: a short hash of the code of the given ``dcfpb`` modules and of
  everything they import inside ``dcfpb`` (static ``import`` scan, no import executed).  Rules
  pass it as a ``params:`` entry so that editing the model library reruns exactly the rules whose
  scripts depend on the edited module.  The code is hashed as its syntax tree without comments,
  docstrings or layout (``source_digest``), so an edit that cannot change a number reruns nothing.
* ``script_logging(snakemake)``: route ``logging`` (and warnings) of a rule's script to its
  ``log:`` file and stderr; use as a context manager so a traceback also lands in the log.
* ``load_thesis_items`` / ``build_index``: the thesis figure/table list and ``reports/index.md``.
"""

from __future__ import annotations

import ast
import contextlib
import csv
import functools
import hashlib
import logging
import os
import sys
import time
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from . import job_profile

PACKAGE = "dcfpb"
STATUSES = ("planned", "not_reproducible")
STAGE_NAMES = ("ingest", "validation", "decomposition", "spectra", "design", "diagnosis", "chapter2", "opensees")
"""Stages a planned thesis item can name (the ``stage`` column of data/raw/thesis_items.csv)."""


# --------------------------------------------------------------------------- code version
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


def _imports_of(path: Path, modname: str) -> set[str]:
    """Absolute names of the dcfpb modules imported by ``path`` (candidates; may include attributes)."""
    return set(_imports_cached(path.name, modname, path.read_bytes()))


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
            continue  # an attribute such as dcfpb.constants.G_MM_S2, not a module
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
    return _digest_cached(Path(path).read_bytes())


@functools.lru_cache(maxsize=4096)
def _digest_cached(source: bytes) -> str:
    try:
        tree = ast.parse(source.decode("utf-8"))
    except (SyntaxError, UnicodeDecodeError, ValueError):
        return "bytes:" + hashlib.sha256(source).hexdigest()
    if b"__doc__" not in source:
        tree = _strip_docstrings(tree)
    return hashlib.sha256(ast.dump(tree, annotate_fields=False).encode()).hexdigest()


def code_version(*modules: str, extra: Iterable[str | os.PathLike] = ()) -> str:
    """Short sha256 (16 hex) of the code of ``modules`` + their dcfpb imports (+ ``extra`` files).

    Module code is hashed by ``source_digest`` (comments and docstrings do not count); ``extra``
    files by their bytes.  A module that does not exist (yet) enters the hash as
    ``missing:<name>``, so the rule reruns when it appears.  Example:
    ``code_version("dcfpb.simulate", "dcfpb.ground_motions.stage")``.
    """
    files, missing = module_closure(*modules)
    root = _package_dir()
    h = hashlib.sha256()
    for f in files:
        h.update(f.relative_to(root).as_posix().encode() + b"\0" + source_digest(f).encode() + b"\0")
    for name in missing:
        h.update(f"missing:{name}\0".encode())
    for f in sorted(Path(p) for p in extra):
        h.update(f.as_posix().encode() + b"\0")
        h.update(f.read_bytes() if f.is_file() else b"<absent>")
    return h.hexdigest()[:16]


def validate_package_section(config: Mapping[str, Any], section: str, package: str, schema_name: str) -> bool:
    """Validate ``config[section]`` against the schema fragment ``<package dir>/<schema_name>``.

    The fragment is YAML ``{section: <JSON schema>}`` (e.g. dcfpb/ground_motions/config_schema.yaml).
    Returns False (nothing checked) if the package or the file is absent; raises
    ``jsonschema.ValidationError`` naming the section on a bad value.
    """
    import importlib.util

    import jsonschema
    import yaml

    try:
        spec = importlib.util.find_spec(package)
    except ModuleNotFoundError:
        return False
    if spec is None or not spec.origin:
        return False
    path = Path(spec.origin).parent / schema_name
    if not path.is_file() or section not in config:
        return False
    fragment = yaml.safe_load(path.read_text(encoding="utf-8"))
    schema = fragment.get(section, fragment)
    try:
        jsonschema.validate(config[section], schema, cls=jsonschema.Draft202012Validator)
    except jsonschema.ValidationError as exc:
        where = "/".join(str(p) for p in exc.absolute_path)
        exc.message = f"config section {section!r} (schema {path}): {where or '.'}: {exc.message}"
        raise
    return True


# --------------------------------------------------------------------------- script logging
@contextlib.contextmanager
def script_logging(snakemake: Any = None, log_path: str | os.PathLike | None = None, level: int = logging.INFO):
    """Send ``logging`` records (all loggers) and warnings to the rule's log file and to stderr.

    Usage inside a ``script:``::

        with script_logging(snakemake) as log:
            log.info("step 1/3 ...")
            ...

    An exception escaping the block is logged with its traceback, then re-raised (so the job
    fails and the log says why).
    """
    if log_path is None and snakemake is not None and len(snakemake.log):
        log_path = snakemake.log[0]
    rule = getattr(snakemake, "rule", None) or "dcfpb"
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if log_path:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path, mode="w", encoding="utf-8"))
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s", "%Y-%m-%d %H:%M:%S")
    root = logging.getLogger()
    old_level = root.level
    for h in handlers:
        h.setFormatter(fmt)
        root.addHandler(h)
    root.setLevel(level)
    logging.captureWarnings(True)
    log = logging.getLogger(f"dcfpb.rule.{rule}")
    profile = job_profile.enabled() and snakemake is not None
    if profile:
        startup_s, t0 = job_profile.process_age_s(), time.perf_counter()
    try:
        yield log
        if profile:
            job_profile.write(rule, startup_s, time.perf_counter() - t0)
    except BaseException:
        log.exception("rule %s failed", rule)
        raise
    finally:
        for h in handlers:
            root.removeHandler(h)
            h.close()
        root.setLevel(old_level)
        logging.captureWarnings(False)


# --------------------------------------------------------------------------- thesis items / index
ITEM_FIELDS = ("id", "kind", "number", "chapter", "section", "caption", "status", "stage", "reason", "note")


def load_thesis_items(path: str | os.PathLike) -> list[dict[str, str]]:
    """Rows of ``data/raw/thesis_items.csv`` in thesis order, checked for the expected columns."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise ValueError(f"{path}: no thesis items")
    missing = set(ITEM_FIELDS) - set(rows[0])
    if missing:
        raise ValueError(f"{path}: missing columns {sorted(missing)}")
    ids = [r["id"] for r in rows]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise ValueError(f"{path}: duplicate ids {sorted(dup)}")
    for r in rows:
        if r["status"] not in STATUSES:
            raise ValueError(f"{path}: {r['id']}: status must be one of {STATUSES}, got {r['status']!r}")
        if r["status"] == "not_reproducible" and not r["reason"]:
            raise ValueError(f"{path}: {r['id']}: a not_reproducible item needs a reason")
        if r["status"] == "planned" and r["stage"] not in STAGE_NAMES:
            raise ValueError(
                f"{path}: {r['id']}: a planned item needs the stage that regenerates it "
                f"(one of {STAGE_NAMES}), got {r['stage']!r}"
            )
    return rows


def planned_reason(stage: str) -> str:
    """Why a planned item has no file: the stage that regenerates it makes none with this configuration."""
    return f"made by the {stage} stage; not with this configuration"


def index_rows(items: list[Mapping[str, str]], registry: Mapping[str, Mapping[str, Any]]) -> list[dict[str, str]]:
    """One row per thesis item: what regenerates it, or why not (registration wins over the default)."""
    out = []
    for it in items:
        reg = registry.get(it["id"])
        if reg is not None:
            state, where = "regenerated", str(reg["path"])
            detail = str(reg.get("note") or it.get("note") or "")
            rule = str(reg.get("rule", ""))
        elif it["status"] == "not_reproducible":
            state, where, rule = "not reproducible", "", ""
            detail = it["reason"]
        else:
            state, where, rule = "not yet implemented", "", ""
            detail = planned_reason(it["stage"]) + (f"; {it['note']}" if it.get("note") else "")
        out.append(
            {
                "id": it["id"],
                "kind": it["kind"],
                "number": it["number"],
                "chapter": it["chapter"],
                "caption": it["caption"],
                "state": state,
                "file": where,
                "rule": rule,
                "detail": detail,
            }
        )
    return out


def _md(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _chapter_title(ch: str) -> str:
    return f"Appendix {ch}" if ch.isalpha() else f"Chapter {ch}"


def build_index(
    items: list[Mapping[str, str]],
    registry: Mapping[str, Mapping[str, Any]],
    extras: Mapping[str, Mapping[str, Any]] | None = None,
    relative_to: str | os.PathLike = "reports",
    title: str = "Thesis figures and tables",
) -> tuple[str, list[dict[str, str]]]:
    """Markdown of ``reports/index.md`` and its rows (thesis order, one line per item)."""
    rows = index_rows(items, registry)
    n = {s: sum(r["state"] == s for r in rows) for s in ("regenerated", "not yet implemented", "not reproducible")}
    lines = [
        f"# {title}",
        "",
        "Every figure and table of the thesis, in thesis order, with the file that regenerates it, "
        "or why it is not reproduced. Regenerate with `snakemake --cores 2`; each file's provenance: "
        "`dcfpb provenance FILE`.",
        "",
        f"{len(rows)} items: {n['regenerated']} regenerated, {n['not yet implemented']} not yet implemented, "
        f"{n['not reproducible']} not reproducible.",
        "",
    ]
    rel = Path(relative_to)

    def link(path: str) -> str:
        try:
            target = os.path.relpath(path, rel)
        except ValueError:  # pragma: no cover - different drive
            target = path
        return f"[`{path}`]({target})"

    chapter = None
    for r in rows:
        if r["chapter"] != chapter:
            chapter = r["chapter"]
            lines += ["", f"## {_chapter_title(chapter)}", "", "| Item | Caption | Status |", "|---|---|---|"]
        label = f"{'Figure' if r['kind'] == 'figure' else 'Table'} {r['number']}"
        if r["state"] == "regenerated":
            status = link(r["file"]) + f" (rule `{r['rule']}`)" + (f"; {_md(r['detail'])}" if r["detail"] else "")
        elif r["state"] == "not reproducible":
            status = f"not reproducible: {_md(r['detail'])}"
        else:
            status = f"not yet implemented ({_md(r['detail'])})"
        lines.append(f"| {label} | {_md(r['caption'])} | {status} |")
    if extras:
        lines += ["", "## Other outputs", "", "| Output | Description |", "|---|---|"]
        for name, reg in sorted(extras.items()):
            if reg.get("skipped"):  # an optional stage this installation does not run
                lines.append(
                    f"| `{reg['path']}` | {_md(reg.get('caption') or name)} (skipped: {_md(reg['skipped'])}) |"
                )
                continue
            lines.append(
                f"| {link(str(reg['path']))} | {_md(reg.get('caption') or name)} (rule `{reg.get('rule', '')}`) |"
            )
    return "\n".join(lines) + "\n", rows


# --------------------------------------------------------------------------- benchmarks
def summarize_benchmarks(folder: str | os.PathLike = "benchmarks"):
    """Per-rule and per-stage run times from ``benchmarks/<stage>/<rule>.tsv`` (Snakemake ``benchmark:``).

    Returns ``(per_rule, per_stage)`` DataFrames: seconds, max RSS (MB) per rule; number of jobs,
    summed job seconds and the longest job per stage.  Example::

        python -c "from dcfpb.pipeline import summarize_benchmarks as s; print(s()[1].to_markdown())"
    """
    import pandas as pd

    rows = []
    for f in sorted(Path(folder).glob("*/*.tsv")):
        df = pd.read_csv(f, sep="\t")
        if df.empty:
            continue
        rows.append(
            {
                "stage": f.parent.name,
                "rule": f.stem,
                "s": float(df["s"].iloc[-1]),
                "max_rss_MB": float(df["max_rss"].iloc[-1]) if "max_rss" in df else float("nan"),
            }
        )
    per_rule = pd.DataFrame(rows, columns=["stage", "rule", "s", "max_rss_MB"])
    per_stage = (
        (
            per_rule.groupby("stage", sort=False)
            .agg(jobs=("rule", "size"), job_s=("s", "sum"), longest_s=("s", "max"))
            .reset_index()
        )
        if rows
        else pd.DataFrame(columns=["stage", "jobs", "job_s", "longest_s"])
    )
    return per_rule, per_stage


def load_datasets(inputs: Any, *keys: str) -> list:
    """Open the named netCDF inputs of a rule fully into memory (files closed): one Dataset per key."""
    import xarray as xr

    out = []
    for key in keys:
        with xr.open_dataset(inputs[key]) as ds:
            out.append(ds.load())
    return out
