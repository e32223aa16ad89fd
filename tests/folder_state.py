"""What the bad-input tests compare: a folder's content before and after a command, and a refusal."""

from __future__ import annotations

import hashlib
import os
import stat
from pathlib import Path


def snapshot(root: Path) -> dict[str, str]:
    """Relative path -> sha256 (or the file type, a link's target) of everything below ``root``."""
    out = {}
    for p in sorted(root.rglob("*")):
        st = os.lstat(p)
        rel = p.relative_to(root).as_posix()
        if stat.S_ISREG(st.st_mode):
            out[rel] = hashlib.sha256(p.read_bytes()).hexdigest()
        elif stat.S_ISLNK(st.st_mode):
            out[rel] = f"link to {os.readlink(p)}"
        else:
            out[rel] = "dir" if stat.S_ISDIR(st.st_mode) else f"mode {stat.S_IFMT(st.st_mode):o}"
    return out


def refused(capsys, argv, expected: str, root: Path) -> str:
    """Run ``dcfpb argv`` in-process; assert exit 2, one stderr line containing ``expected``, nothing on
    stdout, no traceback, ``root`` unchanged.  Returns the line."""
    from dcfpb.cli import main

    before = snapshot(root)
    rc = main(argv)
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1 and expected in lines[0], err
    assert "Traceback" not in err and out == ""
    assert snapshot(root) == before
    return lines[0]
