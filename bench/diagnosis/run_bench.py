"""Confusion-matrix benchmark of `dcfpb diagnose` on EMULATED data with planted effects.

    python bench/diagnosis/run_bench.py [--effects a,b] [--strengths weak,strong] [--null 12] [--out DIR]
                                        [--no-sensor] [--noise-scale X] [--unmodelled a,b | --unmodelled none]
                                        [--variants a,b | --variants none] [--cases 57,58]

Prints the verdicts per group and the rates against the goals (the right effect named,
as the cause or a partial explanation, in >= 95 % of the in-catalogue cases incl. the
shape variants of dcfpb.lab.variants; held-out shrinkage >= 50 % where right; no effect
named on >= 95 % of null cases; on the rig mechanisms outside the catalogue, which the
authors designed themselves: no catalogue effect named as the cause in >= 90 %, true axis
first in >= 80 %, reported apart for the in-sample mechanisms and the held-out ones,
dcfpb.lab.unmodelled.HELD_OUT) and writes
cases.csv, confusion.csv and summary.json to --out (default bench/out/diagnosis).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time
from pathlib import Path

from dcfpb.diagnosis.bench import format_summary, run_bench, verdict_counts
from dcfpb.lab.generate import STRENGTHS
from dcfpb.lab.unmodelled import UNMODELLED
from dcfpb.lab.variants import SHAPE_VARIANTS
from dcfpb.testing_format.effects import EFFECT_NAMES


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--effects", default=",".join(EFFECT_NAMES))
    p.add_argument("--strengths", default=",".join(STRENGTHS))
    p.add_argument("--null", type=int, default=12, help="number of null cases (nothing planted)")
    p.add_argument("--seed", type=int, default=2026)
    p.add_argument("--out", default="bench/out/diagnosis")
    p.add_argument("--no-sensor", action="store_true", help="drop the thermocouple record (T_sensor)")
    p.add_argument("--noise-scale", type=float, default=1.0, help="multiply every rig sensor noise")
    p.add_argument("--workers", type=int, default=1, help="cases run on this many processes")
    p.add_argument(
        "--unmodelled",
        default=",".join(UNMODELLED),
        help="rig mechanisms outside the catalogue to plant ('none' for no such cases)",
    )
    p.add_argument(
        "--variants",
        default=",".join(SHAPE_VARIANTS),
        help="catalogue mechanisms in another form to plant ('none' for no such cases)",
    )
    p.add_argument(
        "--cases", default=None, help="run only these case numbers (comma-separated), drawn as in the full list"
    )
    a = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="%(asctime)s %(message)s")
    t0 = time.perf_counter()
    rows, summary, conf = run_bench(
        a.effects.split(","),
        a.strengths.split(","),
        n_null=a.null,
        seed=a.seed,
        sensor=not a.no_sensor,
        noise_scale=a.noise_scale,
        unmodelled=() if a.unmodelled == "none" else tuple(a.unmodelled.split(",")),
        workers=a.workers,
        only=None if a.cases is None else [int(c) for c in a.cases.split(",")],
        variants=() if a.variants == "none" else tuple(a.variants.split(",")),
    )
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows.to_csv(out / "cases.csv", index=False)
    conf.to_csv(out / "confusion.csv")
    summary["runtime_s"] = time.perf_counter() - t0
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print("EMULATED benchmark (dcfpb virtual rig)")
    print(conf.to_string())
    print(verdict_counts(rows).to_string())
    print(format_summary(summary))
    print(f"runtime {summary['runtime_s']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
