"""Records as units of work: stable record chunks, one-record catalogues gathered into the source's catalogue."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from dcfpb.ground_motions.catalogue import (
    build_catalogue,
    gather_catalogues,
    merge_catalogues,
    open_catalogue,
    write_catalogue,
)
from dcfpb.ground_motions.config import merge_config
from dcfpb.ground_motions.errors import GroundMotionInputError
from dcfpb.ground_motions.pairs import RawPair
from dcfpb.spectra.records import ClassRecords, chunk_members, record_chunk, record_index


def test_a_record_keeps_its_chunk_whatever_else_is_in_the_study():
    """The chunk is a function of the RSN and the chunk count only: adding records moves no other record."""
    few = {rsn: record_chunk(rsn, 8) for rsn in range(1, 200)}
    many = {rsn: record_chunk(rsn, 8) for rsn in range(1, 5000)}
    assert all(many[r] == c for r, c in few.items())
    assert set(many.values()) == set(range(8))
    counts = np.bincount(list(many.values()), minlength=8)
    assert counts.min() > 0.8 * counts.mean(), counts  # spread about evenly
    assert {record_chunk(r, 1) for r in range(1, 50)} == {0}
    with pytest.raises(ValueError, match="record_chunks"):
        record_chunk(1, 0)


def test_the_record_index_partitions_the_cube_records_into_chunks():
    meta = {"duration_s": 10.0}
    cr = ClassRecords(
        members={"NF65": [(101, "a.nc", meta), (102, "a.nc", meta)], "SD": [(201, "b.nc", meta)]},
        thesis_members={"NF65": [(102, "a.nc", meta), (301, "b.nc", meta)]},
        thesis_rsns={"NF65": [102, 301, 999]},
        empty={"LD": "no record with Rjb > 30 km"},
    )
    index = record_index(cr, ["NF65", "SD", "LD"], 3)
    assert index["record"].values.tolist() == [101, 102, 201, 301]  # cube order: classified, then thesis-only
    members = [m for c in range(3) for m in chunk_members(index, c)]
    assert sorted(members) == [(101, "NF65", ""), (102, "NF65", "NF65"), (201, "SD", ""), (301, "", "NF65")]
    assert index["thesis_records_missing"].sel(class_name="NF65").item() == "999"
    assert index.attrs["empty_classes"] == "LD"


def _pair(rsn: int, n: int, seed: int) -> RawPair:
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.01
    a = 0.3 * np.sin(2 * np.pi * t) * np.exp(-t) + 0.01 * rng.standard_normal(n)
    return RawPair(
        rsn=rsn,
        acc_a_g=a,
        acc_b_g=0.5 * a[::-1].copy(),
        dt_s=0.01,
        name_a="a",
        name_b="b",
        meta={"source": "test", "source_set": "synthetic", "event": "e", "station": f"s{rsn}", "M": 6.8},
    )


def test_one_record_catalogues_gather_into_the_catalogue_built_at_once(tmp_path):
    """Records of different lengths and names, written and read back one by one: the gathered catalogue,
    written and read back, equals the one built from all pairs at once (no string cut to the first's width)."""
    cfg = merge_config(None)
    pairs = [_pair(7, 500, 1), _pair(3, 1200, 2), _pair(5, 800, 3)]
    pairs[1].meta["station"] = "a station with a much longer name"
    whole = build_catalogue(pairs, cfg, {"source": "test"})
    parts = []
    for p in pairs:
        write_catalogue(build_catalogue([p], cfg, {"source": "test"}), tmp_path / f"RSN{p.rsn}.nc")
        parts.append(open_catalogue(tmp_path / f"RSN{p.rsn}.nc"))
    write_catalogue(merge_catalogues(parts), tmp_path / "merged.nc")
    write_catalogue(whole.sortby("record"), tmp_path / "whole.nc")
    merged, built = open_catalogue(tmp_path / "merged.nc"), open_catalogue(tmp_path / "whole.nc")
    xr.testing.assert_identical(merged.drop_attrs(deep=False), built.drop_attrs(deep=False))
    assert "a station with a much longer name" in merged["station"].values
    files = [tmp_path / f"RSN{p.rsn}.nc" for p in pairs]
    write_catalogue(gather_catalogues(files), tmp_path / "gathered.nc")  # histories read file by file
    xr.testing.assert_identical(
        open_catalogue(tmp_path / "gathered.nc").drop_attrs(deep=False), merged.drop_attrs(deep=False)
    )
    with pytest.raises(GroundMotionInputError, match="RSN 7 is in parts 0 and 3"):
        merge_catalogues([*parts, parts[0]])
    other = build_catalogue([_pair(9, 300, 4)], {**cfg, "pgd_baseline": "linear_velocity"}, {"source": "test"})
    with pytest.raises(GroundMotionInputError, match="pgd_baseline"):
        merge_catalogues([*parts, other])


def _peer_folder(tmp_path, rsns):
    """A PEER folder of ``rsns``, each the synthetic fixture pair (tests/data) under its own RSN."""
    import shutil

    data = Path(__file__).parent / "data"
    folder = tmp_path / "peer"
    folder.mkdir()
    for f in ("SYNTH990001_A.AT2", "SYNTH990001_B.AT2"):
        shutil.copy(data / f, folder / f)
    head, row = (data / "synthetic_metadata.csv").read_text(encoding="utf-8").splitlines()[:2]
    rows = [row.replace("990001,", f"{rsn},", 1) for rsn in rsns]
    (folder / "metadata.csv").write_text("\n".join([head, *rows]) + "\n", encoding="utf-8")
    return folder


def test_peer_records_read_by_chunk_gather_to_the_catalogue_read_at_once(tmp_path):
    """Each PEER record is read by exactly one chunk job; the chunks' catalogues merge to the one-job catalogue."""
    from dcfpb.ground_motions.peer import record_numbers
    from dcfpb.ground_motions.stage import build_source

    rsns = [990001, 990002, 990003, 990004, 990005]
    cfg = {"peer_dir": str(_peer_folder(tmp_path, rsns))}
    whole = build_source(cfg, "peer")
    assert record_numbers(cfg["peer_dir"], "metadata.csv", {"strike slip": "SS"}) == rsns
    n = 3
    parts = [build_source(cfg, "peer", chunk=(c, n)) for c in range(n)]
    held = [set(p["record"].values.tolist()) for p in parts]
    assert sorted(r for h in held for r in h) == rsns and sum(map(bool, held)) > 1  # each in one chunk only
    assert all(h == {r for r in rsns if record_chunk(r, n) == c} for c, h in enumerate(held))
    gathered = merge_catalogues([p for p in parts if p.sizes["record"]])
    xr.testing.assert_identical(gathered.drop_attrs(), whole.drop_attrs())


def test_a_chunk_is_read_for_the_peer_source_only():
    from dcfpb.ground_motions.stage import build_source

    with pytest.raises(GroundMotionInputError, match="not per chunk"):
        build_source({}, "fema_p695", chunk=(0, 2))
