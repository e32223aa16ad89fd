# Snakemake profile for one machine (the default run):
#   snakemake --profile workflow/profiles/local [--configfile config/test.yaml]
cores: 2                      # the 2-core target machine; jobs share them via `threads:`
rerun-incomplete: true
printshellcmds: true
keep-going: false
# Rules run in the Python environment where `pip install -e .` was done; add `use-conda: true`
# to run each rule in workflow/envs/dcfpb.yaml instead.
default-resources:
  mem_mb: 2000
resources:
  mem_mb: 16000               # total memory the local scheduler may hand out at once
