# Shared set-up of the dcfpb workflow, one job per file under workflow/rules/common/: config loading +
# validation (config.smk), the thesis-output registry (registry.smk), rule params (params.smk), records
# (records.smk) and record chunks (chunks.smk) as DAG items.  These files define no rules.
#
# Conventions for a stage file workflow/rules/<stage>.smk (see also the comment block at the top
# of each placeholder stage file):
#   * names of rules: snake_case verb_noun, e.g. simulate_spectra, plot_fig_4_11, write_gap_table;
#   * outputs: results/<stage>/*.nc (netCDF, written with dcfpb.audit.provenance.stamp_dataset +
#     write_netcdf), figures reports/figures/fig_X-Y.png, tables reports/tables/table_X-Y.csv
#     (+ .md twin, via dcfpb.audit.provenance.write_table);
#   * every rule has
#       log:       "logs/<stage>/<rule>.log"
#       benchmark: "benchmarks/<stage>/<rule>.tsv"
#       params:    cfg=config_subset("<stage>", "model", ...)   # every section the script reads
#                  code=code_version("dcfpb.<module>", ...)     # every dcfpb module it calls
#       conda:     ENV
#     and its script (workflow/scripts/<stage>_<what>.py) wraps its body in
#     `with dcfpb.audit.pipeline.script_logging(snakemake) as log:` and logs progress;
#   * a thesis figure/table is declared where it is produced, e.g.
#       output: fig=thesis_figure("fig_4-11", rule="plot_spectra_1d")
#     (or register_output(...) for a path you build yourself); rule `all` and
#     reports/index.md pick it up from the registry, nothing else needs editing.
#     Pass the producing rule's name positionally or keep `rule=` on the line of the call:


include: "common/config.smk"
include: "common/registry.smk"
include: "common/params.smk"
include: "common/records.smk"
include: "common/chunks.smk"
