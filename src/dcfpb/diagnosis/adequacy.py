"""Which - or none of the catalogue: the per-axis "where", the adequacy check of the winner, the data-driven correction.

1. Where (``dcfpb.diagnosis.axes``): every axis's share of the baseline gap
   and its family-wise p-value; the axes of the data-driven correction are the
   best significant one and, if it is significant once the first is accounted
   for and adds >= ``PAIR_GAIN`` of held-out shrinkage, a second.
2. Adequacy of the best catalogue effect: per fold, the generic correction
   along those axes -- or along the leading significant axis of the effect's own
   held-out residual, whichever closes more (an effect that does not fit can
   move the gap to another axis) -- is fitted on the effect's calibration
   residuals and applied to its held-out residual.  The structure *survives* when it is still
   significant in the effect's held-out residual and the correction closes a
   further >= ``PAIR_GAIN`` of the baseline gap on top of the effect -- the same
   bar by which the diagnosis calls for a second effect.  The effect *falls
   short* of the structure when the correction alone closes >= ``PAIR_GAIN``
   more of the held-out gap than the effect: the cause of a structure explains
   about as much of it as a generic model of its shape.  In either case the effect is
   only a partial explanation (verdict ``partial``, ``dcfpb.diagnosis.verdict``): it stays
   named, and the structure it leaves is reported as unexplained.
   The correction is a friction multiplier, so it scales the frictional heat
   flux too: it is fitted and scored on the force and sensor-temperature
   channels of the gap, like the catalogue effects it is compared with.
3. How far for the unknown: the correction's own held-out shrinkage (from the
   baseline, and on top of a partial effect): what a model of that shape is
   worth, not what the missing physics is.  Without a catalogue winner the
   structure is reported as unexplained when the correction shrinks the
   held-out gap by >= the claim threshold (20 %), the bar a catalogue effect
   must pass to be named.
"""

from __future__ import annotations

import numpy as np

from .axes import ALPHA, AXES, PAIR_GAIN, AxisAnalysis, describe_shape
from .conditional import fold_residuals

CORRECTION_LABEL = (
    "data-driven mu multiplier, piecewise constant in quantile bins of the axes found, run through the "
    "model like a catalogue effect (it acts on the friction force, on the frictional heat and through it "
    "on the friction temperature and the predicted sensor temperature), fitted on the calibration tests "
    "and scored on the held-out ones: what a model of that shape would close, not a claim of the missing "
    "physics"
)


def where_axes(an: AxisAnalysis, R0) -> dict:
    """Per-axis breakdown of the baseline residual R0 and the axes of the data-driven correction."""
    tests, const_share, p_const = an.permutation_test(R0)
    order = sorted(tests, key=lambda a: (tests[a][2] >= ALPHA, -tests[a][0]))  # significant first, by share
    sig = [a for a in order if tests[a][2] < ALPHA]
    chosen, cond = [], {}
    if sig:
        chosen = [sig[0]]
        rest = [a for a in AXES if a != sig[0]]
        ct, _, _ = an.permutation_test(an.corrected(R0, chosen), rest)
        cond = {a: ct[a] for a in rest}
        second = sorted([a for a in rest if ct[a][2] < ALPHA], key=lambda a: -ct[a][0])
        if second:
            s1 = an.shrink(an.share(chosen)[1])
            s2 = an.shrink(an.share(chosen + second[:1])[1])
            if s2 - s1 >= PAIR_GAIN:
                chosen.append(second[0])
    rows = []
    for a in order:
        sh = an.shape(R0, a)
        where, words = describe_shape(sh)
        rows.append(
            {
                "axis": a,
                "label": AXES[a][0],
                "unit": AXES[a][1],
                "share_of_gap": tests[a][0],
                "increment_over_constant": tests[a][1],
                "p": tests[a][2],
                "significant": tests[a][2] < ALPHA,
                "p_given_first": cond[a][2] if a in cond else None,
                "where": where,
                "words": words,
                "shape": sh,
            }
        )
    uniform = not sig and p_const < ALPHA
    use = chosen if chosen or uniform else None
    corr = None
    if use is not None:
        share, after = an.share(use)
        corr = {
            "axes": list(use),
            "label": CORRECTION_LABEL,
            "share_of_gap": share,
            "shrink_heldout": an.shrink(after),
            "gap_after": float(np.mean(after[an.held])),
        }
    return {
        "axes": rows,
        "chosen": chosen,
        "uniform": uniform,
        "constant_share": const_share,
        "p_constant": p_const,
        "independent_of": [a for a in sig[1:] if a in cond and cond[a][2] >= ALPHA and a not in chosen],
        "correction": corr,
    }


def share_by_fold(an: AxisAnalysis, per_fold, axes, gaps_after):
    """(share of the baseline gap^2, gap after per test): the correction fitted per fold on that fold's residuals
    (``per_fold``: the predictions of every test under each fold's fit)."""
    e = an.explained_by_fold([an.normal_equations(preds, axes) for preds in per_fold])
    return an.after_gaps(e, gaps_after)


def _uniform_offset(an: AxisAnalysis, R) -> float:
    """The relative friction offset that residual R shows the same everywhere (the correction without an axis)."""
    return float(
        np.sum([np.sum(np.sum(r * f, axis=1) * m * wt) for r, f, m, wt in zip(R, an.F, an.m, an.w, strict=False)])
        / np.sum([np.sum(d) * wt for d, wt in zip(an.den, an.w, strict=False)])
    )


