"""Stamped writers: netCDF, tables, text and figures written atomically, each with its provenance record."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from .atomic import atomic_target
from .record import PREFIX, netcdf_content_sha256, provenance_record, sha256_file, sidecar_path


def _hash_into(rec: dict, key: str):
    """A ``ready`` callback storing the sha256 of the finished temporary file in ``rec[key]``."""

    def ready(tmp: str) -> None:
        rec[key] = sha256_file(tmp)

    return ready


def _write_sidecar(path: Path, rec: Mapping[str, Any]) -> None:
    with atomic_target(sidecar_path(path), "w") as fh:
        json.dump(rec, fh, indent=2, sort_keys=True)
        fh.write("\n")


def write_netcdf(ds, path: str | os.PathLike, writer=None, **to_netcdf_kwargs) -> Path:
    """Write ``ds`` to ``path`` atomically (temporary file in the same directory + ``os.replace``).

    ``writer(ds, tmp_path)`` replaces ``ds.to_netcdf(tmp_path, **to_netcdf_kwargs)`` (e.g. a
    stage's own writer with its encodings).  A dataset stamped by ``stamp_dataset`` gets
    ``dcfpb_output_sha256`` (``netcdf_content_sha256`` of the written file) and, if it lacks
    one, ``dcfpb_output`` added to the temporary file before it replaces ``path``.
    """
    path = Path(path)
    stamped = PREFIX + "rule" in ds.attrs

    def ready(tmp: str) -> None:
        import netCDF4

        digest = netcdf_content_sha256(tmp)
        with netCDF4.Dataset(tmp, "a") as nc:
            nc.setncattr(PREFIX + "output_sha256", digest)
            if PREFIX + "output" not in nc.ncattrs():
                nc.setncattr(PREFIX + "output", os.fspath(path))

    with atomic_target(path, ready=ready if stamped else None) as tmp:
        if writer is not None:
            writer(ds, tmp)
        else:
            ds.to_netcdf(tmp, **to_netcdf_kwargs)
    return path


def _has_named_index(df) -> bool:
    return any(n is not None for n in df.index.names)


def markdown_table(df, table: str | None = None, float_format: str | None = None) -> str:
    """GitHub-flavoured Markdown table of a DataFrame (no extra dependency such as tabulate).

    Numbers are printed at their column's published precision (``dcfpb.audit.precision``; ``table`` is
    the name of the table the rules are looked up for); ``float_format`` overrides it for a view
    that is not a published table.
    """
    import math

    from ..precision import cell_columns, format_cell

    def fmt(v: Any, col: str) -> str:
        if float_format is not None and isinstance(v, float):
            return "" if math.isnan(v) else float_format.format(v)
        return format_cell(v, col, table).replace("|", "\\|").replace("\n", " ")

    frame = df.reset_index() if _has_named_index(df) else df
    cols = [str(c) for c in frame.columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    for row in frame.itertuples(index=False, name=None):
        lines.append("| " + " | ".join(fmt(v, c) for v, c in zip(row, cell_columns(cols, row), strict=True)) + " |")
    return "\n".join(lines) + "\n"


def write_table(
    df,
    path: str | os.PathLike,
    rule: str,
    config_subset: Any,
    inputs: Sequence[str | os.PathLike] | None,
    title: str | None = None,
    markdown: bool = True,
) -> dict:
    """Write a table as ``path`` (CSV) + ``path.with_suffix('.md')`` (Markdown) + a provenance sidecar.

    The Markdown twin ends with an HTML comment naming commit, rule and config hash (no timestamp,
    so reruns with identical inputs produce identical files); ``markdown=False`` skips the twin.
    The sidecar, written last, holds the sha256 of the CSV (``output_sha256``) and of the whole
    ``.md`` file, footer included (``markdown_sha256``).  Returns the provenance record.
    """
    path = Path(path)
    if path.suffix.lower() != ".csv":
        raise ValueError(f"write_table: {path} must end in .csv (the Markdown twin gets .md)")
    from ..precision import published_frame

    rec = provenance_record(rule, config_subset, inputs, output=path)
    text = published_frame(df, table=path.stem)
    with atomic_target(path, "w", ready=_hash_into(rec, "output_sha256")) as fh:
        text.to_csv(fh, index=False)
    if markdown:
        md = (f"# {title}\n\n" if title else "") + markdown_table(df, table=path.stem) + _md_footer(rec)
        with atomic_target(path.with_suffix(".md"), "w", ready=_hash_into(rec, "markdown_sha256")) as fh:
            fh.write(md)
    _write_sidecar(path, rec)
    return rec


def _md_footer(rec: Mapping[str, Any]) -> str:
    dirty = {True: "+dirty", False: "", None: ""}[rec.get("git_dirty")]
    return (
        f"\n<!-- dcfpb {rec['dcfpb_version']} commit {rec['git_commit']}{dirty} rule {rec['rule']} "
        f"config sha256 {rec['config_sha256'][:12]}; full provenance: dcfpb provenance FILE -->\n"
    )


def write_text(
    text: str, path: str | os.PathLike, rule: str, config_subset: Any, inputs: Sequence[str | os.PathLike] | None
) -> dict:
    """Write a text/Markdown report atomically with a provenance sidecar; returns the record."""
    path = Path(path)
    rec = provenance_record(rule, config_subset, inputs, output=path)
    with atomic_target(path, "w", ready=_hash_into(rec, "output_sha256")) as fh:
        fh.write(text)
    _write_sidecar(path, rec)
    return rec


def stamp_file(
    path: str | os.PathLike,
    rule: str,
    config_subset: Any,
    inputs: Sequence[str | os.PathLike] | None,
    output: str | os.PathLike | None = None,
) -> dict:
    """Write the provenance sidecar (with the file's sha256) of a file an atomic writer has produced.

    ``output``: the path to record if it differs from ``path`` (a file inside an
    ``atomic_directory`` records its final path).
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"stamp_file: {path} does not exist")
    rec = provenance_record(rule, config_subset, inputs, output=path if output is None else output)
    rec["output_sha256"] = sha256_file(path)
    _write_sidecar(path, rec)
    return rec


def save_figure(
    fig,
    path: str | os.PathLike,
    rule: str,
    config_subset: Any,
    inputs: Sequence[str | os.PathLike] | None,
    dpi: int = 150,
    **savefig_kwargs,
) -> dict:
    """Save a matplotlib figure atomically (PNG by default) with a provenance sidecar; returns the record.

    The PNG carries commit/rule/config hash as text metadata too; no timestamp is embedded, so an
    identical figure gives an identical file.
    """
    path = Path(path)
    rec = provenance_record(rule, config_subset, inputs, output=path)
    fmt = savefig_kwargs.pop("format", path.suffix.lstrip(".") or "png")
    meta = savefig_kwargs.pop("metadata", {})
    if fmt == "png":
        meta = {
            "Software": f"dcfpb {rec['dcfpb_version']}",
            "Comment": f"commit {rec['git_commit']} rule {rec['rule']} config sha256 {rec['config_sha256']}",
            **meta,
        }
    with atomic_target(path, ready=_hash_into(rec, "output_sha256")) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi, metadata=meta, **savefig_kwargs)
    _write_sidecar(path, rec)
    return rec
