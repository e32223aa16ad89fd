"""Work of spectra-stage rules whose logic is more than reading and writing (workflow/rules/spectra.smk).

``cfg`` is the rule's ``config_subset``; ``dcfpb.spectra.config`` fills the section's defaults.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Mapping, Sequence

import xarray as xr

from ..ground_motions import load_record
from ..ground_motions.catalogue import catalogue_rows, open_catalogue
from .config import grid_from_config, spectra_options
from .histories import displacement_histories, first_present

LOG = logging.getLogger(__name__)

HISTORY_FIGURES = (("fig_4_9", "mu_n"), ("fig_4_10", "Tb_s"))
"""(key of spectra.histories, the parameter that varies between the curves)."""


def simulate_histories(
    cfg: Mapping, mu0: xr.Dataset, catalogues: Sequence[str], log: logging.Logger = LOG
) -> Iterator[tuple[str, int, xr.Dataset]]:
    """d(t) of NF65 pulse records for Figs 4-8/4-9 (mu_n varies) and 4-10 (Tb varies): (key, RSN, Dataset) each.

    The configured RSN of each figure is used when a catalogue holds it, else the first NF65 pulse
    record present (thesis Figs 4-9/4-10 use NF65 pulse records).
    """
    opt = spectra_options(cfg)
    grid = grid_from_config(cfg)
    where = {}
    for path in catalogues:
        for row in catalogue_rows(open_catalogue(path)):
            where.setdefault(row["rsn"], (path, row))
    h = opt["histories"]
    for key, vary in HISTORY_FIGURES:
        spec = h[key]
        wanted = spec["rsn"]
        rsn = first_present(wanted, where)
        if rsn is None:
            pulses = sorted(r for r, (_, row) in where.items() if row["class"] == "NF65" and row["pulse"] == 1)
            if not pulses:
                raise ValueError(f"spectra.histories.{key}: none of RSN {wanted} and no NF65 pulse record present")
            rsn = pulses[0]
        log.info("%s: RSN %s (wanted %s)", key, rsn, wanted)
        if vary == "mu_n":
            cells = [(float(m), float(spec["Tb_s"])) for m in spec["mu_n"]]
        else:
            cells = [(float(spec["mu_n"]), float(t)) for t in spec["Tb_s"]]
        cells = [c for c in cells if c[0] in grid.mu_n and c[1] in grid.Tb_s] or [
            (grid.mu_n[0], grid.Tb_s[len(grid.Tb_s) // 2])
        ]
        ds = displacement_histories(load_record(rsn, where[rsn][0]), grid, mu0, cells, h["model"])
        ds.attrs["wanted_rsn"] = ",".join(str(w) for w in wanted)
        yield key, rsn, ds
