"""``diagnose``: where the gap lies, which candidate effect closes it, how far it shrinks on held-out tests.

1. Where: the baseline's residual broken down by regime (``regimes``) and, with a
   significance test, along every axis (``axes``).
2. Which: every candidate (catalogue effect off in the baseline and
   applicable to the data) fitted per fold, ranked by held-out shrinkage
   1 - gap_after / gap_before; a signature check (cosine between the
   effect's predicted correction and the baseline residual in the flagged
   regimes; for candidates closing >= 5 %).  Effects with more than one plausible form (``effects.Shape``) are
   refitted in their other shapes when the best candidate leaves more than 10 %
   of the gap, for the ``SHAPE_CANDIDATES`` leading ones only (cost); a shape
   replaces the default when it closes >= ``SHAPE_MARGIN`` more of the held-out
   gap on the same folds.  The verdict (``dcfpb.diagnosis.verdict``) follows:
   ``cause``, ``partial`` (named, with the structure that survives it) or
   ``none`` (``top_effect`` None); the adequacy check runs after the shape choice.
3. How far: held-out metrics before/after (mean and spread over folds) and,
   when the best single effect leaves more than 10 % of the gap, the best
   combination of two of the leading candidates (each closing >= 5 % alone);
   the pair is reported as needed when it adds >= 10 points of shrinkage.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from ..testing_format.baseline import Baseline
from ..testing_format.effects import CATALOGUE, shape_names
from ..testing_format.predict import Predictor
from .adequacy import assess, where_axes
from .axes import AxisAnalysis
from .conditional import alone_through_model, conditional_gain, public
from .fitting import Evaluator, evaluate_effect, evaluate_pair, folds, polish_result
from .metrics import aggregate
from .regimes import flagged_masks, regime_breakdown
from .verdict import MIN_TESTS_AXES, claim_check, decide, sentence

LOG = logging.getLogger(__name__)

CLAIM_SHRINK = 0.20
ONE_IS_ENOUGH = 0.90  # pairs are tried when the best single effect leaves more than 10 % of the gap
PAIR_GAIN = 0.10  # ... and a pair is called for when it adds at least 10 points of held-out shrinkage
PAIR_CANDIDATES = 3
PAIR_MIN_SHRINK = 0.05  # a partner must close at least 5 % of the gap on its own
POLISH_CANDIDATES = 3  # the all-data parameters of the leading candidates (closing >= 5 %) get exact runs
CONDITIONAL_CANDIDATES = 3  # the leading candidates that pass the claim check are tested given the axes
SHAPE_CANDIDATES = 2  # alternative shapes are fitted for the leading candidates only
SHAPE_MARGIN = 0.02  # ... and replace the default when they close at least 2 points more of the held-out gap


def applicable(predictor: Predictor, baseline: Baseline) -> tuple[list[str], dict]:
    """(candidate effects, {effect: reason}) for effects off in the baseline that the data cannot test."""
    cands, skipped = [], {}
    any_2d = any(c.two_d for c in predictor.cases)
    any_sensor = any(c.T_meas is not None for c in predictor.cases)
    for name in baseline.candidates():
        e = CATALOGUE[name]
        if e.needs_2d and not any_2d:
            skipped[name] = "needs a 2D test (the yield-surface shape does not act in 1D)"
        elif e.needs_sensor and not any_sensor:
            skipped[name] = "needs a T_sensor record"
        elif e.needs_dependencies and baseline.model == "constant":
            skipped[name] = "not applicable with model: constant (mu has no dependencies)"
        else:
            cands.append(name)
    return cands, skipped


def signature(predictor, base_preds, settings, masks, weight) -> float:
    """Cosine between the correction (prediction with the effect - baseline) and the baseline residual."""
    num = den_c = den_r = 0.0
    for i, (case, pb) in enumerate(zip(predictor.cases, base_preds, strict=False)):
        pa = predictor.predict(i, settings)
        m = masks[i]
        c = (pa.F_kN - pb.F_kN)[m] / case.F_scale
        r = (case.F_meas - pb.F_kN)[m] / case.F_scale
        num += float(np.sum(c * r))
        den_c += float(np.sum(c * c))
        den_r += float(np.sum(r * r))
        if case.T_meas is not None and weight > 0:
            ct = (pa.T_sensor_C - pb.T_sensor_C)[m] / case.T_scale * math.sqrt(weight)
            rt = (case.T_meas - pb.T_sensor_C)[m] / case.T_scale * math.sqrt(weight)
            num += float(np.sum(ct * rt))
            den_c += float(np.sum(ct * ct))
            den_r += float(np.sum(rt * rt))
    if den_c <= 0 or den_r <= 0:
        return math.nan
    return num / math.sqrt(den_c * den_r)


def choose_shapes(ev, base, results, fold_list, log=LOG) -> None:
    """Refit the leading candidates in their alternative shapes; keep the shape of the best held-out shrinkage.

    In place: each entry of ``results`` gets ``shapes_tried`` {shape: held-out shrinkage}; an entry is
    replaced by its refit when the alternative closes >= ``SHAPE_MARGIN`` more of the held-out gap.
    """
    for r in results:
        r["shapes_tried"] = {r["shape"]: r["shrink_heldout"]}
        r["shape_chosen"] = False
    if not results or not results[0]["shrink_heldout"] < ONE_IS_ENOUGH:
        return
    lead = [r for r in results if len(shape_names(r["effect"])) > 1 and r["shrink_heldout"] >= PAIR_MIN_SHRINK]
    for k, r in enumerate(results):
        if r not in lead[:SHAPE_CANDIDATES]:
            continue
        best = r
        for shape in shape_names(r["effect"])[1:]:
            log.info("fitting %s, shape %s", r["effect"], shape)
            alt = evaluate_effect(ev, base, r["effect"], fold_list, polish_min_shrink=math.inf, shape=shape)
            r["shapes_tried"][shape] = alt["shrink_heldout"]
            if alt["shrink_heldout"] >= best["shrink_heldout"] + SHAPE_MARGIN:
                best = alt
        if best is not r:
            best["default_values"] = r["values"]
            best["shapes_tried"] = r["shapes_tried"]
            best["shape_chosen"] = True
            results[k] = best


def _clean(d: dict) -> dict:
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}


def _candidate_effects(predictor: Predictor, baseline: Baseline, candidates) -> tuple[list[str], dict]:
    """(candidate effects, {effect: reason}): the applicable catalogue effects, only ``candidates`` when given."""
    cands, skipped = applicable(predictor, baseline)
    if candidates is not None:
        unknown = sorted(set(candidates) - set(CATALOGUE))
        if unknown:
            raise ValueError(f"unknown candidate effect(s) {unknown}; expected names from {list(CATALOGUE)}")
        for n in cands:
            if n not in candidates:
                skipped[n] = "not requested"
        cands = [n for n in cands if n in candidates]
    return cands, skipped


def _by_shrink(r):
    """Sort key: best held-out shrinkage first, NaN last."""
    return -r["shrink_heldout"] if math.isfinite(r["shrink_heldout"]) else math.inf


def _ranked_candidates(ev, base, cands, fold_list, log) -> list[dict]:
    """Step 2: every candidate fitted per fold, ranked by held-out shrinkage, the leading ones in every shape."""
    results = []
    for name in cands:
        log.info("fitting %s", name)
        # the held-out shrink does not depend on the all-data polish: it is left to the leading candidates
        results.append(evaluate_effect(ev, base, name, fold_list, polish_min_shrink=math.inf))
    results.sort(key=_by_shrink)
    choose_shapes(ev, base, results, fold_list, log)
    results.sort(key=_by_shrink)
    return results


def _polish_and_sign(ev, base, results, predictor, base_preds, masks, weight) -> None:
    """In place: exact all-data parameters of the leading candidates, and each candidate's signature."""
    for k, r in enumerate(results):
        if k < POLISH_CANDIDATES and r["shrink_heldout"] >= PAIR_MIN_SHRINK and not r["polished"]:
            polish_result(ev, base, r)
        # the signature of a candidate that closes < 5 % says nothing, and would cost a run per test
        r["signature"] = (
            signature(predictor, base_preds, r["settings"], masks, weight)
            if r["shrink_heldout"] >= PAIR_MIN_SHRINK
            else math.nan
        )


