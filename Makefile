# Two commands do all set-up on a fresh machine:
#   make run   -> install, then regenerate every figure/table (snakemake --cores 2)
#   make test  -> install, then run the default test suite (what .ci/run calls)
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: run test install clean-results

$(BIN)/dcfpb: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(BIN)/dcfpb

install: $(BIN)/dcfpb

run: install
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/snakemake --cores 2

test: install
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python -m pytest -q

clean-results:
	rm -rf results reports/figures reports/tables
