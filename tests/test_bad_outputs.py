"""An output lands as a new regular file of the name given, or nowhere; reading provenance never hangs.

One row per way an output path can go wrong: a symbolic link (it would be replaced by a file), a
name ending in a separator (a folder), one output inside another, a name too long for the file
system (or one whose temporary name would be), a target that may not be replaced, a name that is
no UTF-8.  Each is refused before any work: exit 2, one line on stderr naming the option and the
file, no traceback, the folder byte for byte what it was.  A valid long name is written.  SIGHUP,
SIGQUIT and SIGUSR1 while writing remove the temporary file like SIGINT/SIGTERM; a FIFO where
``dcfpb provenance`` reads a sidecar, a netCDF file, an output or a recorded input is reported by
name, never opened.  The commands run in-process (``dcfpb.cli.main``; a FIFO row in a thread that
fails the test, instead of blocking it, if the command opens the FIFO); only the signal tests and the
killed writer start a process.
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import signal
import socket
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest
from folder_state import refused, snapshot

from dcfpb.audit import provenance
from dcfpb.cli import main

LONG = "a" * 242 + ".nc"  # 245 characters: a valid file name
TOO_LONG = "a" * 262 + ".nc"


@pytest.fixture
def project(tmp_path, monkeypatch):
    """A user's folder: an accelerogram, a test file, a catalogue, a folder, a file and links to them."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.txt").write_text("".join(f"{0.1 * ((i % 7) - 3):.3f}\n" for i in range(400)))
    (tmp_path / "catalogue.nc").write_bytes(b"CDF\x01 a catalogue the user keeps")
    (tmp_path / "T05.nc").write_bytes(b"CDF\x01 a measured test")
    (tmp_path / "baseline.yaml").write_text("model: simplified\nmu0: 0.075\n")
    (tmp_path / "target.nc").write_bytes(b"a result the user keeps")
    (tmp_path / "adir").mkdir()
    (tmp_path / "P").mkdir()
    (tmp_path / "ln").mkdir()
    (tmp_path / "ln" / "link.nc").symlink_to("../target.nc")
    (tmp_path / "link.md").symlink_to("target.nc")
    (tmp_path / "dangling.nc").symlink_to("nowhere.nc")
    (tmp_path / "linkdir").symlink_to("adir")
    return tmp_path


# (id, argv, text the one stderr line must contain)
CASES = [
    # 1. an output that is a symbolic link: the writers would replace the link by a regular file
    (
        "simulate-out-symlink",
        ["simulate", "--record", "1063", "--out", "ln/link.nc"],
        "--out ln/link.nc: is a symbolic link (to ../target.nc)",
    ),
    ("ingest-out-symlink", ["gm", "ingest", "--out", "ln/link.nc"], "--out ln/link.nc: is a symbolic link"),
    ("ingest-out-dangling-symlink", ["gm", "ingest", "--out", "dangling.nc"], "--out dangling.nc: is a symbolic link"),
    ("fit-out-symlink", ["fit", "T05.nc", "--out", "link.md"], "--out link.md: is a symbolic link"),
    (
        "diagnose-report-symlink",
        ["diagnose", "T05.nc", "--baseline", "baseline.yaml", "--report", "link.md"],
        "--report link.md: is a symbolic link",
    ),
    (
        "availability-md-symlink",
        ["gm", "availability", "--catalogue", "catalogue.nc", "--md", "link.md", "--csv", "a.csv"],
        "--md link.md: is a symbolic link",
    ),
    ("lab-out-symlink", ["lab", "--table", "2-2", "--out", "linkdir"], "--out linkdir: is a symbolic link"),
    # 2. a file name ending in a separator names a folder
    (
        "simulate-out-trailing-slash",
        ["simulate", "--record", "1063", "--out", "newdir/"],
        "--out newdir/: ends in a separator; expected a file name, got a folder",
    ),
    ("ingest-out-trailing-dot", ["gm", "ingest", "--out", "newdir/."], "--out newdir/.: ends in '.'; expected a file"),
    # 3. one output inside another (one would have to be a file and a folder)
    (
        "availability-md-inside-csv",
        ["gm", "availability", "--catalogue", "catalogue.nc", "--csv", "P/x", "--md", "P/x/a.md"],
        "--md P/x/a.md: lies inside --csv P/x",
    ),
    (
        "availability-csv-inside-md",
        ["gm", "availability", "--catalogue", "catalogue.nc", "--md", "P/y", "--csv", "P/y/a.csv"],
        "--csv P/y/a.csv: lies inside --md P/y",
    ),
    # 4. a file name longer than NAME_MAX: refused saying so (not "cannot check it")
    (
        "ingest-out-name-too-long",
        ["gm", "ingest", "--out", TOO_LONG],
        "the file name is 265 bytes long; expected at most",
    ),
    # 6. a name that is no UTF-8 (typed as $'\xff'.nc): the netCDF and YAML writers cannot store it
    (
        "ingest-out-not-utf8",
        ["gm", "ingest", "--out", os.fsdecode(b"\xff.nc")],
        "--out \\xff.nc: the name is not valid UTF-8",
    ),
    (
        "fit-out-not-utf8",
        ["fit", "T05.nc", "--out", os.fsdecode(b"law\xe9.yaml")],
        "--out law\\xe9.yaml: the name is not valid UTF-8",
    ),
    (
        "simulate-out-folder-not-utf8",
        ["simulate", "--record", "1063", "--out", os.fsdecode(b"r\xff/run.nc")],
        "--out r\\xff/run.nc: the name is not valid UTF-8",
    ),
]


