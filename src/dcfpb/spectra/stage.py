"""Work of spectra-stage rules whose logic is more than reading and writing (workflow/rules/spectra.smk).

``cfg`` is the rule's ``config_subset``; ``dcfpb.spectra.config`` fills the section's defaults.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Mapping, Sequence

import xarray as xr

from ..calibration import mu0_source_from_config
from ..ground_motions import load_record
from ..ground_motions.catalogue import catalogue_rows, open_catalogue
from .config import design_options, grid_from_config, spectra_options
from .fine_selection import selection_cube, selection_grid
from .friction_table import mu0_table
from .histories import displacement_histories, first_present
from .records import class_records
from .tables import THESIS_TABLE_4_10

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


def simulate_selection_grid(
    cfg: Mapping,
    catalogues: Sequence[str],
    threads: int = 1,
    log: logging.Logger = LOG,
    cubes: Sequence[xr.Dataset] = (),
) -> xr.Dataset:
    """Fine mu_n grid (``spectra.selection_mu_n`` + the thesis's optimum mu_n) of Table 4-10, both mu0 sources.

    Only the Table 4-10 classes (``spectra.classes`` that Table 4-10 has) and Tb rows (``design.table_Tb_s``)
    are run, with the ``design.model``; mu0 per fine mu_n from ``dcfpb.calibration.mu0_for_mu_n`` (thesis
    points and T05 calibration), as for the cube.  ``cubes`` (the Table 4-7 cube and the other-mu0 cube)
    lend the cells they already hold (same bearing, same records).  See ``dcfpb.spectra.fine_selection``.
    """
    opt, des = spectra_options(cfg), design_options(cfg)
    full = grid_from_config(cfg)
    classes = [c for c in opt["classes"] if c in THESIS_TABLE_4_10]
    cr = class_records(list(catalogues), classes, cfg.get("ingest"), opt["records_per_class"])
    for cls in classes:
        log.info(
            "%s: classified %s; thesis table %s",
            cls,
            [r for r, _, _ in cr.members.get(cls, [])],
            [r for r, _, _ in cr.thesis_members.get(cls, [])],
        )
    present = sorted(set(cr.members) | set(cr.thesis_members))
    grid = selection_grid(full, opt["selection_mu_n"], present, des["table_Tb_s"], des["model"])
    log.info("fine grid: mu_n %s x Tb %s (%s model)", list(grid.mu_n), list(grid.Tb_s), des["model"])
    table = mu0_table(grid, opt["mu0_calibration"], mu0_source_from_config(cfg))
    return selection_cube(
        cr,
        full,
        table,
        opt["selection_mu_n"],
        des["table_Tb_s"],
        des["model"],
        opt["mu0_calibration"],
        threads,
        int(opt["batch_size"]),
        log,
        reuse={c.attrs.get("mu0_source", "calibrated"): c for c in cubes},
    )
