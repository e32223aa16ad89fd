# Stage "spectra": response spectra over mu_n x Tb per ground-motion class, chapter 4
# (package dcfpb.spectra).
#
#   calibrate_spectra_friction -> results/spectra/mu0.nc        mu_n -> mu0, once per config: the configured
#                                                               friction.mu0_source, both sources beside
#   write_spectra_bearing_tables                                Table 4-7 (printed / thesis points / T05), 4-8, Fig 4-2
#   index_spectra_records      -> results/spectra/records.nc    checkpoint: the cube's records (both record sets),
#                                                               their classes and record chunks (hash of the RSN)
#   simulate_spectra_chunk     -> results/spectra/periods/Tb_{tb}s/chunk_{chunk}.nc
#                                                               one isolation period x one record chunk: mu_n x dims x model
#   gather_spectra             -> results/spectra/spectra.nc    the cube: record x mu_n x Tb x dims x model, the
#                                                               chunks of each period in cube order, then the periods
#   simulate_spectra_chunk_other_mu0 -> gather_spectra_other_mu0
#                                  results/spectra/spectra_other_mu0.nc
#                                                               Tb rows of Tables 4-9/4-10 with the other mu0 source
#   simulate_selection_chunk -> pick_selection_optima -> complete_selection_chunk -> gather_selection_grid
#                              -> results/spectra/selection_grid.nc (fine grid of Table 4-10, by record chunk)
#                                                               fine mu_n grid (spectra.selection_mu_n + the thesis's
#                                                               optimum mu_n) of the Table 4-10 cells, both mu0 sources;
#                                                               cells the two cubes above hold are copied, not rerun
#   plot_model_comparison                                       Figs 4-4/4-5 (simplified vs precise, NF65)
#   simulate_histories -> plot_histories                        Figs 4-8, 4-9, 4-10
#   plot_spectra_<class>                                        Figs 4-11.., 4-16.., 4-21.. of each class
#   write_table_4_9                                             Table 4-9 (thesis mu0 row; d_1D per mu0 source)
#   write_table_4_10_gap -> reports/diagnosis/table_4-10_gap.md what moves our Table 4-10 toward the thesis's, per
#                                                               row (selection grid + C2 runs at the thesis's cells)
#
# Records: two record sets per class (spectra.record_set picks the one the figures show; the cubes hold
# both, each record simulated once): the present records of the class's thesis table (Tables 4-2..4-6)
# or the class members of the ground-motion catalogues (CATALOGUES), unscaled; an empty class stays empty.  Bearing: spectra.phi_mm
# (100 mm) with pressure / T0 / dt of the shared `model` section; mu0 per mu_n from `friction.mu0_source`
# (dcfpb.bearing.mu0_source.mu0_for_mu_n: the thesis's published points, or our T05 calibration).
#
# priority: the chain catalogues -> mu0 -> period cubes -> selection grid -> Table 4-10 -> designs is the run's
# critical path: its jobs start first, the diagnosis benchmark's jobs next, the short jobs fill the other core.

from dcfpb.bearing.published_mu0 import THESIS_MU0_CSV
from dcfpb.spectra.config import design_options, spectra_options

