"""Spectra cells computed once: batch-kernel results keyed by exactly what the kernel reads (section 4.6).

A cell is one bearing under one record: the 1D, 2D and eta_T runs of one row of ``batch.run_batch``. Its result
is a function of the kernel's inputs alone (a row depends on its own job, never on the other jobs of the batch):
the record's samples at the analysis step (C1, C2 in mm/s^2), its heat-kernel table, the bearing's two parameter
vectors (1D, 2D), the friction-law array and the runs asked; and of the machine code that runs it (the code key
of ``dcfpb.spectra.batch`` and everything it imports, numba and numpy versions, the CPU the code is compiled
for). The store keys each cell by all of these, so a job whose inputs changed in part (an edited record, one
more mu_n or selection mu_n) runs only the cells whose key is new and reads the others, bit for bit what the
kernel would return; a change every cell reads (the law, dt, the code, another CPU) makes every key new.

Layout ``<root>/<context>/<record>/<cells>.npz``: context = the machine-code key, record = the record's key,
cells = the sha256 of the cell keys the file holds. A job only adds files, by rename, so jobs running at once
(the periods of one record, SLURM nodes on one file system) never overwrite each other. Root:
``$DCFPB_CELL_STORE``, default ``results/spectra/cells`` (relative to the working directory); ``off`` turns the
store off. Deleting the store is always safe: it costs the cells' run time once.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from . import batch as B

DEFAULT_ROOT = Path("results/spectra/cells")
ENV = "DCFPB_CELL_STORE"


def store_root() -> Path | None:
    """The store's root directory, or None when ``$DCFPB_CELL_STORE`` is ``off``."""
    value = os.environ.get(ENV, "").strip()
    if value.lower() == "off":
        return None
    return Path(value) if value else DEFAULT_ROOT


def open_store() -> CellStore | None:
    """The store at ``store_root()``, or None when it is turned off: what the pipeline's cell jobs use."""
    root = store_root()
    return None if root is None else CellStore(root)


def store_note(store: CellStore | None) -> str:
    """What a job's provenance says of its cells: how many it ran and how many it read from the store."""
    if store is None:
        return "; cell store off: every cell run"
    return f"; cells: {store.computed} run, {store.reused} read from the cell store {store.dir}"


