"""Figures of chapter 4 from the class-mean spectra (Figs 4-4/4-5, 4-11..4-25, 4-27..4-29).

Every function returns a matplotlib Figure; the caller saves it
(``dcfpb.audit.provenance.save_figure``).  Lines are class means; dashed lines are
the displacement limits of section 4.3; circles are our optima (``selection``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from .tables import THESIS_TABLE_4_10

COLORS = ("tab:blue", "tab:red", "tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:gray")


def _subplots(*args, **kwargs):
    """``matplotlib.pyplot.subplots`` on the Agg backend, imported here: the runs never load matplotlib."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(*args, **kwargs)


def pick_values(available, wanted, n_default: int = 3) -> list[float]:
    """The wanted values present in ``available``; if none, ``n_default`` spread over ``available``."""
    avail = [float(v) for v in available]
    hit = [float(w) for w in wanted if any(abs(float(w) - a) < 1e-9 for a in avail)]
    if hit:
        return hit
    idx = np.unique(np.linspace(0, len(avail) - 1, min(n_default, len(avail))).round().astype(int))
    return [avail[i] for i in idx]


def _title(fig, text, n):
    fig.suptitle(f"{text} ({n} records, class means)", fontsize=10)


def _optimum_points(optima: pd.DataFrame | None, cls: str):
    if optima is None or optima.empty:
        return []
    mine = optima[(optima["class"] == cls) & np.isfinite(optima["mu_n"])]
    return list(mine.itertuples(index=False))


def plot_spectra_1d(cs: xr.Dataset, cls: str, tb_lines, mu_lines, optima: pd.DataFrame | None = None):
    """Fig 4-11..4-15: d_1D and a_1D on mu_n (one line per Tb) and on Tb (one line per mu_n), with the limits."""
    c = cs.sel(class_name=cls)
    tb_lines = pick_values(cs["Tb_s"].values, tb_lines)
    mu_lines = pick_values(cs["mu_n"].values, mu_lines)
    fig, ax = _subplots(2, 2, figsize=(10, 7.5))
    mu = cs["mu_n"].values
    for k, tb in enumerate(tb_lines):
        col = COLORS[k % len(COLORS)]
        ax[0, 0].plot(mu, c["d_1d_mm"].sel(Tb_s=tb), "-o", ms=3, color=col, label=f"Tb = {tb:g} s")
        ax[0, 0].plot(mu, c["limit_lower_mm"].sel(Tb_s=tb), "--", color=col, lw=1)
        ax[0, 0].axhline(float(c["limit_upper_mm"].sel(Tb_s=tb)), color=col, ls=":", lw=1)
        ax[1, 0].plot(mu, c["a_1d_g"].sel(Tb_s=tb), "-o", ms=3, color=col, label=f"Tb = {tb:g} s")
    tb = cs["Tb_s"].values
    for k, m in enumerate(mu_lines):
        col = COLORS[k % len(COLORS)]
        ax[0, 1].plot(tb, c["d_1d_mm"].sel(mu_n=m), "-o", ms=3, color=col, label=f"mu_n = {m:g}")
        ax[0, 1].plot(tb, c["limit_lower_mm"].sel(mu_n=m), "--", color=col, lw=1)
        ax[1, 1].plot(tb, c["a_1d_g"].sel(mu_n=m), "-o", ms=3, color=col, label=f"mu_n = {m:g}")
    ratio = float(cs.attrs["vertical_ratio"])
    ax[0, 1].plot(tb, c["limit_upper_mm"], "k--", lw=1, label=f"{ratio:g} x 2Rs")
    for p in _optimum_points(optima, cls):
        ax[0, 0].plot(p.mu_n, p.d_1d_mm, "o", mfc="none", mec="k", ms=11, mew=1.5)
        ax[1, 0].plot(p.mu_n, p.a_1d_g, "o", mfc="none", mec="k", ms=11, mew=1.5)
        ax[0, 1].plot(p.Tb_s, p.d_1d_mm, "o", mfc="none", mec="k", ms=11, mew=1.5)
        ax[1, 1].plot(p.Tb_s, p.a_1d_g, "o", mfc="none", mec="k", ms=11, mew=1.5)
    labels = [
        ("(a) maximum displacement on mu_n", "mu_n", "d_1D (mm)"),
        ("(b) maximum displacement on Tb", "Tb (s)", "d_1D (mm)"),
        ("(c) superstructure acceleration on mu_n", "mu_n", "a_1D (g)"),
        ("(d) superstructure acceleration on Tb", "Tb (s)", "a_1D (g)"),
    ]
    for a, (t, xl, yl) in zip(ax.ravel(), labels, strict=False):
        a.set_title(t, fontsize=9)
        a.set_xlabel(xl)
        a.set_ylabel(yl)
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    top = np.nanmax(c["d_1d_mm"].values) if np.isfinite(c["d_1d_mm"].values).any() else 1.0
    for a in ax[0]:
        a.set_ylim(0, 1.3 * top)
    _title(
        fig,
        f"Response spectra under unidirectional GMs in {cls}\ndashed: mu_n 2Rs, dotted / black dashed: "
        f"{ratio:g} 2Rs (section 4.3); circles: our optima",
        int(c["n_records"]),
    )
    fig.tight_layout()
    return fig


