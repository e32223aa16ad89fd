"""Benchmark of the diagnosis on emulated data with planted effects (confusion matrix).

For every catalogue effect at three strengths (``dcfpb.lab.generate.PLANTS``)
the virtual rig runs the benchmark protocols with the effect planted, and
``diagnose`` runs with a baseline lacking it; null cases plant nothing.
Each case draws its specimen (slider 200/300/400 mm), mu0 (0.06-0.09) and
noise seed from one random generator, so the benchmark is reproducible.

The two-effect search is off by default here (single effects are planted;
``pairs=True`` turns it on).  Every case gets one of the three verdicts (``cause``,
``partial``, ``none``; ``dcfpb.diagnosis.verdict``).  A *misattribution* is any named
effect (as the cause or as a partial explanation) that was not planted; its rate is
counted in every group.  Goals: the right effect named (cause or partial) in >= 95 % of
the in-catalogue cases -- the planted catalogue forms and the shape variants
(``dcfpb.lab.variants``: the same mechanisms in another form) --, held-out shrinkage
>= 50 % where right, no effect named on every null case.

Out-of-catalogue cases plant one rig mechanism the catalogue does not hold
(``dcfpb.lab.unmodelled``, designed by the authors of the diagnosis) with the
baseline's defaults; goals: a catalogue effect named (cause or partial) in <= 5 % of them,
the mechanism's true axis ranked first in the per-axis "where" in >= 80 %.
Their rates are reported in three groups (``dcfpb.lab.unmodelled.group_of``): in-sample, the
mechanisms the adequacy rules were first written on; held-out, mechanisms specified
before the diagnosis had run on them and never tuned; imitating, mechanisms that imitate a
catalogue effect on part of the data, also specified before the diagnosis ran on them.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np
import pandas as pd

from ..lab.generate import PLANTS, STRENGTHS, baseline_lacking, plant_config, run_protocols
from ..lab.protocols import bench_protocols
from ..lab.rig import RigConfig
from ..lab.unmodelled import IMITATING, UNMODELLED, group_of, true_axis, unmodelled_config
from ..lab.variants import SHAPE_VARIANTS, effect_of, variant_config
from ..testing_format.baseline import baseline_from_dict
from ..testing_format.effects import EFFECT_NAMES
from .run import diagnose

LOG = logging.getLogger(__name__)
GOALS = {
    "correct_top_rate": 0.95,
    "shrink_where_correct": 0.50,
    "null_no_claim_rate": 1.0,
    "out_of_catalogue_misattribution_max": 0.05,
    "unmodelled_true_axis_first_rate": 0.80,
}
OUT_OF_CATALOGUE_GROUPS = ("in-sample", "held-out", "imitating")
SPECIMENS_MM = (200.0, 300.0, 400.0)


def kind_of(effect: str) -> str:
    """'catalogue', 'variant' (a catalogue mechanism in another form), 'unmodelled' (outside the catalogue), 'null'."""
    if effect == "none":
        return "null"
    if effect in UNMODELLED:
        return "unmodelled"
    return "variant" if effect in SHAPE_VARIANTS else "catalogue"


def planted_effect(effect: str) -> str:
    """The catalogue effect a right verdict names ('none' for null and out-of-catalogue cases)."""
    kind = kind_of(effect)
    return effect if kind == "catalogue" else (effect_of(effect) if kind == "variant" else "none")


def bench_cases(
    effects=EFFECT_NAMES, strengths=STRENGTHS, *, n_null: int, seed: int, unmodelled=(), variants=()
) -> list[dict]:
    """The case list: every effect x strength, n_null null cases, every unmodelled mechanism x strength, then
    every shape variant x strength, then the imitating mechanisms (``IMITATING``) x strength (n_null, seed:
    ``diagnosis.bench`` of the config schema, which owns their defaults).

    Each case has its specimen/mu0/seed; later groups come last, so the earlier ones are drawn as before.
    """
    rng = np.random.default_rng(seed)
    cases = [{"effect": e, "strength": s} for e in effects for s in strengths]
    cases += [{"effect": "none", "strength": "-"} for _ in range(n_null)]
    cases += [{"effect": e, "strength": s} for e in unmodelled if e not in IMITATING for s in strengths]
    cases += [{"effect": e, "strength": s} for e in variants for s in strengths]
    cases += [{"effect": e, "strength": s} for e in unmodelled if e in IMITATING for s in strengths]
    for k, c in enumerate(cases):
        c.update(
            case=k,
            phi_mm=float(rng.choice(SPECIMENS_MM)),
            mu0=round(float(rng.uniform(0.06, 0.09)), 4),
            seed=int(rng.integers(0, 2**31 - 1)),
        )
    return cases


def _case_rig(case: dict, kind: str, plant: dict, noise_scale: float) -> RigConfig:
    """The virtual rig of a case: its specimen and mu0, the sensor noise scaled, the mechanism planted."""
    ref = RigConfig()
    rig = plant_config(
        RigConfig(
            phi_mm=case["phi_mm"],
            mu0=case["mu0"],
            force_noise_kN=ref.force_noise_kN * noise_scale,
            temperature_noise_c=ref.temperature_noise_c * noise_scale,
            displacement_noise_mm=ref.displacement_noise_mm * noise_scale,
            load_noise_frac=ref.load_noise_frac * noise_scale,
        ),
        plant,
    )
    if kind == "unmodelled":
        rig = unmodelled_config(rig, case["effect"], case["strength"])
    elif kind == "variant":
        rig = variant_config(rig, case["effect"], case["strength"])
    return rig


def _case_row(case: dict, kind: str, res: dict, t_rig: float, t_diag: float) -> dict:
    """The benchmark row of a diagnosed case: the verdict against what was planted, shrinks, axes, run times."""
    rank = {r["effect"]: k for k, r in enumerate(res["ranking"])}
    planted = planted_effect(case["effect"])
    row = dict(case)
    axes = res["axes"]
    sig = [a["axis"] for a in axes if a["significant"]]
    truth = true_axis(case["effect"]) if kind == "unmodelled" else ""
    unexpl = [u["axis"] for u in res["unexplained"]]
    claimed = res["top_effect"] or ("unexplained" if unexpl else "none")
    named = res["top_effect"] or "none"
    lead = res["conditional"][0] if res["conditional"] else {}
    row.update(
        kind=kind,
        group=group_of(case["effect"]) if kind == "unmodelled" else ("shape variant" if kind == "variant" else ""),
        named=named,
        misattributed=named not in ("none", planted),
        verdict=res["verdict"],
        shape=res["shape"] or "",
        claimed=claimed,
        unexplained="+".join(unexpl),
        partial=res["top_effect"] if res["verdict"] == "partial" else "",
        axis_first=axes[0]["axis"] if axes and axes[0]["significant"] else "none",
        axis_first_share=axes[0]["share_of_gap"] if axes else math.nan,
        significant_axes="+".join(sig),
        true_axis=truth,
        true_axis_first=bool(truth) and bool(axes) and axes[0]["axis"] == truth and axes[0]["significant"],
        correction_shrink=res["correction"]["shrink_heldout"] if res["correction"] else math.nan,
        correction_axes="+".join(res["correction"]["axes"]) if res["correction"] else "",
        # the leading candidate past the claim check: what it closes alone, and what it adds to the axes
        lead_effect=lead.get("effect", ""),
        lead_gain_given_axes=math.nan if lead.get("gain") is None else lead["gain"],
        lead_gain_low=math.nan if not lead.get("gain_interval") else lead["gain_interval"][0],
        top_effect=res["top_effect"] or "none",
        top_shrink=res["ranking"][0]["shrink_heldout"] if res["ranking"] else math.nan,
        runner_up=res["ranking"][1]["effect"] if len(res["ranking"]) > 1 else "",
        runner_up_shrink=res["ranking"][1]["shrink_heldout"] if len(res["ranking"]) > 1 else math.nan,
        planted_effect=planted,
        planted_rank=rank.get(planted, -1) + 1 if planted != "none" else 0,
        planted_shrink=res["ranking"][rank[planted]]["shrink_heldout"] if planted in rank else math.nan,
        planted_params=str(res["ranking"][rank[planted]]["params"]) if planted in rank else "",
        gap_before=res["gap_before"]["gap"],
        combination="+".join(res["combination"]["effects"])
        if res["combination"] and res["combination"]["needed"]
        else "",
        # in-catalogue: the planted effect named (cause or partial); null and out of the catalogue: nothing named
        correct=named == planted,
        runtime_rig_s=t_rig,
        runtime_diagnosis_s=t_diag,
    )
    return row


def run_case(
    case: dict, protocols=None, log=LOG, pairs: bool = False, sensor: bool = True, noise_scale: float = 1.0
) -> dict:
    """Plant, emulate, diagnose one case; returns its row (top effect, shrinks, fitted parameters).

    sensor=False drops the thermocouple record (as in the thesis, whose T3 readings were unusable);
    noise_scale multiplies every sensor noise of the rig.
    """
    kind = kind_of(case["effect"])
    plant = {case["effect"]: case["strength"]} if kind == "catalogue" else {}
    rig = _case_rig(case, kind, plant, noise_scale)
    t0 = time.perf_counter()
    tests = run_protocols(protocols or bench_protocols(), rig, f"phi{case['phi_mm']:g}", seed=case["seed"])
    if not sensor:
        for t in tests:
            t.T_sensor_C = None
    t_rig = time.perf_counter() - t0
    base = baseline_from_dict(
        {"model": "simplified", "mu0": case["mu0"], "effects": baseline_lacking(plant)}, f"bench case {case['case']}"
    )
    t0 = time.perf_counter()
    res = diagnose(tests, base, pairs=pairs, log=logging.getLogger("dcfpb.diagnosis.bench.case"))
    t_diag = time.perf_counter() - t0
    row = _case_row(case, kind, res, t_rig, t_diag)
    log.info(
        "case %d %s/%s phi%g: %s %s (shrink %.2f), planted rank %s, first axis %s, unexplained %s",
        case["case"],
        case["effect"],
        case["strength"],
        case["phi_mm"],
        row["verdict"],
        row["top_effect"],
        row["top_shrink"],
        row["planted_rank"],
        row["axis_first"],
        row["unexplained"] or "-",
    )
    return row


def _named(rows: pd.DataFrame) -> pd.Series:
    """The effect each case names, as the cause or a partial explanation ('none' when nothing is named)."""
    if "named" in rows:
        return rows.named.astype(str)
    return rows.top_effect.astype(str)


def misattributed(rows: pd.DataFrame) -> pd.Series:
    """Per case: an effect is named (cause or partial) that was not planted."""
    named = _named(rows)
    planted = rows.effect.map(planted_effect)
    return (named != "none") & (named != planted)


def _out_of_catalogue_rates(rows: pd.DataFrame) -> dict:
    """Rates of a group of out-of-catalogue rows: misattribution, named as the cause, named as a partial
    explanation, true axis first, unexplained structure reported."""
    n = len(rows)
    if not n:
        return {"n": 0}
    verdict = rows.verdict
    named = _named(rows) != "none"
    return {
        "n": int(n),
        "misattribution_rate": float(misattributed(rows).mean()),
        "cause_rate": float((named & (verdict == "cause")).mean()),
        "partial_rate": float((named & (verdict == "partial")).mean()),
        "true_axis_first_rate": float(rows.true_axis_first.astype(bool).mean()),
        "unexplained_reported_rate": float((rows.unexplained.astype(str) != "").mean())
        if "unexplained" in rows
        else math.nan,
    }


def summarize(rows: pd.DataFrame) -> dict:
    """Rates against the goals, the misattribution rate of every group, and the goals met.

    ``out_of_catalogue`` holds the rates of the in-sample, held-out and imitating mechanisms
    (``dcfpb.lab.unmodelled.group_of``), each against the same goals.
    """
    kinds = rows.effect.map(kind_of)
    planted = rows[kinds.isin(["catalogue", "variant"])]
    cat, var = rows[kinds == "catalogue"], rows[kinds == "variant"]
    null = rows[kinds == "null"]
    groups = rows.effect.map(lambda e: group_of(e) if kind_of(e) == "unmodelled" else "")
    correct = planted[planted.correct.astype(bool)]
    wrong = misattributed(rows)
    out = {
        "n_planted": int(len(planted)),
        "n_null": int(len(null)),
        "correct_top_rate": float(planted.correct.mean()) if len(planted) else math.nan,
        "n_catalogue_form": int(len(cat)),
        "catalogue_form_right_rate": float(cat.correct.mean()) if len(cat) else math.nan,
        "n_variant": int(len(var)),
        "variant_right_rate": float(var.correct.mean()) if len(var) else math.nan,
        "variant_cause_rate": float((var.verdict == "cause").mean()) if len(var) and "verdict" in var else math.nan,
        "shrink_where_correct_mean": float(correct.top_shrink.mean()) if len(correct) else math.nan,
        "shrink_where_correct_min": float(correct.top_shrink.min()) if len(correct) else math.nan,
        "shrink_where_correct_share_ge_goal": float((correct.top_shrink >= GOALS["shrink_where_correct"]).mean())
        if len(correct)
        else math.nan,
        "null_no_claim_rate": float((_named(null) == "none").mean()) if len(null) else math.nan,
        "null_unexplained_empty_rate": float((null.unexplained.astype(str) == "").mean())
        if len(null) and "unexplained" in null
        else math.nan,
        "misattribution": {
            g: {"n": int(m.sum()), "rate": float(wrong[m].mean())}
            for g, m in (
                ("catalogue form", kinds == "catalogue"),
                ("shape variant", kinds == "variant"),
                ("null", kinds == "null"),
                *((f"out of the catalogue, {g}", groups == g) for g in OUT_OF_CATALOGUE_GROUPS),
            )
            if m.any()
        },
        "out_of_catalogue": {g: _out_of_catalogue_rates(rows[groups == g]) for g in OUT_OF_CATALOGUE_GROUPS},
        "goals": GOALS,
    }
    ok = {}
    if len(planted):
        ok["correct_top_rate"] = bool(out["correct_top_rate"] >= GOALS["correct_top_rate"])
        ok["shrink_where_correct"] = bool(out["shrink_where_correct_mean"] >= GOALS["shrink_where_correct"])
    if len(null):
        ok["null_no_claim_rate"] = bool(out["null_no_claim_rate"] >= GOALS["null_no_claim_rate"])
    for g, r in out["out_of_catalogue"].items():
        if r["n"]:
            ok[f"{g} misattribution"] = bool(r["misattribution_rate"] <= GOALS["out_of_catalogue_misattribution_max"])
            ok[f"{g} true axis first"] = bool(r["true_axis_first_rate"] >= GOALS["unmodelled_true_axis_first_rate"])
    out["goal_met"] = ok
    return out


def group_label(effect: str) -> str:
    """The benchmark group of a case's planted effect or mechanism, in the words of bench.md."""
    kind = kind_of(effect)
    if kind == "unmodelled":
        return f"out of the catalogue, {group_of(effect)}"
    return {"catalogue": "catalogue form", "variant": "shape variant", "null": "null"}[kind]


