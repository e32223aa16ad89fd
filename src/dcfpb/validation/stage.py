"""Pipeline-level runs of the validation stage: config in, Datasets / DataFrames out.

``cfg`` is {"validation": {...}, "model": {...}} as in config/config.yaml
(keys documented in src/dcfpb/data/config.schema.yaml).  Each function is
one Snakemake rule's work; the scripts only read inputs and write outputs.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from ..bearing.constants import DT_S
from ..bearing.model import BearingModel
from ..bearing.orbits import artificial_orbit, orbit_C, orbit_peak_velocities, ramp_layout, response_orbit
from ..bearing.protocols import lab_protocol, protocol_properties
from ..bearing.simulate import simulate_sdof
from ..ground_motions import load_record, scale_to_pgv
from ..thesis import read_thesis_table
from ..thesis.lab_tests import (
    DATA_DIR,
    ValidationInputError,
    load_asce_tests,
    load_dependency_tests,
    load_orbit_inputs,
    load_specimens,
)
from .runs import (
    Friction,
    history_of,
    lab_bearing,
    ragged_dataset,
    run_lab_sequence,
    run_orbit,
    stride_for,
    summarize_run,
)

LOG = logging.getLogger(__name__)

LAB_VARIABLES = {  # name -> (units, long_name) of every numeric run, history and orbit-input variable
    "phi_mm": ("mm", "slider diameter"),
    "pressure_mpa": ("MPa", "contact pressure"),
    "amplitude_mm": ("mm", "displacement amplitude of the test"),
    "velocity_mm_s": ("mm/s", "peak velocity of the test"),
    "period_s": ("s", "period of the protocol run"),
    "period_listed_s": ("s", "period listed in the thesis table"),
    "cycles": ("1", "number of cycles"),
    "T0_c": ("degC", "initial plate temperature"),
    "travel_mm": ("mm", "accumulated sliding displacement of the protocol"),
    "accumulated_listed_m": ("m", "accumulated displacement listed in the thesis table"),
    "accumulated_model_m": ("m", "accumulated displacement of the protocol run"),
    "F_max_N": ("N", "peak friction force"),
    "E_diss_J": ("J", "dissipated energy"),
    "T_max_C": ("degC", "peak plate temperature"),
    "d_max_mm": ("mm", "peak bearing displacement"),
    "point_time_s": ("s", "time of the zero point t = k T/2"),
    "point_mu": ("1", "friction coefficient at the zero point"),
    "point_T_C": ("degC", "plate temperature at the zero point"),
    "point_speed_mm_s": ("mm/s", "sliding speed at the zero point"),
    "time": ("s", "time of the stored history sample"),
    "u": ("mm", "bearing displacement"),
    "F": ("N", "friction force"),
    "mu": ("1", "friction coefficient"),
    "T": ("degC", "plate temperature at the slider"),
    "speed": ("mm/s", "sliding speed"),
    "ux": ("mm", "bearing displacement, x"),
    "uy": ("mm", "bearing displacement, y"),
    "Fx": ("N", "friction force, x"),
    "Fy": ("N", "friction force, y"),
    "E_dissipated": ("J", "dissipated energy since the start"),
    "scale_factor": ("1", "scale factor of the record"),
    "rsn": ("1", "PEER record sequence number (-1: none)"),
    "available": ("1", "1: the orbit input could be built, 0: not"),
    "pgv_c1_mm_s": ("mm/s", "PGV of component 1 listed in the thesis table"),
    "pgv_c2_mm_s": ("mm/s", "PGV of component 2 listed in the thesis table"),
    "duration_s": ("s", "duration of the orbit input"),
    "C_thesis": ("1", "orbit shape C of the thesis table (eqs 3-1..3-3)"),
    "C_model": ("1", "orbit shape C of our input (eqs 3-1..3-3)"),
    "pgv_c1_model_mm_s": ("mm/s", "peak velocity of our orbit input, x"),
    "pgv_c2_model_mm_s": ("mm/s", "peak velocity of our orbit input, y"),
    "pgv_c1_record_scaled_mm_s": ("mm/s", "PGV of component 1 of the record times the scale factor"),
    "pgv_c2_record_scaled_mm_s": ("mm/s", "PGV of component 2 of the record times the scale factor"),
    "d_max_orbit_mm": ("mm", "peak displacement of the orbit input"),
    "pgv_target_mm_s": ("mm/s", "target PGV of component 1"),
    "mu0": ("1", "reference friction coefficient mu0 of the run"),
}
LAB_UNITS = {k: u for k, (u, _) in LAB_VARIABLES.items()}
LAB_LONG_NAMES = {k: n for k, (_, n) in LAB_VARIABLES.items()}
LAB_POINT_FIELDS = ("point_time_s", "point_mu", "point_T_C", "point_speed_mm_s")


def _v(cfg):
    return cfg["validation"]


def dt_of(cfg) -> float:
    return float(cfg["model"]["dt_s"])


def friction_of(cfg, spec: str) -> Friction:
    s = _v(cfg)[f"spec_{spec.lower()}"]
    return Friction(mu0=float(s["mu0"]), mu_n=float(s["mu_n"]))


def _select(items, wanted, key, what):
    if wanted in (None, "all"):
        return list(items)
    names = [key(i) for i in items]
    bad = [w for w in wanted if w not in names]
    if bad:
        raise ValueError(f"validation.{what}: unknown {bad}; expected from {names}")
    return [i for i in items if key(i) in wanted]


# --------------------------------------------------------------------------- 1D laboratory tests
def lab_runs(cfg, data_dir=None, log=LOG) -> xr.Dataset:
    """Every selected Table 2-2 and Table 2-3 test x specimen x model (sequences in table order)."""
    v = _v(cfg)
    dt = dt_of(cfg)
    stride = stride_for(dt, float(v["dt_store_s"]))
    specimens = load_specimens(data_dir)
    chosen = _select(specimens.values(), v["specimens"], lambda s: s.name, "specimens")
    groups = [
        _select(load_dependency_tests(data_dir), v["dependency_tests"], lambda t: t.test, "dependency_tests"),
        _select(load_asce_tests(data_dir), v["asce_tests"], lambda t: t.test, "asce_tests"),
    ]
    fr = friction_of(cfg, "M")
    runs, hists = [], []
    for tests in groups:
        for spec in chosen:
            for kind in v["models"]:
                for ds, info in run_lab_sequence(
                    tests,
                    spec.name,
                    spec.phi_mm,
                    kind,
                    fr,
                    v["T0_policy"],
                    dt,
                    float(cfg["model"]["Rs_mm"]),
                    v["grid_spacing_1d_mm"],
                    log,
                ):
                    runs.append(info)
                    h = history_of(ds, ("ux", "Fx", "mu", "T", "speed"), stride)
                    hists.append(
                        {"time": h["time"], "u": h["ux"], "F": h["Fx"], "mu": h["mu"], "T": h["T"], "speed": h["speed"]}
                    )
    out = ragged_dataset(runs, hists, dt * stride, LAB_UNITS, LAB_POINT_FIELDS, LAB_LONG_NAMES)
    out.attrs.update(
        title="Tables 2-2/2-3 laboratory tests re-run with the model",
        dt_analysis_s=dt,
        Rs_mm=float(cfg["model"]["Rs_mm"]),
        mu0=fr.mu0,
        mu_n=fr.mu_n,
        note=f"u, F, mu, T, speed stored every {stride:d}-th analysis step; point_* at full resolution",
    )
    return out


def protocol_table(table: str, data_dir=None, dt_s: float = DT_S) -> pd.DataFrame:
    """Table 2-2 or 2-3 re-derived from the generated protocols, listed values beside them."""
    tests = load_dependency_tests(data_dir) if table == "2-2" else load_asce_tests(data_dir)
    rows, total = [], 0.0
    for t in tests:
        tt, u = lab_protocol(t, dt_s)
        p = protocol_properties(tt, u)
        total += p["travel_mm"] / 1000.0
        row = {
            "test": t.test,
            "pressure_mpa": t.pressure_mpa,
            "amplitude_listed_mm": t.amplitude_mm,
            "amplitude_protocol_mm": p["amplitude_mm"],
            "velocity_listed_mm_s": t.velocity_mm_s,
            "velocity_protocol_mm_s": p["peak_velocity_mm_s"],
            "period_listed_s": t.period_s,
            "period_protocol_s": p["period_s"],
            "cycles_listed": t.cycles,
            "cycles_protocol": p["cycles"],
            f"T0_listed_{t.T0_specimen}_c": t.T0_listed_c,
        }
        if table == "2-3":
            row.update(accumulated_listed_m=t.accumulated_m, accumulated_protocol_m=total)
        rows.append(row)
    df = pd.DataFrame(rows)
    if table == "2-3":
        listed_inc = df["accumulated_listed_m"].diff().fillna(df["accumulated_listed_m"])
        proto_inc = df["accumulated_protocol_m"].diff().fillna(df["accumulated_protocol_m"])
        df["extra_travel_listed_per_amplitude"] = (listed_inc - proto_inc) * 1000.0 / df["amplitude_listed_mm"]
    return df


# --------------------------------------------------------------------------- 2D orbits
def find_record(rsn: int, catalogues=()):
    """(Record, where) from the first ground-motion catalogue holding ``rsn``, else the embedded FEMA P695 set.

    The thesis records of Tables 3-1/3-4 are fixed, so a catalogue built with a
    smaller ingest selection (e.g. the test configuration) falls back to the
    embedded set; (None, reason) when no source has the record.
    """
    for nc in [*catalogues, None]:
        try:
            return load_record(int(rsn), None if nc is None else str(nc)), (str(nc) if nc else "embedded FEMA P695 set")
        except ValueError as exc:
            reason = str(exc)
    return None, reason


def _record_for(inp, catalogues):
    if inp.rsn is None:
        return None, "not a PEER record (K-NET/JMA data): not available"
    rec, where = find_record(inp.rsn, catalogues)
    return (rec, "") if rec is not None else (None, where)


def orbit_inputs(cfg, data_dir=None, catalogues=(), log=LOG):
    """Every selected orbit of Tables 3-1/3-2: list of dicts with x, y (mm) or the reason it is unavailable."""
    v = _v(cfg)
    dt = dt_of(cfg)
    out = []
    specs = v["orbit_specimens"]
    every = [i for spec in specs for i in load_orbit_inputs(spec, data_dir)]
    for spec in specs:
        fr = friction_of(cfg, spec)
        phi = float(v[f"spec_{spec.lower()}"]["phi_mm"])
        for inp in _select(every, v["orbits"], lambda i: i.num, "orbits"):
            if inp.spec != spec:
                continue
            row = {
                "num": inp.num,
                "spec": spec,
                "abv": inp.abv,
                "kind": inp.kind,
                "C_thesis": inp.orbit_C,
                "pgv_c1_mm_s": inp.pgv_c1_mm_s,
                "pgv_c2_mm_s": inp.pgv_c2_mm_s,
                "duration_s": inp.duration_s,
                "scale_factor": inp.scale_factor,
                "rsn": -1 if inp.rsn is None else inp.rsn,
                "available": 1,
                "reason": "",
                "startup": "",
            }
            if inp.kind == "artificial":
                w, n, ramp = ramp_layout(inp.a_mm, inp.pgv_c1_mm_s, inp.duration_s)
                _, x, y = artificial_orbit(inp.a_mm, inp.b_mm, inp.pgv_c1_mm_s, inp.duration_s, dt)
                row["startup"] = f"{n} full cycles at w = {w:.4f} rad/s, linear ramps of {ramp:.3f} s at both ends"
            else:
                rec, why = _record_for(inp, catalogues)
                if rec is None:
                    row.update(available=0, reason=why)
                    out.append(row)
                    log.info("orbit %s: unavailable (%s)", inp.num, why)
                    continue
                model = BearingModel(phi_mm=phi, Rs_mm=float(cfg["model"]["Rs_mm"]), mu0=fr.mu_n, model="constant")
                _, x, y, _ = response_orbit(rec.acc_c1_g, rec.acc_c2_g, rec.dt_s, inp.scale_factor, model, dt)
                row["startup"] = (
                    f"response of the constant-mu ({fr.mu_n}) model to RSN {inp.rsn} x {inp.scale_factor} "
                    f"(record PGV-C1 {rec.pgv_c1_mm_s:.0f} mm/s -> {inp.scale_factor * rec.pgv_c1_mm_s:.0f})"
                )
                row["pgv_c1_record_scaled_mm_s"] = inp.scale_factor * rec.pgv_c1_mm_s
                row["pgv_c2_record_scaled_mm_s"] = inp.scale_factor * rec.pgv_c2_mm_s
            vx, vy = orbit_peak_velocities(x, y, dt)
            row.update(
                x=x,
                y=y,
                C_model=orbit_C(x, y, float(v["orbit_inner_fraction"])),
                pgv_c1_model_mm_s=vx,
                pgv_c2_model_mm_s=vy,
                d_max_orbit_mm=float(np.hypot(x, y).max()),
            )
            log.info("orbit %s: C = %.3f (thesis %.2f)", inp.num, row["C_model"], inp.orbit_C)
            out.append(row)
    return out


def _orbit_model_runs(cfg, inputs: list[dict], dt: float, stride: int, log=LOG):
    """(summary rows, stored histories, field snapshots) of every available orbit x friction model."""
    v = _v(cfg)
    runs, hists, fields = [], [], []
    snap_num = v["field_orbit"]
    snaps = v["field_snapshots_s"]
    for row in inputs:
        if not row["available"]:
            continue
        spec = row["spec"]
        fr = friction_of(cfg, spec)
        phi = float(v[f"spec_{spec.lower()}"]["phi_mm"])
        for kind in v["models"]:
            model = lab_bearing(
                kind,
                phi,
                fr,
                float(cfg["model"]["pressure_mpa"]),
                float(cfg["model"]["T0_c"]),
                float(cfg["model"]["Rs_mm"]),
                v["grid_spacing_2d_mm"],
            )
            # the plate field of Figs 3-7/3-8 exists for the models that resolve the plate temperature
            want = snaps if (row["num"] == snap_num and kind in ("precise", "simplified") and snaps) else None
            ds, summ = run_orbit(row["x"], row["y"], dt, model, snapshot_times_s=want)
            if want is not None and "T_field" in ds:
                fields.append((kind, ds[["T_field"]]))
            info = {k: row[k] for k in ("num", "spec", "abv", "kind", "C_thesis", "C_model", "scale_factor")}
            info.update(model=kind, mu0=model.mu0, **summ)
            runs.append(info)
            h = history_of(ds, ("ux", "uy", "Fx", "Fy", "mu", "T", "E_dissipated"), stride)
            hists.append(h)
            log.info(
                "orbit %s %s: F_max %.1f kN, E %.1f kJ, T_max %.1f degC",
                row["num"],
                kind,
                summ["F_max_N"] / 1e3,
                summ["E_diss_J"] / 1e3,
                summ["T_max_C"],
            )
    return runs, hists, fields


def _add_orbit_inputs(ds: xr.Dataset, inputs: list[dict]) -> None:
    """Every orbit's Table 3-1/3-2 inputs (and why one is unavailable) as ``input_*`` variables over ``orbit``."""
    table = pd.DataFrame([{k: val for k, val in r.items() if k not in ("x", "y")} for r in inputs])
    for col in table.columns:
        vals = table[col].to_numpy()
        if table[col].dtype == object:
            vals = np.asarray([("" if (isinstance(x, float) and math.isnan(x)) else str(x)) for x in vals], dtype=str)
        attrs = (
            {"units": LAB_UNITS[col], "long_name": f"orbit input: {LAB_LONG_NAMES[col]}"} if col in LAB_UNITS else {}
        )
        ds[f"input_{col}"] = ("orbit", vals, attrs)


