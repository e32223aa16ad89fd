# Stage "chapter2": chapter 2.5 and appendices A-B (issue 10).
#
# PLACEHOLDER: this stage registers no rule yet, so the DAG runs today; the items it will
# regenerate show "not yet implemented (issue 10)" in reports/index.md.
#
# Conventions (the helpers live in workflow/rules/common.smk):
#   * config: read only config["chapter2"] (plus "model" or other sections you need) and pass
#     every section you read as  params: cfg=config_subset("chapter2", "model").  Add your keys
#     to config/config.yaml (thesis values), config/test.yaml (tiny values; CI runs the whole
#     DAG with it) and describe them under properties.chapter2 in
#     workflow/schemas/config.schema.yaml (types, ranges, defaults; set
#     additionalProperties: false once complete).
#   * code: params: code=code_version("dcfpb.<module>", ...) naming every dcfpb module the
#     script calls (their dcfpb imports are followed automatically), so a library edit reruns
#     exactly the rules that use it.  Jitted kernels live in the package, never in a script.
#   * files: log: "logs/chapter2/<rule>.log", benchmark: "benchmarks/chapter2/<rule>.tsv",
#     conda: ENV, netCDF under results/chapter2/, figures reports/figures/fig_X-Y.png,
#     tables reports/tables/table_X-Y.csv (+ .md twin); rule names snake_case verb_noun.
#   * thesis items: declare them where they are produced,
#         output: fig=thesis_figure("fig_X-Y", rule="<this rule>", note="<how ours differs>")
#     (thesis_table(...) for tables, register_output(...) for a path you build, and
#     register_extra_output(...) for final outputs that are no thesis item); rule "all" and
#     reports/index.md pick them up, nothing else needs editing.
#   * scripts (workflow/scripts/chapter2_<what>.py) stay thin and write through provenance:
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
# rule simulate_chapter2:
#     input:
#         catalogue="results/ingest/catalogue.nc",
#     output:
#         "results/chapter2/chapter2.nc",
#     params:
#         cfg=config_subset("chapter2", "model"),
#         code=code_version("dcfpb.simulate"),
#     log:
#         "logs/chapter2/simulate_chapter2.log",
#     benchmark:
#         "benchmarks/chapter2/simulate_chapter2.tsv"
#     threads: 2
#     resources:
#         runtime=30,
#         mem_mb=2000,
#     conda:
#         ENV
#     script:
#         "../scripts/chapter2_simulate.py"
#
#
# rule plot_fig_2_36:
#     input:
#         "results/chapter2/chapter2.nc",
#     output:
#         fig=thesis_figure("fig_2-36", rule="plot_fig_2_36"),
#     params:
#         cfg=config_subset("chapter2"),
#         code=code_version("dcfpb.simulate"),
#     log:
#         "logs/chapter2/plot_fig_2_36.log",
#     benchmark:
#         "benchmarks/chapter2/plot_fig_2_36.tsv"
#     conda:
#         ENV
#     script:
#         "../scripts/chapter2_plot.py"