def verdict_counts(rows: pd.DataFrame) -> pd.DataFrame:
    """Cases per group (rows) and verdict (cause, partial, none)."""
    groups = rows.effect.map(group_label)
    order = [
        g
        for g in (
            "catalogue form",
            "shape variant",
            "null",
            "out of the catalogue, in-sample",
            "out of the catalogue, held-out",
            "out of the catalogue, imitating",
        )
        if g in set(groups)
    ]
    m = pd.crosstab(groups, rows.verdict).reindex(index=order, columns=["cause", "partial", "none"], fill_value=0)
    m.index.name = "group"
    m.columns.name = None
    return m


def confusion_matrix(rows: pd.DataFrame) -> pd.DataFrame:
    """Counts of the named effect (columns: top effect, as the cause or a partial explanation; 'unexplained' = no
    effect named, structure reported; 'none' = neither) per planted effect or mechanism (rows)."""
    claimed = rows.claimed if "claimed" in rows else rows.top_effect
    order = [
        e
        for e in list(EFFECT_NAMES) + list(SHAPE_VARIANTS) + ["none"] + list(UNMODELLED) + ["unexplained"]
        if e in set(rows.effect) | set(claimed)
    ]
    cols = [e for e in list(EFFECT_NAMES) + ["unexplained", "none"] if e in set(claimed) | set(rows.effect)]
    m = pd.crosstab(rows.effect, claimed).reindex(
        index=[e for e in order if e in set(rows.effect)], columns=cols, fill_value=0
    )
    m.index.name = "planted"
    m.columns.name = "claimed"
    return m


