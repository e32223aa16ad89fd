"""Ground-motion I/O: AT2 parser, user PEER folder, catalogue netCDF, CLI, availability report.

The AT2 files under tests/data/ are synthetic (see tests/data/README.md).
"""

from __future__ import annotations

import csv
import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from dcfpb import thesis
from dcfpb.cli import main
from dcfpb.ground_motions import AT2FormatError, load_record, read_at2
from dcfpb.ground_motions.at2 import parse_at2
from dcfpb.ground_motions.config import DEFAULT_CONFIG, merge_config
from dcfpb.ground_motions.record import embedded_catalogue
from dcfpb.ground_motions.stage import run_availability, run_ingest

DATA = Path(__file__).parent / "data"
REPO = Path(__file__).resolve().parents[1]
AT2_A = DATA / "SYNTH990001_A.AT2"


@pytest.fixture()
def peer_dir(tmp_path):
    d = tmp_path / "peer"
    d.mkdir()
    for f in ("SYNTH990001_A.AT2", "SYNTH990001_B.AT2"):
        shutil.copy(DATA / f, d / f)
    shutil.copy(DATA / "synthetic_metadata.csv", d / "metadata.csv")
    return d


@pytest.fixture(scope="module")
def fema_nc(tmp_path_factory):
    out = tmp_path_factory.mktemp("gm") / "fema_p695.nc"
    run_ingest({}, str(out))
    return out


# --- AT2 parser -------------------------------------------------------------------------------


def test_parse_synthetic_fixture():
    rec = read_at2(AT2_A)
    assert rec.npts == 400 and rec.dt_s == pytest.approx(0.01)
    assert "SYNTHETIC" in rec.title
    assert np.max(np.abs(rec.acc_g)) == pytest.approx(0.30, rel=0.02)


def test_parse_nga_west1_header_and_fortran_exponent():
    text = "t\nev\nACCELERATION TIME SERIES IN UNITS OF G\n   3    0.01000    NPTS, DT\n 1.0D-02 -2.0E-02 .5\n"
    rec = parse_at2(text)
    np.testing.assert_allclose(rec.acc_g, [0.01, -0.02, 0.5])


def _lines():
    return AT2_A.read_text().splitlines(keepends=True)


MALFORMED = {
    "truncated_values": (lambda L: L[:-3], r":\d+: truncated file: header line 4 says NPTS=400 but only 385 values"),
    "truncated_header": (lambda L: L[:2], r":2: truncated file: expected 4 header lines"),
    "bad_units": (
        lambda L: L[:2] + ["VELOCITY TIME SERIES IN UNITS OF CM/S\n"] + L[3:],
        r":3: bad header: expected 'ACCELERATION",
    ),
    "bad_npts_line": (
        lambda L: L[:3] + ["NPTS= abc, DT= 0.01 SEC\n"] + L[4:],
        r":4: bad header: expected 'NPTS= <integer>",
    ),
    "zero_dt": (lambda L: L[:3] + ["NPTS=   400, DT= 0.0000 SEC\n"] + L[4:], r":4: bad header: expected DT > 0"),
    "npts_mismatch": (lambda L: L + ["  1.0E-03\n"], r":4: NPTS mismatch: header says NPTS=400 but 401 values"),
    "non_numeric": (
        lambda L: L[:10] + [L[10].replace("E", "X", 1)] + L[11:],
        r":11: non-numeric value .*expected a number",
    ),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_at2_errors_name_file_line_and_expectation(tmp_path, case):
    edit, pattern = MALFORMED[case]
    bad = tmp_path / f"{case}.AT2"
    bad.write_text("".join(edit(_lines())))
    with pytest.raises(AT2FormatError, match=pattern) as exc:
        read_at2(bad)
    assert str(exc.value).startswith(str(bad) + ":")


# --- user-supplied PEER folder through the CLI ------------------------------------------------


def test_peer_ingest_roundtrip(peer_dir, tmp_path, capsys):
    out = tmp_path / "out" / "peer.nc"
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(peer_dir), "--out", str(out)]) == 0
    assert "NF70 1" in capsys.readouterr().out
    assert main(["gm", "list", "--catalogue", str(out), "--json"]) == 0
    objs = json.loads(capsys.readouterr().out)
    assert len(objs) == 1 and objs[0]["rsn"] == 990001
    assert objs[0]["class"] == "NF70"  # M exactly 7.0 -> upper band
    rec = load_record(990001, str(out))
    assert rec.pgv_c1_mm_s >= rec.pgv_c2_mm_s and rec.acc_c1_g.size == 400
    assert rec.metadata["source"] == "peer" and rec.metadata["pulse"] == 0


