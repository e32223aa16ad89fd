# Stage "decomposition": the 1D -> 2D decomposition of the peak displacement, chapter 3.5-3.7
# (package dcfpb.decomposition).
#
#   simulate_decomposition_set      Table 3-4 records x PGV: d1D, dVxy, dTxy, d2D, etas, b's
#   simulate_decomposition_history  the four runs of one case as histories (Fig 3-29)
#   fit_decomposition_set           LSM factors, eqs 3-24/3-28/3-29 fits, Fig 3-33 predictions
#   simulate_decomposition_chunk    the records of one record chunk as recorded x Table 3-5 bearings
#   gather_decomposition_database   -> database.nc, every catalogue record (section 3.7)
#   write_decomposition_tables      box values (5/25/50/75/95 %) and the thesis comparison table
#   plot_decomposition_set          Figs 3-26..3-33
#   plot_decomposition_database     Figs 3-34, 3-35, 3-37..3-42
#
# Records: thesis abbreviations of src/dcfpb/data/thesis/thesis_table_3-4.csv (or "RSN<n>") looked up in the
# ground-motion catalogues (CATALOGUES, embedded FEMA P695 first); missing ones are reported, never replaced.
# The bearing (phi, Rs, mu0, pressure, T0, dt, model) comes from the shared `model` section.

DECOMP_TABLE = config["decomposition"]["record_table"]
DECOMP_CODE = code_version("dcfpb.decomposition")
_DECOMP_SET_NOTE = (
    "Table 3-4 records present in the catalogues only (FEMA P695 holds IVD, LPG, NCC, KNA; "
    "JKB, TC1 are missing, TSD, TIM are K-NET/JMA records)"
)
_DECOMP_DB_NOTE = (
    "embedded FEMA P695 pairs passing M >= 6.5, PGV-C1 >= 200 mm/s instead of the thesis's 386 PEER pairs; "
    "LD class empty (no Rjb > 30 km record)"
)


rule simulate_decomposition_set:
    input:
        catalogues=named_record_holders(*config["decomposition"]["records"]),
        table=DECOMP_TABLE,
    output:
        "results/decomposition/set.nc",
    log:
        "logs/decomposition/simulate_decomposition_set.log",
    benchmark:
        "benchmarks/decomposition/simulate_decomposition_set.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        cfg=config_subset("decomposition", "model"),
        code=DECOMP_CODE,
    script:
        "../scripts/decomposition_simulate_set.py"


rule simulate_decomposition_history:
    input:
        catalogues=named_record_holders(config["decomposition"]["history_case"]["record"]),
        table=DECOMP_TABLE,
    output:
        "results/decomposition/history.nc",
    log:
        "logs/decomposition/simulate_decomposition_history.log",
    benchmark:
        "benchmarks/decomposition/simulate_decomposition_history.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("decomposition", "model"),
        code=DECOMP_CODE,
    script:
        "../scripts/decomposition_simulate_history.py"


rule fit_decomposition_set:
    input:
        catalogues=named_record_holders(*config["decomposition"]["records"]),
        set="results/decomposition/set.nc",
    output:
        "results/decomposition/set_fits.nc",
    log:
        "logs/decomposition/fit_decomposition_set.log",
    benchmark:
        "benchmarks/decomposition/fit_decomposition_set.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("decomposition", "model"),
        code=DECOMP_CODE,
    script:
        "../scripts/decomposition_fit_set.py"


# The database one job per record chunk (decomposition.database.record_chunks; a record's chunk is a hash of its
# RSN): an edited record reruns its chunk and the gather.  A chunk job reads the keys below.
DATABASE_CHUNK = "results/decomposition/database/chunk_{chunk}.nc"
DATABASE_KEYS = (
    "decomposition.database.records",
    "decomposition.database.bis",
    "decomposition.peak_window_Tb",
    "model",
)


rule simulate_decomposition_chunk:
    input:
        catalogues=database_chunk_holders,
    output:
        DATABASE_CHUNK,
    log:
        "logs/decomposition/simulate_decomposition_chunk/chunk_{chunk}.log",
    benchmark:
        "benchmarks/decomposition/simulate_decomposition_chunk/chunk_{chunk}.tsv"
    wildcard_constraints:
        chunk=r"\d+",
    conda:
        ENV
    threads: 1
    resources:
        runtime=20,
        mem_mb=2000,
    params:
        cfg=config_subset(*DATABASE_KEYS),
        chunks=config["decomposition"]["database"]["record_chunks"],
        code=DECOMP_CODE,
    script:
        "../scripts/decomposition_simulate_database_chunk.py"


rule gather_decomposition_database:
    input:
        catalogues=database_holders(),
        chunks=expand(DATABASE_CHUNK, chunk=database_chunks()),
    output:
        "results/decomposition/database.nc",
    log:
        "logs/decomposition/gather_decomposition_database.log",
    benchmark:
        "benchmarks/decomposition/gather_decomposition_database.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=2000,
    params:
        cfg=config_subset("decomposition.database.records"),
        code=code_version("dcfpb.decomposition.gather", "dcfpb.decomposition.study"),
    script:
        "../scripts/decomposition_gather_database.py"