def _where_along_axes(ev, base, predictor, base_preds, fold_list, weight):
    """Step 1 along the axes: (analysis, baseline residual, ``where_axes``, held-out gaps of the correction alone)."""
    an = AxisAnalysis(predictor, base_preds, [ev.gap(i, base) for i in range(len(predictor))], fold_list, weight)
    R0 = an.residual_blocks(base_preds)
    where = where_axes(an, R0)
    corr = where["correction"]
    axis_alone = None
    if corr is not None:
        # the correction's worth, run through the model (its heat and the friction temperature's answer to it)
        axis_alone = alone_through_model(an, ev, base, where["chosen"])
        corr["shrink_heldout"] = an.shrink(axis_alone)
        corr["gap_after"] = float(np.mean(axis_alone[an.held]))
    return an, R0, where, axis_alone


def _named_effect(an, ev, base, results, best, where, R0, axis_alone):
    """(top effect or None, conditional tests, adequacy, verdict, reason): the effect named and the verdict."""
    # an effect is named only when it adds to what the data-driven axes already show (dcfpb.diagnosis.conditional)
    leading = [r for r in results if claim_check(r, CLAIM_SHRINK)[0]][:CONDITIONAL_CANDIDATES]
    conditional = [
        conditional_gain(an, ev, base, r, where["chosen"], axis_alone if where["chosen"] else None) for r in leading
    ]
    named = next((k for k, c in enumerate(conditional) if c["there"]), None)
    top = leading[named] if named is not None else None
    adq = assess(an, where, R0, ev, base, top, CLAIM_SHRINK, fold=conditional[named]["_fold"] if top else None)
    verdict, reason = decide(best, top, [public(c) for c in conditional], adq, CLAIM_SHRINK)
    if verdict == "none":
        top = None
    return top, conditional, adq, verdict, reason


