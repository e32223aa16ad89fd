"""PEER NGA-West2 downloads as delivered: _SearchResults.csv quirks, zips, several downloads, duplicates.

The records are the synthetic AT2 fixtures of tests/data/ under PEER-style file names; the
_SearchResults.csv files follow the layout of PEER's report (criteria block, metadata section,
notes, spectra).
"""

from __future__ import annotations

import json
import logging
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from dcfpb.cli import main
from dcfpb.ground_motions.at2 import read_at2
from dcfpb.ground_motions.config import DEFAULT_CONFIG
from dcfpb.ground_motions.peer import load_peer_pairs

DATA = Path(__file__).parent / "data"
MECH = DEFAULT_CONFIG["mechanism_classes"]
HEADER = (
    "Result ID, Spectral Ordinate, Record Sequence Number, Mean Squared Error, Scale Factor, "
    "Tp-Pulse Period (sec), 5-75% Duration (sec), 5-95% Duration (sec), Arias Intensity (m/sec), "
    "Earthquake Name, Year, Station Name, Magnitude, Mechanism, Rjb (km), Rrup (km), Vs30 (m/sec), "
    "Lowest Useable Frequency (Hz), Initial-search Scale Factor, Horizontal-1 Acc. Filename, "
    "Horizontal-2 Acc. Filename, Vertical Acc. Filename,,,,"
)


def _row(i, rsn, scale, tp, event, station, mech, rjb, files):
    h1, h2, v = files
    return (
        f'{i}, SRSS,{rsn},0.2,{scale}, {tp},21.7,27.1,2.3," ""{event}""",1992," ""{station}""",7.28, {mech},'
        f"{rjb},{rjb},379.32,0.07,1.5, {h1}, {h2} , {v}  ,,,,"
    )


def search_results(rows: list[str]) -> str:
    return (
        "\n".join(
            [
                " PEER Ground Motion Database, Time Series Search Report -- NGA-West2 -- 2026-12-01,,,,",
                ",,,,",
                " -- Summary of PEER Ground Motion Database Search Criteria --,,,,",
                "Magnitude Min:,6.5,,,,",
                "Rjb Max (km):,60,,,,",
                "Pulse:,Any,,,,",
                ",,,,",
                " -- Summary of Metadata of Selected Records --,,,,",
                HEADER,
                *rows,
                ",,,,",
                " These records were obtained from the NGA-West2 On-Line Ground-Motion Database Tool,,,,",
                " These records are UNSCALED, AS RECORDED,,,,",
                ",,,,",
                " -- Scaled Spectra used in Search & Scaling --,,,,",
                "Period (sec),Target pSa (g),Arithmetic Mean pSa (g),,",
                "0.01,0.74,0.66,,",
            ]
        )
        + "\n"
    )


def _at2_pair(folder: Path, rsn: int) -> tuple[str, str, str]:
    names = (f"RSN{rsn}_SYNTH_000.AT2", f"RSN{rsn}_SYNTH_090.AT2", f"RSN{rsn}_SYNTH-UP.AT2")
    shutil.copy(DATA / "SYNTH990001_A.AT2", folder / names[0])
    shutil.copy(DATA / "SYNTH990001_B.AT2", folder / names[1])
    return names  # the vertical file is listed, never downloaded


@pytest.fixture()
def downloads(tmp_path):
    """peer/ with an unpacked download (990001, 990002) and a zip (990002 again, 990003)."""
    root = tmp_path / "peer"
    a = root / "PEERNGARecords_Unscaled(1)"
    a.mkdir(parents=True)
    rows_a = [
        _row(1, 990001, 1.4457, "-", "Synthetic_ Event", "Station A", "strike slip", 5.0, _at2_pair(a, 990001)),
        _row(2, 990002, 2.0, "2.5", "Synthetic_ Event", "Station B", "Reverse Oblique", 45.0, _at2_pair(a, 990002)),
    ]
    (a / "_SearchResults.csv").write_text(search_results(rows_a))
    stage = tmp_path / "zipstage"
    stage.mkdir()
    rows_b = [
        _row(1, 990002, 2.0, "2.5", "Synthetic_ Event", "Station B", "Reverse Oblique", 12.0, _at2_pair(stage, 990002)),
        _row(2, 990003, 0.5, "-", "Other", "Station C", "normal", 20.0, _at2_pair(stage, 990003)),
    ]
    (stage / "_SearchResults.csv").write_text(search_results(rows_b))
    with zipfile.ZipFile(root / "PEERNGARecords_Unscaled(2).zip", "w") as zf:
        for f in sorted(stage.iterdir()):
            if not f.name.endswith("-UP.AT2"):
                zf.write(f, f.name)
    return root


