"""Figs 4-6 and 4-7: the ground velocity and displacement histories of one record (thesis: RSN 180).

Velocity and displacement by trapezoidal integration of the recorded accelerations from rest, without
a baseline correction (``dcfpb.bearing.intensity``, as for the catalogue's PGV and PGD); both horizontal
components, C1 (the larger PGV, the 1D input of chapter 4) drawn bold; the velocity-pulse period T_p
of the record's metadata in the title.
"""

from __future__ import annotations

import math

import numpy as np

from dcfpb.bearing.intensity import displacement_mm, velocity_mm_s

from .record import load_record


def record_history_figures(rsn: int, catalogue_nc: str):
    """(Fig 4-6 velocity, Fig 4-7 displacement) of record ``rsn`` from the catalogue netCDF."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rec = load_record(rsn, catalogue_nc)
    t = np.arange(rec.acc_c1_g.size) * rec.dt_s
    tp = rec.metadata.get("Tp_s")
    where = f"RSN {rsn}, {rec.metadata.get('event', '')}, {rec.metadata.get('station', '')}".rstrip(", ")
    pulse = f"; velocity pulse T_p {tp:.2f} s" if isinstance(tp, float) and math.isfinite(tp) else ""
    figs = []
    for quantity, unit, series in (
        ("ground velocity", "mm/s", velocity_mm_s),
        ("ground displacement", "mm", displacement_mm),
    ):
        fig, ax = plt.subplots(figsize=(7.0, 3.4))
        for name, acc, style in (("C1", rec.acc_c1_g, "k-"), ("C2", rec.acc_c2_g, "0.6")):
            y = series(acc, rec.dt_s)
            peak = float(np.max(np.abs(y)))
            ax.plot(t, y, style, lw=1.2 if name == "C1" else 0.8, label=f"{name}: peak {peak:.0f} {unit}")
        ax.set(xlabel="time (s)", ylabel=f"{quantity} ({unit})", title=f"{where}{pulse}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        figs.append(fig)
    return figs[0], figs[1]
