"""The shipped NGA-West2 thesis records (data/raw/nga_west2, ingest source nga_west2).

Header variants of the real files, a truncated file refused before any catalogue is written,
metadata taken from the thesis tables only, and `dcfpb gm wanted` with the shipped records.
"""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from dcfpb.cli import main
from dcfpb.ground_motions.at2 import AT2FormatError, parse_at2
from dcfpb.ground_motions.catalogue import build_catalogue, catalogue_rows
from dcfpb.ground_motions.config import merge_config
from dcfpb.ground_motions.errors import GroundMotionInputError
from dcfpb.ground_motions.nga_west2 import load_nga_west2_pairs, read_sources

REPO = Path(__file__).resolve().parents[1]
NGA = REPO / "data" / "raw" / "nga_west2"
TABLES = REPO / "src" / "dcfpb" / "data" / "thesis"

HEADER = "PEER NGA STRONG MOTION DATABASE RECORD{eol}Kobe Japan, 1/16/1995, Takatori, 0{eol}" + (
    "ACCELERATION TIME SERIES IN UNITS OF G{eol}"
)


@pytest.mark.parametrize(
    "npts_line, eol",
    [
        ("NPTS=      6, DT=   .0100 SEC", "\n"),
        ("NPTS=      6  DT=   .0100 SEC,", "\r\n"),  # no comma after NPTS, CRLF (RSN 1120, 6906, ...)
        ("NPTS =      6 , DT =   .0100 SEC ,", "\n"),  # spaces around '=' (RSN 1106)
        ("NPTS =      6 , DT =   .0100 SEC ,", "\r\n"),
    ],
)
def test_header_variants_give_the_same_record(npts_line, eol):
    values = "  .1E-02  -.2E-02  .3E-02  -.4E-02  .5E-02{eol}  -.6E-02{eol}"
    rec = parse_at2(HEADER.format(eol=eol) + npts_line + eol + values.format(eol=eol), "x.AT2")
    assert rec.npts == 6
    assert rec.dt_s == pytest.approx(0.01)
    np.testing.assert_allclose(rec.acc_g, [1e-3, -2e-3, 3e-3, -4e-3, 5e-3, -6e-3])
    assert rec.event_line == "Kobe Japan, 1/16/1995, Takatori, 0"  # no stray '\r'


def test_every_shipped_file_matches_its_header_and_sources_csv():
    sources = read_sources(NGA)
    assert len(sources) == 17 and all(len(c) == 2 for c in sources.values())
    quirks = set()
    for comps in sources.values():
        for c in comps:
            raw = (NGA / c["component_file"]).read_bytes()
            line4 = raw.splitlines()[3].decode()
            if b"\r\n" in raw:
                quirks.add("crlf")
            if "NPTS =" in line4:
                quirks.add("spaced")
            if "," not in line4.split("DT")[0]:
                quirks.add("no_comma")
            rec = parse_at2(raw.decode(), c["component_file"])
            assert rec.npts == c["npts"] and rec.dt_s == pytest.approx(c["dt"])
    assert quirks == {"crlf", "spaced", "no_comma"}  # the real files exercise every variant


def test_ingest_takes_the_metadata_from_the_thesis_tables():
    pairs = {p.rsn: p for p in load_nga_west2_pairs(NGA, TABLES)}
    assert sorted(pairs) == sorted(read_sources(NGA))
    with open(TABLES / "thesis_table_4-6.csv", newline="") as fh:
        t46 = {int(r["rsn"]): r for r in csv.DictReader(fh)}
    m = pairs[738].full_meta()
    assert m["M"] == float(t46[738]["M"]) and m["Rjb_km"] == float(t46[738]["rjb_km"])
    assert m["Vs30_m_s"] == float(t46[738]["vs30_m_s"]) and np.isnan(m["Tp_s"]) and m["pulse"] == 0
    assert pairs[180].full_meta()["Tp_s"] == 4.13 and pairs[180].full_meta()["pulse"] == 1
    # RSN 1549 (TC1): the thesis prints no magnitude, mechanism or Vs30 -> left empty, no class
    tc1 = pairs[1549].full_meta()
    assert np.isnan(tc1["M"]) and np.isnan(tc1["Vs30_m_s"]) and tc1["mechanism"] == ""
    assert tc1["Rjb_km"] == 2.0 and tc1["station"] == "TCU129"
    rows = {r["rsn"]: r for r in catalogue_rows(build_catalogue(list(pairs.values()), merge_config(None)))}
    assert rows[1549]["class"] is None
    got = {cls: sorted(r for r, row in rows.items() if row["class"] == cls) for cls in ("NF65", "SD", "LD")}
    assert got == {"NF65": [180, 1044, 1106, 1120], "SD": [1506, 1536, 6952, 6966], "LD": [731, 738, 786]}