SPECTRA_OPT = spectra_options(config)
SPECTRA_CODE = code_version("dcfpb.spectra")
# the cells' code: the kernels and the cube, not the tables and figures that read it
MU0_CODE = code_version("dcfpb.spectra.friction_table", "dcfpb.bearing.mu0_source", "dcfpb.spectra.config")
PERIOD_CODE = code_version("dcfpb.spectra.periods", "dcfpb.spectra.friction_table")
GATHER_CODE = code_version("dcfpb.spectra.gather")
SPECTRA_CUBE = "results/spectra/spectra.nc"
SPECTRA_MU0 = "results/spectra/mu0.nc"
SPECTRA_OTHER_MU0 = "results/spectra/spectra_other_mu0.nc"
SPECTRA_SELECTION = "results/spectra/selection_grid.nc"
THESIS_MU0_POINTS = workflow_relative(
    THESIS_MU0_CSV
)  # published mu_n -> mu0 points (package data): editing them reruns
# Tb rows and models of the tables that show both mu0 sources (Table 4-10: design; Table 4-9: spectra)
_OTHER_TB = sorted({float(t) for t in design_options(config)["table_Tb_s"]} | {float(SPECTRA_OPT["table_4_9"]["Tb_s"])})
_OTHER_MODELS = sorted({design_options(config)["model"], SPECTRA_OPT["histories"]["model"]})
_SPECTRA_NOTE = (
    "present records of the class's thesis table (Tables 4-2..4-6), unscaled"
    if SPECTRA_OPT["record_set"] == "thesis_tables"
    else "every catalogue record our classifier puts in the class (not the thesis's six per class), unscaled"
)
# keys of the spectra section that no cell and no mu0 reads (the periods are one job each)
SPECTRA_NOT_CELLS = ("spectra.Tb_s", "spectra.table_4_9", "spectra.histories", "spectra.record_set")


TABLE_PERIODS = [period_label(t) for t in design_options(config)["table_Tb_s"]]
# class -> (1D spectra, 2D/1D spectra, eta_T spectra) figure ids
SPECTRA_CLASS_FIGURES = {
    "NF65": ("fig_4-11", "fig_4-16", "fig_4-21"),
    "NF70": ("fig_4-12", "fig_4-17", "fig_4-22"),
    "NF75": ("fig_4-13", "fig_4-18", "fig_4-23"),
    "SD": ("fig_4-14", "fig_4-19", "fig_4-24"),
    "LD": ("fig_4-15", "fig_4-20", "fig_4-25"),
}


rule calibrate_spectra_friction:
    input:
        law=LAW_INPUT,
        mu0_points=THESIS_MU0_POINTS,
    output:
        SPECTRA_MU0,
    log:
        "logs/spectra/calibrate_spectra_friction.log",
    benchmark:
        "benchmarks/spectra/calibrate_spectra_friction.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("spectra", "model", "friction", drop=PRESENTATION + SPECTRA_NOT_CELLS),
        code=MU0_CODE,
    script:
        "../scripts/spectra_calibrate.py"


rule write_spectra_bearing_tables:
    input:
        law=LAW_INPUT,
        mu0=SPECTRA_MU0,
    output:
        table_4_7=thesis_table(
            "table_4-7",
            rule="write_spectra_bearing_tables",
            note="thesis mu0 printed in Table 4-9's mu0 row (Table 4-7 is not printed as text) "
            "beside the thesis-point and T05-calibrated mu0; mu_n checked by rerunning T05",
        ),
        table_4_8=thesis_table(
            "table_4-8",
            rule="write_spectra_bearing_tables",
            note="ours with g = 9806.65 mm/s^2 and with the thesis's g = 9.8 m/s^2, beside Table 4-8",
        ),
        fig_4_2=thesis_figure(
            "fig_4-2",
            rule="write_spectra_bearing_tables",
            note="model mu history of T05 for one calibrated bearing, points e and f marked",
        ),
    log:
        "logs/spectra/write_spectra_bearing_tables.log",
    benchmark:
        "benchmarks/spectra/write_spectra_bearing_tables.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        # Fig 4-2 is drawn at spectra.fig_4_2_mu_n; the lines of the class figures are not read
        cfg=config_subset("spectra", "model", drop=("spectra.plot_Tb_s", "spectra.plot_mu_n")),
        code=SPECTRA_CODE,
    script:
        "../scripts/spectra_bearing_tables.py"