def _best_pair(ev, base, results, fold_list, log) -> dict | None:
    """Step 3: the best pair of the leading candidates (each closing >= 5 % alone) and its gain over one effect."""
    lead = [r for r in results if r["shrink_heldout"] >= PAIR_MIN_SHRINK][:PAIR_CANDIDATES]
    starts = {r["effect"]: r["values"] for r in results}
    best = None
    for a in range(len(lead)):
        for b in range(a + 1, len(lead)):
            names = (lead[a]["effect"], lead[b]["effect"])
            log.info("fitting pair %s + %s", *names)
            shapes = {r["effect"]: r["shape"] for r in results if r["effect"] in names}
            pr = evaluate_pair(ev, base, names, starts, fold_list, shapes)
            if any(r["shape_chosen"] for r in results if r["effect"] in names):
                # a shape chosen alone may have absorbed part of the partner: the catalogue forms compete
                plain_starts = {r["effect"]: r.get("default_values", r["values"]) for r in results}
                plain = evaluate_pair(ev, base, names, plain_starts, fold_list)
                if plain["shrink_heldout"] > pr["shrink_heldout"]:
                    pr = plain
            if best is None or pr["shrink_heldout"] > best["shrink_heldout"]:
                best = pr
    if best is None:
        return None
    gain = best["shrink_heldout"] - results[0]["shrink_heldout"]
    return {
        "effects": best["effects"],
        "shapes": best["shapes"],
        "params": best["params"],
        "gap_after": _clean(best["gap_after"]),
        "shrink_heldout": best["shrink_heldout"],
        "shrink_fold_std": best["shrink_fold_std"],
        "gain_over_single": gain,
        "needed": bool(gain >= PAIR_GAIN),
    }


