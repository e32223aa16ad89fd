"""Reading and verifying the provenance of an output and, recursively, of its inputs."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from .record import (
    PREFIX,
    REQUIRED_KEYS,
    SIDECAR_SUFFIX,
    _attrs_to_record,
    _current_config,
    _kernel_hash,
    check_regular,
    config_json,
    netcdf_content_sha256,
    open_regular,
    sha256_file,
    sidecar_path,
)


# --------------------------------------------------------------------------- reading / verifying
def read_provenance(path: str | os.PathLike) -> dict:
    """The provenance record of a pipeline output.

    netCDF: the ``dcfpb_*`` attributes (+ ``history``); any other file: its sidecar
    ``<path>.provenance.json`` (a table's ``.md`` twin falls back to the ``.csv`` sidecar).
    Raises ``FileNotFoundError`` if the file does not exist and ``ValueError`` if it carries
    no provenance, or if the netCDF file or the sidecar is no regular file (a FIFO is never opened).
    """
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"{p}: no such file")
    if _is_netcdf(p):
        attrs = _netcdf_global_attrs(p)
        rec = _attrs_to_record(attrs)
        if "rule" not in rec:
            raise ValueError(f"{p}: netCDF file has no dcfpb provenance attributes")
        return rec
    for side in (sidecar_path(p), sidecar_path(p.with_suffix(".csv")) if p.suffix.lower() == ".md" else None):
        if side is not None and side.exists():
            with open_regular(side, "a provenance record (a JSON file)") as fh:
                try:
                    rec = json.loads(fh.read().decode("utf-8"))
                except json.JSONDecodeError as exc:
                    raise ValueError(f"{side}: not valid JSON ({exc})") from None
            if not isinstance(rec, dict):
                raise ValueError(f"{side}: not a provenance record (a JSON object)")
            return rec
    raise ValueError(f"{p}: no provenance (neither netCDF attributes nor {sidecar_path(p).name})")


def _is_netcdf(path: Path) -> bool:
    return path.suffix.lower() in (".nc", ".nc4", ".netcdf")


def _carries_provenance(path: Path) -> bool:
    """Whether ``read_provenance`` would find a record for ``path`` (raw inputs have none)."""
    if _is_netcdf(path):
        try:
            return any(k.startswith(PREFIX) for k in _netcdf_global_attrs(path))
        except ValueError:
            return False
    return sidecar_path(path).exists() or (
        path.suffix.lower() == ".md" and sidecar_path(path.with_suffix(".csv")).exists()
    )


def _netcdf_global_attrs(path: Path) -> dict:
    check_regular(path, "a netCDF file")  # the netCDF library would wait on a FIFO for ever
    try:
        import netCDF4

        with netCDF4.Dataset(path) as nc:
            return {k: nc.getncattr(k) for k in nc.ncattrs()}
    except ImportError:  # pragma: no cover - netCDF4 is a dependency
        import xarray as xr

        with xr.open_dataset(path) as ds:
            return dict(ds.attrs)
    except OSError as exc:
        raise ValueError(f"{path}: not a readable netCDF file ({exc})") from None


def _resolve_input(name: str, output: Path, rec: Mapping[str, Any]) -> Path:
    """A recorded (possibly relative) input path in the project being verified, even if the project moved.

    The project is the one the verified file lies in (its absolute path minus the recorded relative output
    path), else the current directory -- never the recorded ``workdir``: a copied project whose input is
    missing must fail, not verify against the original's file.
    """
    p = Path(name)
    if p.is_absolute():
        return p
    recorded_out = rec.get("output")
    if recorded_out and not Path(recorded_out).is_absolute():
        # project root = this file's absolute path minus the recorded relative output path
        parts = Path(recorded_out).parts
        absolute = output.resolve()
        if len(absolute.parts) >= len(parts) and absolute.parts[-len(parts) :] == parts:
            return Path(*absolute.parts[: len(absolute.parts) - len(parts)]) / p
    return Path.cwd() / p


@dataclasses.dataclass(frozen=True)
class _Problem:
    """One verification failure; ``via``: the inputs between it and the verified file, nearest last."""

    kind: str
    subject: str
    via: tuple[str, ...] = ()
    upstream: bool = False
    own: bool = False  # about the verified file itself (its output or its record)

    def __str__(self) -> str:
        chain = "".join(f" <- {v}" for v in self.via)
        return f"{'upstream ' if self.upstream else ''}{self.kind}: {self.subject}{chain}"

    def seen_through(self, name: str) -> _Problem:
        """The problem as the consumer of input ``name`` reports it."""
        via = () if self.own else (*self.via, name)
        return _Problem(self.kind, self.subject, via, upstream=True)


@dataclasses.dataclass
class VerifyResult:
    """``problems``: one line per failure (empty: all ok); ``notes``: informational lines."""

    problems: list[str]
    notes: list[str]
    records: int  # provenance records checked (the file's own and every upstream one)

    @property
    def ok(self) -> bool:
        return not self.problems


def _differences(old: Any, new: Any, where: str) -> list[str]:
    """Dotted keys at which two config values differ."""
    if isinstance(old, Mapping) and isinstance(new, Mapping):
        out: list[str] = []
        for key in sorted(set(old) | set(new), key=str):
            out += _differences(old.get(key), new.get(key), f"{where}.{key}")
        return out
    return [] if config_json(old) == config_json(new) else [where]


class _Verifier:
    def __init__(self, config_files: Sequence[str | os.PathLike] | None):
        self.config_files = None if config_files is None else [os.fspath(f) for f in config_files]
        self.done: dict[str, list[_Problem]] = {}
        self.active: set[str] = set()
        self.hashes: dict[str, str] = {}
        self.notes: list[str] = []
        self.records = 0

    def sha(self, path: Path) -> str:
        key = str(path.resolve())
        if key not in self.hashes:
            self.hashes[key] = sha256_file(path)
        return self.hashes[key]

    def file(self, path: Path, name: str, rec: Mapping[str, Any] | None = None, top: bool = False) -> list[_Problem]:
        key = str(path.resolve())
        if key in self.done:
            return self.done[key]
        if key in self.active:  # a cycle: this file is already being verified further down the chain
            return []
        self.active.add(key)
        try:
            if rec is None:
                try:
                    rec = read_provenance(path)
                except ValueError as exc:
                    self.done[key] = [_Problem("unreadable record", f"{name} ({exc})", own=True)]
                    return self.done[key]
            problems = self.record(path, name, rec, top)
        finally:
            self.active.discard(key)
        unique = list(dict.fromkeys(problems))
        self.done[key] = unique
        return unique

    def record(self, path: Path, name: str, rec: Mapping[str, Any], top: bool) -> list[_Problem]:
        self.records += 1
        lacking = [k for k in REQUIRED_KEYS if k not in rec]
        if "inputs" in rec and not isinstance(rec["inputs"], Mapping):
            lacking.append("inputs as a mapping")
        if lacking:
            return [_Problem("incomplete record", f"{name} (lacks {', '.join(lacking)})", own=True)]
        problems = self.outputs(path, name, rec)
        for inp, digest in rec["inputs"].items():
            f = _resolve_input(inp, path, rec)
            if not f.exists():
                problems.append(_Problem("missing", inp))
                continue
            try:
                changed = self.sha(f) != digest
            except (OSError, ValueError) as exc:  # a FIFO, a device, a file it may not read: not opened/hashed
                problems.append(_Problem("unreadable", f"{inp} ({str(exc).splitlines()[0]})"))
                continue
            if changed:
                problems.append(_Problem("changed", inp))
            for q, qname in self.upstream(f, inp):
                problems += [p.seen_through(qname) for p in self.file(q, qname)]
        problems += self.config(path, rec, top)
        if top:
            self.kernel_note(rec)
        return problems

    @staticmethod
    def upstream(f: Path, name: str) -> list[tuple[Path, str]]:
        """The files of input ``f`` that carry provenance (a directory input: those inside it)."""
        if f.is_dir():
            return [
                (q, f"{name.rstrip('/')}/{q.relative_to(f).as_posix()}")
                for q in sorted(f.rglob("*"))
                if q.is_file() and not q.name.endswith(SIDECAR_SUFFIX) and _carries_provenance(q)
            ]
        return [(f, name)] if _carries_provenance(f) else []

    def outputs(self, path: Path, name: str, rec: Mapping[str, Any]) -> list[_Problem]:
        if "output_sha256" not in rec:
            return [_Problem("record predates output hashing", name, own=True)]
        if _is_netcdf(path):
            files = [(path, name, rec["output_sha256"], netcdf_content_sha256)]
        else:
            twin = not sidecar_path(path).exists() and path.suffix.lower() == ".md"  # reads the .csv sidecar
            owner, owner_name = (
                (path.with_suffix(".csv"), str(Path(name).with_suffix(".csv"))) if twin else (path, name)
            )
            files = [(owner, owner_name, rec["output_sha256"], sha256_file)]
            if "markdown_sha256" in rec:
                files.append(
                    (
                        owner.with_suffix(".md"),
                        str(Path(owner_name).with_suffix(".md")),
                        rec["markdown_sha256"],
                        sha256_file,
                    )
                )
        problems = []
        for f, fname, digest, hasher in files:
            if not f.exists():
                problems.append(_Problem("output missing", fname, own=True))
                continue
            try:
                edited = hasher(f) != digest
            except (OSError, RuntimeError, ValueError) as exc:  # e.g. a truncated netCDF file
                problems.append(_Problem("output unreadable", f"{fname} ({str(exc).splitlines()[0]})", own=True))
                continue
            if edited:
                problems.append(_Problem("output edited", fname, own=True))
        return problems

    def config(self, path: Path, rec: Mapping[str, Any], top: bool) -> list[_Problem]:
        cfg = str(rec["config"])
        if hashlib.sha256(cfg.encode()).hexdigest() != rec["config_sha256"]:
            return [_Problem("config", "stored config does not match its sha256")]
        names = self.config_files if self.config_files is not None else list(rec.get("config_files") or [])
        if not names:
            if top:
                self.notes.append("config not compared with a config file: the record names none (see --config)")
            return []
        recorded = json.loads(cfg)
        sections = rec.get("config_sections")
        if sections is None:  # a record that does not say which sections: every key of the subset
            sections = list(recorded) if isinstance(recorded, Mapping) else []
        if not sections:
            if top:
                self.notes.append("config not compared with a config file: the subset is no set of config sections")
            return []
        files = [Path(n) if self.config_files is not None else _resolve_input(n, path, rec) for n in names]
        absent = [_Problem("config missing", n) for n, f in zip(names, files, strict=False) if not f.is_file()]
        if absent:
            return absent
        from ..config_schema import schema_path

        where = ", ".join(names)
        try:  # the defaults are the installed package's schema: the one the code that verifies runs with
            current = _current_config(files, rec.get("config_overrides"), schema_path())
        except (FileNotFoundError, ValueError) as exc:
            return [_Problem("config unreadable", str(exc))]
        problems = []
        for sec in sections:
            if sec not in current:
                problems.append(_Problem("config changed", f"{sec} (no such section in {where})"))
                continue
            old, new = recorded.get(sec), current[sec]
            if isinstance(old, Mapping) and isinstance(new, Mapping) and old:
                new = {k: new.get(k) for k in old}  # the keys the rule read, not the ones it left out
            keys = _differences(old, new, sec)
            if keys:
                shown = ", ".join(keys[:5]) + (f" and {len(keys) - 5} more" if len(keys) > 5 else "")
                problems.append(_Problem("config changed", f"{shown} ({where})"))
        return problems

    def kernel_note(self, rec: Mapping[str, Any]) -> None:
        recorded = rec.get("kernel_hash")
        if not recorded or recorded == "unknown":
            return
        try:
            current = _kernel_hash()
        except Exception:  # noqa: BLE001 - informational only
            return
        if current not in ("unknown", recorded):
            self.notes.append(f"kernel code differs from the current tree (record {recorded}, tree {current})")


def verify_report(path: str | os.PathLike, config_files: Sequence[str | os.PathLike] | None = None) -> VerifyResult:
    """Verify the provenance of ``path`` and of everything upstream of it (see the module docstring).

    ``config_files`` (merge order) replace the config files the records name.  Raises
    ``FileNotFoundError`` / ``ValueError`` like ``read_provenance`` for ``path`` itself; problems
    upstream are reported, not raised.
    """
    p = Path(path)
    rec = read_provenance(p)
    v = _Verifier(config_files)
    problems = v.file(p, os.fspath(path), rec, top=True)
    return VerifyResult([str(x) for x in problems], list(dict.fromkeys(v.notes)), v.records)


def verify(path: str | os.PathLike, config_files: Sequence[str | os.PathLike] | None = None) -> list[str]:
    """The problem lines of ``verify_report``: ``changed: <input>``, ``missing: <input>``,
    ``output edited: <file>``, ``config changed: ...``, ``upstream ...: <file> <- <input>`` ...;
    empty if everything still matches.
    """
    return verify_report(path, config_files).problems
