"""Attributes a dataset must carry, read without a fallback that could disagree with the rule that wrote it.

A missing attribute means the file was written by another tool or an older dcfpb: the reader says which
file and what it expected, instead of guessing a value.
"""

from __future__ import annotations


class MissingAttributeError(ValueError):
    """A dataset lacks an attribute its reader needs, or holds one outside the expected values."""


def source_of(ds) -> str:
    """The file a dataset was read from ('a dataset in memory' for one built in this process)."""
    return str(getattr(ds, "encoding", {}).get("source") or "a dataset in memory")


def required_attr(ds, key: str, expected: str):
    """``ds.attrs[key]``; MissingAttributeError naming the file and ``expected`` when it is absent."""
    try:
        return ds.attrs[key]
    except KeyError:
        raise MissingAttributeError(
            f"{source_of(ds)}: no attribute {key!r} (expected {expected}); the rule that writes it records it: "
            "rerun that rule, or add the attribute"
        ) from None
