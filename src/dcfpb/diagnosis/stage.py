"""Pipeline entry points of the diagnosis stage (one function per Snakemake rule; scripts stay thin).

``cfg`` is {"diagnosis": {...}, "validation": {...}, "model": {...}} as in
config/config.yaml (keys in src/dcfpb/data/config.schema.yaml).
"""

from __future__ import annotations

import ast
import json
import logging
from pathlib import Path

import numpy as np
import pandas as pd

from ..audit.config_schema import fill_defaults
from .report import finite_json

# each rule's job imports only what its entry point needs (scipy's signal/interpolate/optimize and xarray
# are a second or more of a job's start-up): the heavy modules are imported inside the functions

LOG = logging.getLogger(__name__)


def _d(cfg):
    """The diagnosis section with the schema defaults filled (a rule's config subset is already filled)."""
    return fill_defaults("diagnosis", cfg["diagnosis"])


def emulate_lab(cfg, out_dir, log=LOG) -> dict:
    """Run the configured thesis protocols on the virtual rig with the planted effects; write the test files."""
    from ..lab.generate import plant_config, run_protocols, write_lab
    from ..lab.protocols import table_protocols
    from ..lab.rig import RigConfig

    lab = _d(cfg)["lab"]
    spec = lab["specimen"]
    phi = float(spec.replace("phi", "")) if spec.startswith("phi") else 400.0
    mu0 = float(cfg["validation"]["spec_m"]["mu0"]) if lab.get("mu0") is None else float(lab["mu0"])
    plant = dict(lab["plant"])
    rig = plant_config(RigConfig(phi_mm=phi, mu0=mu0, Rs_mm=float(cfg["model"]["Rs_mm"])), plant)
    protocols, missing = table_protocols(lab["table"], spec, tests=lab.get("tests"))
    tests = run_protocols(protocols, rig, spec, seed=int(lab["seed"]), record_dt_s=float(lab["record_dt_s"]), log=log)
    return write_lab(tests, out_dir, rig, plant, {"table": lab["table"], "specimen": spec, "unavailable": missing})


def diagnose_lab(cfg, test_dir, report_md, json_path, rule: str, log=LOG) -> dict:
    """Diagnose the emulated tests against the configured baseline; write the report and the JSON result."""
    from ..audit.provenance import write_text
    from ..testing_format.baseline import baseline_from_dict
    from ..testing_format.measured import load_tests
    from .report import json_result, write_report
    from .run import diagnose

    d = _d(cfg)
    tests = load_tests([test_dir])
    base = baseline_from_dict(dict(d["baseline"]), "config diagnosis.baseline")
    res = diagnose(tests, base, holdout=d["holdout"], log=log)
    files = sorted(str(p) for p in Path(test_dir).glob("*.nc"))
    write_report(res, report_md, rule=rule, inputs=files)
    out = json_result(res, report_md)
    write_text(json.dumps(finite_json(out), indent=1) + "\n", json_path, rule, cfg, files)
    return out


def _bench_cases(cfg) -> tuple[list[dict], dict]:
    """(every case of the configured benchmark, run_bench keywords); ``diagnosis.bench`` with 'all' resolved."""
    from ..lab.unmodelled import UNMODELLED
    from ..lab.variants import SHAPE_VARIANTS
    from ..testing_format.effects import EFFECT_NAMES
    from .bench import bench_cases

    b = _d(cfg)["bench"]
    spec = dict(
        effects=list(EFFECT_NAMES) if b["effects"] == "all" else list(b["effects"]),
        strengths=tuple(b["strengths"]),
        n_null=int(b["n_null"]),
        seed=int(b["seed"]),
        unmodelled=tuple(UNMODELLED) if b["unmodelled"] == "all" else tuple(b["unmodelled"]),
        variants=tuple(SHAPE_VARIANTS) if b["variants"] == "all" else tuple(b["variants"]),
    )
    return bench_cases(**spec), spec


def bench_chunk(cfg, chunk: int, log=LOG):
    """Rows of the benchmark cases k with k mod ``diagnosis.bench.chunks`` == chunk, as a dataset (EMULATED).

    Case k keeps its draw and its job when later groups add cases (``bench_cases``), so a job's rows are
    those of the whole benchmark run at once.
    """
    import xarray as xr

    from .bench import run_bench

    n = int(_d(cfg)["bench"]["chunks"])
    if not 0 <= chunk < n:
        raise ValueError(f"benchmark job {chunk}: diagnosis.bench.chunks is {n}, so expected 0..{n - 1}")
    cases, spec = _bench_cases(cfg)
    only = [c["case"] for c in cases if c["case"] % n == chunk]
    log.info("benchmark job %d of %d: cases %s", chunk, n, only or "none")
    if not only:
        units, long_name = BENCH_VARIABLES["case"]
        return xr.Dataset(
            coords={"case": ("case", np.array([], dtype=np.int64), {"units": units, "long_name": long_name})}
        )
    rows, _, _ = run_bench(**spec, log=log, only=only)
    return _rows_dataset(rows)


