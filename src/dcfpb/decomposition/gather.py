"""The section 3.7 database gathered from its record chunks (one ``study.run_database`` job per chunk).

Its own module, so that a change to how chunks are put together reruns the gather, not the runs.
"""

from __future__ import annotations

from collections.abc import Sequence

import xarray as xr

from ..ground_motions.chunks import in_record_order, join_chunks


def empty_chunk(chunk: int, n_chunks: int) -> xr.Dataset:
    """What a record chunk with no database record writes: no variable, its chunk in the attributes."""
    return xr.Dataset(attrs={"record_chunk": int(chunk), "record_chunks": int(n_chunks), "n_records": 0})


def gather_database(parts: Sequence[xr.Dataset], order: Sequence[int]) -> xr.Dataset:
    """The database of every chunk's records in ``order`` (``study.database_rows`` of all the catalogues).

    ValueError unless the chunks hold each RSN of ``order`` once and agree on the bearings and quantities."""
    runs = [p.drop_encoding() for p in parts if "record" in p.dims and p.sizes["record"]]
    if not runs:
        raise ValueError("decomposition database: no record passes the section 3.7.1 filters in any chunk")
    ds = join_chunks(runs, "record", "decomposition database chunks do not fit together (same bearings expected)")
    ds = in_record_order(ds, order, "decomposition database chunks", "the catalogues' selection")
    ds.attrs = {k: v for k, v in runs[0].attrs.items() if k not in ("history", "record_chunk")}
    ds.attrs["n_records"] = ds.sizes["record"]
    return ds
