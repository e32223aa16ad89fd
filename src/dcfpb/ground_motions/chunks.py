"""Records as units of work: the chunk of jobs that simulates a record."""

from __future__ import annotations

import zlib


def record_chunk(rsn: int, n_chunks: int) -> int:
    """The chunk (0 .. n_chunks-1) whose jobs simulate record ``rsn``: a hash of the RSN alone, so a record
    added to a class joins one chunk and no other record moves (``spectra.record_chunks``,
    ``decomposition.database.record_chunks``)."""
    if int(n_chunks) < 1:
        raise ValueError(f"spectra.record_chunks {n_chunks}: expected 1 or more")
    return zlib.crc32(f"RSN{int(rsn)}".encode()) % int(n_chunks)
