"""The dcfpb SDOF rebuilt in openseespy with the FPBearingPTV element (Kumar et al. 2015).

Model: a fixed node and a mass node at the same point (3D, 6 dof per node), joined by
FPBearingPTV (local x vertical, local y = global X, local z = global Y).  The mass node
carries the horizontal mass N/g in X (and Y for 2D runs; Y is fixed in 1D), no vertical
mass and no rotations.  The vertical load N = p pi phi^2/4 is applied statically first
(``loadConst -time 0`` resets the element's time history), then the ground acceleration
drives the mass through UniformExcitation with Newmark average acceleration
(gamma 1/2, beta 1/4) and Newton iterations at the same dt as dcfpb.

What the element does, read from FPBearingPTV.cpp (and checked here on its responses):

* friction factors are computed once per step, at the first iteration, from the Newmark
  predictor state, i.e. the displacement and |velocity| of the *previous* step; the speed
  includes the vertical component on the sphere, sqrt((u.v/R)^2 + |v|^2);
* kp = 0.7^((p - pRef)/50), kv = 1 - 0.5 exp(-a v), kT = 0.789 (0.7^(T/50) + 0.4) (0.789, not
  the 0.79 of Kumar et al.), p = N / (22/7 r^2): pi is 22/7 throughout;
* heat flux at the plate centre q = mu p v while |u| < 0.886 r (a circle on the resultant
  displacement, like dcfpb's |u| <= sqrt(pi) phi/4), whether sliding or not; temperature
  T = 20 + sqrt(D/pi)/k sum_j q_{n-j} dt / sqrt(t_j): a rectangle rule that weights the newest
  step by dt/sqrt(dt) instead of 2 sqrt(dt), so it reads low; ambient fixed at 20 degC; O(N^2) work per run;
* IsTemperatureDependent = 0 still runs that O(N^2) sum (any flag within 10 of 1 does);
  a flag of 20 skips it (``skip_heat=True``);
* pendulum stiffness N / sqrt(R^2 - u^2) per axis (dcfpb: N/R).

Units: N, mm, s, degC (FPBearingPTV unit flag 3); conductivity k in N/(s degC), which is
the number of W/(m degC): dcfpb's 0.016 W/(mm degC) is 16.
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..bearing.constants import DT_S, G_MM_S2, STEEL_CONDUCTIVITY_W_MM_C, STEEL_DIFFUSIVITY_MM2_S
from ..bearing.friction import get_law
from ..bearing.model import BearingModel
from ..bearing.simulate import _check_series, resample
from .loader import import_opensees

UNIT_N_MM_S = 3
"""FPBearingPTV unit flag: N, mm, s, degC."""

SKIP_HEAT_FLAG = 20
"""IsTemperatureDependent value that skips the element's O(N^2) heat sum (|flag - 1| > 10)."""

AMBIENT_C = 20.0
"""Plate temperature hard-coded in FPBearingPTV, degC."""

VERTICAL_STIFFNESS_N_MM = 1.0e9
"""Axial spring of the bearing (rigid in practice: 0.008 mm under 7.5 MN)."""


@dataclass(frozen=True)
class ElementArgs:
    """FPBearingPTV arguments derived from a BearingModel (N, mm, s, degC)."""

    mu_ref: float
    pressure_dep: int
    p_ref_mpa: float
    temperature_flag: int
    diffusivity_mm2_s: float
    conductivity_n_s_c: float
    velocity_dep: int
    rate_s_mm: float
    r_effective_mm: float
    r_contact_mm: float
    k_initial_n_mm: float
    vertical_load_n: float
    mass: float
    kT_scale: float


def _law_coefficients(model: BearingModel) -> tuple[float, float, float]:
    """(p_ref MPa, rate s/mm, kT scale) of a Kumar-form law set; ValueError for any other law."""
    law = get_law(model.law)
    rows = law.as_array()
    p, v, t = rows
    ok = (
        int(p[0]) == 4
        and np.allclose(p[1:3], (0.7, 0.02))
        and int(v[0]) == 2
        and math.isclose(v[1], 0.5)
        and int(t[0]) == 5
        and np.allclose(t[2:5], (0.7, 0.02, 0.40))
    )
    if not ok:
        raise ValueError(
            f"BearingModel.law={law.name!r}: FPBearingPTV hard-codes the Kumar et al. (2015) forms; "
            "expected dcfpb.bearing.friction.kumar2015(p_ref_mpa=..., rate_s_per_m=...)"
        )
    return float(p[3]), float(v[2]), float(t[1])


