"""The files of reports/opensees/: tables, run facts and report written with provenance, and read back."""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from .report import markdown_report


def write_reports(
    main: pd.DataFrame,
    expl: pd.DataFrame,
    meta: dict,
    out_dir: str | os.PathLike,
    rule: str = "bench_opensees",
    config: dict | None = None,
) -> list[Path]:
    """reports/opensees/: opensees.csv, opensees_explain.csv, opensees_meta.json, opensees.md (atomic, sidecars)."""
    from ..audit.provenance import write_table, write_text

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    cfg = config or {}
    import json

    paths = [out / "opensees.csv", out / "opensees_explain.csv", out / "opensees_meta.json", out / "opensees.md"]
    write_table(main, paths[0], rule, cfg, None, markdown=False)
    if not expl.empty:
        write_table(expl, paths[1], rule, cfg, None, markdown=False)
    else:
        paths.pop(1)
    write_text(json.dumps(meta, indent=1, sort_keys=True) + "\n", out / "opensees_meta.json", rule, cfg, None)
    write_text(markdown_report(main, expl, meta), paths[-1], rule, cfg, None)
    return paths


def load_study(out_dir: str | os.PathLike) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """(main, explanation, meta) as written by ``write_reports``, to regenerate the report text."""
    import json

    out = Path(out_dir)
    main = pd.read_csv(out / "opensees.csv")
    expl_path = out / "opensees_explain.csv"
    expl = pd.read_csv(expl_path) if expl_path.is_file() else pd.DataFrame()
    meta = json.loads((out / "opensees_meta.json").read_text())
    return main, expl, meta


def unavailable_report(
    reason: str, out_dir: str | os.PathLike, rule: str = "bench_opensees", config: dict | None = None
) -> Path:
    """reports/opensees/opensees.md saying why the comparison was not run (openseespy absent)."""
    from ..audit.provenance import write_text

    path = Path(out_dir) / "opensees.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text("# dcfpb vs OpenSees FPBearingPTV\n\nNot run: " + reason + "\n", path, rule, config or {}, None)
    return path
