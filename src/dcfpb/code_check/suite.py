"""A record suite selected and scaled to the target spectrum by its RotD100 spectra (ASCE 7-16 17.3).

Over the scaling range (0.75 T_M at the upper-bound properties to 1.25 T_M at the lower-bound ones)
every candidate pair gets the scale factor that matches the target in the mean of ln Sa, and a misfit
(the standard deviation of ln(s Sa / Sa_target) there).  The ``pairs`` best-fitting candidates whose
factor lies in the allowed range are taken, at most ``max_per_event`` from one earthquake; then the
whole suite is amplified by one factor so that its mean RotD100 spectrum is nowhere below the target
times ``scaling_spectrum_ratio`` over the range.  A suite that needs a factor outside the allowed
range to get there is refused.
"""

from __future__ import annotations

import numpy as np

from ..audit.provenance.attributes import required_attr
from . import constants as C
from .lambdas import CodeInputError
from .rotd import rotd100


def candidates(catalogues) -> list[dict]:
    """Every two-component record of the catalogues (``dcfpb.ground_motions`` datasets), once per RSN."""
    out, seen = [], set()
    for ds in catalogues:
        src = str(required_attr(ds, "source", "the catalogue's record source, e.g. fema_p695"))
        for i, rsn in enumerate(ds["record"].values):
            if int(rsn) in seen:
                continue
            seen.add(int(rsn))
            npts = int(ds["npts"].values[i])
            acc = ds["acc"].values[i, :, :npts]
            out.append(
                {
                    "rsn": int(rsn),
                    "event": str(ds["event"].values[i]) if "event" in ds else "",
                    "station": str(ds["station"].values[i]) if "station" in ds else "",
                    "source": src,
                    "dt_s": float(ds["dt_s"].values[i]),
                    "acc_x_g": acc[0].astype(float),
                    "acc_y_g": acc[1].astype(float),
                }
            )
    return out


def scaling_periods(T_low_s: float, T_high_s: float, n: int) -> np.ndarray:
    """n log-spaced periods over the scaling range (s)."""
    if not (0 < T_low_s < T_high_s and n >= 2):
        raise CodeInputError(f"scaling range {T_low_s!r}..{T_high_s!r} s: expected 0 < low < high")
    return np.geomspace(T_low_s, T_high_s, n)


def select(cands, target, periods_s, pairs: int, sf_min: float, sf_max: float, max_per_event: int) -> dict:
    """The scaled suite (see the module docstring): pairs with their factors, spectra and the suite check."""
    if pairs < C.value("suite_min_pairs"):
        raise CodeInputError(
            f"suite pairs {pairs}: expected at least {C.value('suite_min_pairs'):g} ({C.cite('suite_min_pairs')})"
        )
    if not (0 < sf_min < 1 < sf_max):
        raise CodeInputError(f"scale factor range {sf_min!r}..{sf_max!r}: expected 0 < min < 1 < max")
    T = np.asarray(periods_s, dtype=float)
    sa_t = target.sa_g(T)
    rows = []
    for c in cands:
        sa = rotd100(c["acc_x_g"], c["acc_y_g"], c["dt_s"], T, C.value("spectrum_damping"))
        r = np.log(sa_t / sa)
        s = float(np.exp(r.mean()))
        rows.append({**c, "sa_g": sa, "scale_factor": s, "misfit": float(np.std(r))})
    ok = sorted((r for r in rows if sf_min <= r["scale_factor"] <= sf_max), key=lambda r: r["misfit"])
    chosen, per_event = [], {}
    for r in ok:
        if per_event.get(r["event"], 0) >= max_per_event:
            continue
        chosen.append(r)
        per_event[r["event"]] = per_event.get(r["event"], 0) + 1
        if len(chosen) == pairs:
            break
    if len(chosen) < pairs:
        raise CodeInputError(
            f"record suite: only {len(chosen)} of {len(rows)} candidate pairs can be scaled to the target within "
            f"the factors {sf_min:g}..{sf_max:g} (at most {max_per_event} per earthquake); expected {pairs}: "
            "allow larger factors, more pairs per event, or add records"
        )
    ratio = C.value("scaling_spectrum_ratio")
    mean = np.mean([r["scale_factor"] * r["sa_g"] for r in chosen], axis=0)
    amplification = max(1.0, float(np.max(ratio * sa_t / mean)))
    for r in chosen:
        r["scale_factor"] *= amplification
    worst = max(r["scale_factor"] for r in chosen)
    if worst > sf_max:
        raise CodeInputError(
            f"record suite: lifting its mean spectrum to the target needs a scale factor of {worst:.3g} "
            f"(RSN {max(chosen, key=lambda r: r['scale_factor'])['rsn']}), above the allowed {sf_max:g}"
        )
    mean = np.mean([r["scale_factor"] * r["sa_g"] for r in chosen], axis=0)
    return {
        "pairs": chosen,
        "periods_s": T,
        "target_sa_g": sa_t,
        "mean_sa_g": mean,
        "amplification": amplification,
        "min_mean_over_target": float(np.min(mean / sa_t)),
        "n_candidates": len(rows),
        "n_within_factors": len(ok),
    }


def suite_table(suite: dict) -> list[dict]:
    """One row per selected pair (rsn, event, station, source, scale factor, misfit)."""
    return [
        {
            "rsn": p["rsn"],
            "event": p["event"],
            "station": p["station"],
            "source": p["source"],
            "scale_factor": p["scale_factor"],
            "misfit_ln": p["misfit"],
        }
        for p in suite["pairs"]
    ]


def mean_is_not_below(suite: dict, ratio: float | None = None) -> bool:
    """The code's condition: the mean scaled spectrum is nowhere below ratio times the target over the range."""
    r = C.value("scaling_spectrum_ratio") if ratio is None else ratio
    return bool(np.all(suite["mean_sa_g"] >= r * suite["target_sa_g"] * (1 - 1e-12)))
