"""Friction-law files: a bearing's law mu = mu0 gamma(sigma) alpha(v) beta(T) (eq 2-7) as YAML.

Written by ``dcfpb fit`` and accepted wherever a law is named: ``model.law`` in
the config, ``--law FILE`` on ``simulate``, ``calibrate``, ``decompose`` and
``design``.  Layout::

    dcfpb_law_file: 1
    name: my_bearing
    mu0: 0.071                      # reference friction (60 MPa, 400 mm/s, 20 degC), as fitted
    pressure:    {form: power_plus_const, coeffs: [2.03, -0.19, 0.068]}   # sigma in MPa
    velocity:    {form: one_minus_exp,    coeffs: [0.55, 0.019]}          # v in mm/s
    temperature: {form: exp,              coeffs: [1.13, 0.007]}          # T in degC
    heat_partition: 1.0             # optional: fraction of the frictional heat entering the plates
    model: simplified               # optional: the heat model the coefficients were fitted with
    fit: {...}                      # optional: how it was identified (ignored when read)

The temperature factor acts on the model's contact temperature, which the
simplified and precise heat models compute differently (section 2.4), so a law
fitted with one model is refused with the other (on emulated tests the fitted
temperature decay differed by 40 % between them).

Forms are those of ``dcfpb.bearing.friction.FORMS``.  A law with a factor outside
``FACTOR_RANGE`` anywhere over 5-150 MPa, 0-2000 mm/s and -20-400 degC is
refused: friction would vanish or grow beyond any sliding material's (the
thesis and Kumar laws stay within 0.06-1.7 there).
"""

from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from .friction import FORMS, LAWS, Factor, FrictionLaw, factor_value

FORMAT_VERSION = 1
FACTORS = ("pressure", "velocity", "temperature")
# the range over which a law must give a finite, positive factor (what a DCFP bearing meets)
CHECK_RANGE = {
    "pressure": (5.0, 150.0, "MPa"),
    "velocity": (0.0, 2000.0, "mm/s"),
    "temperature": (-20.0, 400.0, "degC"),
}
FACTOR_RANGE = (0.01, 10.0)
KEYS = ("dcfpb_law_file", "name", "mu0", "heat_partition", "model", "fit") + FACTORS
HEAT_MODELS = ("simplified", "precise")


class LawFileError(ValueError):
    """A law file cannot be read (message names the file, key and expectation)."""


@dataclass(frozen=True)
class LawFile:
    """A law read from a file: the law (its ``digest`` set), the fitted mu0 and heat partition."""

    law: FrictionLaw
    mu0: float | None
    heat_partition: float | None
    model: str | None
    path: str
    sha256: str


def is_law_file(spec) -> bool:
    """True when ``spec`` names a file rather than one of ``dcfpb.bearing.friction.LAWS``."""
    return isinstance(spec, (str, os.PathLike)) and str(spec) not in LAWS


