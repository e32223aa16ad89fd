# Record chunks as DAG items: the members of each spectra, selection-grid and database chunk, read
# from the record index checkpoints and the configured selections.

import functools
import os


# --------------------------------------------------------------------------- spectra record chunks
# Input functions of the spectra chunk jobs (workflow/rules/spectra.smk): they read the record index that the
# checkpoint index_spectra_records wrote, so a chunk job's records are known once it has run.
@functools.lru_cache(maxsize=4)
def _load_spectra_index(path, mtime_ns):
    import xarray as xr

    return xr.load_dataset(path)


def spectra_index():
    """The record index the checkpoint wrote (the cube's records, classes and chunks)."""
    path = checkpoints.index_spectra_records.get().output[0]
    return _load_spectra_index(path, os.stat(path).st_mtime_ns)


def spectra_chunk_members(wildcards):
    """[RSN, class, thesis-table class] of the records of chunk ``wildcards.chunk``."""
    from dcfpb.spectra.records import chunk_members

    return [list(m) for m in chunk_members(spectra_index(), int(wildcards.chunk))]


def spectra_chunk_records(wildcards):
    """The catalogues that hold chunk ``wildcards.chunk``'s records (record_holders)."""
    return record_holders([m[0] for m in spectra_chunk_members(wildcards)])


def spectra_chunk_files(pattern, periods):
    """Input function: ``pattern`` of every (period in ``periods``, chunk the record index uses)."""

    def files(wildcards):
        chunks = sorted({int(c) for c in spectra_index()["record_chunk"].values}) or [0]
        return expand(pattern, tb=periods, chunk=chunks)

    return files


@functools.lru_cache(maxsize=4)
def _load_selection_index(path, mtime_ns):
    from dcfpb.spectra.records import selection_index, table_4_10_classes

    classes = table_4_10_classes(spectra_options(config)["classes"])
    return selection_index(_load_spectra_index(path, mtime_ns), classes)


def _selection_index():
    """The fine selection grid's record index: the spectra index's records of the Table 4-10 classes (made once
    per index file: every selection chunk job's input functions and params read it)."""
    path = checkpoints.index_spectra_records.get().output[0]
    return _load_selection_index(path, os.stat(path).st_mtime_ns)


def selection_chunk_members(wildcards):
    """[RSN, class, thesis-table class] of the fine selection grid's records in chunk ``wildcards.chunk``."""
    from dcfpb.spectra.records import chunk_members

    return [list(m) for m in chunk_members(_selection_index(), int(wildcards.chunk))]


def selection_chunk_records(wildcards):
    """The catalogues that hold the fine selection grid's records of chunk ``wildcards.chunk``."""
    return record_holders([m[0] for m in selection_chunk_members(wildcards)])


def selection_classes(wildcards):
    """The Table 4-10 classes with a record in either set: the fine grid holds their thesis cells."""
    from dcfpb.spectra.records import present_classes

    return present_classes(_selection_index())


def selection_chunk_files(pattern):
    """Input function: ``pattern`` of every chunk that holds a record of the fine selection grid."""

    def files(wildcards):
        return expand(pattern, chunk=sorted({int(c) for c in _selection_index()["record_chunk"].values}))

    return files


# --------------------------------------------------------------------------- decomposition database chunks
def _database_selection():
    """The RSNs decomposition.database.records names (None: every catalogue record)."""
    sel = config["decomposition"]["database"]["records"]
    return None if sel == "all" else [int(r) for r in sel]


def database_chunks():
    """The record chunks of the section 3.7 database: all of them, or those of the RSNs it names."""
    from dcfpb.ground_motions.chunks import record_chunk

    n = int(config["decomposition"]["database"]["record_chunks"])
    sel = _database_selection()
    return list(range(n)) if sel is None else sorted({record_chunk(r, n) for r in sel})


def database_chunk_holders(wildcards):
    """The catalogues that can hold the database records of chunk ``wildcards.chunk`` (record_holders)."""
    from dcfpb.ground_motions.chunks import record_chunk

    n = int(config["decomposition"]["database"]["record_chunks"])
    sel = _database_selection()
    rsns = NGA_WEST2_RSNS if sel is None else sel
    return record_holders([r for r in rsns if record_chunk(r, n) == int(wildcards.chunk)])


def database_holders():
    """The catalogues the gathered database's record order comes from."""
    sel = _database_selection()
    return CATALOGUES if sel is None else record_holders(sel)
