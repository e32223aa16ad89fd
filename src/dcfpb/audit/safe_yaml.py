"""Strict YAML for the files users hand the study: configs, law files, diagnosis baselines.

``load(path)`` parses like ``yaml.safe_load`` but refuses, with one line naming the file and line:

* an anchor or alias (``&a`` / ``*a``): nested aliases expand a few hundred bytes into gigabytes
  when the value is walked (validated, hashed, printed); no study file needs them;
* a key given twice in one mapping (``yaml.safe_load`` keeps the last one silently);
* a number that is not finite (``.nan``, ``.inf``): no quantity of the study is;
* a value its tag cannot hold (``2001-13-45``, ``!!float abc``, an integer of thousands of digits);
* nesting deeper than ``MAX_DEPTH`` (the parser would run out of stack; no study file nests so deep);
* a file above ``MAX_BYTES`` (PyYAML parses ~1 MB a second: a 100 MB file would be parsed for minutes
  before any of the above is found), or what is no regular file (a FIFO would block the read forever):
  refused before a byte is parsed.
"""

from __future__ import annotations

import math
import os
import stat
from pathlib import Path
from typing import Any

import yaml

__all__ = ["YAMLInputError", "StrictLoader", "load", "loads"]


class YAMLInputError(ValueError):
    """A YAML file the study refuses (message: file, line and what was expected)."""


MAX_DEPTH = 100
"""Deepest nesting of mappings and sequences read (the study's files nest a few levels)."""

MAX_BYTES = 2**20
"""Largest YAML file (or text) read: 1 MiB (a pipeline config is ~5 kB, a law file or a baseline ~1 kB)."""


def _too_large(where: str, size: int, unit: str = "bytes") -> YAMLInputError:
    return YAMLInputError(
        f"{where}: {size / 2**20:.1f} MiB ({size} {unit}), above the {MAX_BYTES / 2**20:g} MiB a config, law "
        "file or baseline may have: not parsed; expected a YAML file of the study"
    )


def _where(mark) -> str:
    return f"line {mark.line + 1}" if mark is not None else "?"


def _shown(text: str) -> str:
    """A scalar's text for a message: quoted, and cut when long (a 5000-digit number)."""
    return repr(text) if len(text) <= 40 else f"{text[:20]!r}... ({len(text)} characters)"


class StrictLoader(yaml.SafeLoader):
    """SafeLoader without anchors/aliases, duplicate keys, non-finite numbers, invalid values or deep nesting."""

    def compose_node(self, parent, index):
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            raise YAMLInputError(
                f"{_where(event.start_mark)}: alias *{event.anchor} refused; write the value out (anchors and "
                "aliases are not accepted)"
            )
        anchor = getattr(event, "anchor", None)
        if anchor is not None:
            raise YAMLInputError(
                f"{_where(event.start_mark)}: anchor &{anchor} refused; write the value out (anchors and "
                "aliases are not accepted)"
            )
        depth = getattr(self, "_depth", 0)
        if depth >= MAX_DEPTH:
            raise YAMLInputError(f"{_where(event.start_mark)}: nested over {MAX_DEPTH} levels deep; expected fewer")
        self._depth = depth + 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth = depth

    def construct_object(self, node, deep=False):
        try:
            return super().construct_object(node, deep=deep)
        except (YAMLInputError, yaml.YAMLError):
            raise
        except (ValueError, OverflowError, TypeError, AttributeError, IndexError, KeyError) as exc:
            # PyYAML's constructors fail so on a value their tag cannot hold: a date 2001-13-45, a
            # 5000-digit int, '!!float abc', '!!float' (empty), '!!bool maybe', '!!timestamp x'
            kind = str(node.tag).rsplit(":", 1)[-1]
            what = _shown(node.value) if isinstance(node.value, str) else f"a {node.id}"
            reason = f" ({' '.join(str(exc).split(':')[0].split())})" if isinstance(exc, ValueError) else ""
            raise YAMLInputError(f"{_where(node.start_mark)}: {what} is not a valid {kind}{reason}") from None

    def construct_mapping(self, node, deep=False):
        if not isinstance(node, yaml.MappingNode):  # '!!map [1]': PyYAML's own refusal
            return super().construct_mapping(node, deep=deep)
        seen: dict[Any, Any] = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                raise YAMLInputError(f"{_where(key_node.start_mark)}: a mapping key must be a plain value") from None
            if key in seen:
                raise YAMLInputError(
                    f"{_where(key_node.start_mark)}: key {key!r} given twice in one mapping (first on "
                    f"{_where(seen[key])}); keep one"
                )
            seen[key] = key_node.start_mark
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_float(self, node):
        value = super().construct_yaml_float(node)
        if not math.isfinite(value):
            raise YAMLInputError(f"{_where(node.start_mark)}: {node.value!r} is not a finite number; expected one")
        return value

    def construct_yaml_int(self, node):
        value = super().construct_yaml_int(node)
        if value.bit_length() > 1024:  # beyond any float; from 4300 digits on, Python cannot even print it
            raise YAMLInputError(
                f"{_where(node.start_mark)}: {_shown(node.value)} is too large an integer; expected a number"
            )
        return value


StrictLoader.add_constructor("tag:yaml.org,2002:float", StrictLoader.construct_yaml_float)
StrictLoader.add_constructor("tag:yaml.org,2002:int", StrictLoader.construct_yaml_int)
StrictLoader.add_constructor("tag:yaml.org,2002:map", StrictLoader.construct_yaml_map)


def loads(text: str, where: str = "<yaml>") -> Any:
    """The value of YAML ``text``; YAMLInputError naming ``where`` and the line on anything refused."""
    if len(text) > MAX_BYTES:  # characters: at least as many bytes
        raise _too_large(where, len(text), "characters")
    try:
        return yaml.load(text, Loader=StrictLoader)  # noqa: S506 - StrictLoader is a SafeLoader
    except YAMLInputError as exc:
        raise YAMLInputError(f"{where}: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise YAMLInputError(f"{where}: not valid YAML ({_where(mark)}: {problem})") from None


def load(path: str | os.PathLike) -> Any:
    """The value of the YAML file ``path`` (see ``loads``); YAMLInputError if it cannot be read."""
    p = Path(os.fspath(path))
    try:
        st = p.stat()
    except OSError as exc:
        raise YAMLInputError(f"{p}: cannot read ({exc.strerror or exc})") from None
    if not stat.S_ISREG(st.st_mode):
        raise YAMLInputError(f"{p}: not a regular file; expected a YAML file")
    if st.st_size > MAX_BYTES:
        raise _too_large(str(p), st.st_size)
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise YAMLInputError(f"{p}: not a UTF-8 text file; expected YAML") from None
    except OSError as exc:
        raise YAMLInputError(f"{p}: cannot read ({exc.strerror or exc})") from None
    return loads(text, str(p))
