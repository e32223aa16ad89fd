# Two commands do all set-up on a fresh machine:
#   make run   -> install, then regenerate every figure/table (snakemake --cores 2)
#   make check -> install, the lint gate (ruff, snakefmt), regenerate reports/ from scratch and
#                 compare it with the committed one, then the default test suite (what .ci/run calls)
# make test alone runs the test suite; make check-reports alone the report comparison.
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: run test check check-reports lint install clean-results

$(BIN)/dcfpb: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test,lint]'
	touch $(BIN)/dcfpb

install: $(BIN)/dcfpb

run: install
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/snakemake --cores 2

test: install
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python -m pytest -q

# Published = computed: every job reruns with this checkout's code, then every committed CSV and
# Markdown table under reports/ must equal the regenerated one (provenance footers aside).
check-reports: install
	START=$$(date +%s) && PATH=$(abspath $(BIN)):$$PATH $(BIN)/snakemake --cores 2 --forceall \
	  && $(BIN)/python -m dcfpb.report_check --since $$START

# The lint gate: ruff (rules E, F, I, B, UP), ruff format and snakefmt, as in .pre-commit-config.yaml.
lint: install
	$(BIN)/ruff check . && $(BIN)/ruff format --check . && $(BIN)/snakefmt --check Snakefile workflow/rules

check: lint check-reports test

clean-results:
	rm -rf results reports/figures reports/tables
