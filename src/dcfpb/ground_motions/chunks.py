"""Records as units of work: the chunk of jobs that simulates a record, and the join of the chunks' results."""

from __future__ import annotations

import zlib
from collections.abc import Sequence

import xarray as xr


def record_chunk(rsn: int, n_chunks: int) -> int:
    """The chunk (0 .. n_chunks-1) whose jobs simulate record ``rsn``: a hash of the RSN alone, so a record
    added to a class joins one chunk and no other record moves (``spectra.record_chunks``,
    ``decomposition.database.record_chunks``)."""
    if int(n_chunks) < 1:
        raise ValueError(f"record_chunks {n_chunks}: expected 1 or more chunks")
    return zlib.crc32(f"RSN{int(rsn)}".encode()) % int(n_chunks)


def in_record_order(ds: xr.Dataset, order: Sequence[int], what: str, selection: str) -> xr.Dataset:
    """``ds`` (chunks joined along ``record``) with its records in ``order``; ValueError unless it holds each RSN
    of ``order`` once (``what`` names the chunks, ``selection`` where ``order`` comes from)."""
    have, want = ds["record"].values.tolist(), [int(r) for r in order]
    if sorted(have) != sorted(want):
        raise ValueError(
            f"{what} hold RSN {sorted(set(have) ^ set(want))} that {selection} does not (or the other way round), "
            "or a record twice: rerun the chunks"
        )
    return ds.sel(record=want)


def join_chunks(parts: Sequence[xr.Dataset], dim: str, what: str) -> xr.Dataset:
    """``parts`` joined along ``dim``; everything without ``dim`` must be equal in all (ValueError ``what``)."""
    try:
        return xr.concat(
            list(parts),
            dim=dim,
            data_vars="minimal",
            coords="minimal",
            compat="equals",
            join="exact",
            combine_attrs="override",
        )
    except ValueError as exc:
        raise ValueError(f"{what}: {exc}") from None