def file_sha256(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def check_law(law: FrictionLaw, where: str = "law") -> None:
    """Refuse a law with a factor outside ``FACTOR_RANGE`` (or not finite) anywhere over ``CHECK_RANGE``."""
    arr = law.as_array()
    for row, name in enumerate(FACTORS):
        lo, hi, unit = CHECK_RANGE[name]
        for x in np.linspace(lo, hi, 41):
            f = factor_value(arr[row], float(x))
            if not (math.isfinite(f) and FACTOR_RANGE[0] <= f <= FACTOR_RANGE[1]):
                raise LawFileError(
                    f"{where}: {name} factor is {f:g} at {x:g} {unit}; expected a factor within "
                    f"{FACTOR_RANGE[0]:g}-{FACTOR_RANGE[1]:g} over {lo:g}-{hi:g} {unit}"
                )


def _finite(c: int | float) -> bool:
    """True for a float that is finite or an int a float can hold (math.isfinite(10**400) raises)."""
    try:
        return math.isfinite(float(c))
    except OverflowError:
        return False


def _factor(src, key, spec) -> Factor:
    if not isinstance(spec, dict) or set(spec) - {"form", "coeffs", "source"} or "form" not in spec:
        raise LawFileError(f"{src}: {key}: expected {{form: NAME, coeffs: [c0, ...]}}")
    form = spec["form"]
    if not isinstance(form, str) or form not in FORMS:  # a list or set is no form (and no dict key)
        raise LawFileError(f"{src}: {key}.form={form!r}: expected one of {sorted(FORMS)}")
    coeffs = spec.get("coeffs") or []
    if not isinstance(coeffs, list) or len(coeffs) > 4:
        raise LawFileError(f"{src}: {key}.coeffs: expected a list of at most 4 numbers")
    out = []
    for i, c in enumerate(coeffs):
        if isinstance(c, bool) or not isinstance(c, (int, float)) or not _finite(c):
            raise LawFileError(f"{src}: {key}.coeffs[{i}]={c!r:.40}: expected a finite number")
        out.append(float(c))
    return Factor(form, tuple(out), str(spec.get("source", f"{key} factor of {src}")))


def law_from_mapping(doc: dict, src: str = "<law>") -> tuple[FrictionLaw, float | None, float | None, str | None]:
    """(law, mu0, heat_partition, heat model) of a law-file mapping, validated."""
    if not isinstance(doc, dict):
        raise LawFileError(f"{src}: expected a mapping with keys {list(KEYS)}")
    unknown = sorted(set(doc) - set(KEYS))
    if unknown:
        raise LawFileError(f"{src}: unknown key(s) {unknown}; expected some of {list(KEYS)}")
    version = doc.get("dcfpb_law_file")
    if version != FORMAT_VERSION:
        raise LawFileError(
            f"{src}: dcfpb_law_file={version!r}: expected {FORMAT_VERSION} (a file written by dcfpb fit)"
        )
    missing = [k for k in FACTORS if k not in doc]
    if missing:
        raise LawFileError(
            f"{src}: missing factor(s) {missing}; a law names all of {list(FACTORS)} "
            "(form: unity for a factor the bearing does not have)"
        )
    mu0 = doc.get("mu0")
    if mu0 is not None and (isinstance(mu0, bool) or not isinstance(mu0, (int, float)) or not 0 < mu0 < 1):
        raise LawFileError(f"{src}: mu0={mu0!r}: expected a friction coefficient in (0, 1)")
    if mu0 is not None:
        from .bounds import BoundError, check

        try:  # a law file has no --allow-implausible: mu0 0.9 is refused as 9 % written as 0.9 would be
            check(f"{src}: mu0", "mu0", float(mu0), override=None)
        except BoundError as exc:
            raise LawFileError(str(exc)) from None
    hp = doc.get("heat_partition")
    if hp is not None and (isinstance(hp, bool) or not isinstance(hp, (int, float)) or not 0 < hp <= 1):
        raise LawFileError(f"{src}: heat_partition={hp!r}: expected a fraction in (0, 1]")
    model = doc.get("model")
    if model is not None and model not in HEAT_MODELS:
        raise LawFileError(f"{src}: model={model!r}: expected one of {list(HEAT_MODELS)} (the heat model of the fit)")
    name = str(doc.get("name") or Path(src).stem)
    law = FrictionLaw(name=name, **{k: _factor(src, k, doc[k]) for k in FACTORS}, notes=f"law file {src}")
    check_law(law, src)
    return law, (None if mu0 is None else float(mu0)), (None if hp is None else float(hp)), model


def read_law_file(path) -> LawFile:
    """Read and validate a law file; the law carries the file's SHA-256 as ``digest``."""
    from ..audit.safe_yaml import YAMLInputError, load

    p = Path(os.fspath(path))
    if p.exists() and not p.is_file():  # a folder, a FIFO (reading one would block forever), a device
        raise LawFileError(f"{p}: not a regular file; expected a law file (YAML written by dcfpb fit)")
    if not p.is_file():
        raise LawFileError(
            f"{p}: law file not found (expected a YAML file written by dcfpb fit, or one of {sorted(LAWS)})"
        )
    try:
        doc = load(p)
    except YAMLInputError as exc:
        raise LawFileError(str(exc)) from None
    law, mu0, hp, model = law_from_mapping(doc, str(p))
    digest = file_sha256(p)
    return LawFile(law=replace(law, digest=digest), mu0=mu0, heat_partition=hp, model=model, path=str(p), sha256=digest)


def check_model(lf: LawFile | None, model: str, where: str) -> None:
    """Refuse to run a law fitted with one heat model under another (``where`` names the setting)."""
    if lf is not None and lf.model is not None and model != "constant" and model != lf.model:
        raise LawFileError(
            f"{lf.path}: fitted with the {lf.model} heat model, but {where} is {model!r}; its "
            "temperature factor belongs to that model's contact temperature (section 2.4): use "
            f"{lf.model}, or fit the law again with {model}"
        )


def open_law(spec, models=(), where: str = "model"):
    """(law, law file or None) of a law name, a ``FrictionLaw`` or a law file path.

    A law file is read and checked against each heat model in ``models`` (``where`` names the
    setting in the message); LawFileError on a bad file.
    """
    if isinstance(spec, FrictionLaw) or not is_law_file(spec):
        return spec, None
    lf = read_law_file(spec)
    for model in models:
        check_model(lf, model, where)
    return lf.law, lf


def heat_partition_override(lf: LawFile | None) -> dict:
    """``{"heat_partition": x}`` when a law file fixes the heat partition, else ``{}`` (BearingModel kwargs)."""
    return {} if lf is None or lf.heat_partition is None else {"heat_partition": lf.heat_partition}


def resolve_law(spec) -> FrictionLaw:
    """A law by name (``dcfpb.bearing.friction.LAWS``), a ``FrictionLaw``, or a law file path."""
    law, _ = open_law(spec)
    return law if isinstance(law, FrictionLaw) else LAWS[str(law)]


def law_name(law) -> str:
    """The name of a law given by name or as a ``FrictionLaw``."""
    return law if isinstance(law, str) else law.name


def law_record(law: FrictionLaw) -> dict:
    """What provenance records of a law: its name, and for a law file its SHA-256."""
    out = {"law": law.name}
    if law.digest:
        out["law_sha256"] = law.digest
    return out


def law_mapping(
    law: FrictionLaw,
    mu0: float | None = None,
    heat_partition: float | None = None,
    fit: dict | None = None,
    model: str | None = None,
) -> dict:
    """The law-file mapping of a law (inverse of ``law_from_mapping``)."""
    doc = {"dcfpb_law_file": FORMAT_VERSION, "name": law.name}
    if mu0 is not None:
        doc["mu0"] = float(mu0)
    for k in FACTORS:
        f = getattr(law, k)
        doc[k] = {"form": f.form, "coeffs": [float(c) for c in f.coeffs]}
    if heat_partition is not None:
        doc["heat_partition"] = float(heat_partition)
    if model is not None:
        doc["model"] = model
    if fit:
        doc["fit"] = fit
    return doc


def _non_finite(value, where: str = "") -> str:
    """The dotted key of the first float that is NaN or infinite in a law mapping ('' if none)."""
    if isinstance(value, float) and not math.isfinite(value):
        return where or "a value"
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list | tuple) else ()
    for k, v in items:
        bad = _non_finite(v, f"{where}.{k}" if where else str(k))
        if bad:
            return bad
    return ""


def write_law_file(
    path,
    law: FrictionLaw,
    mu0: float | None = None,
    heat_partition: float | None = None,
    fit: dict | None = None,
    header: str = "",
    model: str | None = None,
) -> Path:
    """Write a law file atomically (validated first: nothing half-written, nothing impossible)."""
    import yaml

    from ..audit.provenance import atomic_target

    doc = law_mapping(law, mu0, heat_partition, fit, model)
    law_from_mapping(doc, str(path))
    bad = _non_finite(doc)
    if bad:
        raise LawFileError(f"{path}: {bad} is not a finite number: no law file is written with it")

    class _NoAliases(yaml.SafeDumper):  # law files are read without anchors/aliases (dcfpb.audit.safe_yaml)
        def ignore_aliases(self, data):
            return True

    body = yaml.dump(doc, Dumper=_NoAliases, sort_keys=False)
    text = "".join(f"# {line}\n" for line in header.splitlines()) + body
    p = Path(os.fspath(path))
    with atomic_target(p, "w") as fh:
        fh.write(text)
    return p