def element_args(model: BearingModel, skip_heat: bool = False) -> ElementArgs:
    """Translate a dcfpb BearingModel into FPBearingPTV arguments; ValueError when it cannot match.

    The element is a single concave surface with centre-point heating and 20 degC ambient,
    so the model must be ``kinematics='single'``, ``model='simplified'``, ``T0_c=20``,
    ``heat_partition=1``, coupled, undamped and use the Kumar law forms.  kInitial is
    kf + N/Rs so that the elastic (sticking) stiffness equals dcfpb's kp + kf.
    """
    checks = [
        ("kinematics", model.kinematics == "single", "'single' (FPBearingPTV is a single concave surface)"),
        ("model", model.model == "simplified", "'simplified' (FPBearingPTV heats the plate centre only)"),
        ("T0_c", math.isclose(model.T0_c, AMBIENT_C), f"{AMBIENT_C} (FPBearingPTV hard-codes 20 degC)"),
        ("heat_partition", math.isclose(model.heat_partition, 1.0), "1.0 (FPBearingPTV puts all heat into the plate)"),
        ("coupling", model.coupling, "True (FPBearingPTV uses a circular yield surface)"),
        ("damping_n_s_mm", model.damping_n_s_mm == 0.0, "0 (no viscous damping in the comparison)"),
    ]
    for name, ok, expected in checks:
        if not ok:
            raise ValueError(f"BearingModel.{name}={getattr(model, name)!r}: expected {expected}")
    p_ref, rate, kt_scale = _law_coefficients(model)
    n_load = model.vertical_load_n
    t_flag = SKIP_HEAT_FLAG if skip_heat else int(model.temperature_dep)
    return ElementArgs(
        mu_ref=model.mu0,
        pressure_dep=int(model.pressure_dep),
        p_ref_mpa=p_ref,
        temperature_flag=t_flag,
        diffusivity_mm2_s=STEEL_DIFFUSIVITY_MM2_S,
        # W/(mm degC) -> N mm/s/(mm degC) = N/(s degC)
        conductivity_n_s_c=STEEL_CONDUCTIVITY_W_MM_C * 1000.0,
        velocity_dep=int(model.velocity_dep),
        rate_s_mm=rate,
        r_effective_mm=model.Rs_mm,
        r_contact_mm=model.phi_mm / 2.0,
        k_initial_n_mm=model.kf_n_mm + n_load / model.Rs_mm,
        vertical_load_n=n_load,
        mass=model.mass,
        kT_scale=kt_scale,
    )


def _build(ops, a: ElementArgs, two_d: bool, tol_mm: float, max_iter: int) -> None:
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    ops.node(1, 0.0, 0.0, 0.0)
    ops.node(2, 0.0, 0.0, 0.0)
    ops.fix(1, 1, 1, 1, 1, 1, 1)
    ops.fix(2, 0, 0 if two_d else 1, 0, 1, 1, 1)
    ops.mass(2, a.mass, a.mass if two_d else 0.0, 0.0, 0.0, 0.0, 0.0)
    ops.uniaxialMaterial("Elastic", 1, VERTICAL_STIFFNESS_N_MM)
    for tag in (2, 3, 4):  # torsion and rocking: restrained at the nodes anyway
        ops.uniaxialMaterial("Elastic", tag, 1.0)
    ops.element(
        "FPBearingPTV",
        1,
        1,
        2,
        a.mu_ref,
        a.pressure_dep,
        a.p_ref_mpa,
        a.temperature_flag,
        a.diffusivity_mm2_s,
        a.conductivity_n_s_c,
        a.velocity_dep,
        a.rate_s_mm,
        a.r_effective_mm,
        a.r_contact_mm,
        a.k_initial_n_mm,
        1,
        2,
        3,
        4,
        0.0,
        0.0,
        1.0,  # local x: vertical
        1.0,
        0.0,
        0.0,  # local y: global X (local z = x cross y = global Y)
        0.0,
        0,
        0.0,
        max_iter,
        1e-12,
        UNIT_N_MM_S,
    )
    # static vertical load, then freeze it and restart the clock (the element resets its history)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, 0.0, 0.0, -a.vertical_load_n, 0.0, 0.0, 0.0)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("BandGeneral")
    ops.test("NormDispIncr", tol_mm, max_iter)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    if ops.analyze(1) != 0:
        raise RuntimeError("OpenSees: the static vertical load step did not converge")
    ops.loadConst("-time", 0.0)
    ops.wipeAnalysis()