@pytest.fixture()
def nga_copy(tmp_path):
    d = tmp_path / "nga_west2"
    d.mkdir()
    for f in NGA.iterdir():
        if f.name.startswith("RSN143_") or f.name.startswith("RSN1044_"):
            shutil.copy(f, d / f.name)
    with open(NGA / "SOURCES.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r["rsn"] in ("143", "1044")]
    with open(d / "SOURCES.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return d


def test_truncated_file_is_refused_with_one_line_and_no_catalogue(nga_copy, tmp_path, capsys):
    f = nga_copy / "RSN143_TABAS_TAB-L1.AT2"
    lines = f.read_text().splitlines()
    f.write_text("\n".join(lines[:200]) + "\n")  # 196 lines of 5 values: 980 of 1650
    with pytest.raises(AT2FormatError, match=r"RSN143_TABAS_TAB-L1\.AT2:\d+: truncated file.*NPTS=1650.*980 values"):
        load_nga_west2_pairs(nga_copy, TABLES)
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"ground_motions": {"nga_west2_dir": str(nga_copy)}}))
    out = tmp_path / "cat.nc"
    assert main(["gm", "ingest", "--source", "nga_west2", "--config", str(cfg), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "RSN143_TABAS_TAB-L1.AT2" in err[0] and "1650" in err[0] and "980" in err[0]
    assert not out.exists()


def test_file_disagreeing_with_sources_csv_is_refused(nga_copy):
    text = (nga_copy / "SOURCES.csv").read_text().replace(",1650,", ",1651,", 1)
    (nga_copy / "SOURCES.csv").write_text(text)
    with pytest.raises(GroundMotionInputError, match=r"TAB-.1\.AT2: 1650 values .* NPTS 1651"):
        load_nga_west2_pairs(nga_copy, TABLES)


def test_ingest_of_a_small_folder(nga_copy, tmp_path, capsys):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"ground_motions": {"nga_west2_dir": str(nga_copy)}}))
    out = tmp_path / "cat.nc"
    assert main(["gm", "ingest", "--source", "nga_west2", "--config", str(cfg), "--out", str(out)]) == 0
    assert "NF65 1" in capsys.readouterr().out  # RSN 1044 (Table 4-2); RSN 143 is NF70


def test_wanted_lists_only_the_records_still_missing(capsys, tmp_path):
    assert main(["gm", "wanted", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert sorted(int(r) for r in res["rsn_list"].split(",")) == [573, 832, 838, 5482, 5664]
    assert sorted(o["id"] for o in res["not_in_peer"]) == ["TIM", "TSD"]
    cfg = {"ground_motions": {"sources": ["fema_p695"]}}  # without the shipped records: 22 missing, as before
    (tmp_path / "fema.yaml").write_text(yaml.safe_dump(cfg))
    assert main(["gm", "wanted", "--json", "--config", str(tmp_path / "fema.yaml")]) == 0
    assert len(json.loads(capsys.readouterr().out)["rsn_list"].split(",")) == 22


def test_availability_names_the_records_still_missing(tmp_path):
    from dcfpb.ground_motions.catalogue import write_catalogue
    from dcfpb.ground_motions.record import embedded_catalogue
    from dcfpb.ground_motions.stage import build_source, run_availability

    fema, nga = tmp_path / "fema.nc", tmp_path / "nga.nc"
    write_catalogue(embedded_catalogue(), fema)
    write_catalogue(build_source({}, "nga_west2"), nga)
    md, out_csv = tmp_path / "a.md", tmp_path / "a.csv"
    rows = run_availability({"thesis_tables_dir": str(TABLES)}, [str(fema), str(nga)], str(md), str(out_csv))
    line = next(x for x in md.read_text().splitlines() if x.startswith("Thesis records still missing"))
    for rsn in (5482, 5664, 832, 838, 573):
        assert f"RSN {rsn} " in line
    assert "TSD" in line and "TIM" in line and "1106" not in line and "1549" not in line
    jkb = [r for r in rows if r["kind"] == "thesis_record" and r["thesis_id"] in ("JKB", "TC1")]
    assert jkb and {r["status"] for r in jkb} == {"present"}
