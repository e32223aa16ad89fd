# The same checks as `make lint` (and .ci/run): pre-commit install, then they run on every commit.
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.7
    hooks:
      - id: ruff
      - id: ruff-format
  - repo: https://github.com/snakemake/snakefmt
    rev: v2.1.0
    hooks:
      - id: snakefmt
        files: ^(Snakefile|workflow/rules/.*\.smk)$
