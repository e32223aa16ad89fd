"""`dcfpb fit` benchmark: what identifying a bearing's law costs, measured in one run on this machine.

    python bench/bench_fit.py [--repeat 3]

On EMULATED tests (dcfpb lab, the short bench protocols, phi300, half the thesis velocity
dependency): one evaluation of the objective (every test run once by the simplified model), the
full fit of mu0 + 4 shape coefficients, and the whole `fit_law` (fit + leave-one-test-out refits
+ the base-law comparison).  Ratios are to one objective evaluation; times are medians (all runs
in brackets).
"""

from __future__ import annotations

import argparse

from bench_library import _median  # bench/ is on sys.path when run as a script


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    from dcfpb.identify.law_fit import LawFit, fit_law, parameter_names
    from dcfpb.lab.generate import plant_config, run_protocols
    from dcfpb.lab.protocols import bench_protocols
    from dcfpb.lab.rig import RigConfig

    cfg = plant_config(RigConfig(phi_mm=300.0), {"velocity": 0.5})
    tests = run_protocols(bench_protocols(), cfg, "phi300", seed=1)
    lf = LawFit(tests)
    free, _ = parameter_names(lf.base, lf.pressures_mpa)
    x0 = lf.start(free)
    idx = list(range(len(tests)))
    lf.residuals(free, x0, idx)  # compile / load the kernels
    t_eval, all_eval, _ = _median(lambda: lf.residuals(free, x0, idx), max(args.repeat, 5))
    t_fit, all_fit, _ = _median(lambda: lf.fit(free, idx), args.repeat)
    t_all, all_all, res = _median(lambda: fit_law(tests), args.repeat)
    samples = sum(t.n for t in tests)
    print(f"EMULATED: {len(tests)} tests, {samples} samples, free {', '.join(free)}")

    def row(name, t, runs):
        print(f"{name:44s} {t:8.3f} s  {t / t_eval:8.1f} x  [{', '.join(f'{r:.3f}' for r in runs)}]")

    row("one objective evaluation (all tests)", t_eval, all_eval)
    row("fit on all tests", t_fit, all_fit)
    row("fit_law (fit + leave-one-out + base law)", t_all, all_all)
    print(f"held-out NRMSE {res.heldout_nrmse:.4f} (base law with mu0 alone: {res.heldout_nrmse_base:.4f})")


if __name__ == "__main__":
    main()
