"""`dcfpb diagnose`: sim-to-real gap diagnosis of measured (or emulated) tests against a baseline model.

stdout: a short summary, or with --json exactly one JSON object (keys gap_before, regimes,
ranking, top_effect, report, unexplained, verdict, ...); logs on stderr.  ``verdict`` is
``cause``, ``partial`` (top_effect named, the structure it leaves in unexplained) or
``none`` (top_effect null).
"""

from __future__ import annotations

import json
import logging
import sys

from . import UserError, measured_test_files, measured_test_inputs, require_distinct, require_output


def register(sub) -> None:
    p = sub.add_parser(
        "diagnose",
        help="where the model-test gap lies, which unmodelled effect closes it, how far (held-out)",
        description="Residual between measured tests and a baseline model broken down by regime; every catalogue "
        "effect the baseline lacks fitted on calibration tests and ranked by its held-out gap shrinkage; "
        "gap metrics before/after. Test files: netCDF, or CSV + JSON sidecar "
        "(see docs in dcfpb.testing_format.measured).",
    )
    p.add_argument("tests", nargs="+", metavar="TESTS", help="test files (.nc, .csv + .json) or directories of them")
    p.add_argument(
        "--baseline",
        required=True,
        metavar="CONFIG.yaml",
        help="baseline model: model, mu0 or mu_n, phi/Rs if not in the files, effects: {name: true|false}",
    )
    p.add_argument(
        "--holdout",
        default="loo",
        metavar="RULE",
        help="'loo' (leave one test out, default) or 'order' (calibrate on earlier tests of the sequence)",
    )
    p.add_argument("--candidates", metavar="A,B", help="only these catalogue effects (default: every applicable one)")
    p.add_argument(
        "--report",
        default="diagnosis_report.md",
        metavar="FILE.md",
        help="Markdown report path; figures are written next to it, missing folders are created "
        "(default diagnosis_report.md)",
    )
    p.add_argument("--no-figures", action="store_true", help="skip the report figures")
    p.add_argument("--no-pairs", action="store_true", help="skip the two-effect combination")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.set_defaults(func=run)


def _print_summary(out: dict) -> None:
    """The diagnosis in a few lines: gap, regimes, axes, ranking, verdict, unexplained part, best pair."""
    gb = out["gap_before"]
    print(("EMULATED data - " if out.get("emulated") else "") + f"gap before (held-out mean): {gb['gap']:.4g}")
    print(
        "regimes flagged: "
        + (", ".join(f"{r['name']} ({r['share']:.0%})" for r in out["regimes"] if r["flagged"]) or "none")
    )
    sig = [a for a in out.get("axes", []) if a["significant"]]
    print(
        "axes (significant, by share of gap): "
        + (", ".join(f"{a['axis']} ({a['share_of_gap']:.2f})" for a in sig) or "none")
    )
    for k, r in enumerate(out["ranking"], 1):
        params = ", ".join(f"{n}={v:.4g}" for n, v in r["params"].items())
        print(
            f"{k:2d}. {r['effect']:22s} held-out shrink {r['shrink_heldout']:7.1%}  gap after {r['gap_after']:.4g}"
            f"  ({params})"
        )
    print(f"verdict: {out['verdict']} - {out['verdict_sentence']}")
    if out["top_effect"]:
        print(f"top effect: {out['top_effect']} ({out['verdict']}; shape {out['shape']})")
    else:
        print("top effect: none")
    for u in out.get("unexplained", []):
        print(f"unexplained ({u['axis']}, share of gap {u['share_of_gap']:.2f}): {u['words']}")
    if out.get("combination"):
        c = out["combination"]
        print(f"best pair: {' + '.join(c['effects'])}, held-out shrink {c['shrink_heldout']:.1%}")


def run(args) -> int:
    from ..diagnosis.fitting import HoldoutError
    from ..diagnosis.report import finite_json, json_result, write_report
    from ..diagnosis.run import diagnose
    from ..testing_format.baseline import BaselineError, load_baseline
    from ..testing_format.measured import MeasuredTestError, load_tests
    from ..testing_format.predict import DiagnosisInputError

    logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="dcfpb diagnose: %(message)s")
    log = logging.getLogger("dcfpb.diagnose")
    from pathlib import Path

    from ..audit.provenance import sidecar_path

    report = require_output("--report", args.report)
    figures = (
        []
        if args.no_figures
        else [("--report", report.with_name(f"{report.stem}_{k}.png")) for k in ("residual", "ranking", "axes")]
    )
    outputs = [("--report", args.report), *figures]
    sidecars = [(flag, sidecar_path(p)) for flag, p in outputs]
    for flag, p in [*figures, *sidecars]:  # every file the report writes, not only the report: before any work
        require_output(flag, p)
    test_inputs = measured_test_inputs("TESTS", args.tests)
    require_distinct([*outputs, *sidecars], [*test_inputs, ("--baseline", args.baseline)])
    if Path(args.baseline).is_dir():
        raise UserError(f"--baseline {args.baseline}: is a directory; expected a YAML baseline file")
    try:
        baseline = load_baseline(args.baseline)  # a small file: checked before the tests are read
    except BaselineError as exc:
        raise UserError(str(exc)) from None
    # the baseline's law file (relative to the baseline) is an input too
    law_input = [(f"--baseline {args.baseline} law:", baseline.law_file)] if baseline.law_file else []
    require_distinct([*outputs, *sidecars], law_input)
    try:
        tests = load_tests(args.tests)
    except MeasuredTestError as exc:
        raise UserError(str(exc)) from None
    cands = [c.strip() for c in args.candidates.split(",")] if args.candidates else None
    log.info(
        "%d tests%s, baseline %s", len(tests), " (EMULATED)" if any(t.emulated for t in tests) else "", args.baseline
    )
    try:
        result = diagnose(tests, baseline, holdout=args.holdout, candidates=cands, pairs=not args.no_pairs, log=log)
    except (HoldoutError, DiagnosisInputError) as exc:
        raise UserError(str(exc)) from None
    except ValueError as exc:
        if "candidate" in str(exc):
            raise UserError(str(exc)) from None
        raise
    # what the report depends on: the tests with their sidecars, the baseline and its law file
    inputs = [*measured_test_files(tests), args.baseline, *(p for _, p in law_input)]
    report = write_report(result, args.report, inputs=list(dict.fromkeys(inputs)), figures=not args.no_figures)
    log.info("report %s", report)
    out = finite_json(json_result(result, report))
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    _print_summary(out)
    print(f"report: {report}")
    return 0