def plot_ratio_spectra(cs: xr.Dataset, cls: str, kind: str, tb_lines, mu_lines, optima: pd.DataFrame | None = None):
    """Figs 4-16..4-20 (kind '2d': d_2D/d_1D, a_2D/a_1D) and 4-21..4-25 (kind 'txy': d_Txy/d_1D, a_Txy/a_1D)."""
    dvar, avar, dl, al = {
        "2d": ("d2d_d1d", "a2d_a1d", "d_2D / d_1D", "a_2D / a_1D"),
        "txy": ("dtxy_d1d", "atxy_a1d", "d_Txy / d_1D", "a_Txy / a_1D"),
    }[kind]
    c = cs.sel(class_name=cls)
    tb_lines = pick_values(cs["Tb_s"].values, tb_lines)
    mu_lines = pick_values(cs["mu_n"].values, mu_lines)
    fig, ax = _subplots(2, 2, figsize=(10, 7.5))
    for k, tb in enumerate(tb_lines):
        col = COLORS[k % len(COLORS)]
        ax[0, 0].plot(cs["mu_n"], c[dvar].sel(Tb_s=tb), "-o", ms=3, color=col, label=f"Tb = {tb:g} s")
        ax[1, 0].plot(cs["mu_n"], c[avar].sel(Tb_s=tb), "-o", ms=3, color=col, label=f"Tb = {tb:g} s")
    for k, m in enumerate(mu_lines):
        col = COLORS[k % len(COLORS)]
        ax[0, 1].plot(cs["Tb_s"], c[dvar].sel(mu_n=m), "-o", ms=3, color=col, label=f"mu_n = {m:g}")
        ax[1, 1].plot(cs["Tb_s"], c[avar].sel(mu_n=m), "-o", ms=3, color=col, label=f"mu_n = {m:g}")
    for p in _optimum_points(optima, cls):
        ax[0, 0].plot(p.mu_n, getattr(p, dvar), "o", mfc="none", mec="k", ms=11, mew=1.5)
        ax[1, 0].plot(p.mu_n, getattr(p, avar), "o", mfc="none", mec="k", ms=11, mew=1.5)
    labels = [
        (f"(a) {dl} on mu_n", "mu_n", dl),
        (f"(b) {dl} on Tb", "Tb (s)", dl),
        (f"(c) {al} on mu_n", "mu_n", al),
        (f"(d) {al} on Tb", "Tb (s)", al),
    ]
    for a, (t, xl, yl) in zip(ax.ravel(), labels, strict=False):
        a.axhline(1.0, color="k", lw=0.6)
        a.set_title(t, fontsize=9)
        a.set_xlabel(xl)
        a.set_ylabel(yl)
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    what = "Response increase 2D / 1D" if kind == "2d" else "Contribution of the 2D temperature (eta_T)"
    _title(fig, f"{what} in {cls}\nmean of per-record ratios; circles: our optima", int(c["n_records"]))
    fig.tight_layout()
    return fig


def plot_model_comparison(
    cs_simplified: xr.Dataset, cs_precise: xr.Dataset, cls: str, quantity: str, tb_lines, mu_lines
):
    """Figs 4-4 (quantity 'a') / 4-5 ('d'): simplified (solid) vs precise (dashed) under one class."""
    v1, v2, vr, unit = {"a": ("a_1d_g", "a_2d_g", "a2d_a1d", "g"), "d": ("d_1d_mm", "d_2d_mm", "d2d_d1d", "mm")}[
        quantity
    ]
    name = {"a": "Acc(sup)", "d": "displacement"}[quantity]
    s, p = cs_simplified.sel(class_name=cls), cs_precise.sel(class_name=cls)
    tb_lines = pick_values(cs_simplified["Tb_s"].values, tb_lines)
    mu_lines = pick_values(cs_simplified["mu_n"].values, mu_lines)
    fig, ax = _subplots(3, 2, figsize=(10, 10))
    rows = [(v1, f"1D {name} ({unit})"), (v2, f"2D {name} ({unit})"), (vr, f"{name} increase ratio 2D/1D")]
    for r, (var, yl) in enumerate(rows):
        for k, tb in enumerate(tb_lines):
            col = COLORS[k % len(COLORS)]
            ax[r, 0].plot(
                cs_simplified["mu_n"], s[var].sel(Tb_s=tb), "-o", ms=3, color=col, label=f"simplified Tb = {tb:g} s"
            )
            ax[r, 0].plot(
                cs_precise["mu_n"],
                p[var].sel(Tb_s=tb),
                "--s",
                ms=3,
                color=col,
                mfc="none",
                label=f"precise Tb = {tb:g} s",
            )
        for k, m in enumerate(mu_lines):
            col = COLORS[k % len(COLORS)]
            ax[r, 1].plot(
                cs_simplified["Tb_s"], s[var].sel(mu_n=m), "-o", ms=3, color=col, label=f"simplified mu_n = {m:g}"
            )
            ax[r, 1].plot(
                cs_precise["Tb_s"],
                p[var].sel(mu_n=m),
                "--s",
                ms=3,
                color=col,
                mfc="none",
                label=f"precise mu_n = {m:g}",
            )
        for c_, xl in ((0, "mu_n"), (1, "Tb (s)")):
            a = ax[r, c_]
            a.set_xlabel(xl)
            a.set_ylabel(yl)
            a.grid(alpha=0.3)
            a.legend(fontsize=6, ncol=2)
            a.set_title(f"({'abcdef'[2 * r + c_]})", fontsize=9)
    _title(fig, f"Simplified vs precise model under {cls}", int(s["n_records"]))
    fig.tight_layout()
    return fig