def _one_blas_thread():
    """Limit BLAS to one thread in this process (returns the limiter; ``with`` it to restore on exit).

    A case runs on one core: with a BLAS pool per worker, two workers on two cores oversubscribe and spin
    (the permutation test's products cost ~3x the CPU), and the last bits of a product would follow the
    job's thread count; on one thread the rows are the same whatever the number of workers or cores.
    """
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")


_LIMIT = []


def _worker_start():
    _LIMIT.append(_one_blas_thread())  # kept for the worker's life


def _case_task(task):
    case, sensor, noise_scale = task
    return run_case(case, bench_protocols(), LOG, sensor=sensor, noise_scale=noise_scale)


def run_bench(
    effects=EFFECT_NAMES,
    strengths=STRENGTHS,
    *,
    n_null: int,
    seed: int,
    log=LOG,
    sensor: bool = True,
    noise_scale: float = 1.0,
    unmodelled=tuple(UNMODELLED),
    workers: int = 1,
    variants=tuple(SHAPE_VARIANTS),
    only=None,
    protocols=None,
):
    """Run every case (on ``workers`` processes; each case has its own seed and BLAS runs on one thread, so the
    rows do not depend on the number of workers).

    ``only``: run just these case numbers, drawn as in the full list (to look at single cases again);
    ``protocols``: instead of the benchmark protocols (one process).
    Returns (rows DataFrame, summary dict, confusion matrix DataFrame).
    """
    unknown = sorted(set(effects) - set(PLANTS))
    if unknown:
        raise ValueError(f"unknown effect(s) {unknown}; expected names from {list(PLANTS)}")
    unknown = sorted(set(unmodelled) - set(UNMODELLED))
    if unknown:
        raise ValueError(f"unknown unmodelled mechanism(s) {unknown}; expected names from {list(UNMODELLED)}")
    unknown = sorted(set(variants) - set(SHAPE_VARIANTS))
    if unknown:
        raise ValueError(f"unknown shape variant(s) {unknown}; expected names from {list(SHAPE_VARIANTS)}")
    cases = bench_cases(effects, strengths, n_null=n_null, seed=seed, unmodelled=unmodelled, variants=variants)
    if only is not None:
        missing = sorted(set(only) - {c["case"] for c in cases})
        if missing:
            raise ValueError(f"no case(s) {missing}; the list has cases 0-{len(cases) - 1}")
        cases = [c for c in cases if c["case"] in set(only)]
    if workers > 1 and len(cases) > 1 and protocols is None:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        # the first case runs here: the kernels it compiles or loads are inherited by the forked workers, which
        # would otherwise each compile them on a cold cache
        with _one_blas_thread():
            rows = [_case_task((cases[0], sensor, noise_scale))]
        log.info("bench case 1/%d done", len(cases))
        # fork: a spawned child would re-run the calling script (Snakemake scripts have no __main__ guard)
        ctx = multiprocessing.get_context("fork")
        rest = [(c, sensor, noise_scale) for c in cases[1:]]
        with ProcessPoolExecutor(
            max_workers=min(workers, len(rest)), mp_context=ctx, initializer=_worker_start
        ) as pool:
            for k, row in enumerate(pool.map(_case_task, rest), 2):
                log.info("bench case %d/%d done", k, len(cases))
                rows.append(row)
    else:
        protocols = protocols or bench_protocols()
        rows = []
        with _one_blas_thread():
            for k, case in enumerate(cases):
                log.info("bench case %d/%d", k + 1, len(cases))
                rows.append(run_case(case, protocols, log, sensor=sensor, noise_scale=noise_scale))
    df = pd.DataFrame(rows)
    return df, summarize(df), confusion_matrix(df)


