# Two commands do all set-up on a fresh machine:
#   make run   -> install, then regenerate every figure/table (snakemake --cores 2)
#   make check -> install, the lint gate (ruff, snakefmt), regenerate reports/ from scratch and
#                 compare it with the committed one, then every test, both tiers (what .ci/run calls)
# make test runs the unit tier (what a developer runs after each change, a few minutes);
# make test-integration the other tier (DAGs, fresh interpreters, tests > ~5 s: tests/conftest.py);
# make profile the cost of every job of an existing run (bench/profile_run.py);
# make check-reports alone the report comparison;
# make check-portable the full run with another machine's code (generic x86-64, no SIMD beyond the
# baseline) from records moved by one unit in the last place, compared with the published tables
# within their tolerances.
# Every install takes the exact versions of requirements-lock.txt (make lock refreshes it).
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
LOCK := requirements-lock.txt
UV_VERSION ?= 0.13.15
# Another machine, simulated on this one: Numba compiles for a generic x86-64 CPU and numpy's
# dispatch uses no SIMD extension beyond its baseline (those this CPU has are switched off).
PORTABLE_ENV = NUMBA_CPU_NAME=generic NUMBA_CACHE_DIR=$(abspath .numba-generic) \
	NPY_DISABLE_CPU_FEATURES="$$($(BIN)/python -m dcfpb.audit.machine --disable-features)"

.PHONY: run test test-integration test-all profile check check-reports check-portable lint lock install clean-results

# uv installs the same locked versions as pip in a fraction of the time; pip does it where uv cannot
# be had or cannot reach the index.  Both compile the installed modules to bytecode (uv only when
# asked): where PYTHONDONTWRITEBYTECODE is set no import writes it, and every job would compile
# numpy, xarray, scipy and matplotlib from source again (5 s each, measured).  Our own package is
# compiled too; an edited module is compiled in memory as Python always does.
$(BIN)/dcfpb: pyproject.toml $(LOCK)
	$(PY) -m venv $(VENV)
	{ $(BIN)/pip install --quiet uv==$(UV_VERSION) \
	  && $(BIN)/uv pip install --quiet --compile-bytecode --python $(BIN)/python -c $(LOCK) -e '.[test,lint]'; } \
	|| { $(BIN)/pip install --quiet --upgrade pip && $(BIN)/pip install --quiet -c $(LOCK) -e '.[test,lint]'; }
	$(BIN)/python -m compileall -q src
	touch $(BIN)/dcfpb

install: $(BIN)/dcfpb

run: install
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/snakemake --cores 2

# pytest's addopts leave the integration tier out; the -m given here replaces them.
# One pytest worker per core (pytest-xdist); a file's tests stay on one worker, so a module's
# fixtures (the workflow copies of test_workflow.py) are built once.
XDIST ?= -n auto --dist loadfile
test: install
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python -m pytest -q $(XDIST)

test-integration: install
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python -m pytest -q $(XDIST) -m 'integration and not slow and not slurm'

# Both tiers in one session; DCFPB_DEFAULT_RUN=1 says results/ and reports/ hold the full default run
# (make check runs it just before), so the tests that only read it use it instead of building it again.
test-all: install
	PATH=$(abspath $(BIN)):$$PATH DCFPB_DEFAULT_RUN=$(DEFAULT_RUN) $(BIN)/python -m pytest -q $(XDIST) -m 'not slow and not slurm'

# Per rule: wall and CPU seconds, start-up, first kernel calls, kernel time (reads benchmarks/ and
# the job profiles of the last `bench/profile_run.py --run` or profiled run).
profile: install
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python bench/profile_run.py --out bench/profile_run.md

# Published = computed: every job reruns with this checkout's code, then every committed CSV and
# Markdown table under reports/ must equal the regenerated one (provenance footers aside).
# The checks compute every spectra cell (the cell store off): published = computed by this run's kernels.
check-reports: install
	START=$$(date +%s) && PATH=$(abspath $(BIN)):$$PATH DCFPB_CELL_STORE=off $(BIN)/snakemake --cores 2 --forceall \
	  && $(BIN)/python -m dcfpb.audit.report_check --since $$START

CATALOGUES := results/ground_motions/catalogue.nc results/ground_motions/catalogue_nga_west2.nc
check-portable: install
	START=$$(date +%s) && export $(PORTABLE_ENV) DCFPB_CELL_STORE=off && PATH=$(abspath $(BIN)):$$PATH \
	  && $(BIN)/snakemake --cores 2 --forceall && $(BIN)/python -m dcfpb.audit.machine --perturb $(CATALOGUES) \
	  && $(BIN)/snakemake --cores 2 && $(BIN)/python -m dcfpb.audit.report_check --since $$START --moved

# The exact version of every dependency (all extras, Python >= 3.11), resolved anew from PyPI.
lock: install
	$(BIN)/pip install --quiet uv==$(UV_VERSION)
	$(BIN)/uv pip compile pyproject.toml --all-extras --universal --python-version 3.11 -o $(LOCK)

# The lint gate: ruff (rules E, F, I, B, UP), ruff format and snakefmt, as in .pre-commit-config.yaml.
lint: install
	$(BIN)/ruff check . && $(BIN)/ruff format --check . && $(BIN)/snakefmt --check Snakefile workflow/rules

DEFAULT_RUN ?= 0
check: DEFAULT_RUN = 1
check: lint check-reports test-all

clean-results:
	rm -rf results reports/figures reports/tables
