#!/usr/bin/env bash
# Runs inside the freshly created conda env (snakemake --use-conda), in the directory snakemake
# was started from: install the dcfpb package of this checkout without touching its dependencies.
set -euo pipefail
if [ ! -f pyproject.toml ]; then
    echo "dcfpb post-deploy: run snakemake from the repository root (no pyproject.toml in $PWD)" >&2
    exit 1
fi
python -m pip install --no-deps --no-build-isolation -e .