def test_a_folder_of_downloads_is_read_as_delivered(downloads, caplog):
    with caplog.at_level(logging.WARNING):
        pairs = load_peer_pairs(downloads, "metadata.csv", MECH)
    by_rsn = {p.rsn: p for p in pairs}
    assert sorted(by_rsn) == [990001, 990002, 990003]
    assert "990002" in caplog.text and "kept once" in caplog.text
    m1, m2 = by_rsn[990001].meta, by_rsn[990002].meta
    assert m1["event"] == "Synthetic_ Event" and m1["station"] == "Station A"  # PEER's doubled quotes removed
    assert np.isnan(m1["Tp_s"]) and m1["pulse"] == 0  # '-' = no pulse
    assert m2["Tp_s"] == 2.5 and m2["pulse"] == 1 and m2["mechanism"] == "Reverse Oblique"
    assert m2["Rjb_km"] == 45.0  # the first download in path order wins
    assert m1["peer_scale_factor"] == pytest.approx(1.4457)
    assert by_rsn[990003].meta["source_set"] == "PEERNGARecords_Unscaled(2).zip"
    # used as recorded: the scale factor is reported, not applied
    rec = read_at2(DATA / "SYNTH990001_A.AT2")
    assert np.abs(by_rsn[990001].acc_a_g).max() == pytest.approx(np.abs(rec.acc_g).max())


def test_scale_factor_applied_only_when_asked(downloads):
    plain = {p.rsn: p for p in load_peer_pairs(downloads, "metadata.csv", MECH)}
    scaled = {p.rsn: p for p in load_peer_pairs(downloads, "metadata.csv", MECH, apply_scale_factor=True)}
    for rsn, f in ((990001, 1.4457), (990003, 0.5)):
        assert np.allclose(scaled[rsn].acc_a_g, f * plain[rsn].acc_a_g)
        assert f"scaled by PEER's factor {f:g}" in scaled[rsn].meta["note"]


def test_one_zip_and_the_cli(downloads, tmp_path, capsys):
    out = tmp_path / "peer.nc"
    zip_path = downloads / "PEERNGARecords_Unscaled(2).zip"
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(zip_path), "--out", str(out)]) == 0
    with xr.open_dataset(out) as ds:
        assert sorted(int(r) for r in ds["record"].values) == [990002, 990003]
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(downloads), "--out", str(out)]) == 0
    with xr.open_dataset(out) as ds:
        assert sorted(int(r) for r in ds["record"].values) == [990001, 990002, 990003]


def test_a_metadata_csv_still_takes_precedence(downloads):
    (downloads / "metadata.csv").write_text(
        "RSN,file_c1,file_c2,M,mechanism,Rjb_km,Vs30_m_s,Tp_s,event,station\n"
        "990009,PEERNGARecords_Unscaled(1)/RSN990001_SYNTH_000.AT2,PEERNGARecords_Unscaled(1)/RSN990001_SYNTH_090.AT2,"
        "7.0,strike slip,5,400,,hand,written\n"
    )
    assert [p.rsn for p in load_peer_pairs(downloads, "metadata.csv", MECH)] == [990009]