# The cube is run one isolation period per job: adding a period to spectra.Tb_s runs only that period, and the
# jobs spread over cores or cluster nodes.  A period job reads the keys below, never the list of periods.
SPECTRA_CELL_KEYS = [
    f"spectra.{k}"
    for k in (
        "mu_n",
        "phi_mm",
        "classes",
        "models",
        "precise_classes",
        "mu0_calibration",
        "grid_spacing_1d_mm",
        "grid_spacing_2d_mm",
        "grid_extent_mm",
        "vertical_limit_ratio",
        "records_per_class",
        "batch_size",
    )
]
SPECTRA_PERIODS = [period_label(t) for t in SPECTRA_OPT["Tb_s"]]
# Tables 4-9/4-10 with the other mu0 source: their periods that the grid has (else its shortest one)
OTHER_PERIODS = [p for p in map(period_label, _OTHER_TB) if p in SPECTRA_PERIODS] or [
    period_label(min(map(float, SPECTRA_OPT["Tb_s"])))
]
# One job per isolation period and record chunk (spectra.record_chunks; a record's chunk is a hash of its RSN):
# an edited record reruns its chunk's jobs, an added period its own jobs, and a cluster spreads them.
CHUNK = "results/spectra/periods/Tb_{tb}s/chunk_{chunk}.nc"
CHUNK_OTHER_MU0 = "results/spectra/periods_other_mu0/Tb_{tb}s/chunk_{chunk}.nc"
SPECTRA_RECORDS = "results/spectra/records.nc"
# a chunk's cells read neither the class list nor the record cap: the record index hands them their records
CHUNK_CELL_KEYS = [k for k in SPECTRA_CELL_KEYS if k not in ("spectra.classes", "spectra.records_per_class")]


checkpoint index_spectra_records:
    input:
        catalogues=CATALOGUES,
        thesis_tables=thesis_record_tables(),
    output:
        SPECTRA_RECORDS,
    log:
        "logs/spectra/index_spectra_records.log",
    benchmark:
        "benchmarks/spectra/index_spectra_records.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("spectra.classes", "spectra.records_per_class", "spectra.record_chunks", "ground_motions"),
        code=code_version("dcfpb.spectra.records"),
    script:
        "../scripts/spectra_index_records.py"


rule simulate_spectra_chunk:
    input:
        law=LAW_INPUT,
        catalogues=spectra_chunk_records,
        mu0=SPECTRA_MU0,
    output:
        CHUNK,
    log:
        "logs/spectra/simulate_spectra_chunk/Tb_{tb}s/chunk_{chunk}.log",
    benchmark:
        "benchmarks/spectra/simulate_spectra_chunk/Tb_{tb}s/chunk_{chunk}.tsv"
    wildcard_constraints:
        tb=r"\d+(\.\d+)?",
        chunk=r"\d+",
    priority: 20
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1500,
    params:
        cfg=config_subset(*CHUNK_CELL_KEYS, "model"),
        members=spectra_chunk_members,
        mu0_source="configured",
        models=None,
        code=PERIOD_CODE,
    script:
        "../scripts/spectra_simulate_period.py"


rule simulate_spectra_chunk_other_mu0:
    input:
        law=LAW_INPUT,
        catalogues=spectra_chunk_records,
        mu0=SPECTRA_MU0,
    output:
        CHUNK_OTHER_MU0,
    log:
        "logs/spectra/simulate_spectra_chunk_other_mu0/Tb_{tb}s/chunk_{chunk}.log",
    benchmark:
        "benchmarks/spectra/simulate_spectra_chunk_other_mu0/Tb_{tb}s/chunk_{chunk}.tsv"
    wildcard_constraints:
        tb=r"\d+(\.\d+)?",
        chunk=r"\d+",
    priority: 20
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1500,
    params:
        cfg=config_subset(*CHUNK_CELL_KEYS, "model"),
        members=spectra_chunk_members,
        mu0_source="other",
        models=_OTHER_MODELS,
        code=PERIOD_CODE,
    script:
        "../scripts/spectra_simulate_period.py"


