"""Work of the opensees stage (workflow/rules/opensees.smk): dcfpb beside OpenSees FPBearingPTV.

``compare_opensees(cfg, out_dir, rule)`` runs the whole study (every record x dims x length of
the ``opensees:`` config section) and writes ``opensees.csv``, ``opensees_explain.csv``,
``opensees_meta.json`` and ``opensees.md`` into ``out_dir`` (``reports/opensees``).  The stage is
in the default DAG only when openseespy is importable (``available()``); otherwise the report
index lists it as skipped with ``SKIP_REASON``.
"""

from __future__ import annotations

import os
from pathlib import Path

from .loader import opensees_status

SKIP_REASON = "openseespy not installed (`pip install -e .[opensees]`)"


def available() -> bool:
    """True when openseespy imports (the stage then runs in the default DAG)."""
    return opensees_status()[0]


def compare_opensees(
    cfg: dict,
    out_dir: str | os.PathLike,
    rule: str = "compare_opensees",
    command: str = "snakemake --cores 2 reports/opensees/opensees.csv",
) -> list[Path]:
    """Run the comparison configured by ``cfg["opensees"]``; the written paths (needs openseespy)."""
    from .outputs import write_reports
    from .study import load_average, run_study, study_meta

    ok, reason = opensees_status()
    if not ok:
        raise RuntimeError(f"the opensees stage needs openseespy: {reason}")
    sec = cfg["opensees"]
    records = [int(r) for r in sec["records"]]
    dims = [int(d) for d in sec["dims"]]
    lengths = [float(x) for x in sec["lengths_s"]]
    repeats = int(sec["repeats"])
    load0 = load_average()
    main_df, expl = run_study(records, dims, lengths, repeats, bool(sec["time_noheat"]), explain=True)
    meta = study_meta(repeats, load0, command)
    study_cfg = dict(records=records, dims=dims, lengths_s=lengths, repeats=repeats)
    meta["config"] = study_cfg
    return write_reports(main_df, expl, meta, out_dir, rule=rule, config=cfg)