def _field_snapshots(fields: list, snap_num) -> xr.Dataset:
    """The plate temperature field snapshots of the field orbit per model (Figs 3-7/3-8)."""
    field = xr.Dataset()
    for kind, f in fields:
        tf = f["T_field"]
        field[f"T_field_{kind}"] = (
            ("snapshot", f"point_{kind}"),
            tf.values,
            {"units": "degC", "long_name": f"plate temperature field, {kind} model"},
        )
        field[f"point_x_{kind}"] = (
            f"point_{kind}",
            tf["point_x"].values,
            {"units": "mm", "long_name": "monitor point x"},
        )
        field[f"point_y_{kind}"] = (
            f"point_{kind}",
            tf["point_y"].values,
            {"units": "mm", "long_name": "monitor point y"},
        )
        field = field.assign_coords(
            snapshot_time=("snapshot", tf["snapshot_time"].values, {"units": "s", "long_name": "time of the snapshot"})
        )
    if fields:
        field.attrs.update(
            orbit=snap_num,
            note="monitor-point temperatures in plate coordinates (precise: the 2D "
            "grid; simplified: the plate-centre point only)",
        )
    return field


def orbit_runs(cfg, data_dir=None, catalogues=(), log=LOG) -> tuple[xr.Dataset, xr.Dataset]:
    """(runs of every available orbit x model, plate temperature field snapshots of orbit M2 [Figs 3-7/3-8])."""
    v = _v(cfg)
    dt = dt_of(cfg)
    stride = stride_for(dt, float(v["dt_store_s"]))
    inputs = orbit_inputs(cfg, data_dir, catalogues, log)
    runs, hists, fields = _orbit_model_runs(cfg, inputs, dt, stride, log)
    ds = ragged_dataset(runs, hists, dt * stride, LAB_UNITS, long_names=LAB_LONG_NAMES)
    _add_orbit_inputs(ds, inputs)
    ds.attrs.update(
        title="Tables 3-1/3-2 orbits re-run with the three friction models",
        dt_analysis_s=dt,
        note=f"histories every {stride:d}-th analysis step",
    )
    return ds, _field_snapshots(fields, v["field_orbit"])


