"""Rule simulate_appendix_b: unscaled records, 1D (C1) vs 2D (C1 + C2), phi 100 / 400, mu_n 0.045, Tb 6 s.

mu0 per slider from friction.mu0_source; the Table B-1 model is also run with the other source."""
from dcfpb.appendices import run_appendix_b
from dcfpb.calibration import mu0_source_from_config
from dcfpb.dependency_study import attach_availability, bearing_from_config, resolve_records
from dcfpb.pipeline import script_logging
from dcfpb.provenance import stamp_dataset, write_netcdf

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    study = cfg["chapter2"]["appendix_b"]
    records = resolve_records(study["records"], snakemake.input.table, list(snakemake.input.catalogues))
    for r in records:
        log.info("record %s: %s (%s)", r.label, r.status, r.detail)
    ds = run_appendix_b(records, bearing_from_config(cfg["model"]), study["phi_mm"], float(study["mu_n"]),
                        float(study["Tb_s"]), study["models"], float(cfg["model"]["dt_s"]),
                        study.get("grid_spacing_mm"), study.get("grid_extent_mm"), study["contact_shape"],
                        float(study["history_step_s"]), progress=log.info, mu0_source=mu0_source_from_config(cfg),
                        compare_model=study["table_model"] if study["table_model"] in study["models"] else None)
    log.info("mu0 (%s): %s", ds.attrs["mu0_source"],
             {f"phi{p:g}": [round(float(v), 5) for v in ds["mu0"].sel(phi=p).values] for p in ds["phi"].values})
    off = int(ds["steps_off_grid"].sum())
    if off:
        log.warning("%d steps with the slider off the precise monitor grid: widen grid_extent_mm", off)
    ds = attach_availability(ds, records)
    ds = stamp_dataset(ds, snakemake.rule, cfg, list(snakemake.input),
                       action="appendix B: 1D vs 2D contact temperature", output=snakemake.output[0])
    write_netcdf(ds, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