def _unexplained_entries(an: AxisAnalysis, R, axes, share_of) -> list[dict]:
    """The structure of residual R left unexplained: one entry per axis (its shape in words), or the uniform offset."""
    ents = []
    for a in axes or []:
        sh = an.shape(R, a)
        w, words = describe_shape(sh)
        ents.append(
            {"axis": a, "label": AXES[a][0], "where": w, "words": words, "shape": sh, "share_of_gap": share_of[a]}
        )
    if not axes:
        c = _uniform_offset(an, R)
        ents.append(
            {
                "axis": "uniform",
                "label": "no axis: the same everywhere",
                "where": "everywhere",
                "words": f"the measured friction differs from the model's by about {c:+.1%} everywhere",
                "shape": None,
                "share_of_gap": share_of["uniform"],
            }
        )
    return ents


def _best_correction_on_top(an: AxisAnalysis, per_fold, axes, gaps_w, tests_w, p_const_w, shrink_w) -> tuple:
    """(gain, axes, share left, shrinkage, p) of the correction on top of the effect that closes most of the gap."""
    # the structure of step 1, and the leading structure of the effect's own held-out residual (an effect that
    # does not fit can move the gap to another axis): the one the correction closes most of counts
    lead = sorted([a for a in AXES if tests_w[a][2] < ALPHA], key=lambda a: -tests_w[a][0])
    options = [list(axes)] + ([[lead[0]]] if lead and lead[0] not in axes else [])
    best = None
    for opt in options:
        share_w, after_w = share_by_fold(an, per_fold, opt, gaps_w)
        p_opt = min(tests_w[a][2] for a in opt) if opt else p_const_w
        cand = (an.shrink(after_w) - shrink_w, opt, share_w, an.shrink(after_w), p_opt)
        if best is None or cand[0] > best[0]:
            best = cand
    return best


def _what_is_left(an: AxisAnalysis, R0, axes, step1, held_R, left_axes, tests_w, const_w, falls_short, shortfall):
    """(unexplained entries, why) of a partial explanation: the step-1 structure, or what survives the effect."""
    if falls_short:
        # the effect does not account for the structure of step 1: that structure is what stays unexplained
        why = (
            f"the data-driven correction along {', '.join(AXES[a][0] for a in axes) or 'no axis (uniform)'} "
            f"closes {shortfall:.0%} more of the held-out gap than it does"
        )
        return _unexplained_entries(an, R0, axes, step1), why
    share_of = {a: tests_w[a][0] for a in left_axes} if left_axes else {}
    share_of["uniform"] = const_w
    why = (
        "the structure along " + ", ".join(AXES[a][0] for a in left_axes) if left_axes else "a uniform friction offset"
    ) + " survives it"
    return _unexplained_entries(an, held_R, left_axes, share_of), why


def assess(an: AxisAnalysis, where: dict, R0, ev, base, top, claim: float, fold=None) -> dict:
    """Adequacy of ``top`` (the catalogue result to be named, or None) and the unexplained structure.

    ``where``: the per-axis breakdown of ``where_axes``; ``fold``: the per-fold predictions, residuals and gaps
    of ``top`` (``conditional.fold_residuals``; computed here when not given).
    """
    corr = where["correction"]
    axes = where["chosen"]
    out = {"where": where, "adequacy": None, "unexplained": [], "partial_explanation": None, "top_ok": top is not None}
    if corr is None:
        return out
    rows = {r["axis"]: r for r in where["axes"]}
    step1 = {a: rows[a]["share_of_gap"] for a in axes}
    step1["uniform"] = where["constant_share"]
    if top is None:
        if corr["shrink_heldout"] >= claim:
            out["unexplained"] = _unexplained_entries(an, R0, axes, step1)
        return out
    per_fold, held_R, gaps_w = (fold if fold is not None else fold_residuals(an, ev, base, top))[:3]
    shrink_w = an.shrink(np.asarray(gaps_w))
    tests_w, const_w, p_const_w = an.permutation_test(held_R)
    best = _best_correction_on_top(an, per_fold, axes, gaps_w, tests_w, p_const_w, shrink_w)
    gain, left_axes, share_w, shrink_wg, p_after = best
    survives = bool(p_after < ALPHA and gain >= PAIR_GAIN)
    # consistency of the effect's shrink with the strength of the structure: the cause of a structure closes at
    # least about as much of it as a generic model of its shape (scored alike: held out, force and sensor channels)
    shortfall = corr["shrink_heldout"] - shrink_w
    falls_short = bool(shortfall >= PAIR_GAIN)
    out["adequacy"] = {
        "effect": top["effect"],
        "axes": list(left_axes) or ["uniform"],
        "shrink_effect": shrink_w,
        "shrink_effect_plus_correction": shrink_wg,
        "gain": gain,
        "p_after": p_after,
        "share_left_along_axes": share_w,
        "shrink_correction_alone": corr["shrink_heldout"],
        "survives": survives,
        "shortfall": shortfall,
        "falls_short": falls_short,
        "rule": f"the structure survives when it is significant (family-wise p < {ALPHA}) in the "
        f"effect's held-out residual and the correction closes >= {PAIR_GAIN:.0%} more of the "
        "gap on top of the effect",
        "rule_shortfall": "the effect falls short of the structure when the data-driven correction "
        f"alone (along {', '.join(axes) or 'no axis (uniform)'}) closes >= "
        f"{PAIR_GAIN:.0%} more of the held-out gap than the effect",
    }
    corr["on_top_of"] = {"effect": top["effect"], "shrink_heldout": shrink_wg, "gain_over_effect": gain}
    if falls_short or survives:
        out["unexplained"], why = _what_is_left(
            an, R0, axes, step1, held_R, left_axes, tests_w, const_w, falls_short, shortfall
        )
        out["partial_explanation"] = {
            "effect": top["effect"],
            "params": top["params"],
            "shrink_heldout": top["shrink_heldout"],
            "shape": top.get("shape"),
            "note": "partial explanation only: " + why,
            "why": why,
        }
        out["top_ok"] = False
    return out
