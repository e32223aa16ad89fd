"""Figures of the validation stage (chapters 2-3): model curves only.

The laboratory's measured curves (hysteresis, thermocouples, friction
coefficients) are not published, so every figure shows the model (precise /
simplified / constant) and says so in its footnote.  Each ``fig_*`` function
takes the stage's Datasets and returns a matplotlib Figure.  Units: mm, N
(plots in kN), degC, s.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..audit.provenance.attributes import required_attr  # noqa: E402
from ..bearing.calibration import trend_line_intercept  # noqa: E402
from ..bearing.constants import PRESSURE_MPA, T0_C  # noqa: E402
from ..bearing.friction import alpha, beta, gamma  # noqa: E402
from ..bearing.heat import contact_side_mm  # noqa: E402
from ..bearing.model import BearingModel  # noqa: E402
from ..bearing.protocols import lab_protocol  # noqa: E402
from ..thesis import SPECIMEN  # noqa: E402
from ..thesis.lab_tests import load_asce_tests, load_dependency_tests, load_thesis_values  # noqa: E402
from .runs import MODEL_KINDS, run_history, select_run  # noqa: E402

NOT_MEASURED = "Model curves; the laboratory's measured curves are not available."
COLORS = {"precise": "tab:red", "simplified": "tab:green", "constant": "tab:blue"}
STYLES = {"precise": "-", "simplified": "--", "constant": ":"}


def _thesis(key: str) -> float:
    """A number of ``thesis_validation_values.csv`` (``dcfpb.thesis``), drawn beside the model."""
    return float(load_thesis_values()[key]["value"])


def _footnote(fig, text=NOT_MEASURED):
    fig.tight_layout(rect=(0, 0.045, 1, 1))
    fig.text(0.01, 0.005, text, fontsize=7, style="italic", ha="left", va="bottom")


def _missing(ax, what, why="not run in this configuration"):
    ax.text(0.5, 0.5, f"{what}\n{why}", ha="center", va="center", transform=ax.transAxes, fontsize=8)
    ax.set_xticks([])
    ax.set_yticks([])


def _run(ds, **match):
    try:
        return select_run(ds, **match)
    except ValueError:
        return None


def _lab_hist(lab, **match):
    i = _run(lab, **match)
    return (None, None) if i is None else (i, run_history(lab, i))


def _points(lab, i):
    n = int(np.isfinite(lab["point_mu"].values[i]).sum())
    names = list(lab["point_name"].values[:n])
    return names, {f: lab[f].values[i, :n] for f in ("point_time_s", "point_mu", "point_T_C", "point_speed_mm_s")}


def _new(nrows=1, ncols=1, w=6.4, h=4.2, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=(w, h), squeeze=False, **kw)
    return fig, axes


# --------------------------------------------------------------------------- chapter 2
def fig_2_12(lab, specimen="phi200", test="T05"):
    """Plate-centre temperature (simplified model) under the 400 mm/s dependency test, with the input."""
    fig, ax = _new()
    ax = ax[0, 0]
    i, h = _lab_hist(lab, table="2-2", test=test, specimen=specimen, model="simplified")
    if i is None:
        _missing(ax, f"{specimen}-{test}")
        return fig
    ax.plot(h["time"], h["T"], color="tab:red", label="model T at the plate centre (simplified)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("temperature (degC)")
    ax2 = ax.twinx()
    ax2.plot(h["time"], h["u"], color="0.5", lw=0.8, label="input displacement")
    ax2.set_ylabel("displacement (mm)")
    ax.set_title(f"Fig 2-12 (a): {specimen}-{test} (dependency test), T0 = {float(lab['T0_c'].values[i]):.2f} degC")
    ax.legend(loc="upper left", fontsize=8)
    ax2.legend(loc="lower right", fontsize=8)
    _footnote(fig, "Model temperature only; the measured thermocouple history (Fig 2-12 b) is not available.")
    return fig


def fig_2_13():
    """Loading protocols: (a) dependency test T05 (4 cycles), (b) ASCE test T01 (3 cycles)."""
    fig, ax = _new(1, 2, w=9.5, h=3.6)
    dep = next(t for t in load_dependency_tests() if t.test == "T05")
    asce = next(t for t in load_asce_tests() if t.test == "T01")
    for a, t, lab in ((ax[0, 0], dep, "(a) dependency test T05"), (ax[0, 1], asce, "(b) ASCE test T01")):
        tt, u = lab_protocol(t)
        a.plot(tt, u)
        a.set_title(f"{lab}: A = {t.amplitude_mm:g} mm, v = {t.velocity_mm_s:g} mm/s, {t.cycles} cycles", fontsize=9)
        a.set_xlabel("time (s)")
        a.set_ylabel("displacement (mm)")
    _footnote(fig, "Generated from src/dcfpb/data/thesis/thesis_table_2-2.csv / 2-3.csv (pure sine, no start-up path).")
    return fig


def fig_2_14():
    """Pressure and velocity dependency equations (eqs 2-4, 2-5)."""
    fig, ax = _new(1, 2, w=9.5, h=3.6)
    s = np.linspace(5, 100, 200)
    v = np.linspace(0, 800, 200)
    ax[0, 0].plot(s, gamma(s))
    ax[0, 0].set(xlabel="pressure (MPa)", ylabel="gamma", title="(a) eq 2-4")
    ax[0, 1].plot(v, alpha(v))
    ax[0, 1].set(xlabel="velocity (mm/s)", ylabel="alpha", title="(b) eq 2-5")
    _footnote(fig, "Equations only; the small-scale test data of [2-7] are not available.")
    return fig


def fig_3_9():
    """Friction dependencies eqs 3-8..3-10."""
    fig, ax = _new(1, 3, w=11, h=3.4)
    s, v, T = np.linspace(5, 100, 200), np.linspace(0, 800, 200), np.linspace(0, 250, 200)
    for a, x, y, lab in (
        (ax[0, 0], s, gamma(s), "pressure (MPa) / gamma, eq 3-8"),
        (ax[0, 1], v, alpha(v), "velocity (mm/s) / alpha, eq 3-9"),
        (ax[0, 2], T, beta(T), "temperature (degC) / beta, eq 3-10"),
    ):
        a.plot(x, y)
        a.set_title(lab, fontsize=9)
    _footnote(fig, "Equations only; the small-scale material test data are not available.")
    return fig


def fig_2_16(lab, specimen="phi200", test="T05"):
    """(a) displacement input with points a-g, (b) mu-displacement curve with points a, b."""
    fig, ax = _new(1, 2, w=10, h=3.8)
    i0, h0 = _lab_hist(lab, table="2-2", test=test, specimen=specimen, model="simplified")
    if i0 is None:
        _missing(ax[0, 0], f"{specimen}-{test}")
        return fig
    names, pts = _points(lab, i0)
    ax[0, 0].plot(h0["time"], h0["u"], color="0.3")
    ax[0, 0].plot(pts["point_time_s"], np.zeros(len(names)), "o", color="tab:orange")
    for n, t in zip(names, pts["point_time_s"], strict=False):
        ax[0, 0].annotate(n, (t, 0), textcoords="offset points", xytext=(2, 6), fontsize=8)
    ax[0, 0].set(xlabel="time (s)", ylabel="displacement (mm)", title=f"(a) {specimen}-{test} input")
    for kind in ("precise", "simplified"):
        i, h = _lab_hist(lab, table="2-2", test=test, specimen=specimen, model=kind)
        if i is None:
            continue
        ax[0, 1].plot(
            h["u"],
            h["F"] / (60.0 * math.pi * float(lab["phi_mm"].values[i]) ** 2 / 4),
            STYLES[kind],
            color=COLORS[kind],
            lw=0.9,
            label=f"{kind}: F/N",
        )
        _, p = _points(lab, i)
        ax[0, 1].plot([0, 0], p["point_mu"][:2] * np.array([-1, 1]), "o", color=COLORS[kind])
    ax[0, 1].set(xlabel="displacement (mm)", ylabel="F / N (-)", title="(b) mu-displacement, points a, b at d = 0")
    ax[0, 1].legend(fontsize=8)
    _footnote(fig)
    return fig


def fig_2_17(lab, specimen="phi200", test="T05"):
    """beta at points a-g (model temperature) with eq 2-6; the points are the model analogue of eq 2-9."""
    fig, ax = _new()
    ax = ax[0, 0]
    T = np.linspace(0, 250, 200)
    ax.plot(T, beta(T), color="k", label="eq 2-6")
    for kind in ("precise", "simplified"):
        i = _run(lab, table="2-2", test=test, specimen=specimen, model=kind)
        if i is None:
            continue
        names, p = _points(lab, i)
        # model analogue of eq 2-9: mu(point) / mu(20 degC) with the same p and v
        mu20 = float(lab["mu0"].values[i]) * gamma(PRESSURE_MPA) * alpha(p["point_speed_mm_s"]) * beta(T0_C)
        ax.plot(
            p["point_T_C"],
            p["point_mu"] / mu20 * beta(T0_C),
            "o",
            color=COLORS[kind],
            label=f"{kind}: points a-g (mu / mu(20 degC) x beta(20))",
        )
    ax.set(xlabel="contact temperature (degC)", ylabel="beta", title=f"Fig 2-17: {specimen}-{test}")
    ax.legend(fontsize=8)
    _footnote(fig, "Model points lie on eq 2-6 by construction; the experimental beta points are not available.")
    return fig


def fig_2_20(lab, specimen="phi200"):
    """Sine inputs at 50 and 400 mm/s with points a-g and the model temperature at them."""
    fig, ax = _new(1, 2, w=10.5, h=3.9)
    for a, test, lab_ in (
        (ax[0, 0], "T02", "(a) max. velocity 50 mm/s"),
        (ax[0, 1], "T05", "(b) max. velocity 400 mm/s"),
    ):
        i, h = _lab_hist(lab, table="2-2", test=test, specimen=specimen, model="simplified")
        if i is None:
            _missing(a, f"{specimen}-{test}")
            continue
        a.plot(h["time"], h["u"], color="0.5", lw=0.8)
        a.set(xlabel="time (s)", ylabel="displacement (mm)", title=f"{lab_} ({specimen}-{test})")
        a2 = a.twinx()
        for kind in ("precise", "simplified"):
            j, hk = _lab_hist(lab, table="2-2", test=test, specimen=specimen, model=kind)
            if j is None:
                continue
            names, p = _points(lab, j)
            a2.plot(hk["time"], hk["T"], STYLES[kind], color=COLORS[kind], lw=0.9, label=f"T {kind}")
            a2.plot(p["point_time_s"], p["point_T_C"], "o", color=COLORS[kind], ms=4)
            if kind == "simplified":
                for n, t, T in zip(names, p["point_time_s"], p["point_T_C"], strict=False):
                    a2.annotate(f"{n}: {T:.0f}", (t, T), textcoords="offset points", xytext=(2, 4), fontsize=7)
        a2.set_ylabel("temperature (degC)")
        a2.legend(fontsize=7, loc="lower right")
    _footnote(fig, NOT_MEASURED + " Thesis: 44 degC at (a) point a, 103 degC at (b) point d.")
    return fig


def fig_2_21(lab, specimen="phi200"):
    """alpha(50 mm/s, a) from mu(50, a)/mu(400, d): raw (eq 2-16) and beta-eliminated (eq 2-17)."""
    fig, ax = _new(1, 2, w=10, h=3.8)
    v = np.linspace(0, 800, 200)
    for a, title in (
        (ax[0, 0], f"(a) raw ratio (eq 2-16; thesis exp. {_thesis('ratio_mu50a_mu400d'):g})"),
        (ax[0, 1], f"(b) beta eliminated (eq 2-17; thesis {_thesis('alpha_50_eliminated'):g})"),
    ):
        a.plot(v, alpha(v), color="k", label="eq 2-5")
        a.set(xlabel="velocity (mm/s)", ylabel="alpha", title=title)
    for kind in ("precise", "simplified"):
        ia = _run(lab, table="2-2", test="T02", specimen=specimen, model=kind)
        idd = _run(lab, table="2-2", test="T05", specimen=specimen, model=kind)
        if ia is None or idd is None:
            continue
        _, pa = _points(lab, ia)
        _, pd_ = _points(lab, idd)
        raw = pa["point_mu"][0] / pd_["point_mu"][3]
        elim = (pa["point_mu"][0] / beta(pa["point_T_C"][0])) / (pd_["point_mu"][3] / beta(pd_["point_T_C"][3]))
        ax[0, 0].plot([50], [raw], "D", color=COLORS[kind], label=f"{kind}: {raw:.2f}")
        ax[0, 1].plot([50], [elim], "o", color=COLORS[kind], label=f"{kind}: {elim:.2f}")
    ratio = _thesis("ratio_mu50a_mu400d")
    ax[0, 0].plot([50], [ratio], "kx", label=f"thesis (experiment) {ratio:g}")
    for a in ax[0]:
        a.legend(fontsize=7)
    _footnote(fig, NOT_MEASURED + f" {specimen}: T02 point a over T05 point d.")
    return fig


def _dependency_panels(lab, specimen, kind_of_test, tests, ref_test, xkey, curve, xlabel, ylabel, figlabel):
    """Raw and beta-eliminated dependency factors at points a-g (model analogue of Figs 2-22..2-27).

    Raw factor: model mu at a point over the mean mu of the reference test (eqs 2-10..2-12).
    """
    fig, ax = _new(1, 2, w=10, h=3.8)
    xs = np.linspace(*((0, 800) if xkey == "velocity_mm_s" else (20, 100)), 200)
    for a, title in ((ax[0, 0], "(a) mu / mean mu of the reference test"), (ax[0, 1], "(b) beta eliminated")):
        a.plot(xs, curve(xs), color="k", label=figlabel)
        a.set(xlabel=xlabel, ylabel=ylabel, title=title)
    for kind in ("precise", "simplified"):
        ir = _run(lab, table="2-2", test=ref_test, specimen=specimen, model=kind)
        if ir is None:
            continue
        _, pr = _points(lab, ir)
        ref_raw = pr["point_mu"].mean()
        ref_el = (pr["point_mu"] / beta(pr["point_T_C"])).mean()
        first = True
        for test in tests:
            i = _run(lab, table="2-2", test=test, specimen=specimen, model=kind)
            if i is None:
                continue
            _, p = _points(lab, i)
            x = np.full(p["point_mu"].size, float(lab[xkey].values[i]))
            lbl = kind if first else None
            ax[0, 0].plot(x, p["point_mu"] / ref_raw, "D", color=COLORS[kind], ms=3, label=lbl)
            ax[0, 1].plot(x, (p["point_mu"] / beta(p["point_T_C"])) / ref_el, "o", color=COLORS[kind], ms=3, label=lbl)
            first = False
    for a in ax[0]:
        a.legend(fontsize=7)
    fig.suptitle(f"{specimen}, {kind_of_test}", fontsize=9)
    _footnote(fig, NOT_MEASURED + " Markers: model mu at the zero-displacement points a-g.")
    return fig


def fig_velocity_dependency(lab, specimen):
    """Figs 2-22 (phi200) / 2-25 (phi400): alpha at points a-g of T01-T07 over mean mu of T05 (eqs 2-8, 2-10)."""
    return _dependency_panels(
        lab,
        specimen,
        "velocity dependency, T01-T07 (60 MPa)",
        [f"T0{k}" for k in range(1, 8)],
        "T05",
        "velocity_mm_s",
        alpha,
        "velocity (mm/s)",
        "alpha",
        "eq 2-5",
    )


def fig_pressure_dependency(lab, specimen, v400: bool):
    """Figs 2-23/2-26 (400 mm/s: T09, T05, T11) and 2-24/2-27 (20 mm/s: T08, T01, T10)."""
    tests, ref = (["T09", "T05", "T11"], "T05") if v400 else (["T08", "T01", "T10"], "T01")
    return _dependency_panels(
        lab,
        specimen,
        f"pressure dependency at {'400' if v400 else '20'} mm/s",
        tests,
        ref,
        "pressure_mpa",
        lambda s: gamma(s) / gamma(PRESSURE_MPA),
        "pressure (MPa)",
        "gamma / gamma(60)",
        "eq 2-4 (normalised at 60 MPa)",
    )


def fig_2_29(phi_mm=SPECIMEN.phi_mm):
    """Monitor points of the precise (5 mm line) and simplified (centre point) 1D models."""
    fig, ax = _new(2, 1, w=8, h=4.2, sharex=True)
    side = contact_side_mm(phi_mm)
    for a, kind in ((ax[0, 0], "precise"), (ax[1, 0], "simplified")):
        m = BearingModel(phi_mm=phi_mm, model=kind, grid_extent_mm=400.0)
        px, _ = m.monitor_points(False)
        a.plot(px[::4] if kind == "precise" else px, np.zeros_like(px[::4] if kind == "precise" else px), "k.", ms=3)
        a.add_patch(plt.Rectangle((-side / 2 + 60, -0.4), side, 0.8, fill=False, color="tab:red"))
        a.set_ylim(-1, 1)
        a.set_yticks([])
        a.set_title(
            f"({'a' if kind == 'precise' else 'b'}) {kind}: "
            + ("line of points every 5 mm (every 4th shown)" if kind == "precise" else "plate-centre point only"),
            fontsize=9,
        )
    ax[1, 0].set_xlabel("position along the sliding direction on the plate (mm); red: equal-area contact square")
    _footnote(fig, f"Drawn from BearingModel.monitor_points, phi = {phi_mm:g} mm.")
    return fig


def fig_3_4(phi_mm=SPECIMEN.phi_mm):
    """2D monitor points: precise grid (25 mm) and simplified centre point."""
    fig, ax = _new(1, 2, w=9, h=4.4)
    side = contact_side_mm(phi_mm)
    for a, kind in ((ax[0, 0], "precise"), (ax[0, 1], "simplified")):
        m = BearingModel(phi_mm=phi_mm, model=kind, grid_extent_mm=400.0)
        px, py = m.monitor_points(True)
        a.plot(px, py, "k.", ms=1.5)
        a.add_patch(plt.Rectangle((-side / 2 + 80, -side / 2 + 40), side, side, fill=False, color="tab:red"))
        a.set_aspect("equal")
        a.set(
            xlim=(-450, 450),
            ylim=(-450, 450),
            xlabel="x (mm)",
            ylabel="y (mm)",
            title=f"({'a' if kind == 'precise' else 'b'}) {kind}",
        )
    _footnote(fig, "Library grid: 25 mm spacing (section 4.4); the thesis' Fig 3-4 describes 6 x 6 points.")
    return fig


def fig_2_30(lab, specimen="phi300", test="T05"):
    """mu at the zero-displacement points vs time and its trend line to t = 0 (mu0, Fig 2-30)."""
    fig, ax = _new()
    ax = ax[0, 0]
    for kind in ("precise", "simplified"):
        i = _run(lab, table="2-2", test=test, specimen=specimen, model=kind)
        if i is None:
            continue
        _, p = _points(lab, i)
        b = trend_line_intercept(p["point_time_s"], p["point_mu"])
        slope = np.polyfit(p["point_time_s"], p["point_mu"], 1)[0]
        tt = np.linspace(0, p["point_time_s"].max(), 20)
        ax.plot(p["point_time_s"], p["point_mu"], "o", color=COLORS[kind], label=f"{kind}: points a-g")
        ax.plot(tt, b + slope * tt, STYLES[kind], color=COLORS[kind], label=f"{kind} trend line: mu(0) = {b:.3f}")
    mu0 = _thesis("mu0_spec_m")
    ax.axhline(mu0, color="k", lw=0.8, label=f"thesis mu0 = {mu0:g} (experiment)")
    ax.set(xlabel="time (s)", ylabel="mu", title=f"Fig 2-30: {specimen}-{test}, model started from mu0 = {mu0:g}")
    ax.legend(fontsize=7)
    _footnote(fig)
    return fig


def _first_cycle(lab, test, specimen, kinds, ax, title):
    for kind in kinds:
        i, h = _lab_hist(lab, table="2-3", test=test, specimen=specimen, model=kind)
        if i is None:
            continue
        period = float(lab["period_s"].values[i])
        keep = h["time"].values <= period
        ax.plot(h["u"].values[keep], h["F"].values[keep] / 1e3, STYLES[kind], color=COLORS[kind], label=kind)
    if not ax.lines:
        _missing(ax, f"{specimen}-{test}")
    ax.set(xlabel="displacement (mm)", ylabel="force (kN)", title=title)
    ax.legend(fontsize=8)


def fig_2_31(lab, specimen="phi400"):
    """First hysteresis cycle of ASCE T01 (strong) and T02 (weak): precise vs simplified."""
    fig, ax = _new(1, 2, w=10, h=4)
    _first_cycle(lab, "T01", specimen, ("precise", "simplified"), ax[0, 0], f"(a) {specimen} ASCE T01 (strong)")
    _first_cycle(lab, "T02", specimen, ("precise", "simplified"), ax[0, 1], f"(b) {specimen} ASCE T02 (weak)")
    _footnote(fig)
    return fig


def fig_2_33(lab, specimen="phi400"):
    """First cycle of ASCE T01 / T02 with the constant mu_n against the precise model."""
    fig, ax = _new(1, 2, w=10, h=4)
    _first_cycle(lab, "T01", specimen, ("precise", "constant"), ax[0, 0], f"(a) {specimen} ASCE T01 (seismic)")
    _first_cycle(lab, "T02", specimen, ("precise", "constant"), ax[0, 1], f"(b) {specimen} ASCE T02 (wind-like)")
    _footnote(fig)
    return fig


# --------------------------------------------------------------------------- chapter 3
def _input_rows(orbits, spec):
    nums = [str(n) for n in orbits["input_num"].values]
    return [(k, n) for k, n in enumerate(nums) if str(orbits["input_spec"].values[k]) == spec]


def fig_3_2(orbits):
    """Input orbits of Spec. M and L (longitudinal C1 = x, lateral C2 = y)."""
    fig, ax = _new(2, 7, w=17, h=5.6)
    for r, spec in enumerate(("M", "L")):
        for c, (k, num) in enumerate(_input_rows(orbits, spec)[:7]):
            a = ax[r, c]
            i = _run(orbits, num=num, model="constant") if int(orbits["input_available"].values[k]) else None
            if i is None:
                _missing(
                    a,
                    f"{num} {orbits['input_abv'].values[k]}",
                    "unavailable:\nJMA/K-NET record" if not int(orbits["input_available"].values[k]) else "not run",
                )
                continue
            h = run_history(orbits, i)
            a.plot(h["ux"] / 10, h["uy"] / 10, lw=0.6)
            a.set_aspect("equal")
            a.set(xlim=(-50, 50), ylim=(-50, 50))
            a.set_title(
                f"{num} {orbits['input_abv'].values[k]}\nC = {float(orbits['input_C_model'].values[k]):.2f} "
                f"(thesis {float(orbits['input_C_thesis'].values[k]):.2f})",
                fontsize=8,
            )
            a.tick_params(labelsize=6)
    fig.supxlabel("longitudinal C1 (cm)", fontsize=8)
    fig.supylabel("lateral C2 (cm)", fontsize=8)
    _footnote(
        fig,
        "Our generated orbits (artificial: linear start-up ramps; response: constant-mu analysis of the "
        "scaled FEMA P695 pair).",
    )
    return fig


def fig_3_3(orbits):
    """Orbit shape factor C of every input: ours vs the thesis."""
    fig, ax = _new(w=8, h=4)
    ax = ax[0, 0]
    nums = [str(n) for n in orbits["input_num"].values]
    x = np.arange(len(nums))
    ax.bar(x - 0.2, orbits["input_C_thesis"].values, 0.4, label="thesis (Tables 3-1/3-2)", color="0.6")
    cm = np.where(orbits["input_available"].values == 1, orbits["input_C_model"].values.astype(float), np.nan)
    ax.bar(x + 0.2, cm, 0.4, label="this study (eqs 3-1..3-3)", color="tab:blue")
    for xi, v in zip(x, cm, strict=False):
        if not np.isfinite(v):
            ax.text(xi + 0.2, 0.02, "n/a", rotation=90, fontsize=7, ha="center")
    ax.set_xticks(x, nums)
    ax.set(ylabel="C", title="Fig 3-3: orbit shape factors of the input orbits")
    ax.legend(fontsize=8)
    _footnote(fig, "n/a: TSD/TIM are JMA/K-NET records, not in the embedded FEMA P695 set.")
    return fig


def _field_panel(field, snap, ax):
    t = float(field["snapshot_time"].values[snap])
    px, py = field["point_x_precise"].values, field["point_y_precise"].values
    n = int(round(math.sqrt(px.size)))
    T = field["T_field_precise"].values[snap].reshape(n, n)
    X, Y = px.reshape(n, n), py.reshape(n, n)
    idx = np.flatnonzero(np.abs(X[0]) <= 450.0)  # square grid: the same window in x and y
    sub = np.ix_(idx, idx)
    im = ax.pcolormesh(X[sub], Y[sub], T[sub], shading="nearest", cmap="inferno")
    tc = float(field["T_field_simplified"].values[snap, 0]) if "T_field_simplified" in field else math.nan
    ax.set_aspect("equal")
    ax.set(
        xlabel="x on the plate (mm)",
        ylabel="y (mm)",
        title=f"t = {t:.2f} s: precise grid max {T.max():.0f} degC; simplified centre {tc:.0f} degC",
    )
    ax.title.set_fontsize(8)
    return im


def fig_field(field, snap: int, label: str):
    """Figs 3-7 / 3-8: monitor-point temperatures under orbit M2 at one instant of the first cycle."""
    fig, ax = _new(w=5.8, h=5)
    if "T_field_precise" not in field or field.sizes.get("snapshot", 0) <= snap:
        _missing(ax[0, 0], "M2 temperature field")
        return fig
    im = _field_panel(field, snap, ax[0, 0])
    fig.colorbar(im, ax=ax[0, 0], label="temperature (degC)")
    fig.suptitle(f"Temperature of the monitor points under orbit M2 ({label})", fontsize=9)
    _footnote(fig, "Model only (precise 25 mm grid; simplified = plate-centre point).")
    return fig


def fig_force_displacement(orbits, nums, title):
    """Force-displacement (longitudinal Fx vs ux) of the given orbits, three models (Figs 3-11/3-12/3-15/3-16)."""
    fig, ax = _new(1, len(nums), w=4.2 * len(nums), h=4)
    for a, num in zip(ax[0], nums, strict=False):
        for kind in MODEL_KINDS:
            i = _run(orbits, num=num, model=kind)
            if i is None:
                continue
            h = run_history(orbits, i)
            a.plot(h["ux"], h["Fx"] / 1e3, STYLES[kind], color=COLORS[kind], lw=0.7, label=kind)
        if not a.lines:
            _missing(a, num, "unavailable or not run")
            continue
        a.set(xlabel="longitudinal displacement (mm)", ylabel="longitudinal force (kN)", title=num)
        a.legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    _footnote(fig)
    return fig


def fig_force_history(orbits, num, title):
    """Longitudinal force history under one orbit: (a) precise, (b) simplified, constant dotted (Figs 3-13/14/17/18)."""
    fig, ax = _new(2, 1, w=9, h=5, sharex=True)
    ic = _run(orbits, num=num, model="constant")
    for a, kind in zip(ax[:, 0], ("precise", "simplified"), strict=False):
        i = _run(orbits, num=num, model=kind)
        if i is None:
            _missing(a, num)
            continue
        h = run_history(orbits, i)
        a.plot(h["time"], h["Fx"] / 1e3, color=COLORS[kind], lw=0.8, label=kind)
        if ic is not None:
            hc = run_history(orbits, ic)
            a.plot(hc["time"], hc["Fx"] / 1e3, ":", color=COLORS["constant"], lw=0.8, label="constant (mu_n)")
        a.set(ylabel="longitudinal force (kN)", title=f"({'a' if kind == 'precise' else 'b'}) {kind} model")
        a.legend(fontsize=7, loc="upper right")
    ax[1, 0].set_xlabel("time (s)")
    fig.suptitle(title, fontsize=9)
    _footnote(fig)
    return fig


def _scatter_vs_precise(ax, ds, field, scale, kinds, key):
    lim = 0.0
    for kind in kinds:
        xs, ys = [], []
        for i in range(ds.sizes["run"]):
            if str(ds["model"].values[i]) != kind:
                continue
            match = {key: str(ds[key].values[i])}
            if "pgv_target_mm_s" in ds:
                match["pgv_target_mm_s"] = float(ds["pgv_target_mm_s"].values[i])
            j = _run(ds, model="precise", **match)
            if j is None:
                continue
            xs.append(float(ds[field].values[j]) * scale)
            ys.append(float(ds[field].values[i]) * scale)
        if xs:
            ax.plot(xs, ys, "o" if kind == "simplified" else "s", color=COLORS[kind], ms=4, label=f"{kind}")
            lim = max(lim, max(xs), max(ys))
    if lim > 0:
        ax.plot([0, lim * 1.05], [0, lim * 1.05], "k-", lw=0.6, label="1:1")
    ax.legend(fontsize=7)


def fig_3_19(orbits):
    """Max horizontal force and dissipated energy: simplified / constant vs precise, every available orbit."""
    fig, ax = _new(1, 2, w=10, h=4.4)
    _scatter_vs_precise(ax[0, 0], orbits, "F_max_N", 1e-3, ("simplified", "constant"), "num")
    ax[0, 0].set(xlabel="precise model: max force (kN)", ylabel="model: max force (kN)", title="(a) maximum force")
    _scatter_vs_precise(ax[0, 1], orbits, "E_diss_J", 1e-3, ("simplified", "constant"), "num")
    ax[0, 1].set(xlabel="precise model: energy (kJ)", ylabel="model: energy (kJ)", title="(b) dissipated energy")
    _footnote(
        fig, "Models compared with the precise model; the experimental force and energy values are not available."
    )
    return fig


def fig_3_20(orbits):
    """Max contact temperature: simplified vs precise, every available orbit."""
    fig, ax = _new(w=5.5, h=4.6)
    _scatter_vs_precise(ax[0, 0], orbits, "T_max_C", 1.0, ("simplified",), "num")
    ax[0, 0].set(
        xlabel="precise model: max temperature (degC)", ylabel="simplified: max temperature (degC)", title="Fig 3-20"
    )
    _footnote(fig, "Model only (the contact temperature was not measured).")
    return fig


def fig_3_23(resp):
    """Section 3.5.2: D_max (simplified / constant vs precise) and max temperature (simplified vs precise)."""
    fig, ax = _new(1, 2, w=10, h=4.4)
    if resp.sizes.get("run", 0) == 0:
        _missing(ax[0, 0], "response analyses")
        return fig
    _scatter_vs_precise(ax[0, 0], resp, "d_max_mm", 1.0, ("simplified", "constant"), "abv")
    ax[0, 0].set(xlabel="precise model: D_max (mm)", ylabel="model: D_max (mm)", title="(a) maximum displacement")
    _scatter_vs_precise(ax[0, 1], resp, "T_max_C", 1.0, ("simplified",), "abv")
    ax[0, 1].set(xlabel="precise model: max T (degC)", ylabel="simplified: max T (degC)", title="(b) temperature")
    missing = required_attr(resp, "unavailable", "the records not found")
    _footnote(fig, f"Model only. Records unavailable: {missing}"[:180])
    return fig


def fig_3_24(resp, abv: str, pgv: float):
    """Section 3.5.2: displacement |d| and contact temperature history (validation.response.history_record at
    history_pgv_mm_s, mm/s), three models."""
    fig, ax = _new(2, 1, w=9, h=5.2, sharex=True)
    for kind in MODEL_KINDS:
        i = _run(resp, abv=abv, pgv_target_mm_s=pgv, model=kind)
        if i is None or int(resp["run_count"].values[i]) == 0:
            continue
        h = run_history(resp, i)
        ax[0, 0].plot(h["time"], np.hypot(h["ux"], h["uy"]), STYLES[kind], color=COLORS[kind], lw=0.8, label=kind)
        ax[1, 0].plot(h["time"], h["T"], STYLES[kind], color=COLORS[kind], lw=0.8, label=kind)
    if not ax[0, 0].lines:
        _missing(ax[0, 0], f"{abv} {pgv:g} mm/s")
        return fig
    ax[0, 0].set(ylabel="|d| (mm)", title=f"{abv}, PGV-C1 = {pgv:g} mm/s (2D)")
    ax[1, 0].set(ylabel="contact temperature (degC)", xlabel="time (s)")
    ax[0, 0].legend(fontsize=7)
    _footnote(fig, "Model only.")
    return fig


# --------------------------------------------------------------------------- the figure list
def _checked(makers: dict, numbers: tuple, rule: str) -> dict:
    if tuple(makers) != numbers:
        raise RuntimeError(
            f"{rule}: plotting functions for {tuple(makers)} but dcfpb.validation.figure_list lists {numbers}"
        )
    return makers


def chapter2_figures(lab) -> dict:
    """{figure number: () -> Figure} of ``figure_list.CH2_FIGURES``, from the laboratory runs."""
    from .figure_list import CH2_FIGURES

    return _checked(
        {
            "2-12": lambda: fig_2_12(lab),
            "2-13": fig_2_13,
            "2-14": fig_2_14,
            "2-16": lambda: fig_2_16(lab),
            "2-17": lambda: fig_2_17(lab),
            "2-20": lambda: fig_2_20(lab),
            "2-21": lambda: fig_2_21(lab),
            "2-22": lambda: fig_velocity_dependency(lab, "phi200"),
            "2-23": lambda: fig_pressure_dependency(lab, "phi200", True),
            "2-24": lambda: fig_pressure_dependency(lab, "phi200", False),
            "2-25": lambda: fig_velocity_dependency(lab, "phi400"),
            "2-26": lambda: fig_pressure_dependency(lab, "phi400", True),
            "2-27": lambda: fig_pressure_dependency(lab, "phi400", False),
            "2-29": fig_2_29,
            "2-30": lambda: fig_2_30(lab),
            "2-31": lambda: fig_2_31(lab),
            "2-33": lambda: fig_2_33(lab),
        },
        CH2_FIGURES,
        "plot_validation_ch2",
    )


def chapter3_figures(orb, fld, resp, response_cfg: dict) -> dict:
    """{figure number: () -> Figure} of ``figure_list.CH3_FIGURES``, from the orbit / field / response runs;
    ``response_cfg`` is the config's ``validation.response`` (Fig 3-24's record and PGV)."""
    from .figure_list import CH3_FIGURES

    r = response_cfg
    return _checked(
        {
            "3-2": lambda: fig_3_2(orb),
            "3-3": lambda: fig_3_3(orb),
            "3-4": fig_3_4,
            "3-7": lambda: fig_field(fld, 0, "Position 1"),
            "3-8": lambda: fig_field(fld, 1, "Position 2"),
            "3-9": fig_3_9,
            "3-11": lambda: fig_force_displacement(orb, ["M1", "M2"], "Fig 3-11: Spec. M under artificial graphics"),
            "3-12": lambda: fig_force_displacement(orb, ["L1", "L2"], "Fig 3-12: Spec. L under artificial graphics"),
            "3-13": lambda: fig_force_history(orb, "M1", "Fig 3-13: longitudinal force, Spec. M, circular orbit"),
            "3-14": lambda: fig_force_history(orb, "L1", "Fig 3-14: longitudinal force, Spec. L, circular orbit"),
            "3-15": lambda: fig_force_displacement(
                orb, ["M3", "M4", "M5", "M6", "M7"], "Fig 3-15: Spec. M under earthquake response orbits"
            ),
            "3-16": lambda: fig_force_displacement(
                orb, ["L3", "L4", "L5", "L6", "L7"], "Fig 3-16: Spec. L under earthquake response orbits"
            ),
            "3-17": lambda: fig_force_history(orb, "M5", "Fig 3-17: longitudinal force, Spec. M, KNA-M orbit"),
            "3-18": lambda: fig_force_history(orb, "L5", "Fig 3-18: longitudinal force, Spec. L, KNA-L orbit"),
            "3-19": lambda: fig_3_19(orb),
            "3-20": lambda: fig_3_20(orb),
            "3-23": lambda: fig_3_23(resp),
            "3-24": lambda: fig_3_24(resp, r["history_record"], float(r["history_pgv_mm_s"])),
        },
        CH3_FIGURES,
        "plot_validation_ch3",
    )