rule gather_spectra:
    input:
        index=SPECTRA_RECORDS,
        chunks=spectra_chunk_files(CHUNK, SPECTRA_PERIODS),
    output:
        SPECTRA_CUBE,
    log:
        "logs/spectra/gather_spectra.log",
    benchmark:
        "benchmarks/spectra/gather_spectra.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=2000,
    params:
        cfg=config_subset("spectra.precise_classes"),
        code=GATHER_CODE,
    script:
        "../scripts/spectra_gather.py"


rule gather_spectra_other_mu0:
    input:
        index=SPECTRA_RECORDS,
        chunks=spectra_chunk_files(CHUNK_OTHER_MU0, OTHER_PERIODS),
    output:
        SPECTRA_OTHER_MU0,
    log:
        "logs/spectra/gather_spectra_other_mu0.log",
    benchmark:
        "benchmarks/spectra/gather_spectra_other_mu0.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("spectra.precise_classes"),
        code=GATHER_CODE,
    script:
        "../scripts/spectra_gather.py"


# The fine selection grid of Table 4-10 by record chunk: 1D runs per chunk, the optima (class means over all
# chunks), the 2D runs per chunk at the optima, one gather.  The 2D jobs read the optima file, so a change of any
# record reruns them all: their params cannot come from the optima, a checkpoint whose inputs another checkpoint
# gives (Snakemake would hand them the optima of the last run before the new ones are picked).  A chunk's 1D job copies the cells its spectra chunks
# hold at the Table 4-10 periods (another period added runs no selection).
SELECTION_1D = "results/spectra/selection/chunk_{chunk}_1d.nc"
SELECTION_OPTIMA = "results/spectra/selection/optima.nc"
SELECTION_CHUNK = "results/spectra/selection/chunk_{chunk}.nc"
# what a chunk of the fine grid reads: the cells' keys, the Table 4-10 rows and model, the mu0 source
SELECTION_KEYS = (
    *CHUNK_CELL_KEYS,
    "spectra.selection_mu_n",
    "model",
    "friction",
    "design.table_Tb_s",
    "design.model",
)
SELECTION_CODE = code_version("dcfpb.spectra.fine_chunks")


rule simulate_selection_chunk:
    input:
        law=LAW_INPUT,
        catalogues=selection_chunk_records,
        mu0_points=THESIS_MU0_POINTS,
        cube=lambda wc: expand(CHUNK, tb=[t for t in TABLE_PERIODS if t in SPECTRA_PERIODS], chunk=wc.chunk),
        other=lambda wc: expand(CHUNK_OTHER_MU0, tb=[t for t in TABLE_PERIODS if t in OTHER_PERIODS], chunk=wc.chunk),
    output:
        SELECTION_1D,
    log:
        "logs/spectra/simulate_selection_chunk/chunk_{chunk}.log",
    benchmark:
        "benchmarks/spectra/simulate_selection_chunk/chunk_{chunk}.tsv"
    wildcard_constraints:
        chunk=r"\d+",
    priority: 20
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1500,
    params:
        cfg=config_subset(*SELECTION_KEYS),
        members=selection_chunk_members,
        classes=selection_classes,
        code=SELECTION_CODE,
    script:
        "../scripts/spectra_selection_chunk.py"


rule pick_selection_optima:
    input:
        law=LAW_INPUT,
        mu0_points=THESIS_MU0_POINTS,
        index=SPECTRA_RECORDS,
        chunks=selection_chunk_files(SELECTION_1D),
    output:
        SELECTION_OPTIMA,
    log:
        "logs/spectra/pick_selection_optima.log",
    benchmark:
        "benchmarks/spectra/pick_selection_optima.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1500,
    params:
        cfg=config_subset(*SELECTION_KEYS, "spectra.classes"),
        code=SELECTION_CODE,
    script:
        "../scripts/spectra_selection_optima.py"


