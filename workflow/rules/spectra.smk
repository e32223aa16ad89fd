# Stage "spectra": response spectra over mu_n x Tb per ground-motion class, chapter 4 (issue 7).
#
# PLACEHOLDER: this stage registers no rule yet, so the DAG runs today; the items it will
# regenerate show "not yet implemented (issue 7)" in reports/index.md.
#
# Conventions (the helpers live in workflow/rules/common.smk):
#   * config: read only config["spectra"] (plus "model" or other sections you need) and pass
#     every section you read as  params: cfg=config_subset("spectra", "model").  Add your keys
#     to config/config.yaml (thesis values), config/test.yaml (tiny values; CI runs the whole
#     DAG with it) and describe them under properties.spectra in
#     workflow/schemas/config.schema.yaml (types, ranges, defaults; set
#     additionalProperties: false once complete).
#   * code: params: code=code_version("dcfpb.<module>", ...) naming every dcfpb module the
#     script calls (their dcfpb imports are followed automatically), so a library edit reruns
#     exactly the rules that use it.  Jitted kernels live in the package, never in a script.
#   * files: log: "logs/spectra/<rule>.log", benchmark: "benchmarks/spectra/<rule>.tsv",
#     conda: ENV, netCDF under results/spectra/, figures reports/figures/fig_X-Y.png,
#     tables reports/tables/table_X-Y.csv (+ .md twin); rule names snake_case verb_noun.
#   * thesis items: declare them where they are produced,
#         output: fig=thesis_figure("fig_X-Y", rule="<this rule>", note="<how ours differs>")
#     (thesis_table(...) for tables, register_output(...) for a path you build, and
#     register_extra_output(...) for final outputs that are no thesis item); rule "all" and
#     reports/index.md pick them up, nothing else needs editing.
#   * scripts (workflow/scripts/spectra_<what>.py) stay thin and write through provenance:
#         from dcfpb.pipeline import script_logging
#         from dcfpb.provenance import stamp_dataset, write_netcdf, write_table, save_figure
#         with script_logging(snakemake) as log:          # log file + stderr, traceback on failure
#             ds = <package function>(...)                # log.info() progress of long loops
#             ds = stamp_dataset(ds, snakemake.rule, snakemake.params.cfg,
#                                list(snakemake.input), action="<what was done>")
#             write_netcdf(ds, snakemake.output[0])       # atomic
#   * resources: give long rules threads/resources (runtime in min, mem_mb) so the SLURM
#     profile (workflow/profiles/slurm) can schedule them; batch many runs per job.
#
# Example (delete the leading "# " to use):
#
# rule simulate_spectra:
#     input:
#         catalogue="results/ingest/catalogue.nc",
#     output:
#         "results/spectra/spectra.nc",
#     params:
#         cfg=config_subset("spectra", "model"),
#         code=code_version("dcfpb.simulate"),
#     log:
#         "logs/spectra/simulate_spectra.log",
#     benchmark:
#         "benchmarks/spectra/simulate_spectra.tsv"
#     threads: 2
#     resources:
#         runtime=30,
#         mem_mb=2000,
#     conda:
#         ENV
#     script:
#         "../scripts/spectra_simulate.py"
#
#
# rule plot_fig_4_11:
#     input:
#         "results/spectra/spectra.nc",
#     output:
#         fig=thesis_figure("fig_4-11", rule="plot_fig_4_11"),
#     params:
#         cfg=config_subset("spectra"),
#         code=code_version("dcfpb.simulate"),
#     log:
#         "logs/spectra/plot_fig_4_11.log",
#     benchmark:
#         "benchmarks/spectra/plot_fig_4_11.tsv"
#     conda:
#         ENV
#     script:
#         "../scripts/spectra_plot.py"
