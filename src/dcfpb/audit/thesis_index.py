"""The thesis's figure/table list (``data/raw/thesis_items.csv``) and ``reports/index.md``.

``load_thesis_items`` reads and checks the list; ``build_index`` writes the index: every thesis
item in thesis order with the file that regenerates it, or the reason it cannot be regenerated.
"""

from __future__ import annotations

import csv
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .stages import STAGE_NAMES

STATUSES = ("reproducible", "not_reproducible")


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
        if r["status"] == "reproducible" and r["stage"] not in STAGE_NAMES:
            raise ValueError(
                f"{path}: {r['id']}: a reproducible item needs the stage that regenerates it "
                f"(one of {STAGE_NAMES}), got {r['stage']!r}"
            )
    return rows


def planned_reason(stage: str) -> str:
    """Why a reproducible item has no file: the stage that regenerates it makes none with this configuration."""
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
