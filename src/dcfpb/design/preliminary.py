"""Preliminary design of a DCFP system from the response spectra (section 4.7.1, steps a-d).

a. lower limit of Tb from the superstructure:
   * resonance: Tb >= TS_RATIO * Ts with TS_RATIO = 2.5 (rigid-body substitution, [4-14]);
   * uplift (Fig 4-26, energy-balance chart [4-11]): NOT available as data.  We use
     only the thesis's worked example, ``ASPECT_UPLIFT_TB_S`` = {2.0: 2.0}
     ("aspect ratio 2 -> Tb > 2 s" at V_E ~ 120 cm/s).  Because the chart's Tb
     grows with H/B, 2 s is also used (conservatively) for H/B < 2; for
     H/B > 2 the caller must read Fig 4-26 and pass ``tb_min_uplift_s``.
b. upper limit of Tb from the class spectra: the largest grid Tb at which some
   mu_n keeps the class-mean d_1D within mu_n < d_1D/(2Rs) < spectra.vertical_limit_ratio and d_1D <= d_max.
c. optimum mu_n per admissible Tb, and one overall optimum (Tb, mu_n), by the
   utopia-distance rule of ``dcfpb.spectra.selection`` (same rule as Table 4-10).
d. the 2D amplification d_2D/d_1D, a_2D/a_1D at the optimum (Figs 4-16..4-20).

The bearing to specify is (Tb, mu_n) plus the mu0 the spectra were run with for that mu_n:
each cell reports it, with the cube's ``mu0_source`` (thesis points or T05 calibration,
``dcfpb.bearing.mu0_source.mu0_for_mu_n``) and whether the thesis value was extrapolated.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..audit.provenance.attributes import required_attr
from ..bearing.mu0_source import mu0_source_of
from ..spectra.grid import within_limits
from ..spectra.selection import RULE, select_optimum

TS_RATIO = 2.5
"""Tb / Ts for which the superstructure may be taken as rigid ([4-14], section 4.7.1 a-2)."""

ASPECT_UPLIFT_TB_S = {2.0: 2.0}
"""H/B -> minimum Tb (s) against uplift.  Only the thesis's worked example of Fig 4-26
(V_E ~ 120 cm/s); the chart itself is not available as data."""


def uplift_tb_min_s(aspect: float, tb_min_uplift_s: float | None = None) -> tuple[float, str]:
    """Minimum Tb (s) against uplift for aspect ratio H/B, with the basis used (Fig 4-26, see module doc)."""
    if not (math.isfinite(aspect) and aspect > 0):
        raise ValueError(f"aspect ratio H/B={aspect!r}: expected a positive number")
    if tb_min_uplift_s is not None:
        if not (math.isfinite(tb_min_uplift_s) and tb_min_uplift_s >= 0):
            raise ValueError(f"tb_min_uplift_s={tb_min_uplift_s!r}: expected a non-negative period in s")
        return float(tb_min_uplift_s), "given by the user (read from Fig 4-26)"
    known = max(ASPECT_UPLIFT_TB_S)
    if aspect in ASPECT_UPLIFT_TB_S:
        return ASPECT_UPLIFT_TB_S[aspect], "thesis worked example of Fig 4-26 (H/B = 2 -> Tb > 2 s, V_E ~ 120 cm/s)"
    if aspect < known:
        return ASPECT_UPLIFT_TB_S[known], (
            f"H/B = {aspect:g} < {known:g}: the H/B = {known:g} value of the thesis "
            "example is used (Fig 4-26 grows with H/B, so this is conservative)"
        )
    raise ValueError(
        f"aspect ratio H/B = {aspect:g} > {known:g}: Fig 4-26 is not available as data (only the "
        f"thesis example H/B = 2 -> Tb > 2 s); read the chart and pass the uplift limit explicitly"
    )


def preliminary_design(
    cs: xr.Dataset, cls: str, d_max_mm: float, ts_s: float, aspect: float, tb_min_uplift_s: float | None = None
) -> dict:
    """Steps a-d of section 4.7.1 on class-mean spectra ``cs`` (``dcfpb.spectra.stats.class_spectra``).

    Returns a JSON-ready dict: lower limits, admissible Tb range, per-Tb optima and
    the overall optimum (None with a ``reason`` if no grid cell qualifies).
    """
    for name, v in (("d_max_mm", d_max_mm), ("ts_s", ts_s)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name}={v!r}: expected a positive number")
    classes = [str(c) for c in cs["class_name"].values]
    if cls not in classes:
        raise ValueError(f"class {cls!r} is not in the spectra (classes: {', '.join(classes)})")
    c = cs.sel(class_name=cls)
    if int(c["n_records"]) == 0 or not bool(c["has_model_runs"]):
        raise ValueError(f"class {cls} has no records in the spectra: no design possible from it")
    tb_uplift, basis = uplift_tb_min_s(aspect, tb_min_uplift_s)
    tb_res = TS_RATIO * ts_s
    tb_lower = max(tb_uplift, tb_res)
    ratio = float(cs.attrs["vertical_ratio"])
    mu = c["mu_n"].values
    tb = c["Tb_s"].values
    d, a = c["d_1d_mm"].values, c["a_1d_g"].values
    rs = c["Rs_mm"].values
    ok = within_limits(d, mu[:, None], rs[None, :], ratio) & (d <= d_max_mm)
    feasible_tb = [float(t) for k, t in enumerate(tb) if ok[:, k].any()]
    tb_upper = max(feasible_tb) if feasible_tb else None
    in_range = ok & (tb[None, :] >= tb_lower - 1e-9)
    per_tb = []
    for k in range(len(tb)):
        if not in_range[:, k].any():
            continue
        i = select_optimum(d[:, k], a[:, k], in_range[:, k])
        per_tb.append(_cell(c, i, k))
    out = {
        "class": cls,
        "n_records": int(c["n_records"]),
        "model": required_attr(cs, "model", "the friction model of the spectra"),
        "mu0_source": mu0_source_of(cs),
        "inputs": {"d_max_mm": d_max_mm, "Ts_s": ts_s, "aspect_H_B": aspect},
        "step_a": {
            "Tb_min_resonance_s": tb_res,
            "resonance_rule": f"Tb >= {TS_RATIO:g} Ts ([4-14])",
            "Tb_min_uplift_s": tb_uplift,
            "uplift_basis": basis,
            "Tb_min_s": tb_lower,
        },
        "step_b": {
            "Tb_max_s": tb_upper,
            "feasible_Tb_s": feasible_tb,
            "Tb_max_at_grid_edge": bool(tb_upper is not None and tb_upper >= float(tb.max())),
            "rule": f"largest grid Tb with a mu_n satisfying mu_n < d_1D/(2Rs) < {ratio:g} and "
            f"d_1D <= {d_max_mm:g} mm (class mean)",
        },
        "Tb_range_s": [tb_lower, tb_upper] if tb_upper is not None and tb_upper >= tb_lower else None,
        "spectra_Tb_s": [float(t) for t in tb],
        "spectra_mu_n": [float(m) for m in mu],
        "step_c_per_Tb": per_tb,
        "selection_rule": RULE,
    }
    flat = select_optimum(d, a, in_range)
    if flat is None:
        out["optimum"] = None
        out["reason"] = (
            "no grid cell satisfies the limits with d_1D <= d_max at Tb >= Tb_min"
            if feasible_tb
            else "no grid cell satisfies the limits with d_1D <= d_max"
        )
    else:
        i, k = np.unravel_index(flat, d.shape)
        out["optimum"] = _cell(c, int(i), int(k))
    return out


def _cell(c: xr.Dataset, i: int, k: int) -> dict:
    """Expected class-mean response of grid cell (mu_n index i, Tb index k), incl. step d ratios."""
    s = c.isel(mu_n=i, Tb_s=k)
    d1, r = float(s["d_1d_mm"]), float(s["d2d_d1d"])
    cell = {
        "Tb_s": float(s["Tb_s"]),
        "mu_n": float(s["mu_n"]),
        "Rs_mm": float(s["Rs_mm"]),
        "d_1d_mm": d1,
        "a_1d_g": float(s["a_1d_g"]),
        "d2d_d1d": r,
        "a2d_a1d": float(s["a2d_a1d"]),
        "d_2d_mm": float(s["d_2d_mm"]),
        "a_2d_g": float(s["a_2d_g"]),
        "dtxy_d1d": float(s["dtxy_d1d"]),
    }
    if "mu0" in s:  # the reference mu0 of eq 2-7 the spectra ran this mu_n with (its mu0 source)
        cell["mu0"] = float(s["mu0"])
    if "mu0_extrapolated" in s:
        cell["mu0_extrapolated"] = bool(s["mu0_extrapolated"])
    return cell


def json_ready(o):
    """Copy of a result with NaN -> None (JSON null), recursively."""
    if isinstance(o, dict):
        return {k: json_ready(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [json_ready(v) for v in o]
    if isinstance(o, float) and not math.isfinite(o):
        return None
    return o


def design_summary(res: dict) -> str:
    """Short text summary of a ``preliminary_design`` result."""
    a, b = res["step_a"], res["step_b"]
    lines = [
        f"class {res['class']} ({res['n_records']} records, {res['model']} model, mu0 source {res['mu0_source']})",
        f"Tb >= {a['Tb_min_s']:g} s  (resonance {a['Tb_min_resonance_s']:g} s; uplift {a['Tb_min_uplift_s']:g} s: "
        f"{a['uplift_basis']})",
        (
            f"Tb <= {b['Tb_max_s']:g} s  ({b['rule']})"
            + ("; at the edge of the spectra grid, the true limit may be higher" if b["Tb_max_at_grid_edge"] else "")
        )
        if b["Tb_max_s"] is not None
        else "Tb upper limit: none found",
        f"spectra cover Tb {min(res['spectra_Tb_s']):g}..{max(res['spectra_Tb_s']):g} s",
    ]
    for c in res["step_c_per_Tb"]:
        lines.append(
            f"  Tb {c['Tb_s']:g} s: mu_n {c['mu_n']:g}, d_1D {c['d_1d_mm']:.0f} mm, a_1D {c['a_1d_g']:.3f} g, "
            f"d2D/d1D {c['d2d_d1d']:.2f}, a2D/a1D {c['a2d_a1d']:.2f}"
        )
    o = res["optimum"]
    mu0 = ""
    if o and "mu0" in o:
        mu0 = f" (mu0 {o['mu0']:.3g}{', extrapolated' if o.get('mu0_extrapolated') else ''})"
    lines.append(
        f"optimum: Tb {o['Tb_s']:g} s, mu_n {o['mu_n']:g}{mu0}, d_1D {o['d_1d_mm']:.0f} mm, "
        f"a_1D {o['a_1d_g']:.3f} g, d2D/d1D {o['d2d_d1d']:.2f}"
        if o
        else f"optimum: none ({res['reason']})"
    )
    return "\n".join(lines)
