"""Rule select_optimum_designs: Table 4-10 (long form) by the utopia-distance rule, thesis values beside ours."""

from pathlib import Path

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_table, write_text
from dcfpb.design.stage import select_optimum_designs
from dcfpb.spectra.tables import table_4_10_markdown

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    df, title = select_optimum_designs(
        cfg,
        xr.load_dataset(snakemake.input.cube),
        xr.load_dataset(snakemake.input.other),
        xr.load_dataset(snakemake.input.fine),
    )
    inputs = list(snakemake.input)
    write_table(df, snakemake.output.table, snakemake.rule, cfg, inputs, title=title, markdown=False)
    md = Path(snakemake.output.table).with_suffix(".md")
    md_text = table_4_10_markdown(df, title, df.attrs["rule"], df.attrs.get("leave_one_out"))
    write_text(md_text, md, snakemake.rule, cfg, inputs)
    for _, r in df[df["configured"]].iterrows():
        log.info(
            "%s Tb %g (%s, %s; %d records): mu_n grid %s fine %s (thesis %s)",
            r["class"],
            r["Tb_s"],
            r["record_set"],
            r["mu0_source"],
            r["n_records"],
            r["mu_n"],
            r["mu_n_fine"],
            r["mu_n_thesis"],
        )