def _excite(ops, agx_mm_s2, agy_mm_s2, dt_s: float, tol_mm: float, max_iter: int) -> None:
    ops.timeSeries("Path", 2, "-dt", dt_s, "-values", *agx_mm_s2.tolist())
    ops.pattern("UniformExcitation", 2, 1, "-accel", 2)
    if agy_mm_s2 is not None:
        ops.timeSeries("Path", 3, "-dt", dt_s, "-values", *agy_mm_s2.tolist())
        ops.pattern("UniformExcitation", 3, 2, "-accel", 3)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("BandGeneral")
    ops.test("NormDispIncr", tol_mm, max_iter)
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")


RECORDERS = {
    # name: (kind, response, columns kept after the time column)
    "disp": ("Node", "disp", 2),
    "vel": ("Node", "vel", 2),
    "force": ("Element", "basicForce", 6),
    "temp": ("Element", "temperature", 1),
    "factors": ("Element", "MuFactors", 3),
    "flux": ("Element", "HeatFlux", 1),
}


def _add_recorders(ops, folder: str) -> dict:
    paths = {}
    for name, (kind, resp, _) in RECORDERS.items():
        path = os.path.join(folder, f"{name}.out")
        if kind == "Node":
            ops.recorder("Node", "-file", path, "-time", "-precision", 16, "-node", 2, "-dof", 1, 2, resp)
        else:
            ops.recorder("Element", "-file", path, "-time", "-precision", 16, "-ele", 1, resp)
        paths[name] = path
    return paths


def _run_steps(ops, n_steps: int, dt_s: float) -> int:
    """Analyse n_steps of dt_s; a step Newton fails is retried with other algorithms. Returns retried steps."""
    retried = 0
    while True:
        done = int(round(ops.getTime() / dt_s))
        if done >= n_steps or ops.analyze(n_steps - done, dt_s) == 0:
            return retried
        done = int(round(ops.getTime() / dt_s))
        ok = -1
        for algo in (("ModifiedNewton", "-initial"), ("KrylovNewton",), ("NewtonLineSearch",)):
            ops.algorithm(*algo)
            ok = ops.analyze(1, dt_s)
            if ok == 0:
                break
        ops.algorithm("Newton")
        if ok != 0:
            raise RuntimeError(f"OpenSees: step {done + 1} (t = {(done + 1) * dt_s:.4f} s) did not converge")
        retried += 1


def _read(path: str, n_rows: int, n_cols: int) -> np.ndarray:
    data = np.loadtxt(path, ndmin=2)
    if data.shape[0] != n_rows:
        raise RuntimeError(f"OpenSees recorder {path}: expected {n_rows} rows, got {data.shape[0]}")
    return data[:, 1 : 1 + n_cols]


def run_fpbearingptv(
    ag_x_g,
    ag_y_g=None,
    dt_input_s: float = 0.01,
    model: BearingModel | None = None,
    dt_s: float = DT_S,
    skip_heat: bool = False,
    tol_mm: float = 1e-8,
    max_iter: int = 50,
) -> xr.Dataset:
    """Rigid mass on one FPBearingPTV under ground acceleration (g), same interface as ``simulate_sdof``.

    The record is resampled (linear, ``dcfpb.bearing.simulate.resample``) to dt_s, so both
    programs see the same excitation.  ``skip_heat`` passes IsTemperatureDependent=20.
    Returns a Dataset with ``ux, uy, vx, vy`` (mm, mm/s), ``Fx, Fy`` (N, horizontal
    bearing force), ``T`` (degC, plate centre), ``kp, kT, kv`` (friction factors), ``mu``
    and ``q`` (W/mm^2, centre heat flux); index 0 is the state at rest.  Attributes:
    ``runtime_s`` (wall time of the analysis loop, recorders included, model set-up
    excluded), ``d_max_mm``, ``T_max_C`` (NaN with skip_heat), ``F_max_N``,
    ``retried_steps``, ``n_steps``.
    """
    model = model or BearingModel(kinematics="single", law="kumar2015")
    args = element_args(model, skip_heat=skip_heat)
    agx = resample(_check_series("ag_x_g", ag_x_g), dt_input_s, dt_s) * G_MM_S2
    two_d = ag_y_g is not None
    agy = None
    if two_d:
        agy = resample(_check_series("ag_y_g", ag_y_g), dt_input_s, dt_s) * G_MM_S2
        n = min(agx.size, agy.size)
        agx, agy = agx[:n], agy[:n]
    n = agx.size
    ops = import_opensees()
    with tempfile.TemporaryDirectory(prefix="dcfpb_opensees_") as folder:
        _build(ops, args, two_d, tol_mm, max_iter)
        _excite(ops, agx, agy, dt_s, tol_mm, max_iter)
        paths = _add_recorders(ops, folder)
        t0 = time.perf_counter()
        retried = _run_steps(ops, n - 1, dt_s)
        runtime = time.perf_counter() - t0
        ops.wipe()  # closes (flushes) the recorders
        cols = {name: _read(paths[name], n - 1, RECORDERS[name][2]) for name in RECORDERS}
    return _to_dataset(cols, n, dt_s, model, args, two_d, runtime, retried, skip_heat, agx, agy)


