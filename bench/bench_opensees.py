"""dcfpb vs OpenSees FPBearingPTV on the same SDOF: agreement and speed.

    python bench/bench_opensees.py                      # RSN 1063 + 1503, 1D + 2D, 20/80/180 s, 3 runs each
    python bench/bench_opensees.py --lengths 20 --repeats 1 --no-explain   # quick look

Writes reports/opensees/opensees.csv (one row per record x dims x length), opensees_explain.csv
(the gap as FPBearingPTV's features are switched on in dcfpb) and opensees.md; prints one
line per case with the ratios.  Needs openseespy (pip install -e .[opensees]); without it the
script says so and exits 2, or with --allow-missing writes a report saying why and exits 0.
"""

from __future__ import annotations

import argparse
import sys

from dcfpb.opensees import opensees_status
from dcfpb.opensees.outputs import load_study, unavailable_report, write_reports
from dcfpb.opensees.study import add_kinematics_contrast, add_pendulum_nrmse, load_average, run_study, study_meta


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--records", type=int, nargs="+", default=[1063, 1503], help="RSNs (embedded FEMA P695 set)")
    p.add_argument("--dims", type=int, nargs="+", default=[1, 2], choices=[1, 2])
    p.add_argument("--lengths", type=float, nargs="+", default=[20.0, 80.0, 180.0], help="durations, s (cut/pad)")
    p.add_argument("--repeats", type=int, default=3, help="timed runs per program and case (median)")
    p.add_argument("--no-noheat", action="store_true", help="do not time FPBearingPTV with its heat sum skipped")
    p.add_argument("--no-explain", action="store_true", help="skip the switch-by-switch explanation")
    p.add_argument("--out-dir", default="reports/opensees")
    p.add_argument("--allow-missing", action="store_true", help="without openseespy write a 'not run' report")
    p.add_argument(
        "--report-only",
        action="store_true",
        help="rewrite opensees.md from the tables already in --out-dir (no OpenSees run)",
    )
    a = p.parse_args(argv)
    if a.report_only:
        main_df, expl, meta = load_study(a.out_dir)
        if "d_dcfpb_double_mm" not in main_df:
            main_df = add_kinematics_contrast(main_df)
        if "pendulum_force_nrmse" not in main_df:
            ok, reason = opensees_status()
            if ok:
                main_df = add_pendulum_nrmse(main_df)
        for path in write_reports(main_df, expl, meta, a.out_dir, config=meta.get("config")):
            print(f"wrote {path}", file=sys.stderr)
        return 0
    if a.repeats < 1 or any(x <= 0 for x in a.lengths):
        p.error("--repeats must be >= 1 and --lengths positive")
    ok, reason = opensees_status()
    if not ok:
        if a.allow_missing:
            print(f"wrote {unavailable_report(reason, a.out_dir)}", file=sys.stderr)
            return 0
        print(f"bench_opensees: {reason}", file=sys.stderr)
        return 2
    load0 = load_average()
    main_df, expl = run_study(a.records, a.dims, a.lengths, a.repeats, not a.no_noheat, not a.no_explain)
    meta = study_meta(a.repeats, load0, "python bench/bench_opensees.py " + " ".join(argv or sys.argv[1:]))
    cfg = dict(records=a.records, dims=a.dims, lengths_s=a.lengths, repeats=a.repeats)
    meta["config"] = cfg
    for path in write_reports(main_df, expl, meta, a.out_dir, config=cfg):
        print(f"wrote {path}", file=sys.stderr)
    print(
        f"speedup (OpenSees / dcfpb wall time): median x{main_df.speedup.median():.0f}, "
        f"range x{main_df.speedup.min():.0f}..x{main_df.speedup.max():.0f}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