def _csv_with(peer_dir: Path, **changes):
    path = peer_dir / "metadata.csv"
    rows = list(csv.DictReader(path.open()))
    header = list(rows[0])
    for key, value in changes.items():
        if value is None:
            header.remove(key)
            rows[0].pop(key)
        else:
            rows[0][key] = value
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, header)
        w.writeheader()
        w.writerows(rows)


BAD_INPUTS = {
    "missing_column": (dict(Vs30_m_s=None), r"metadata.csv:1: missing column\(s\) Vs30_m_s: expected header"),
    "non_numeric_M": (dict(M="seven"), r"metadata.csv:2: column 'M': expected a moment magnitude .* got 'seven'"),
    "bad_rsn": (dict(RSN="12a"), r"metadata.csv:2: column 'RSN': expected a positive integer"),
    "bad_mechanism": (dict(mechanism="sideways"), r"column 'mechanism': unknown fault mechanism 'sideways'"),
    "missing_file": (dict(file_c2="NOPE.AT2"), r"column 'file_c2': AT2 file 'NOPE.AT2' not found"),
    "negative_Rjb": (
        dict(Rjb_km="-5"),
        r"metadata.csv:2: column 'Rjb_km': expected a Joyner-Boore distance in km "
        r"\(number >= 0\), got '-5'",
    ),
    "zero_Vs30": (
        dict(Vs30_m_s="0"),
        r"metadata.csv:2: column 'Vs30_m_s': expected Vs30 in m/s \(number > 0\), got '0'",
    ),
    "same_file": (
        dict(file_c2="SYNTH990001_A.AT2"),
        r"metadata.csv:2: column 'file_c2': same AT2 file as file_c1 "
        r"\('SYNTH990001_A.AT2'\): expected the other horizontal component",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_INPUTS) + ["truncated_at2"])
def test_bad_peer_inputs_exit_2_and_leave_no_file(peer_dir, tmp_path, capsys, case):
    if case == "truncated_at2":
        text = (peer_dir / "SYNTH990001_B.AT2").read_text().splitlines(keepends=True)
        (peer_dir / "SYNTH990001_B.AT2").write_text("".join(text[:20]))
        pattern = r"SYNTH990001_B.AT2:20: truncated file"
    else:
        changes, pattern = BAD_INPUTS[case]
        _csv_with(peer_dir, **changes)
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    rc = main(["gm", "ingest", "--source", "peer", "--peer-dir", str(peer_dir), "--out", str(out_dir / "peer.nc")])
    err = capsys.readouterr().err
    assert rc == 2
    assert len(err.strip().splitlines()) == 1
    assert re.search(pattern, err), err
    assert list(out_dir.iterdir()) == []