@functools.cache
def context_key() -> str:
    """16-hex key of the machine code that computes a cell: kernel code, numba/numpy, target CPU."""
    from ..audit.kernel_key import module_key
    from ..audit.provenance.record import machine

    text = json.dumps({"batch": module_key("dcfpb.spectra.batch"), "machine": machine()}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def record_keys(packed: dict) -> list[str]:
    """Key of each record of ``packed`` (``batch.pack_records``): its samples and its heat-kernel table."""
    keys = []
    for r, (a0, n) in enumerate(zip(packed["rec_start"], packed["rec_len"], strict=True)):
        h = hashlib.sha256(b"dcfpb spectra record 1\n")
        for part in (packed["ag_x"][a0 : a0 + n], packed["ag_y"][a0 : a0 + n]):
            h.update(np.ascontiguousarray(part, dtype=np.float64).tobytes())
        k = int(packed["k_len"][r])
        for part in (packed["s_all"][r, :k], packed["w_all"][r, :k]):
            h.update(np.ascontiguousarray(part, dtype=np.float64).tobytes())
        keys.append(h.hexdigest()[:32])
    return keys


def cell_keys(record_key: Sequence[str], par_1d: np.ndarray, par_2d: np.ndarray, law: np.ndarray, runs: int):
    """Key of each job: its record's key, its two kernel parameter vectors, the law array and the runs."""
    law_bytes = np.ascontiguousarray(law, dtype=np.float64).tobytes()
    keys = []
    for rec, p1, p2 in zip(record_key, par_1d, par_2d, strict=True):
        h = hashlib.sha256(f"dcfpb spectra cell 1\n{rec}\n{int(runs)}\n".encode())
        h.update(np.ascontiguousarray(p1, dtype=np.float64).tobytes())
        h.update(np.ascontiguousarray(p2, dtype=np.float64).tobytes())
        h.update(law_bytes)
        keys.append(h.hexdigest()[:32])
    return keys


class CellStore:
    """The cells of one context under ``root``; each record's files are read once, when first asked for."""

    def __init__(self, root: str | os.PathLike):
        self.dir = Path(root) / context_key()
        self._cells: dict[str, dict[str, np.ndarray]] = {}
        self.reused = 0
        self.computed = 0

    def _record(self, record: str) -> dict[str, np.ndarray]:
        if record not in self._cells:
            cells: dict[str, np.ndarray] = {}
            folder = self.dir / record
            for f in sorted(folder.glob("*.npz")) if folder.is_dir() else ():
                try:
                    with np.load(f, allow_pickle=False) as z:
                        keys, rows = z["keys"], z["rows"]
                except (OSError, ValueError, KeyError):
                    continue  # files appear whole (rename): one that fails to load is damaged, its cells run again
                if rows.shape == (keys.size, B.N_OUT):
                    cells.update(zip(keys.tolist(), rows, strict=True))
            self._cells[record] = cells
        return self._cells[record]

    def get(self, record: str, cell: str) -> np.ndarray | None:
        return self._record(record).get(cell)

    def put(self, record: str, cells: dict[str, np.ndarray]) -> None:
        """Add ``cells`` (cell key -> result row) of ``record``: one new file, written under a temporary name."""
        if not cells:
            return
        keys = sorted(cells)
        name = hashlib.sha256("\n".join(keys).encode()).hexdigest()[:32]
        folder = self.dir / record
        folder.mkdir(parents=True, exist_ok=True)
        final = folder / f"{name}.npz"
        if not final.exists():
            fd, tmp = tempfile.mkstemp(dir=folder, prefix=".", suffix=".npz")
            try:
                with os.fdopen(fd, "wb") as fh:
                    np.savez(fh, keys=np.array(keys), rows=np.stack([cells[k] for k in keys]))
                os.replace(tmp, final)
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
        self._record(record).update(cells)


def run_batch_stored(
    store: CellStore | None,
    record_key: Sequence[str],
    packed: dict,
    job_rec,
    models,
    dt_s: float,
    runs: int,
    models_2d=None,
) -> tuple[np.ndarray, np.ndarray]:
    """``batch.run_batch`` with the cells ``store`` holds read from it and the others run and added to it:
    (results, which jobs the kernel ran).

    record_key: ``record_keys(packed)``; store None: every cell is run (``run_batch`` itself)."""
    inputs = B.kernel_inputs(packed, job_rec, models, dt_s, runs, models_2d)
    if inputs is None:
        return np.zeros((0, B.N_OUT)), np.zeros(0, dtype=bool)
    job_rec, par1, par2, law = inputs
    if store is None:
        return B.run_kernel(packed, job_rec, par1, par2, law, runs), np.ones(job_rec.size, dtype=bool)
    recs = [record_key[r] for r in job_rec]
    keys = cell_keys(recs, par1, par2, law, runs)
    out = np.full((job_rec.size, B.N_OUT), np.nan)
    ran = np.zeros(job_rec.size, dtype=bool)
    for j, (rec, key) in enumerate(zip(recs, keys, strict=True)):
        row = store.get(rec, key)
        if row is None:
            ran[j] = True
        else:
            out[j] = row
    if ran.any():
        out[ran] = B.run_kernel(packed, job_rec[ran], par1[ran], par2[ran], law, runs)
        by_record: dict[str, dict[str, np.ndarray]] = {}
        for j in np.flatnonzero(ran):
            by_record.setdefault(recs[j], {})[keys[j]] = out[j]
        for rec, cells in by_record.items():
            store.put(rec, cells)
    store.computed += int(ran.sum())
    store.reused += int(job_rec.size - ran.sum())
    return out, ran
