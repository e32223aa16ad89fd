# dcfpb: reproducible study pipeline for double concave friction pendulum bearings.
#
#   snakemake --cores 2                                   # the thesis study (config/config.yaml)
#   snakemake --cores 2 --configfile config/test.yaml     # the tiny CI configuration
#   snakemake --report reports/report.html                # HTML report of the figures/tables
#   snakemake --profile workflow/profiles/slurm           # scale out on SLURM
#
# This file only includes the stage files and names the default target.  Shared helpers and conventions: workflow/rules/common.smk.
# Stage files register their thesis outputs; report.smk (last) builds reports/index.md and `all`.


include: "workflow/rules/common.smk"
include: "workflow/rules/ground_motions.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/decomposition.smk"
include: "workflow/rules/spectra.smk"
include: "workflow/rules/design.smk"
include: "workflow/rules/code_check.smk"
include: "workflow/rules/diagnosis.smk"
include: "workflow/rules/dependency.smk"
include: "workflow/rules/opensees.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        FINAL_OUTPUTS,
