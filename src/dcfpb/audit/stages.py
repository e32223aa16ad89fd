"""The stages of the study: one table naming each stage, its package, config section and rules file.

A stage's name is the one of its Snakemake rules file (`workflow/rules/<name>.smk`), its config
section, its `results/<name>/`, `logs/<name>/` and `benchmarks/<name>/` folders and the `stage`
column of `data/raw/thesis_items.csv`, and of the `dcfpb.<name>` package that holds its rules' work
(`stage.py`); the workflow and the tests read this table.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Stage:
    name: str  # rules file, config section, results/logs/benchmarks folder
    package: str | None  # dcfpb.<package> holding the stage's rule work (stage.py); None: workflow only
    chapter: str  # what of the thesis it rebuilds
    optional: bool = False  # runs only where its extra is installed
    uses: tuple[str, ...] = ()  # other stages whose package it may import (see ALLOWED_IMPORTS)


STAGES: tuple[Stage, ...] = (
    Stage("ground_motions", "ground_motions", "records of Tables 2-4, 3-1/3-2, 3-4, 4-2..4-6"),
    Stage("validation", "validation", "chapters 2-3: laboratory tests, Tables 2-2/2-3, 3-1/3-2"),
    Stage("decomposition", "decomposition", "chapter 3.5-3.7: eta_V, eta_T, eta_0*eta_C"),
    Stage("spectra", "spectra", "chapter 4: response spectra, Tables 4-7..4-10"),
    Stage("design", "design", "chapter 4: optimum selection and design example", uses=("spectra",)),
    Stage(
        "code_check",
        "code_check",
        "code-format design check of the design example (beyond the thesis)",
        uses=("design", "spectra"),
    ),
    Stage("diagnosis", "diagnosis", "sim-to-real gap diagnosis (beyond the thesis)"),
    Stage("dependency", "dependency", "chapter 2.5 and appendices A-B: friction dependencies"),
    Stage("opensees", "opensees", "OpenSees FPBearingPTV side by side (beyond the thesis)", optional=True),
    Stage("report", None, "reports/index.md: every thesis item, its file or why not"),
)

STAGE_NAMES: tuple[str, ...] = tuple(s.name for s in STAGES)

# Which dcfpb package may import which (tests/test_imports.py checks every import against it).
# The library is these packages; stages build on it, never on each other's internals, except
# where a stage's `uses` says so.
LIBRARY_PACKAGES: dict[str, str] = {
    "bearing": "the bearing model: friction laws, heating, kernels and twins, simulation, T05 calibration",
    "audit": "reproducibility: provenance and verification, config schema, code versions, report checks",
    "thesis": "every value the thesis publishes, and its laboratory tables",
    "testing_format": "measured tests: the file format, friction laws, the effect catalogue, baseline and prediction",
    "lab": "the virtual test rig (EMULATED measured tests)",
    "identify": "a bearing's friction law fitted from its tests (dcfpb fit)",
    "ground_motions": "the records: AT2/PEER/FEMA readers, catalogues, classes (also a stage)",
}
LIBRARY_USES: dict[str, tuple[str, str]] = {}  # library package -> (stage package it still imports, why)
FRONT_ENDS = ("cli",)  # the dcfpb command: may import everything


def allowed_import(importer: str, imported: str) -> bool:
    """May package ``importer`` (a dcfpb package name, or "" for a top-level module) import ``imported``?"""
    library = set(LIBRARY_PACKAGES) | {""}
    if importer == imported or imported in library or importer in FRONT_ENDS:
        return True
    if importer in library:
        return LIBRARY_USES.get(importer, ("",))[0] == imported
    by_package = {s.package: s for s in STAGES if s.package}
    if importer in by_package and imported in by_package:
        return by_package[imported].name in by_package[importer].uses
    return False


def stage(name: str) -> Stage:
    """The stage called `name` (KeyError naming the known stages otherwise)."""
    for s in STAGES:
        if s.name == name:
            return s
    raise KeyError(f"no stage {name!r}; the stages are {', '.join(STAGE_NAMES)}")
