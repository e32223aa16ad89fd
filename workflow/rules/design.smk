# Stage "design": preliminary design and the Table 4-10 optimum selection, chapter 4.7 (issue 7).
#
# PLACEHOLDER: this stage registers no rule yet, so the DAG runs today; the items it will
# regenerate show "not yet implemented (issue 7)" in reports/index.md.
#
# Conventions (the helpers live in workflow/rules/common.smk):
#   * config: read only config["design"] (plus "model" or other sections you need) and pass
#     every section you read as  params: cfg=config_subset("design", "model").  Add your keys
#     to config/config.yaml (thesis values), config/test.yaml (tiny values; CI runs the whole
#     DAG with it) and describe them under properties.design in
#     workflow/schemas/config.schema.yaml (types, ranges, defaults; set
#     additionalProperties: false once complete).
#   * code: params: code=code_version("dcfpb.<module>", ...) naming every dcfpb module the
#     script calls (their dcfpb imports are followed automatically), so a library edit reruns
#     exactly the rules that use it.  Jitted kernels live in the package, never in a script.
#   * files: log: "logs/design/<rule>.log", benchmark: "benchmarks/design/<rule>.tsv",
#     conda: ENV, netCDF under results/design/, figures reports/figures/fig_X-Y.png,
#     tables reports/tables/table_X-Y.csv (+ .md twin); rule names snake_case verb_noun.
#   * thesis items: declare them where they are produced,
#         output: fig=thesis_figure("fig_X-Y", rule="<this rule>", note="<how ours differs>")
#     (thesis_table(...) for tables, register_output(...) for a path you build, and
#     register_extra_output(...) for final outputs that are no thesis item); rule "all" and
#     reports/index.md pick them up, nothing else needs editing.
#   * scripts (workflow/scripts/design_<what>.py) stay thin and write through provenance:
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
# rule simulate_design:
#     input:
#         catalogue="results/spectra/spectra.nc",
#     output:
#         "results/design/design.nc",
#     params:
#         cfg=config_subset("design", "model"),
#         code=code_version("dcfpb.simulate"),
#     log:
#         "logs/design/simulate_design.log",
#     benchmark:
#         "benchmarks/design/simulate_design.tsv"
#     threads: 2
#     resources:
#         runtime=30,
#         mem_mb=2000,
#     conda:
#         ENV
#     script:
#         "../scripts/design_simulate.py"
#
#
# rule plot_fig_4_27:
#     input:
#         "results/design/design.nc",
#     output:
#         fig=thesis_figure("fig_4-27", rule="plot_fig_4_27"),
#     params:
#         cfg=config_subset("design"),
#         code=code_version("dcfpb.simulate"),
#     log:
#         "logs/design/plot_fig_4_27.log",
#     benchmark:
#         "benchmarks/design/plot_fig_4_27.tsv"
#     conda:
#         ENV
#     script:
#         "../scripts/design_plot.py"
