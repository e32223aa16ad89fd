# Workflow profile that Snakemake (>= 8) reads on every run of this workflow, whatever --profile
# is given (it looks for profiles/default beside the Snakefile): a job that was killed (SIGKILL,
# a lost node) is rerun instead of stopping the next run with IncompleteFilesException.  A kill
# also leaves the directory lock behind: `snakemake --unlock`, then `snakemake --cores 2`.
rerun-incomplete: true
