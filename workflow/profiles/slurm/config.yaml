# Snakemake profile for SLURM (snakemake-executor-plugin-slurm >= 1.0, Snakemake >= 8):
#   pip install snakemake-executor-plugin-slurm
#   snakemake --profile workflow/profiles/slurm [--configfile config/test.yaml]
# Run it from the repository root on a login node; the working directory must be on a file system
# shared with the compute nodes (the default "shared-fs" storage), with the dcfpb package installed
# in the Python environment the jobs see (or add --use-conda).
executor: slurm
jobs: 50                      # jobs queued at once
latency-wait: 60              # s to wait for outputs to appear on a shared file system
retries: 1
rerun-incomplete: true
printshellcmds: true

# Clusters without SLURM accounting (slurmdbd), e.g. the one-node cluster of
# scripts/slurm-local.sh: sacct is unavailable, so poll squeue and submit without an account.
# On a cluster with accounting, delete these two lines and set slurm_account below if needed.
slurm-status-command: squeue
slurm-no-account: true
slurm-init-seconds-before-status-checks: 5
slurm-keep-successful-logs: true

# Every rule declares runtime (min) / mem_mb (and threads) itself where it matters; these are the
# defaults for rules that do not.  Add slurm_partition / slurm_account here for your site.
default-resources:
  runtime: 30
  mem_mb: 2000
  cpus_per_task: 1

# Per-rule overrides for the site (rule: {resource: value}); the rules' own `resources:` are the
# defaults.  Spectra jobs are batched (many runs per job), so give them cores rather than jobs.
set-resources:
  build_catalogue:
    runtime: 10
    mem_mb: 2000
  write_availability:
    runtime: 5
  write_report_index:
    runtime: 5
    mem_mb: 1000