def _rows_dataset(rows: pd.DataFrame):
    """The benchmark rows as a dataset over ``case`` with units and long names."""
    import xarray as xr

    table = rows.copy()
    for col in ("correct", "misattributed"):
        table[col] = table[col].astype(int)
    ds = xr.Dataset.from_dataframe(table.set_index("case"))
    for name, (units, long_name) in BENCH_VARIABLES.items():
        if name in ds.variables:
            ds[name].attrs.update(units=units, long_name=long_name)
    return ds


def bench_gather(parts) -> tuple:
    """(cases DataFrame, summary, confusion matrix, dataset) of the benchmark from its jobs' datasets."""
    import xarray as xr

    from ..lab.rig import EMULATED_NOTE
    from .bench import confusion_matrix, summarize

    parts = [p for p in parts if p.sizes.get("case", 0)]
    if not parts:
        raise ValueError("the benchmark has no case: diagnosis.bench selects nothing")
    ds = xr.concat(parts, dim="case").sortby("case")
    rows = ds.to_dataframe().reset_index()
    for col in ("correct", "misattributed", "true_axis_first"):
        rows[col] = rows[col].astype(bool)
    summary = summarize(rows)
    ds.attrs = dict(
        title="EMULATED benchmark of dcfpb diagnose (planted effects, virtual rig)",
        emulated=1,
        source=EMULATED_NOTE,
        summary=json.dumps(finite_json(summary)),
    )
    return rows, summary, confusion_matrix(rows), ds


BENCH_VARIABLES = {  # numeric columns of results/diagnosis/bench_cases.nc -> (units, long_name)
    "case": ("1", "benchmark case number"),
    "phi_mm": ("mm", "slider diameter of the emulated tests"),
    "mu0": ("1", "reference friction coefficient of the virtual rig"),
    "seed": ("1", "random seed of the case"),
    "axis_first_share": ("1", "share of the gap on the first residual axis"),
    "true_axis_first": ("1", "1: the planted effect's axis ranks first and is significant"),
    "correction_shrink": ("1", "held-out gap shrink of the axis correction"),
    "top_shrink": ("1", "held-out gap shrink of the top-ranked effect"),
    "runner_up_shrink": ("1", "held-out gap shrink of the second-ranked effect"),
    "planted_rank": ("1", "rank of the planted effect (0: none planted)"),
    "planted_shrink": ("1", "held-out gap shrink of the planted effect"),
    "gap_before": ("1", "normalised RMS gap (force, temperature) of the baseline before any correction"),
    "lead_gain_given_axes": ("1", "held-out shrink the leading candidate adds to the axis correction"),
    "lead_gain_low": ("1", "5 % bootstrap bound of the leading candidate's gain given the axes"),
    "correct": ("1", "1: the diagnosis names the planted effect (or none)"),
    "misattributed": ("1", "1: an effect not planted is named, as the cause or a partial explanation"),
    "runtime_rig_s": ("s", "wall time of the virtual rig"),
    "runtime_diagnosis_s": ("s", "wall time of the diagnosis"),
}


def _mark_held_out(conf: pd.DataFrame) -> pd.DataFrame:
    """The confusion matrix with the held-out and imitating mechanisms' rows labelled by their group."""
    from ..lab.unmodelled import HELD_OUT, IMITATING

    return conf.rename(index={**{e: f"{e} (held-out)" for e in HELD_OUT}, **{e: f"{e} (imitating)" for e in IMITATING}})


