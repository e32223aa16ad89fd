"""The fine selection grid of Table 4-10 run by record chunk (``dcfpb.spectra.fine_selection``, section 4.6).

Its three steps become jobs: the 1D runs of one chunk's records (``simulate_selection_chunk``), the fine optima,
which are class means over every chunk (``pick_selection_optima``), and the 2D and eta_T runs of one chunk's
records at those optima (``complete_selection_chunk``); ``dcfpb.spectra.gather.gather_selection`` joins the chunks.
The records, their chunks and the classes come from the spectra record index (``records.selection_index``), so
the grid is the one run at once (up to the order in which class means add their records).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from ..bearing.mu0_source import mu0_source_from_config, mu0_source_of
from .cell_store import CellStore
from .config import design_options, grid_from_config, spectra_options
from .fine_selection import (
    FineRuns,
    fine_1d,
    fine_2d,
    fine_optima,
    fine_runs,
    optima_dataset,
    optima_picks,
    selection_grid,
)
from .friction_table import mu0_table
from .gather import gather_selection
from .records import members_records, present_classes, selection_index, table_4_10_classes

LOG = logging.getLogger(__name__)


def study_index(cfg: Mapping, index: xr.Dataset) -> xr.Dataset:
    """The fine grid's record index (``selection_index``) of the spectra record index: ``spectra.classes`` that
    Table 4-10 has."""
    return selection_index(index, table_4_10_classes(spectra_options(cfg)["classes"]))


def selection_runs(cfg: Mapping, classes: Sequence[str], threads: int = 1, store: CellStore | None = None) -> FineRuns:
    """The ``FineRuns`` of the study: ``design.table_Tb_s`` rows, ``design.model``, mu0 per fine mu_n from
    ``friction.mu0_source`` (thesis points or T05 calibration, ``spectra.mu0_calibration``); store: the cell
    store the runs read and add to (``dcfpb.spectra.cell_store``)."""
    opt, des = spectra_options(cfg), design_options(cfg)
    full = grid_from_config(cfg, Tb_s=des["table_Tb_s"])
    grid = selection_grid(full, opt["selection_mu_n"], classes, des["table_Tb_s"], des["model"])
    table = mu0_table(grid, opt["mu0_calibration"], mu0_source_from_config(cfg))
    return fine_runs(
        grid, table, opt["selection_mu_n"], classes, opt["mu0_calibration"], threads, int(opt["batch_size"]), store
    )


def simulate_selection_chunk(
    cfg: Mapping,
    catalogues: Sequence[str],
    members: Sequence[tuple[int, str, str]],
    classes: Sequence[str],
    threads: int = 1,
    log: logging.Logger = LOG,
    cubes: Sequence[xr.Dataset] = (),
    store: CellStore | None = None,
) -> xr.Dataset:
    """Step 1 for one record chunk: the 1D runs of ``members`` ((RSN, class, thesis-table class) of the fine
    grid's index) over the fine grid of ``classes`` (``present_classes``); ``cubes``, the chunk's cells of the
    spectra cubes at the Table 4-10 periods, lend the cells they hold; ``store``: the cell store."""
    runs = selection_runs(cfg, classes, threads, store)
    log.info("fine grid: mu_n %s x Tb %s (%s model)", list(runs.grid.mu_n), list(runs.grid.Tb_s), runs.model)
    cr = members_records(list(catalogues), members)
    return fine_1d(cr, runs, log, reuse={mu0_source_of(c): c for c in cubes})


def pick_selection_optima(cfg: Mapping, parts: Sequence[xr.Dataset], index: xr.Dataset) -> xr.Dataset:
    """Step 2: the fine optima (``optima_dataset``) of the 1D runs of every chunk (``parts``) with the class
    variables of the spectra record ``index``."""
    sel = study_index(cfg, index)
    runs = selection_runs(cfg, present_classes(sel))
    return optima_dataset(fine_optima(gather_selection(parts, sel), runs), runs)


def complete_selection_chunk(
    cfg: Mapping,
    catalogues: Sequence[str],
    members: Sequence[tuple[int, str, str]],
    part: xr.Dataset,
    optima: xr.Dataset,
    threads: int = 1,
    store: CellStore | None = None,
) -> xr.Dataset:
    """Step 3 for one record chunk: its 1D ``part`` (``simulate_selection_chunk``) with the 2D and eta_T runs of its
    records at the fine ``optima`` (``pick_selection_optima``, whose attribute ``classes`` made the grid); a class
    with no record in the chunk runs nothing; ``store``: the cell store."""
    runs = selection_runs(cfg, [c for c in str(optima.attrs["classes"]).split(",") if c], threads, store)
    if not np.allclose(runs.grid.mu_n, part["mu_n"].values, rtol=0, atol=1e-9):
        raise ValueError(
            f"fine grid chunk over mu_n {part['mu_n'].values.tolist()}: the fine grid is {list(runs.grid.mu_n)}; "
            "rerun the chunk's 1D runs"
        )
    return fine_2d(part, members_records(list(catalogues), members), optima_picks(optima), runs)