def test_defects_name_the_download_line_and_peer_column(downloads, tmp_path, capsys):
    csv_path = downloads / "PEERNGARecords_Unscaled(1)" / "_SearchResults.csv"
    (downloads / "PEERNGARecords_Unscaled(1)" / "RSN990002_SYNTH_090.AT2").unlink()
    out = tmp_path / "x.nc"
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(downloads), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{csv_path}:11: column 'Horizontal-2 Acc. Filename': AT2 file 'RSN990002_SYNTH_090.AT2' not found" in err
    assert not out.exists()
    text = csv_path.read_text().replace(",5.0,5.0,", ",five,five,")
    csv_path.write_text(text)
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(downloads), "--out", str(out)]) == 2
    assert f"{csv_path}:10: column 'Rjb (km)': expected a Joyner-Boore distance in km" in capsys.readouterr().err
    csv_path.write_text(text.replace("Rjb (km)", "Distance"))
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(downloads), "--out", str(out)]) == 2
    assert "metadata table lacks column(s) 'Rjb (km)'" in capsys.readouterr().err


def test_a_zip_without_search_results_is_refused(tmp_path, capsys):
    bad = tmp_path / "records.zip"
    with zipfile.ZipFile(bad, "w") as zf:
        zf.writestr("RSN1_X.AT2", "x")
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(bad), "--out", str(tmp_path / "x.nc")]) == 2
    assert "no _SearchResults.csv inside" in capsys.readouterr().err


def _thesis_rsns(table: str) -> list[int]:
    import csv

    rows = csv.DictReader(open(Path(__file__).resolve().parents[1] / f"src/dcfpb/data/thesis/thesis_table_{table}.csv"))
    return [
        int(r.get("rsn") or r.get("rsn_guess"))
        for r in rows
        if (r.get("rsn") or r.get("rsn_guess") or "").isdigit() and r.get("peer_record") != "no"
    ]


def _shipped_rsns() -> set[int]:
    import csv

    path = Path(__file__).resolve().parents[1] / "data/raw/nga_west2/SOURCES.csv"
    return {int(r["rsn"]) for r in csv.DictReader(open(path))}


@pytest.mark.integration
def test_wanted_lists_missing_thesis_records_until_they_are_downloaded(tmp_path, capsys):
    ld = [r for r in _thesis_rsns("4-6") if r not in _shipped_rsns()]
    assert len(ld) == 3  # FEMA P695 has no Rjb > 30 km record; 3 of the 6 ship in data/raw/nga_west2
    assert main(["gm", "wanted", "--class", "LD", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [w["rsn"] for w in out["records"]] == ld
    assert out["rsn_list"] == ",".join(map(str, ld))
    assert all(w["tables"] == ["4-6"] and w["classes"] == ["LD"] for w in out["records"])
    # download the first one (synthetic AT2s standing in for it, Rjb 45 km): it is no longer wanted
    folder = tmp_path / "peer" / "PEERNGARecords_Unscaled"
    folder.mkdir(parents=True)
    row = _row(1, ld[0], 1.0, "-", "Loma Prieta", "Palo Alto", "reverse oblique", 45.0, _at2_pair(folder, ld[0]))
    (folder / "_SearchResults.csv").write_text(search_results([row]))
    nc = tmp_path / "peer.nc"
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(tmp_path / "peer"), "--out", str(nc)]) == 0
    capsys.readouterr()
    assert main(["gm", "wanted", "--class", "LD", "--catalogue", str(nc)]) == 0
    text = capsys.readouterr().out
    assert ",".join(map(str, ld[1:])) in text and f"{ld[0]}," not in text
    assert main(["gm", "wanted", "--table", "4-6", "--class", "NF65"]) == 0
    assert "No thesis record of Table 4-6, class NF65 is missing" in capsys.readouterr().out
    assert main(["gm", "wanted", "--class", "XX"]) == 2


def test_a_bad_scale_factor_names_peer_column(downloads, tmp_path, capsys):
    csv_path = downloads / "PEERNGARecords_Unscaled(1)" / "_SearchResults.csv"
    csv_path.write_text(csv_path.read_text().replace("0.2,1.4457,", "0.2,-1,"))
    assert (
        main(["gm", "ingest", "--source", "peer", "--peer-dir", str(downloads), "--out", str(tmp_path / "x.nc")]) == 2
    )
    assert f"{csv_path}:10: column 'Scale Factor': expected a positive number, got '-1'" in capsys.readouterr().err