# --------------------------------------------------------------------------- section 3.5.2
def response_runs(cfg, data_dir=None, catalogues=(), log=LOG) -> xr.Dataset:
    """2D response analyses of section 3.5.2 (Figs 3-23/3-24): Table 3-4 records x PGV-C1 x model, Spec. M."""
    v = _v(cfg)
    r = v["response"]
    dt = dt_of(cfg)
    stride = stride_for(dt, float(v["dt_store_s"]))
    path = Path(data_dir or DATA_DIR) / "thesis_table_3-4.csv"
    table = read_thesis_table(path, key="abv", error=ValidationInputError)
    fr = friction_of(cfg, "M")
    phi = float(v["spec_m"]["phi_mm"])
    runs, hists, unavailable = [], [], []
    for abv in r["records"]:
        if abv not in table:
            raise ValueError(f"validation.response.records: {abv!r} not in {path} (expected one of {list(table)})")
        rsn = table[abv]["rsn_guess"].strip()
        rec = None
        if rsn and table[abv]["peer_record"] == "yes":
            rec, where = find_record(int(rsn), catalogues)
            if rec is None:
                unavailable.append(f"{abv} (RSN {rsn}): not in the ground-motion catalogues nor the embedded set")
        else:
            unavailable.append(f"{abv}: not a PEER record (K-NET/JMA data)")
        if rec is None:
            continue
        for pgv in r["pgv_mm_s"]:
            factor, c1, c2 = scale_to_pgv(rec, float(pgv))
            for kind in v["models"]:
                model = lab_bearing(
                    kind,
                    phi,
                    fr,
                    float(cfg["model"]["pressure_mpa"]),
                    float(cfg["model"]["T0_c"]),
                    float(cfg["model"]["Rs_mm"]),
                    v["grid_spacing_2d_mm"],
                )
                ds = simulate_sdof(c1, c2, rec.dt_s, model, dt_s=dt)
                summ = summarize_run(ds)
                runs.append(
                    {
                        "abv": abv,
                        "rsn": int(rsn),
                        "pgv_target_mm_s": float(pgv),
                        "scale_factor": factor,
                        "model": kind,
                        "mu0": model.mu0,
                        **summ,
                    }
                )
                keep_hist = abv == r["history_record"] and math.isclose(float(pgv), float(r["history_pgv_mm_s"]))
                h = (
                    history_of(ds, ("ux", "uy", "T", "mu"), stride)
                    if keep_hist
                    else {
                        "time": np.zeros(0),
                        "ux": np.zeros(0),
                        "uy": np.zeros(0),
                        "T": np.zeros(0),
                        "mu": np.zeros(0),
                    }
                )
                hists.append(h)
                log.info(
                    "response %s %g mm/s %s: d_max %.1f mm, T_max %.1f degC",
                    abv,
                    pgv,
                    kind,
                    summ["d_max_mm"],
                    summ["T_max_C"],
                )
    ds = ragged_dataset(runs, hists, dt * stride, LAB_UNITS, long_names=LAB_LONG_NAMES)
    ds.attrs.update(
        title="Section 3.5.2 response analyses (Figs 3-23/3-24), Spec. M",
        unavailable="; ".join(unavailable),
        phi_mm=phi,
        mu0=fr.mu0,
        mu_n=fr.mu_n,
        dt_analysis_s=dt,
    )
    return ds