@pytest.mark.parametrize("argv, expected", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_a_bad_output_path_is_refused_before_anything_is_written(project, capsys, argv, expected):
    refused(capsys, argv, expected, project)


# --------------------------------------------------------------------------- 4. long names
def test_a_valid_245_character_file_name_is_written(project, capsys):
    """The temporary name next to it stays within NAME_MAX (it used to grow past 255 bytes)."""
    before = snapshot(project)
    assert main(["gm", "ingest", "--out", LONG]) == 0, capsys.readouterr().err
    after = snapshot(project)
    assert set(after) - set(before) == {LONG}
    assert {k: v for k, v in after.items() if k != LONG} == before


KILLED_WRITER = textwrap.dedent(
    """
    import socket, sys, time
    socket.gethostname = lambda: "h" * 64  # a long host name: the temp name must still fit
    from dcfpb.audit.provenance import atomic_target
    with atomic_target(sys.argv[1], "w") as fh:
        fh.write("half")
        fh.flush()
        print("writing", flush=True)
        time.sleep(60)
    """
)


def test_a_killed_writers_temp_of_a_long_name_is_removed_by_the_next_writer(tmp_path, monkeypatch):
    """The temporary name of a 250-character output fits NAME_MAX and is found again by the next writer."""
    target = tmp_path / ("b" * 246 + ".csv")
    proc = subprocess.Popen(
        [sys.executable, "-c", KILLED_WRITER, str(target)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout.readline().strip() == "writing", proc.stderr.read()
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        proc.kill()
    stale = [p.name for p in tmp_path.iterdir()]
    assert len(stale) == 1 and stale[0].endswith(".tmp") and len(os.fsencode(stale[0])) <= 255
    monkeypatch.setattr(socket, "gethostname", lambda: "h" * 64)
    with provenance.atomic_target(target, "w") as fh:
        fh.write("done")
    assert [p.name for p in tmp_path.iterdir()] == [target.name] and target.read_text() == "done"


# --------------------------------------------------------------------------- 5. a target that may not be replaced
def _chattr(flag: str, path: Path) -> bool:
    exe = shutil.which("chattr")
    return exe is not None and subprocess.run([exe, flag, str(path)], capture_output=True).returncode == 0


def test_an_immutable_output_is_refused_before_the_run(project, capsys):
    run = project / "run.nc"
    run.write_text("previous run")
    if not _chattr("+i", run):
        pytest.skip("chattr +i is not permitted here")
    try:
        refused(capsys, ["simulate", "--record", "1063", "--out", "run.nc"], "--out run.nc: is immutable", project)
    finally:
        _chattr("-i", run)


def test_a_permission_error_at_the_final_replace_is_one_line_and_leaves_no_temp_file(project, capsys, monkeypatch):
    """E.g. a target made immutable, or a sticky folder, after the check: the replace fails."""
    real_replace = os.replace

    def replace(src, dst, *args, **kwargs):
        if os.path.basename(os.fspath(dst)) == "out.nc":
            raise PermissionError(errno.EPERM, "Operation not permitted", os.fspath(src), os.fspath(dst))
        return real_replace(src, dst, *args, **kwargs)

    monkeypatch.setattr(os, "replace", replace)
    refused(capsys, ["gm", "ingest", "--out", "out.nc"], "output out.nc: cannot write it (Operation not", project)


# --------------------------------------------------------------------------- 7. more signals
WRITER = textwrap.dedent(
    """
    import signal, sys, time
    from dcfpb.audit.provenance import atomic_target
    sig = int(sys.argv[2])
    signal.signal(sig, signal.SIG_IGN if sys.argv[3] == "ignored" else signal.SIG_DFL)
    with atomic_target(sys.argv[1], "w") as fh:
        fh.write("half")
        fh.flush()
        print("writing", flush=True)
        time.sleep(60 if sys.argv[3] != "ignored" else 2)
    print("done", flush=True)
    """
)


def _writer(target: Path, sig: int, disposition: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-c", WRITER, str(target), str(int(sig)), disposition],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.mark.parametrize("sig", [signal.SIGHUP, signal.SIGQUIT, signal.SIGUSR1], ids=lambda s: s.name)
def test_a_hangup_or_quit_while_writing_removes_the_temp_file_and_exits_at_once(tmp_path, sig):
    target = tmp_path / "run.nc"
    target.write_text("previous run")
    proc = _writer(target, sig, "default")
    try:
        assert proc.stdout.readline().strip() == "writing"
        start = time.monotonic()
        proc.send_signal(sig)
        rc = proc.wait(timeout=10)
    finally:
        proc.kill()
    assert rc == 128 + sig and time.monotonic() - start < 5
    err = proc.stderr.read().strip().splitlines()
    assert err == [f"dcfpb: interrupted ({sig.name}); the unfinished output was removed"]
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"] and target.read_text() == "previous run"


def test_an_ignored_hangup_stays_ignored(tmp_path):
    """Guard (not a defect row): under ``nohup`` (SIGHUP ignored) a hang-up does not stop the write."""
    target = tmp_path / "run.nc"
    proc = _writer(target, signal.SIGHUP, "ignored")
    try:
        assert proc.stdout.readline().strip() == "writing"
        proc.send_signal(signal.SIGHUP)
        rc = proc.wait(timeout=20)
    finally:
        proc.kill()
    assert rc == 0 and proc.stdout.read().strip() == "done"
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"] and target.read_text() == "half"


# --------------------------------------------------------------------------- 8. FIFOs where provenance is read
@pytest.fixture
def records(tmp_path, monkeypatch):
    """Reports with sidecars made from ``in.txt`` (and one made from ``up.md``, itself a report)."""
    monkeypatch.chdir(tmp_path)
    Path("in.txt").write_text("x\n")
    for name in ("r.md", "s.md", "t.md", "up.md"):
        provenance.write_text("hello\n", name, "rule", {}, ["in.txt"])
    provenance.write_text("hello\n", "down.md", "rule", {}, ["up.md"])
    return tmp_path


# (id, FIFO to put in place, argv, exit code, text of the stdout line, text of the one stderr line)
FIFO_CASES = [
    ("sidecar", "r.md.provenance.json", ["r.md"], 2, None, "FILE: r.md.provenance.json: is a FIFO (named pipe)"),
    ("netcdf", "f.nc", ["f.nc"], 2, None, "FILE: f.nc: is a FIFO (named pipe), not a regular file"),
    ("verify-netcdf", "f.nc", ["--verify", "f.nc"], 2, None, "FILE: f.nc: is a FIFO (named pipe)"),
    ("verify-output", "s.md", ["--verify", "s.md"], 1, "output unreadable: s.md (", "s.md: 1 problem(s)"),
    ("verify-input", "in.txt", ["--verify", "t.md"], 1, "unreadable: in.txt (", "t.md: 1 problem(s)"),
    (
        "verify-upstream-sidecar",
        "up.md.provenance.json",
        ["--verify", "down.md"],
        1,
        "upstream unreadable record: up.md (",
        "down.md: 1 problem(s)",
    ),
]


def run_unless_blocked(argv, fifo: str, timeout: float = 20.0) -> int:
    """``main(argv)`` in a thread; fails the test if it is still running after ``timeout`` s (it opened
    the FIFO and waits for a writer: one is given, that closes at once, so the thread ends too)."""
    result: dict = {}

    def target():
        try:
            result["rc"] = main(argv)
        except BaseException as exc:  # noqa: BLE001 - reported by the assertion below
            result["exc"] = exc

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(timeout)
    blocked = thread.is_alive()
    while thread.is_alive():  # release the reader: a writer that closes at once (end of file)
        with contextlib.suppress(OSError):
            os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
        thread.join(0.2)
    assert not blocked, f"dcfpb {' '.join(argv)} blocked reading the FIFO {fifo}"
    assert "exc" not in result, repr(result.get("exc"))
    return result["rc"]


@pytest.mark.parametrize(
    "fifo, argv, code, line, err_line", [c[1:] for c in FIFO_CASES], ids=[c[0] for c in FIFO_CASES]
)
def test_a_fifo_where_provenance_is_read_is_reported_by_name_never_opened(
    records, capsys, fifo, argv, code, line, err_line
):
    Path(fifo).unlink(missing_ok=True)
    os.mkfifo(fifo)
    before = snapshot(records)
    rc = run_unless_blocked(["provenance", *argv], fifo)
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert rc == code, err
    assert len(lines) == 1 and err_line in lines[0] and "Traceback" not in err, err
    if line is not None:
        assert any(x.startswith(line) and "FIFO" in x for x in out.splitlines()), out
    assert snapshot(records) == before