def _ranking_rows(results) -> list[dict]:
    """The ranking of the result: one entry per candidate, best held-out shrinkage first."""
    return [
        {
            "effect": r["effect"],
            "shape": r["shape"],
            "shape_chosen": r["shape_chosen"],
            "shapes_tried": r["shapes_tried"],
            "params": r["params"],
            "gap_after": _clean(r["gap_after"])["gap"],
            "shrink_heldout": r["shrink_heldout"],
            "shrink_fold_std": r["shrink_fold_std"],
            "shrink_interval": r["shrink_interval"],
            "signature": None if not math.isfinite(r["signature"]) else r["signature"],
            "params_polished": r["polished"],
            "metrics_after": _clean(r["gap_after"]),
            "folds": r["folds"],
        }
        for r in results
    ]


def diagnose(tests, baseline: Baseline, holdout: str = "loo", candidates=None, pairs: bool = True, log=LOG) -> dict:
    """Run the three-step diagnosis; returns the result dict (the documented JSON keys plus details).

    ``candidates``: restrict the candidate list (default: every applicable effect).
    """
    fold_list = folds(tests, holdout)
    predictor = Predictor(tests, baseline)
    weight = baseline.temperature_weight
    ev = Evaluator(predictor, weight)
    base = baseline.settings()
    base_preds = [predictor.predict(i, base) for i in range(len(predictor))]
    regimes = regime_breakdown(predictor, base_preds, weight)
    masks = flagged_masks(predictor, base_preds, regimes)
    cands, skipped = _candidate_effects(predictor, baseline, candidates)
    results = _ranked_candidates(ev, base, cands, fold_list, log)
    _polish_and_sign(ev, base, results, predictor, base_preds, masks, weight)
    held = sorted({i for _, h in fold_list for i in h})
    gap_before = _clean(results[0]["gap_before"] if results else aggregate([ev.metrics(i, base) for i in held]))
    best = results[0] if results else None
    an, R0, where, axis_alone = _where_along_axes(ev, base, predictor, base_preds, fold_list, weight)
    top, conditional, adq, verdict, reason = _named_effect(an, ev, base, results, best, where, R0, axis_alone)
    combo = None
    if pairs and results and results[0]["shrink_heldout"] < ONE_IS_ENOUGH:
        combo = _best_pair(ev, base, results, fold_list, log)
    out = {
        "gap_before": gap_before,
        "regimes": regimes,
        "ranking": _ranking_rows(results),
        "top_effect": top["effect"] if top else None,
        "unexplained": adq["unexplained"],
        "conditional": [public(c) for c in conditional],
        "verdict": verdict,
        "verdict_reason": reason,
        "shape": top["shape"] if top else None,
        "partial": verdict == "partial",
        "few_tests": len(tests) < MIN_TESTS_AXES,
        "partial_explanation": adq["partial_explanation"] if verdict == "partial" else None,
        "axes": adq["where"]["axes"],
        "correction": adq["where"]["correction"],
        "adequacy": adq["adequacy"],
        "independent_of": adq["where"]["independent_of"],
        "combination": combo,
        "not_applicable": skipped,
        "holdout": holdout,
        "n_tests": len(tests),
        "tests": [c.test.test_id for c in predictor.cases],
        "emulated": any(t.emulated for t in tests),
        "baseline": baseline.describe(),
        "claim_threshold": CLAIM_SHRINK,
        "_internal": {"predictor": predictor, "base_preds": base_preds, "results": results, "evaluator": ev},
    }
    out["verdict_sentence"] = sentence(out)
    return out