# --------------------------------------------------------------------------- tables 3-1 / 3-2 / 3-3
def orbit_table(orbits: xr.Dataset, spec: str) -> pd.DataFrame:
    """Table 3-1 (spec M) / 3-2 (spec L): thesis inputs beside the generated orbits (C, PGVs, availability)."""
    rows = []
    for k in range(orbits.sizes["orbit"]):
        if str(orbits["input_spec"].values[k]) != spec:
            continue

        def get(name, default=math.nan, k=k):
            return orbits[f"input_{name}"].values[k] if f"input_{name}" in orbits else default

        rows.append(
            {
                "num": str(get("num")),
                "abv": str(get("abv")),
                "kind": str(get("kind")),
                "scale_factor": float(get("scale_factor")),
                "duration_s": float(get("duration_s")),
                "pgv_c1_thesis_mm_s": float(get("pgv_c1_mm_s")),
                "pgv_c2_thesis_mm_s": float(get("pgv_c2_mm_s")),
                "pgv_c1_scaled_record_mm_s": float(get("pgv_c1_record_scaled_mm_s")),
                "pgv_c2_scaled_record_mm_s": float(get("pgv_c2_record_scaled_mm_s")),
                "peak_vx_orbit_mm_s": float(get("pgv_c1_model_mm_s")),
                "peak_vy_orbit_mm_s": float(get("pgv_c2_model_mm_s")),
                "d_max_orbit_mm": float(get("d_max_orbit_mm")),
                "C_thesis": float(get("C_thesis")),
                "C_model": float(get("C_model")),
                "available": int(get("available")),
                "orbit_generation": str(get("startup")),
                "reason": str(get("reason")),
            }
        )
    return pd.DataFrame(rows)