rule complete_selection_chunk:
    input:
        law=LAW_INPUT,
        catalogues=selection_chunk_records,
        mu0_points=THESIS_MU0_POINTS,
        part=SELECTION_1D,
        optima=SELECTION_OPTIMA,
    output:
        SELECTION_CHUNK,
    log:
        "logs/spectra/complete_selection_chunk/chunk_{chunk}.log",
    benchmark:
        "benchmarks/spectra/complete_selection_chunk/chunk_{chunk}.tsv"
    wildcard_constraints:
        chunk=r"\d+",
    priority: 20
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1500,
    params:
        cfg=config_subset(*SELECTION_KEYS),
        members=selection_chunk_members,
        code=SELECTION_CODE,
    script:
        "../scripts/spectra_selection_complete.py"


rule gather_selection_grid:
    input:
        index=SPECTRA_RECORDS,
        optima=SELECTION_OPTIMA,
        chunks=selection_chunk_files(SELECTION_CHUNK),
    output:
        SPECTRA_SELECTION,
    log:
        "logs/spectra/gather_selection_grid.log",
    benchmark:
        "benchmarks/spectra/gather_selection_grid.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=2000,
    params:
        cfg=config_subset("spectra.classes"),
        code=code_version("dcfpb.spectra.gather", "dcfpb.spectra.records"),
    script:
        "../scripts/spectra_selection_gather.py"


_COMPARE = [c for c in SPECTRA_OPT["precise_classes"] if c in SPECTRA_OPT["classes"]]
if "precise" in SPECTRA_OPT["models"] and _COMPARE:

    rule plot_model_comparison:
        input:
            SPECTRA_CUBE,
        output:
            fig_4_4=thesis_figure(
                "fig_4-4",
                rule="plot_model_comparison",
                note=f"{_COMPARE[0]}: {_SPECTRA_NOTE}; "
                + (
                    "both models with the thesis's mu0 per mu_n (friction.mu0_source thesis)"
                    if config["friction"]["mu0_source"] == "thesis"
                    else "each model with its own T05-calibrated mu0 (per_model calibration unless "
                    "spectra.mu0_calibration says otherwise)"
                ),
            ),
            fig_4_5=thesis_figure("fig_4-5", rule="plot_model_comparison", note=f"{_COMPARE[0]}: {_SPECTRA_NOTE}"),
        log:
            "logs/spectra/plot_model_comparison.log",
        benchmark:
            "benchmarks/spectra/plot_model_comparison.tsv"
        conda:
            ENV
        resources:
            runtime=5,
            mem_mb=1000,
        params:
            cfg=config_subset("spectra"),
            cls=_COMPARE[0],
            code=SPECTRA_CODE,
        script:
            "../scripts/spectra_plot_comparison.py"


rule simulate_histories:
    input:
        law=LAW_INPUT,
        catalogues=CATALOGUES,
        mu0=SPECTRA_MU0,
    output:
        fig_4_9="results/spectra/histories_fig_4-9.nc",
        fig_4_10="results/spectra/histories_fig_4-10.nc",
    log:
        "logs/spectra/simulate_histories.log",
    benchmark:
        "benchmarks/spectra/simulate_histories.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("spectra", "model", drop=PRESENTATION + ("spectra.Tb_s",)),
        code=SPECTRA_CODE,
    script:
        "../scripts/spectra_histories.py"


rule plot_histories:
    input:
        fig_4_9="results/spectra/histories_fig_4-9.nc",
        fig_4_10="results/spectra/histories_fig_4-10.nc",
    output:
        fig_4_8=thesis_figure("fig_4-8", rule="plot_histories", note="C1, trapezoidal integration without baseline"),
        fig_4_9=thesis_figure("fig_4-9", rule="plot_histories", note="C1 unscaled, simplified model"),
        fig_4_10=thesis_figure(
            "fig_4-10",
            rule="plot_histories",
            note="the first present of spectra.histories.fig_4_10.rsn: RSN 180 (shipped NGA-West2 record) "
            "or RSN 182 (El Centro Array #7, same event, Tp 4.38 s in Table 4-2)",
        ),
    log:
        "logs/spectra/plot_histories.log",
    benchmark:
        "benchmarks/spectra/plot_histories.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("spectra.histories"),  # the figures draw the histories files; no other key
        code=SPECTRA_CODE,
    script:
        "../scripts/spectra_plot_histories.py"


