"""What a fine selection grid ran, per mu0 source: its runs, their time, the mu_n copied from the spectra
cubes and the mu_n of its 2D runs.

Kept as one JSON attribute (``TALLY``) beside the data, so a grid gathered from its record chunks sums its
chunks' tallies and writes the attributes the grid run at once writes (``with_totals``).  Its own module
without numba, for the gather job.
"""

from __future__ import annotations

import json
from collections.abc import Sequence

import xarray as xr

from ..audit.provenance.attributes import required_attr

TALLY = "per_source"
"""Attribute of a fine grid with each mu0 source's runs, times, copied mu_n and 2D mu_n (JSON), the other
attributes are made from."""


def with_tally(ds: xr.Dataset, **update) -> xr.Dataset:
    """``ds`` of one mu0 source with its tally (n_runs, runtime_s, copied_mu_n, full_runs_mu_n) in ``attrs[TALLY]``."""
    tally = {"n_runs": int(ds.attrs["n_runs"]), "runtime_s": float(ds.attrs["runtime_s"]), "full_runs_mu_n": {}}
    tally.update(update)
    tally["copied_mu_n"] = sorted(float(m) for m in tally.get("copied_mu_n", []))
    tally["full_runs_mu_n"] = {c: sorted(float(m) for m in v) for c, v in sorted(tally["full_runs_mu_n"].items())}
    ds.attrs[TALLY] = json.dumps(tally, sort_keys=True)
    return ds


def tallies(fine: xr.Dataset) -> dict[str, dict]:
    """{mu0 source: tally} of a fine grid (``with_tally``)."""
    return json.loads(required_attr(fine, TALLY, "fine selection grid"))


def with_totals(fine: xr.Dataset) -> xr.Dataset:
    """``fine`` with ``full_runs_mu_n``, ``n_runs`` and ``runtime_s`` made from its tally."""
    by_source = tallies(fine)
    by_source = {str(s): by_source[str(s)] for s in fine["mu0_source"].values}  # in the grid's order
    fine.attrs.update(
        full_runs_mu_n=";".join(
            f"{s}: " + ", ".join(f"{c} {' '.join(f'{m:g}' for m in v)}" for c, v in t["full_runs_mu_n"].items())
            for s, t in by_source.items()
        ),
        n_runs=int(sum(t["n_runs"] for t in by_source.values())),
        runtime_s=round(float(sum(t["runtime_s"] for t in by_source.values())), 3),
    )
    return fine


def summed_tallies(parts: Sequence[xr.Dataset]) -> dict[str, dict]:
    """The tally of the grid made of ``parts`` (its record chunks): runs and times summed, mu_n sets joined."""
    out: dict[str, dict] = {}
    for part in parts:
        for source, t in tallies(part).items():
            o = out.setdefault(source, {"n_runs": 0, "runtime_s": 0.0, "copied_mu_n": set(), "full_runs_mu_n": {}})
            o["n_runs"] += int(t["n_runs"])
            o["runtime_s"] += float(t["runtime_s"])
            o["copied_mu_n"] |= set(t["copied_mu_n"])
            for cls, mus in t["full_runs_mu_n"].items():
                o["full_runs_mu_n"].setdefault(cls, set()).update(mus)
    return {
        s: {
            "n_runs": o["n_runs"],
            "runtime_s": round(o["runtime_s"], 3),
            "copied_mu_n": sorted(o["copied_mu_n"]),
            "full_runs_mu_n": {c: sorted(v) for c, v in sorted(o["full_runs_mu_n"].items())},
        }
        for s, o in out.items()
    }