def shape_factor_table(r_mm: float = 400.0, a_mm: float = 400.0, b_mm: float = 133.0, n: int = 4000) -> pd.DataFrame:
    """Table 3-3: C of a sampled circle, ellipse and line (eqs 3-1..3-3) beside the closed forms."""
    th = np.linspace(0.0, 2.0 * np.pi, n + 1)
    h = ((a_mm - b_mm) / (a_mm + b_mm)) ** 2
    perimeter = math.pi * (a_mm + b_mm) * (1 + 3 * h / (10 + math.sqrt(4 - 3 * h)))  # Ramanujan
    line = np.linspace(-r_mm, r_mm, n)
    cases = [
        ("circular", f"r = {r_mm:g} mm", r_mm * np.cos(th), r_mm * np.sin(th), 1.0, "C = r / r = 1"),
        (
            "ellipse",
            f"a x b = {a_mm:g} x {b_mm:g} mm",
            a_mm * np.cos(th),
            b_mm * np.sin(th),
            2 * math.pi * b_mm / perimeter,
            "C = 2 pi b / perimeter (thesis: 1 > C > 0)",
        ),
        ("linear", f"length {2 * r_mm:g} mm through the origin", line, 0.0 * line, 0.0, "A = 0, C = 0"),
    ]
    return pd.DataFrame(
        [
            {"orbit": name, "geometry": geom, "C_closed_form": c, "C_computed": orbit_C(x, y), "thesis": note}
            for name, geom, x, y, c, note in cases
        ]
    )