def _bench_method_lines() -> list[str]:
    """The method paragraphs of bench.md: how the cases are made and what makes a verdict right."""
    return [
        "Every case: the virtual test rig (`dcfpb lab`, finite-volume plate conduction, breakaway, wear, "
        "platen inertia + machine friction, thermocouple, noise) runs the benchmark protocols with one "
        "catalogue effect planted (or nothing: null cases); `dcfpb diagnose` runs with a baseline lacking it "
        "(leave-one-test-out). Specimen, mu0 and noise seed are drawn per case.",
        "",
        "Out-of-catalogue cases plant one rig mechanism that no catalogue effect holds (`dcfpb.lab.unmodelled`), "
        "with the baseline's defaults. **These mechanisms were designed by the authors of the diagnosis**, so "
        "their rates measure the behaviour on effects its authors invented, not on a laboratory's unknowns. A "
        "verdict is correct there when no catalogue effect is named, neither as the cause nor as a partial "
        "explanation; 'unexplained' = no effect named and the structure reported. A *misattribution* is any "
        "named effect (cause or partial) that was not planted; its rate is given for every group.",
        "",
        "The out-of-catalogue rates come in three groups. *In-sample*: a friction patch on the plate, direction "
        "asymmetry, outward/return asymmetry, a low-speed rise, a run-in of every test; earlier adequacy rules "
        "of the diagnosis were written after studying its misses on these cases. *Held-out*: friction softening "
        "above 110 degC of friction-surface temperature (true axis temperature), hardening with the velocity "
        "reversals of each test (cycle), a 60 mm waviness of the plate (position), specified before the "
        "diagnosis had run on them. *Imitating*: mechanisms that imitate a catalogue effect's signature on part "
        "of the data (`dcfpb.lab.unmodelled.IMITATING`): friction rising toward the plate edge, "
        "1 + e (|x|/100 mm)^4 (position; reached by the large-amplitude tests, which also heat most); higher "
        "while the plate is cold, 1 + c exp(-(T_f - T0)/15 degC) (temperature; like a colder start); rising "
        "beyond 1 m of travel in a test (travel_test; like wear); higher on the outer band of the plate, "
        "|x| > 70 mm (position) and higher sliding in +x only (direction), the last two carrying a mean rise "
        "that any extra freedom can absorb. Their forms, strengths and true axes were fixed before the "
        "diagnosis ran on them and not tuned after.",
        "",
        "Shape variants plant a catalogue mechanism in a form other than the catalogue's "
        "(`dcfpb.lab.variants`, written into the rig apart from the catalogue's code): wear stepping between "
        "tests with the travel before each (friction constant within a test); a breakaway decaying in two "
        "stages (8 mm and, half as large, 150 mm of slip); a heat share of the plate falling with the friction "
        "temperature, f / (1 + c (T_f - T0) / 100 degC). Their forms and strengths were fixed before the "
        "diagnosis had run on them and were not tuned afterwards; they were written together with the "
        "catalogue's alternative shapes (wear stepwise -- the same mechanism, a linear instead of a saturating "
        "law --, a long static-friction decay, a heat partition linear in the contact temperature), so the "
        "wear variant in particular is not independent of them. A verdict is right there when it names the "
        "planted effect, as the cause or as a partial explanation.",
        "",
        "Verdicts (`dcfpb.diagnosis.verdict`): an effect can be named only when it closes at least the claim "
        "threshold (20 %) of the held-out gap, with a 5-95 % bootstrap interval above 0, and adds to the "
        "data-driven correction along the leading significant axes (the interval of S(effect + correction) - "
        "S(correction alone) above 0; `dcfpb.diagnosis.conditional`); *cause* = such an effect, and nothing "
        "significant survives it; *partial* = such an effect, and structure survives it (it is named, the "
        "structure reported); *none* = no effect passes. Columns `lead_*`: the leading candidate past the claim "
        "check, its gain given the axes and the 5 % bound of that gain.",
        "",
    ]


def _bench_cases_table(rows: pd.DataFrame) -> str:
    """The per-case table of bench.md, the planted parameters published as numbers."""
    from ..audit.provenance import markdown_table

    cols = [
        "case",
        "kind",
        "group",
        "effect",
        "strength",
        "phi_mm",
        "mu0",
        "verdict",
        "top_effect",
        "shape",
        "top_shrink",
        "planted_rank",
        "planted_shrink",
        "planted_params",
        "runner_up",
        "runner_up_shrink",
        "gap_before",
        "combination",
        "claimed",
        "unexplained",
        "partial",
        "axis_first",
        "true_axis",
        "significant_axes",
        "correction_axes",
        "correction_shrink",
        "lead_effect",
        "lead_gain_given_axes",
        "lead_gain_low",
    ]
    view = rows[[c for c in cols if c in rows]].copy()
    if "planted_params" in view:  # stored as text in the netCDF; published as numbers at their precision
        view["planted_params"] = view["planted_params"].map(lambda s: ast.literal_eval(s) if s else "")
    return markdown_table(view, table="bench")


def bench_markdown(rows: pd.DataFrame, summary: dict, conf: pd.DataFrame) -> str:
    """reports/diagnosis/bench.md: rates against the goals, confusion matrix, cases."""
    from ..audit.provenance import markdown_table
    from .bench import format_summary, verdict_counts

    lines = [
        "# Benchmark of `dcfpb diagnose` - EMULATED data",
        "",
        *_bench_method_lines(),
        "```",
        format_summary(summary),
        "```",
        "",
        "## Verdicts per group",
        "",
        markdown_table(verdict_counts(rows).reset_index(), table="bench"),
        "",
        "## Confusion matrix (planted x named effect: top effect as cause or partial, 'unexplained' or 'none')",
        "",
        markdown_table(_mark_held_out(conf).reset_index(), table="bench"),
        "",
        "## Cases",
        "",
    ]
    lines.append(_bench_cases_table(rows))
    return "\n".join(lines) + "\n"