def _to_dataset(cols, n, dt_s, model, args: ElementArgs, two_d, runtime, retried, skip_heat, agx, agy) -> xr.Dataset:
    def series(values, at_rest=0.0):
        out = np.empty(n)
        out[0] = at_rest
        out[1:] = values
        return out

    disp, vel, force, fac = cols["disp"], cols["vel"], cols["force"], cols["factors"]
    # with skip_heat the element never updates it and reports its initial value
    temp = series(cols["temp"][:, 0], AMBIENT_C)
    mu = series(args.mu_ref * fac[:, 0] * fac[:, 1] * fac[:, 2], np.nan)
    v = {
        "ux": (series(disp[:, 0]), "mm", "bearing displacement, x"),
        "uy": (series(disp[:, 1]) if two_d else np.zeros(n), "mm", "bearing displacement, y"),
        "vx": (series(vel[:, 0]), "mm/s", "bearing velocity, x"),
        "vy": (series(vel[:, 1]) if two_d else np.zeros(n), "mm/s", "bearing velocity, y"),
        "Fx": (series(force[:, 1]), "N", "bearing horizontal force (basic qb2), x"),
        "Fy": (series(force[:, 2]) if two_d else np.zeros(n), "N", "bearing horizontal force (basic qb3), y"),
        "N": (series(-force[:, 0], args.vertical_load_n), "N", "axial compression"),
        "T": (temp, "degC", "plate-centre temperature (FPBearingPTV)"),
        "kp": (series(fac[:, 0], np.nan), "1", "pressure factor"),
        "kT": (series(fac[:, 1], np.nan), "1", "temperature factor"),
        "kv": (series(fac[:, 2], np.nan), "1", "velocity factor"),
        "mu": (mu, "1", "friction coefficient used in the step"),
        # N/(mm s) = mW/mm^2 -> W/mm^2
        "q": (series(cols["flux"][:, 0]) * 1e-3, "W/mm2", "plate-centre heat flux"),
        "ag_x": (agx / G_MM_S2, "g", "ground acceleration, x"),
    }
    if two_d:
        v["ag_y"] = (agy / G_MM_S2, "g", "ground acceleration, y")
    ds = xr.Dataset(
        {k: ("time", a, {"units": u, "long_name": ln}) for k, (a, u, ln) in v.items()},
        coords={"time": ("time", np.arange(n) * dt_s, {"units": "s", "long_name": "time"})},
    )
    d = np.hypot(ds.ux.values, ds.uy.values)
    f = np.hypot(ds.Fx.values, ds.Fy.values)
    ds.attrs.update(
        kind="opensees_fpbearingptv",
        dims=2 if two_d else 1,
        dt_s=dt_s,
        n_steps=n,
        runtime_s=runtime,
        d_max_mm=float(d.max()),
        F_max_N=float(f.max()),
        T_max_C=float(np.nanmax(temp)) if not skip_heat else float("nan"),
        retried_steps=int(retried),
        skip_heat=int(skip_heat),
        opensees_version=_version(),
        **{f"ele_{k}": v for k, v in args.__dict__.items()},
    )
    return ds


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("openseespy")
    except Exception:  # pragma: no cover - metadata missing
        return "unknown"
