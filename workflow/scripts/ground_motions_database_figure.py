"""Rule plot_database: Fig 4-1 from the ground-motion catalogues."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.ground_motions.database_figure import plot_database

with script_logging(snakemake) as log:
    catalogues = list(snakemake.input.catalogues)
    fig = plot_database(catalogues)
    save_figure(fig, snakemake.output.fig, snakemake.rule, snakemake.params.cfg, catalogues)
    log.info("wrote %s from %d catalogue(s)", snakemake.output.fig, len(catalogues))
