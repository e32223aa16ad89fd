"""Rule write_decomposition_tables: box values, the per-case table and the thesis comparison."""

from dcfpb.audit.pipeline import load_datasets, script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf, write_table
from dcfpb.decomposition.prediction import summary_of
from dcfpb.decomposition.study import values_table
from dcfpb.decomposition.summary import distribution_dataset, distribution_table
from dcfpb.decomposition.thesis import comparison_table, record_set_note

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    st, fits, db = load_datasets(snakemake.input, "set", "fits", "database")
    edges = cfg["decomposition"]["database"]["pgv_bands_mm_s"]
    box = distribution_table(db, pgv_edges=edges)
    dist = stamp_dataset(
        distribution_dataset(box),
        snakemake.rule,
        cfg,
        inputs,
        action="section 3.7 box values (5/25/50/75/95 %) per bearing and group",
        output=snakemake.output.distributions,
    )
    write_netcdf(dist, snakemake.output.distributions)
    write_table(
        box,
        snakemake.output.box,
        snakemake.rule,
        cfg,
        inputs,
        title=f"Section 3.7 box values ({db.sizes['record']} records as recorded; percentiles by linear "
        "interpolation, numpy default; n = records in the group)",
    )
    set_note = record_set_note(st)
    db_note = f"{db.sizes['record']} catalogue pairs (thesis: 386 PEER pairs)"
    gap = comparison_table(summary_of(fits), set_note, box, str(db.attrs["base_bis"]), db_note, database=db)
    write_table(
        gap,
        snakemake.output.gap,
        snakemake.rule,
        cfg,
        inputs,
        title="Sections 3.5-3.7: ours beside the thesis (relative gap = ours/thesis - 1)",
    )
    cases = values_table(st)
    write_table(
        cases,
        snakemake.output.cases,
        snakemake.rule,
        cfg,
        inputs,
        title=f"Section 3.5 cases ({set_note}; unavailable in detail: {st.attrs.get('unavailable_records') or 'none'})",
    )
    log.info("wrote %s", ", ".join(map(str, snakemake.output)))
