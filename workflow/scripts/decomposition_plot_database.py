"""Rule plot_decomposition_database: Figs 3-34, 3-35, 3-37..3-42 from the database runs."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.decomposition import figures as F
from dcfpb.decomposition.stage import bearing_from_config, variant_groups, variants_from_config

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input[0]) as ds:
        db = ds.load()
    base = str(db.attrs["base_bis"])
    edges = cfg["decomposition"]["database"]["pgv_bands_mm_s"]
    groups = variant_groups(variants_from_config(cfg), bearing_from_config(cfg["model"]))
    figures = {
        "fig_3_34": F.fig_3_34(db.sel(bis=base)),
        "fig_3_35": F.fig_cdf_by_class(db, base, "etaT", edges),
        "fig_3_37": F.fig_box_by_class(db, base, "etaT", edges),
        "fig_3_38": F.fig_cdf_by_class(db, base, "eta0C", edges, boxes=True),
        "fig_3_39": F.fig_3_39(db, base, edges),
        "fig_3_40": F.fig_bis_variants(db, groups["mu0"], "friction coefficient mu0", edges),
        "fig_3_41": F.fig_bis_variants(db, groups["Rs_mm"], "isolation period Tr (plate radius Rs)", edges),
        "fig_3_42": F.fig_bis_variants(db, groups["phi_mm"], "slider diameter phi", edges),
    }
    for key, fig in figures.items():
        save_figure(fig, snakemake.output[key], snakemake.rule, cfg, inputs)
        log.info("wrote %s", snakemake.output[key])