def _thesis_optima(classes):
    rows = []
    for cls in classes:
        for tb, v in THESIS_TABLE_4_10.get(cls, {}).items():
            if v is not None:
                rows.append(
                    {"class": cls, "Tb_s": float(tb), "mu_n": v[0], "d_1d_mm": v[1], "a_1d_g": v[2], "d2d_d1d": v[3]}
                )
    return pd.DataFrame(rows, columns=["class", "Tb_s", "mu_n", "d_1d_mm", "a_1d_g", "d2d_d1d"])


def plot_optima(table: pd.DataFrame, classes, title: str):
    """Figs 4-27 / 4-29: optimum mu_n vs Tb and (d, a) at the optima per class; ours filled, thesis hollow."""
    th = _thesis_optima(classes)
    fig, ax = _subplots(1, 3, figsize=(13, 4.2))
    for k, cls in enumerate(classes):
        col = COLORS[k % len(COLORS)]
        o = table[table["class"] == cls]
        t = th[th["class"] == cls]
        ax[0].plot(o["Tb_s"], o["mu_n"], "-o", color=col, label=f"{cls} ours")
        ax[0].plot(t["Tb_s"], t["mu_n"], "--o", color=col, mfc="none", label=f"{cls} thesis")
        ax[1].plot(o["Tb_s"], o["d_1d_mm"], "-o", color=col, label=f"{cls} ours d_1D")
        ax[1].plot(o["Tb_s"], o["d_1d_mm"] * o["d2d_d1d"], ":^", color=col, label=f"{cls} ours d_2D")
        ax[1].plot(t["Tb_s"], t["d_1d_mm"], "--o", color=col, mfc="none", label=f"{cls} thesis d_1D")
        ax[2].plot(o["Tb_s"], o["a_1d_g"], "-o", color=col, label=f"{cls} ours")
        ax[2].plot(t["Tb_s"], t["a_1d_g"], "--o", color=col, mfc="none", label=f"{cls} thesis")
    for a, (tt, yl) in zip(
        ax,
        [
            ("(a) optimum mu_n", "mu_n"),
            ("(b) displacement at the optimum", "d (mm)"),
            ("(c) superstructure acceleration at the optimum", "a_1D (g)"),
        ],
        strict=False,
    ):
        a.set_title(tt, fontsize=9)
        a.set_xlabel("Tb (s)")
        a.set_ylabel(yl)
        a.grid(alpha=0.3)
        a.legend(fontsize=6)
    fig.suptitle(title + " (ours: utopia-distance rule on our records; thesis: Table 4-10)", fontsize=10)
    fig.tight_layout()
    return fig


def plot_magnitude_effect(table: pd.DataFrame, classes=("NF65", "NF70", "NF75"), magnitudes=(6.75, 7.25, 7.75)):
    """Fig 4-28: d_2D/d_1D at the optima vs the NF magnitude band, one line per Tb; ours solid, thesis dashed."""
    th = _thesis_optima(classes)
    fig, ax = _subplots(figsize=(6, 4.2))
    mag = dict(zip(classes, magnitudes, strict=False))
    for k, tb in enumerate(sorted(set(table["Tb_s"]))):
        col = COLORS[k % len(COLORS)]
        o = table[(table["Tb_s"] == tb) & table["class"].isin(classes)]
        t = th[th["Tb_s"] == tb]
        ax.plot([mag[c] for c in o["class"]], o["d2d_d1d"], "-o", color=col, label=f"Tb = {tb:g} s ours")
        ax.plot([mag[c] for c in t["class"]], t["d2d_d1d"], "--o", color=col, mfc="none", label=f"Tb = {tb:g} s thesis")
    labels = [f"{c}\n(M {m - 0.25:g}-{m + 0.25:g})" for c, m in zip(classes, magnitudes, strict=False)]
    ax.set_xticks(list(magnitudes), labels)
    ax.set_ylabel("d_2D / d_1D at the optimum")
    ax.axhline(1.0, color="k", lw=0.6)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("Effect of earthquake magnitude on d_2D/d_1D (near-fault classes)", fontsize=10)
    fig.tight_layout()
    return fig