# One plotting rule per configured class.  A class whose thesis items are "not_reproducible" in
# data/raw/thesis_items.csv gets no rule, so the index keeps saying why (LD has 3 of the 6 Table 4-6
# records since data/raw/nga_west2 ships them, so its figures are "reproducible").
for _cls in SPECTRA_OPT["classes"]:
    _ids = SPECTRA_CLASS_FIGURES[_cls]
    if any(THESIS_ITEMS[i]["status"] == "not_reproducible" for i in _ids):
        continue

    rule:
        name:
            f"plot_spectra_{_cls.lower()}"
        input:
            SPECTRA_CUBE,
        output:
            fig_1d=thesis_figure(
                _ids[0],
                rule=f"plot_spectra_{_cls.lower()}",
                note=f"{_SPECTRA_NOTE}; circles: our optima (Table 4-10 rule)",
            ),
            fig_2d=thesis_figure(
                _ids[1], rule=f"plot_spectra_{_cls.lower()}", note=f"{_SPECTRA_NOTE}; mean of per-record ratios"
            ),
            fig_txy=thesis_figure(
                _ids[2],
                rule=f"plot_spectra_{_cls.lower()}",
                note=f"{_SPECTRA_NOTE}; d_Txy: C1 with the 2D run's temperature (eq 3-18)",
            ),
        log:
            f"logs/spectra/plot_spectra_{_cls.lower()}.log",
        benchmark:
            f"benchmarks/spectra/plot_spectra_{_cls.lower()}.tsv"
        conda:
            ENV
        resources:
            runtime=5,
            mem_mb=1000,
        params:
            cfg=config_subset("spectra", "design"),
            cls=_cls,
            code=SPECTRA_CODE,
        script:
            "../scripts/spectra_plot_class.py"


rule write_table_4_9:
    input:
        cube=SPECTRA_CUBE,
        other=SPECTRA_OTHER_MU0,
        thesis_table=SPECTRA_OPT["table_4_9"]["thesis_table"],
    output:
        table=thesis_table(
            "table_4-9",
            rule="write_table_4_9",
            note="thesis mu0 row beside the mu0 of both sources, d_1D with each (thesis d_1D withheld); "
            "the six Table 4-2 records first, then the other records our classifier puts in NF65, each "
            "with the record sets that hold it (thesis_tables / classified); missing thesis records listed",
        ),
    log:
        "logs/spectra/write_table_4_9.log",
    benchmark:
        "benchmarks/spectra/write_table_4_9.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("spectra", drop=PRESENTATION),
        code=SPECTRA_CODE,
    script:
        "../scripts/spectra_table_4_9.py"


rule write_table_4_10_gap:
    input:
        fine=SPECTRA_SELECTION,
        catalogues=CATALOGUES,
    output:
        md=register_extra_output(
            "table_4-10_gap",
            "reports/diagnosis/table_4-10_gap.md",
            rule="write_table_4_10_gap",
            caption="Table 4-10 gap: record set, missing records, mu_n resolution, selection rule, component, "
            "mean vs median, mu0 source, each measured per row, and the verdict",
        ),
        table="reports/tables/table_4-10_gap.csv",
    log:
        "logs/spectra/write_table_4_10_gap.log",
    benchmark:
        "benchmarks/spectra/write_table_4_10_gap.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("spectra", "model", "ground_motions", "design", drop=PRESENTATION + ("spectra.Tb_s",)),
        code=SPECTRA_CODE,
    script:
        "../scripts/spectra_table_4_10_gap.py"