rule write_decomposition_tables:
    input:
        set="results/decomposition/set.nc",
        fits="results/decomposition/set_fits.nc",
        database="results/decomposition/database.nc",
    output:
        distributions="results/decomposition/distributions.nc",
        box=register_extra_output(
            "decomposition_box_values",
            "reports/tables/decomposition_box_values.csv",
            "write_decomposition_tables",
            caption="Section 3.7: 5/25/50/75/95 % values of eta_T and eta0*eta_C per bearing (Table 3-5), "
            "grouping and group, with the record count",
        ),
        gap=register_extra_output(
            "decomposition_thesis_gap",
            "reports/tables/decomposition_thesis_gap.csv",
            "write_decomposition_tables",
            caption="Sections 3.5-3.7: LSM eta factors, bT/bv/bmu, eqs 3-24/3-28 fits and 75 % values "
            "beside the thesis values, with relative gap and record-set difference",
        ),
        cases=register_extra_output(
            "decomposition_set_cases",
            "reports/tables/decomposition_set_cases.csv",
            "write_decomposition_tables",
            caption="Section 3.5: d1D, dVxy, dTxy, d2D, etas and b coefficients of every Table 3-4 case",
        ),
    log:
        "logs/decomposition/write_decomposition_tables.log",
    benchmark:
        "benchmarks/decomposition/write_decomposition_tables.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("decomposition", "model"),
        code=DECOMP_CODE,
    script:
        "../scripts/decomposition_tables.py"


rule plot_decomposition_set:
    input:
        set="results/decomposition/set.nc",
        fits="results/decomposition/set_fits.nc",
        history="results/decomposition/history.nc",
    output:
        fig_3_26=thesis_figure("fig_3-26", rule="plot_decomposition_set", note=_DECOMP_SET_NOTE),
        fig_3_27=thesis_figure("fig_3-27", rule="plot_decomposition_set", note=_DECOMP_SET_NOTE),
        fig_3_28=thesis_figure(
            "fig_3-28",
            rule="plot_decomposition_set",
            note=f"{_DECOMP_SET_NOTE}; bT with T in degC (eq 3-20 as printed), " "crosses: with T - T0",
        ),
        fig_3_29=thesis_figure(
            "fig_3-29",
            rule="plot_decomposition_set",
            note="peaks: max T - T0 within Tb/2 before, max mu within Tb/2 after each " "run's own peak displacement",
        ),
        fig_3_30=thesis_figure("fig_3-30", rule="plot_decomposition_set", note=_DECOMP_SET_NOTE),
        fig_3_31=thesis_figure("fig_3-31", rule="plot_decomposition_set", note=_DECOMP_SET_NOTE),
        fig_3_32=thesis_figure("fig_3-32", rule="plot_decomposition_set", note=_DECOMP_SET_NOTE),
        fig_3_33=thesis_figure(
            "fig_3-33",
            rule="plot_decomposition_set",
            note="the [3-3] energy-based d1D(PGV) line is not available: 1D analyses with "
            "constant mu_n (and mu_n x eq 3-30) stand in for it",
        ),
    log:
        "logs/decomposition/plot_decomposition_set.log",
    benchmark:
        "benchmarks/decomposition/plot_decomposition_set.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("decomposition"),
        code=DECOMP_CODE,
    script:
        "../scripts/decomposition_plot_set.py"


rule plot_decomposition_database:
    input:
        "results/decomposition/database.nc",
    output:
        fig_3_34=thesis_figure("fig_3-34", rule="plot_decomposition_database", note=_DECOMP_DB_NOTE),
        fig_3_35=thesis_figure("fig_3-35", rule="plot_decomposition_database", note=_DECOMP_DB_NOTE),
        fig_3_37=thesis_figure("fig_3-37", rule="plot_decomposition_database", note=_DECOMP_DB_NOTE),
        fig_3_38=thesis_figure(
            "fig_3-38", rule="plot_decomposition_database", note=f"{_DECOMP_DB_NOTE}; CDFs (top) and boxes (bottom)"
        ),
        fig_3_39=thesis_figure("fig_3-39", rule="plot_decomposition_database", note=_DECOMP_DB_NOTE),
        fig_3_40=thesis_figure("fig_3-40", rule="plot_decomposition_database", note=_DECOMP_DB_NOTE),
        fig_3_41=thesis_figure("fig_3-41", rule="plot_decomposition_database", note=_DECOMP_DB_NOTE),
        fig_3_42=thesis_figure("fig_3-42", rule="plot_decomposition_database", note=_DECOMP_DB_NOTE),
    log:
        "logs/decomposition/plot_decomposition_database.log",
    benchmark:
        "benchmarks/decomposition/plot_decomposition_database.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("decomposition", "model"),
        code=DECOMP_CODE,
    script:
        "../scripts/decomposition_plot_database.py"