def _met(ok: dict, key: str) -> str:
    return "met" if ok.get(key) else "NOT met"


def format_summary(summary: dict) -> str:
    """Plain-text lines of the rates against the goals, the misattribution rate of every group last."""
    g = summary["goals"]
    ok = summary["goal_met"]
    lines = []
    # a run of chosen cases (``only``) may lack a kind: its lines are left out rather than read as goals missed
    if summary["n_planted"]:
        variants = (
            f", shape variants {summary['variant_right_rate']:.1%} of {summary['n_variant']} "
            f"(named as the cause in {summary['variant_cause_rate']:.1%})"
            if summary.get("n_variant")
            else ""
        )
        lines += [
            f"right effect named (cause or partial): {summary['correct_top_rate']:.1%} of "
            f"{summary['n_planted']} in-catalogue cases (goal >= {g['correct_top_rate']:.0%}: "
            f"{_met(ok, 'correct_top_rate')}); catalogue form "
            f"{summary['catalogue_form_right_rate']:.1%} of {summary['n_catalogue_form']}{variants}",
            f"held-out shrinkage where right: mean {summary['shrink_where_correct_mean']:.1%}, "
            f"min {summary['shrink_where_correct_min']:.1%}, "
            f"{summary['shrink_where_correct_share_ge_goal']:.0%} of them "
            f">= 50 % (goal mean >= {g['shrink_where_correct']:.0%}: {_met(ok, 'shrink_where_correct')})",
        ]
    if summary["n_null"]:
        lines += [
            f"null cases with no effect named: {summary['null_no_claim_rate']:.1%} of {summary['n_null']} "
            f"(goal {g['null_no_claim_rate']:.0%}: {_met(ok, 'null_no_claim_rate')}); with nothing reported as "
            f"unexplained: {summary['null_unexplained_empty_rate']:.1%}",
        ]
    words = {
        "in-sample": "in-sample (mechanisms designed by the authors; the adequacy rules were first written on them)",
        "held-out": "held-out (mechanisms specified before the diagnosis ran on them, never tuned)",
        "imitating": "imitating a catalogue effect on part of the data (specified before the diagnosis ran on "
        "them, never tuned)",
    }
    for grp, r in summary["out_of_catalogue"].items():
        if not r["n"]:
            continue
        lines += [
            f"out-of-catalogue cases, {words[grp]}: a catalogue effect named in {r['misattribution_rate']:.1%} of "
            f"{r['n']} (goal <= {g['out_of_catalogue_misattribution_max']:.0%}: {_met(ok, f'{grp} misattribution')};"
            f" as the cause {r['cause_rate']:.1%}, as a partial explanation {r['partial_rate']:.1%}); "
            f"unexplained structure reported in {r['unexplained_reported_rate']:.1%}",
            f"out-of-catalogue cases, {grp}, with the true axis ranked first in the per-axis breakdown: "
            f"{r['true_axis_first_rate']:.1%} (goal >= {g['unmodelled_true_axis_first_rate']:.0%}: "
            f"{_met(ok, f'{grp} true axis first')})",
        ]
    lines.append(
        "misattribution (an effect named, as the cause or a partial explanation, that was not planted): "
        + "; ".join(f"{k} {v['rate']:.1%} of {v['n']}" for k, v in summary["misattribution"].items())
    )
    return "\n".join(lines)
