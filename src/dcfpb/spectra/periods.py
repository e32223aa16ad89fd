"""The spectra cells of one isolation period, for every record or one record chunk (sections 4.4-4.6).

Cells of different periods or records share no state: each (period, record chunk) is one job
(``simulate_period``), adding a period runs only its cells, and ``dcfpb.spectra.gather`` gives the cube the
whole grid run at once would give.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Mapping, Sequence

import xarray as xr

from .cell_store import CellStore
from .config import grid_from_config, spectra_options
from .cube import compute_spectra
from .records import class_records, members_records

LOG = logging.getLogger(__name__)


def simulate_period(
    cfg: Mapping,
    catalogues: Sequence[str],
    mu0: xr.Dataset,
    tb_s: float,
    threads: int = 1,
    log: logging.Logger = LOG,
    models: Sequence[str] | None = None,
    members: Sequence[tuple[int, str, str]] | None = None,
    store: CellStore | None = None,
) -> xr.Dataset:
    """The spectra cube of one isolation period ``tb_s`` (s): every record x mu_n x dims x model of the grid.

    The cells of a period share no state with another period's, so the cube over ``spectra.Tb_s`` is these
    cubes gathered (``dcfpb.spectra.gather``); adding a period runs only its own.  mu0: the ``mu0_table`` of the
    grid's mu_n, from either source; models: a subset of ``spectra.models`` (None: all of them).
    members: run only these records ((RSN, class, thesis-table class) of one chunk of the record index,
    ``chunk_members``); its class variables are then the chunk's, and ``gather_chunks`` replaces them.
    store: the cells it holds are read, not run (``dcfpb.spectra.cell_store``).
    """
    opt = spectra_options(cfg)
    grid = grid_from_config(cfg, Tb_s=(float(tb_s),))
    if models is not None:
        grid = dataclasses.replace(grid, models=tuple(m for m in grid.models if m in models) or grid.models[:1])
    if members is None:
        cr = class_records(list(catalogues), opt["classes"], cfg.get("ground_motions"), opt["records_per_class"])
        for cls, why in cr.empty.items():
            log.warning("%s: EMPTY, %s", cls, why)
    else:
        cr = members_records(list(catalogues), members)
    for cls, mine in cr.members.items():
        log.info("%s: %d records (%s)", cls, len(mine), ", ".join(str(r) for r, _, _ in mine))
    return compute_spectra(
        cr,
        grid,
        opt["precise_classes"],
        threads=threads,
        calibration=opt["mu0_calibration"],
        batch_size=int(opt["batch_size"]),
        mu0=mu0.sel(model=list(grid.models)),
        store=store,
    )
