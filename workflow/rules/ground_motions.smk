# Stage "ground_motions": ground-motion ingestion and classification (package
# dcfpb.ground_motions, entry points in dcfpb.ground_motions.stage).
#
# Outputs every later stage reads (names defined in common.smk):
#   CATALOGUE  = results/ground_motions/catalogue.nc        the embedded FEMA P695 records (always built)
#   CATALOGUES = catalogue_paths() = [CATALOGUE, results/ground_motions/catalogue_<source>.nc of every other
#                ground_motions.sources entry: nga_west2 (the shipped thesis records), peer (the user's downloads)]
#   nga_west2_record(rsn) = results/ground_motions/records/nga_west2/RSN<n>.nc  one shipped record (one job each);
#                catalogue_nga_west2.nc gathers them.  A rule that reads named records takes
#                record_holders(rsns) / named_record_holders(labels) instead of CATALOGUES.
#   peer_chunk(c) = results/ground_motions/records/peer/chunk_<c>.nc  the PEER records of record chunk c of
#                ground_motions.peer_chunks (a hash of the RSN; one job each); catalogue_peer.nc gathers them.
# Stage rules take `input: catalogue=CATALOGUE` (or `catalogues=CATALOGUES`) and read records with
# dcfpb.ground_motions.load_record(rsn, catalogue_nc).  Classes with no record (LD in FEMA P695)
# stay empty: report them, never fake them.

INGEST_CODE = code_version("dcfpb.ground_motions.stage")
CATALOGUES = catalogue_paths()


rule build_catalogue:
    output:
        CATALOGUE,
    log:
        "logs/ground_motions/build_catalogue.log",
    benchmark:
        "benchmarks/ground_motions/build_catalogue.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        cfg=config_subset("ground_motions"),
        source="fema_p695",
        code=INGEST_CODE,
    script:
        "../scripts/ground_motions_catalogue.py"


rule ingest_nga_west2_record:
    input:
        nga_west2_record_files,
    output:
        "results/ground_motions/records/nga_west2/RSN{rsn}.nc",
    log:
        "logs/ground_motions/ingest_nga_west2_record/RSN{rsn}.log",
    benchmark:
        "benchmarks/ground_motions/ingest_nga_west2_record/RSN{rsn}.tsv"
    wildcard_constraints:
        rsn=r"\d+",
    priority: 20
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset(
            "ground_motions", drop=("ground_motions.sources", "ground_motions.fema_sets", "ground_motions.peer_dir")
        ),
        source="nga_west2",
        code=INGEST_CODE,
    script:
        "../scripts/ground_motions_catalogue.py"


rule build_nga_west2_catalogue:
    input:
        records=[nga_west2_record(r) for r in NGA_WEST2_RSNS],
    output:
        "results/ground_motions/catalogue_nga_west2.nc",
    log:
        "logs/ground_motions/build_nga_west2_catalogue.log",
    benchmark:
        "benchmarks/ground_motions/build_nga_west2_catalogue.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=2000,
    params:
        cfg=config_subset(),
        code=INGEST_CODE,
    script:
        "../scripts/ground_motions_gather_records.py"


rule ingest_peer_chunk:
    input:
        peer_input_files(),
    output:
        "results/ground_motions/records/peer/chunk_{chunk}.nc",
    log:
        "logs/ground_motions/ingest_peer_chunk/chunk_{chunk}.log",
    benchmark:
        "benchmarks/ground_motions/ingest_peer_chunk/chunk_{chunk}.tsv"
    wildcard_constraints:
        chunk=r"\d+",
    priority: 20
    conda:
        ENV
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        cfg=config_subset("ground_motions", drop=("ground_motions.sources", "ground_motions.fema_sets")),
        n_chunks=config["ground_motions"]["peer_chunks"],
        source="peer",
        code=INGEST_CODE,
    script:
        "../scripts/ground_motions_catalogue.py"


rule build_peer_catalogue:
    input:
        records=[peer_chunk(c) for c in PEER_CHUNKS],
    output:
        "results/ground_motions/catalogue_peer.nc",
    log:
        "logs/ground_motions/build_peer_catalogue.log",
    benchmark:
        "benchmarks/ground_motions/build_peer_catalogue.tsv"
    priority: 20
    conda:
        ENV
    resources:
        runtime=20,
        mem_mb=4000,
    params:
        cfg=config_subset(),
        code=INGEST_CODE,
    script:
        "../scripts/ground_motions_gather_records.py"


_AVAILABILITY_NOTE = (
    "record availability in the embedded set: thesis records present/missing, their class, " "PGV thesis vs catalogue"
)
for _table in ("2-4", "3-4", "4-2", "4-3", "4-4", "4-5", "4-6"):
    register_output(
        f"table_{_table}", "reports/ground_motions/availability.md", "write_availability", note=_AVAILABILITY_NOTE
    )
register_extra_output(
    "availability_csv",
    "reports/ground_motions/availability.csv",
    "write_availability",
    caption="Ground-motion availability per thesis table and class (CSV)",
)


rule write_availability:
    input:
        catalogues=CATALOGUES,
        thesis_tables=thesis_record_tables(),
    output:
        md=report(
            "reports/ground_motions/availability.md",
            caption="../report/availability.rst",
            category="Ground motions",
            labels={"item": "availability", "thesis caption": "Tables 2-4, 3-1, 3-2, 3-4, 4-2..4-6", "note": ""},
        ),
        csv="reports/ground_motions/availability.csv",
    log:
        "logs/ground_motions/write_availability.log",
    benchmark:
        "benchmarks/ground_motions/write_availability.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=2000,
    params:
        cfg=config_subset("ground_motions"),
        code=INGEST_CODE,
    script:
        "../scripts/ground_motions_availability.py"


rule plot_database:
    input:
        catalogues=CATALOGUES,
    output:
        fig=thesis_figure(
            "fig_4-1", "plot_database", note="embedded FEMA P695 set instead of the thesis's 386 PEER pairs"
        ),
    log:
        "logs/ground_motions/plot_database.log",
    benchmark:
        "benchmarks/ground_motions/plot_database.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("ground_motions"),
        code=code_version("dcfpb.ground_motions.database_figure"),
    script:
        "../scripts/ground_motions_database_figure.py"


# Figs 4-6/4-7 show RSN 180 (El Centro Array #5, Imperial Valley), one of the NGA-West2 records
# shipped in data/raw/nga_west2: drawn whenever that source is ingested.
if 180 in NGA_WEST2_RSNS:

    rule plot_record_histories:
        input:
            catalogue=nga_west2_record(180),
        output:
            fig_4_6=thesis_figure(
                "fig_4-6",
                "plot_record_histories",
                note="both components (C1 bold), integrated from rest without baseline correction",
            ),
            fig_4_7=thesis_figure(
                "fig_4-7",
                "plot_record_histories",
                note="both components (C1 bold), integrated from rest without baseline correction",
            ),
        log:
            "logs/ground_motions/plot_record_histories.log",
        benchmark:
            "benchmarks/ground_motions/plot_record_histories.tsv"
        conda:
            ENV
        resources:
            runtime=5,
            mem_mb=1000,
        params:
            cfg=config_subset("ground_motions"),
            rsn=180,
            code=code_version("dcfpb.ground_motions.history_figure"),
        script:
            "../scripts/ground_motions_record_histories.py"