def test_duplicate_rsn_and_missing_csv(peer_dir, tmp_path, capsys):
    path = peer_dir / "metadata.csv"
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines + [lines[1]]) + "\n")
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(peer_dir), "--out", str(tmp_path / "x.nc")]) == 2
    assert "metadata.csv:3: column 'RSN': duplicate RSN 990001 (first on line 2)" in capsys.readouterr().err
    path.unlink()
    assert main(["gm", "ingest", "--source", "peer", "--peer-dir", str(peer_dir), "--out", str(tmp_path / "x.nc")]) == 2
    assert "metadata CSV not found" in capsys.readouterr().err
    assert not (tmp_path / "x.nc").exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["gm", "ingest", "--out", "{folder}"],
        ["gm", "ingest", "--out", "{blocker}/peer.nc"],
        ["gm", "availability", "--catalogue", "{tmp}/x.nc", "--md", "{folder}", "--csv", "{tmp}/a.csv"],
        ["gm", "availability", "--catalogue", "{tmp}/x.nc", "--md", "{tmp}/a.md", "--csv", "{blocker}/a.csv"],
    ],
)
def test_output_paths_checked_before_anything_is_read(tmp_path, capsys, argv):
    folder, blocker = tmp_path / "folder", tmp_path / "blocker"
    folder.mkdir()
    blocker.write_text("")
    argv = [a.format(folder=folder, blocker=blocker, tmp=tmp_path) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert (
        f"{folder}: is a directory; expected the name of a file to write" in err[0]
        or f"{blocker} is a file, not a directory" in err[0]
    ), err
    assert list(folder.iterdir()) == [] and sorted(p.name for p in tmp_path.iterdir()) == ["blocker", "folder"]


def test_component_dt_mismatch_is_resampled_to_the_finer_step(peer_dir):
    from dcfpb.ground_motions.peer import load_peer_pairs

    b = peer_dir / "SYNTH990001_B.AT2"
    lines = b.read_text().splitlines(keepends=True)
    vals = np.array([float(v) for line in lines[4:] for v in line.split()])[::2]  # every 2nd sample at 0.02 s
    from dcfpb.ground_motions.at2 import format_at2

    b.write_text(format_at2(vals, 0.02, lines[0].strip(), lines[1].strip()))
    (pair,) = load_peer_pairs(peer_dir, "metadata.csv", DEFAULT_CONFIG["mechanism_classes"])
    assert pair.dt_s == pytest.approx(0.01) and "interpolated" in pair.meta["note"]
    assert pair.acc_b_g.size == 399


# --- catalogue netCDF ---------------------------------------------------------------------------


def test_catalogue_netcdf_layout(fema_nc):
    with xr.open_dataset(fema_nc) as ds:
        assert ds["acc"].dims == ("record", "component", "time")
        assert list(ds["component"].values) == ["C1", "C2"]
        assert ds.sizes["record"] == 50
        for name, var in ds.variables.items():
            if name != "time":
                assert "units" in var.attrs and "long_name" in var.attrs, name
        assert "fema-p695" in ds.attrs["source_package"]
        assert ds.attrs["source_variable"] == "RecordedAcceleration (unscaled)"
    assert not [p for p in fema_nc.parent.iterdir() if p.name.endswith(".tmp")]


def test_failed_write_leaves_no_file(tmp_path, monkeypatch):
    from dcfpb.ground_motions.catalogue import write_catalogue

    def broken(self, path, **kw):
        Path(path).write_bytes(b"half")
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    with pytest.raises(OSError):
        write_catalogue(embedded_catalogue().isel(record=[0]), tmp_path / "x.nc")
    assert list(tmp_path.iterdir()) == []


def test_load_record_from_file_equals_embedded(fema_nc):
    a, b = load_record(1111, str(fema_nc)), load_record(1111)
    np.testing.assert_array_equal(a.acc_c1_g, b.acc_c1_g)
    assert a.metadata.keys() == b.metadata.keys()
    for k, v in a.metadata.items():
        assert v == b.metadata[k] or (v != v and b.metadata[k] != b.metadata[k]), k
    with pytest.raises(ValueError, match=f"dcfpb gm list --catalogue {fema_nc}"):
        load_record(5, str(fema_nc))


def test_a_record_read_from_a_catalogue_file_reads_its_own_history_only(fema_nc):
    """The catalogue a job caches holds the metadata, not every record's history: a job reading a few records
    of a large catalogue reads those; each equals the record in the catalogue, every sample of both components."""
    from dcfpb.ground_motions.record import get_catalogue

    cached = get_catalogue(str(fema_nc))
    assert "acc" not in cached.variables and cached.sizes["record"] > 1
    full = embedded_catalogue()
    for rsn in (int(full["record"].values[0]), int(full["record"].values[-1])):
        a, b = load_record(rsn, str(fema_nc)), load_record(rsn)
        assert a.acc_c1_g.shape == b.acc_c1_g.shape and a.acc_c2_g.shape == b.acc_c2_g.shape
        np.testing.assert_array_equal(a.acc_c1_g, b.acc_c1_g)
        np.testing.assert_array_equal(a.acc_c2_g, b.acc_c2_g)


# --- CLI list/show ------------------------------------------------------------------------------


def test_gm_list_json(capsys):
    assert main(["gm", "list", "--json"]) == 0
    objs = json.loads(capsys.readouterr().out)
    assert len(objs) == 50
    for o in objs:
        assert {"rsn", "class", "event", "station", "M", "Rjb_km", "pgv_c1_mm_s"} <= set(o)
    assert [o["class"] for o in objs if o["rsn"] == 68] == [None]
    assert main(["gm", "list", "--class", "NF70", "--json"]) == 0
    assert sorted(o["rsn"] for o in json.loads(capsys.readouterr().out)) == [825, 828, 829, 879, 1605]


def test_gm_list_with_config_reclassifies(tmp_path, capsys):
    cfg = tmp_path / "config.yaml"
    cfg.write_text(yaml.safe_dump({"ground_motions": {"filters": {"M_min": 7.0}}}))
    assert main(["gm", "list", "--config", str(cfg), "--class", "NF65", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == []


def test_gm_cli_user_errors(capsys):
    assert main(["gm", "list", "--class", "NF99"]) == 2
    assert "expected one of NF65, NF70, NF75, SD, LD" in capsys.readouterr().err
    assert main(["gm", "show", "424242"]) == 2
    assert "unknown RSN 424242" in capsys.readouterr().err
    assert main(["gm", "list", "--catalogue", "/nonexistent/x.nc"]) == 2
    assert "catalogue not found" in capsys.readouterr().err


def test_gm_show(capsys):
    assert main(["gm", "show", "960", "--json"]) == 0
    meta = json.loads(capsys.readouterr().out)
    assert meta["station"] == "Canyon Country-WLC" and meta["class"] == "SD" and meta["Tp_s"] is None


# --- availability report ------------------------------------------------------------------------


def test_availability_report(fema_nc, tmp_path):
    md, out_csv = tmp_path / "rep" / "availability.md", tmp_path / "rep" / "availability.csv"
    rows = run_availability({"thesis_tables_dir": str(thesis.DATA_DIR)}, str(fema_nc), str(md), str(out_csv))
    assert md.is_file() and out_csv.is_file()
    status = {(r["table"], str(r["thesis_id"])): r["status"] for r in rows if r["kind"] == "thesis_record"}
    assert status[("4-2", "182")] == "present" and status[("4-2", "180")] == "missing"
    assert status[("2-4", "TSD")] == "not_in_peer" and status[("3-1", "M1")] == "artificial"
    assert status[("2-4", "KNA")] == "present" and status[("2-4", "JKB")] == "missing"
    assert all(s == "missing" for (t, _), s in status.items() if t in ("4-5", "4-6"))
    (ld,) = [r for r in rows if r["class"] == "LD" and r["kind"].startswith("class_")]
    assert ld["kind"] == "class_empty" and "Rjb" in ld["detail"]
    assert "### LD: EMPTY" in md.read_text()
    sd = [r for r in rows if r["kind"] == "class_member" and r["class"] == "SD"]
    assert len(sd) == 16 and all(r["role"] == "substitute" for r in sd)


def test_availability_cli_bad_catalogue_leaves_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.nc"
    bad.write_text("not netcdf")
    rc = main(
        [
            "gm",
            "availability",
            "--catalogue",
            str(bad),
            "--md",
            str(tmp_path / "a.md"),
            "--csv",
            str(tmp_path / "a.csv"),
        ]
    )
    assert rc == 2 and "not a readable netCDF catalogue" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.nc"]


# --- config -------------------------------------------------------------------------------------


def test_ingest_defaults_come_from_the_pipeline_schema():
    import jsonschema

    from dcfpb.audit.config_schema import section_schema

    schema = section_schema("ground_motions")
    jsonschema.validate({"ground_motions": DEFAULT_CONFIG}, schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"ground_motions": {**DEFAULT_CONFIG, "pgd_baseline": "cubic"}}, schema)
    assert DEFAULT_CONFIG["filters"] == {"M_min": 6.5, "pgv_c1_min_mm_s": 200.0}  # section 3.7.1
    # a given nested section keeps the defaults of the keys it leaves out
    assert merge_config({"filters": {"M_min": 7.0}})["filters"] == {"M_min": 7.0, "pgv_c1_min_mm_s": 200.0}
    with pytest.raises(ValueError, match="ground_motions.pgd_baseline"):
        merge_config({"pgd_baseline": "cubic"})


def test_embedded_catalogue_is_cached():
    assert embedded_catalogue() is embedded_catalogue()


@pytest.mark.parametrize("where", ["outside", "absolute", "link", "fifo"])
def test_an_at2_name_that_leaves_the_folder_or_is_no_file_is_refused_unread(peer_dir, tmp_path, capsys, where):
    import os

    secret = tmp_path / "secret.txt"
    secret.write_text("line one\nline two\nTHE SECRET LINE\nline four\n")
    name = {"outside": "../secret.txt", "absolute": str(secret), "link": "link.AT2", "fifo": "pipe.AT2"}[where]
    if where == "link":
        (peer_dir / name).symlink_to(secret)
    if where == "fifo":
        os.mkfifo(peer_dir / name)  # reading it would block for ever
    _csv_with(peer_dir, file_c1=name)
    rc = main(["gm", "ingest", "--source", "peer", "--peer-dir", str(peer_dir), "--out", str(tmp_path / "o.nc")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1
    assert ("outside" if where != "fifo" else "not a regular file") in err[0]
    assert "SECRET" not in err[0] and "line four" not in err[0]
    assert not (tmp_path / "o.nc").exists()
