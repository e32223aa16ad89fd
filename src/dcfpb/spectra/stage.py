"""Work of spectra-stage rules whose logic is more than reading and writing (workflow/rules/spectra.smk).

``cfg`` is the rule's ``config_subset``; ``dcfpb.spectra.config`` fills the section's defaults.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Iterator, Mapping, Sequence

import numba
import numpy as np
import xarray as xr

from ..audit.provenance.attributes import required_attr
from ..ground_motions import load_record
from ..ground_motions.catalogue import catalogue_rows, open_catalogue
from .components import one_component_runs
from .config import design_options, grid_from_config, spectra_options
from .fine_selection import source_slice, thesis_cells
from .histories import displacement_histories, first_present
from .records import class_records
from .stats import set_classes
from .table_4_10_gap import REFERENCE, diagnose, row_inputs
from .table_4_10_gap_report import table_4_10_gap_markdown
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
    h = opt["histories"]
    # the periods the figures ask for, whether or not the spectra grid has them (spectra.Tb_s is not read)
    periods = {float(h["fig_4_9"]["Tb_s"])} | {float(t) for t in h["fig_4_10"]["Tb_s"]}
    grid = grid_from_config(cfg, Tb_s=sorted(periods))
    where = {}
    for path in catalogues:
        for row in catalogue_rows(open_catalogue(path)):
            where.setdefault(row["rsn"], (path, row))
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
        # a mu_n needs its mu0 from the grid's mu0 table
        cells = [c for c in cells if c[0] in grid.mu_n] or [(grid.mu_n[0], cells[0][1])]
        ds = displacement_histories(load_record(rsn, where[rsn][0]), grid, mu0, cells, h["model"])
        ds.attrs["wanted_rsn"] = ",".join(str(w) for w in wanted)
        yield key, rsn, ds


def check_selection_grid(fine: xr.Dataset, path: str = "selection grid") -> None:
    """ValueError naming ``path`` unless it is a fine selection grid with both record sets and the thesis's mu0."""
    need = {"d_mm", "a_g", "mu0"}
    missing = sorted(need - set(fine.data_vars))
    if missing or "mu0_source" not in fine.dims:
        raise ValueError(
            f"{path}: expected a fine selection grid (variables {sorted(need)}, dimension mu0_source); "
            f"missing {missing or ['mu0_source']}"
        )
    if "thesis" not in [str(s) for s in fine["mu0_source"].values]:
        raise ValueError(f"{path}: mu0_source {list(fine['mu0_source'].values)}: expected 'thesis' among them")
    for coord in ("cls", "thesis_cls"):
        if coord not in fine.coords:
            raise ValueError(f"{path}: no '{coord}' coordinate (record set of each record): expected both record sets")


def write_table_4_10_gap(
    cfg: Mapping, fine: xr.Dataset, catalogues: Sequence[str], threads: int = 1, log: logging.Logger = LOG
) -> tuple[dict, str]:
    """The Table 4-10 gap diagnosis (``table_4_10_gap``): (result with its long table, Markdown report).

    Reads the fine selection grid; the only runs are 1D under C2 at the thesis's own cells (thesis mu0,
    the records of record set thesis_tables), through the batch kernel on ``threads`` threads.
    """
    check_selection_grid(fine)
    opt, des = spectra_options(cfg), design_options(cfg)
    model = des["model"]
    classes = [c for c in opt["classes"] if c in THESIS_TABLE_4_10 and c in [str(x) for x in fine["class_name"].values]]
    cells = thesis_cells(classes, des["table_Tb_s"])
    ref = source_slice(fine, REFERENCE[1])
    grid = grid_from_config(cfg, Tb_s=des["table_Tb_s"])  # the runs are at the thesis's cells, not spectra.Tb_s
    if not np.isclose(float(required_attr(fine, "dt_s", "the time step of its runs (s)")), grid.dt_s):
        raise ValueError(f"selection grid dt {fine.attrs['dt_s']} s differs from model.dt_s {grid.dt_s} s: rerun it")
    cr = class_records(list(catalogues), classes, cfg.get("ground_motions"), opt["records_per_class"])
    where = {rsn: path for members in cr.thesis_members.values() for rsn, path, _ in members}
    members = set_classes(ref, REFERENCE[0])
    mu0 = ref["mu0"].sel(model=model)

    def mu0_of(mu_n):
        hit = np.flatnonzero(np.isclose(mu0["mu_n"].values, mu_n, rtol=0, atol=1e-9))
        if not hit.size:
            raise ValueError(f"selection grid: no mu0 at mu_n {mu_n:g} (the thesis's cells are expected in it)")
        return float(mu0.values[hit[0]])

    numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    c2, n_runs = {}, 0
    for cls in classes:
        rsns = [int(r) for r in ref["record"].values[members == cls]]
        absent = [r for r in rsns if r not in where]
        if absent:
            raise ValueError(f"catalogues {list(catalogues)}: RSN {absent} of the selection grid not found")
        mine = [(mu, tb) for (c, tb), mu in cells.items() if c == cls]
        if not rsns or not mine:
            continue
        recs = [load_record(r, where[r]) for r in rsns]
        d, a = one_component_runs(recs, mine, dataclasses.replace(grid, models=(model,)), mu0_of, model, "C2")
        n_runs += d.size
        for j, (_, tb) in enumerate(mine):
            c2[(cls, float(tb))] = (d[:, j], a[:, j])
    log.info("C2 1D runs at the thesis's cells: %d", n_runs)
    rows = [
        r
        for (cls, tb) in cells
        if (r := row_inputs(fine, cls, tb, opt["selection_mu_n"], opt["mu_n"], model, c2)) is not None
    ]
    res = diagnose(rows)
    res["n_c2_runs"] = n_runs
    ref_rec = ref.isel(record=np.flatnonzero(np.isin(members, classes)))
    n_rec = int(ref_rec.sizes["record"])
    swapped = int((ref_rec["pgv_c2_mm_s"].values > ref_rec["pgv_c1_mm_s"].values).sum())
    note = (
        f"C2 runs: {n_runs} 1D runs under C2 alone at the thesis's cells (thesis mu0, record set "
        f"{REFERENCE[0]}), the same bearings as the C1 runs of the selection grid. The thesis's C1 is the "
        f"component with the larger PGV (section 3.2.2); our C2 has the larger PGV in {swapped} of the {n_rec} "
        "records"
        + (
            ", so the larger-PGV column equals the reference and C2 alone is the other direction, not the thesis's."
            if swapped == 0
            else "."
        )
    )
    return res, table_4_10_gap_markdown(res, note)
