"""Readers of a stage's files need the attributes its writer records: a file without one is refused, naming it."""

from __future__ import annotations

import pytest
import xarray as xr

from dcfpb.audit.provenance.attributes import MissingAttributeError


def _without(ds: xr.Dataset, key: str, source: str) -> xr.Dataset:
    ds = ds.copy()
    ds.attrs.pop(key, None)
    ds.encoding["source"] = source
    return ds


def test_the_record_set_note_needs_the_unavailable_records():
    from dcfpb.decomposition.thesis import record_set_note

    ds = xr.Dataset(coords={"label": ("run", ["NCC"])}, attrs={"unavailable_labels": "TSD", "unavailable_rsns": ""})
    assert record_set_note(ds) == "present: NCC; unavailable: TSD"
    with pytest.raises(MissingAttributeError, match=r"set\.nc: no attribute 'unavailable_labels'"):
        record_set_note(_without(ds, "unavailable_labels", "set.nc"))


def test_the_response_claims_need_the_unavailable_records():
    from dcfpb.validation.gaps import _response_claim_rows

    with pytest.raises(MissingAttributeError, match=r"response\.nc: no attribute 'unavailable'"):
        _response_claim_rows({}, _without(xr.Dataset(), "unavailable", "response.nc"))
