"""Rules simulate_spectra_chunk / simulate_spectra_chunk_other_mu0: the spectra cells of one isolation period
for the records of one record chunk (``params.members``, from the record index).

The first runs every mu_n x dims x model of the configured ``friction.mu0_source``; the second the models that
Tables 4-9 and 4-10 show, with the other source's mu0, so both tables set the two sources side by side.
"""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.bearing.mu0_source import mu0_source_of
from dcfpb.spectra.cell_store import open_store, store_note
from dcfpb.spectra.friction_table import with_mu0_source
from dcfpb.spectra.periods import simulate_period

with script_logging(snakemake) as log:
    store = open_store()
    cfg = snakemake.params.cfg
    tb_s = float(snakemake.wildcards.tb)
    mu0 = xr.load_dataset(snakemake.input.mu0)
    source = mu0_source_of(mu0)
    if snakemake.params.mu0_source == "other":
        source = "calibrated" if source == "thesis" else "thesis"
        mu0 = with_mu0_source(mu0, source)
    members = [tuple(m) for m in snakemake.params.members]
    ds = simulate_period(
        cfg,
        list(snakemake.input.catalogues),
        mu0,
        tb_s,
        snakemake.threads,
        log,
        snakemake.params.models,
        members,
        store,
    )
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"spectra cells of Tb {tb_s:g} s, record chunk {snakemake.wildcards.chunk} ({len(members)} records), "
        f"mu0 source {source}: {ds.attrs['n_runs']} SDOF runs (eqs 2-22, "
        f"3-11..3-16, 3-18) in {ds.attrs['runtime_s']} s on {ds.attrs['threads']} thread(s){store_note(store)}",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
