"""Virtual test rig: a higher-fidelity emulation of a displacement-controlled DCFP bearing test.

``RigConfig`` holds every rig effect with its own parameter (each switchable:
the default value means "not planted", i.e. what the design model assumes);
``run_rig`` imposes a displacement history and returns what the laboratory
would record, as a ``MeasuredTest`` labelled EMULATED.

Measurement side (not in the kernel): the platen inertia and machine friction
left in the recorded force (F_a = F_b + F_I + F_m, eq 2-3: the laboratory
should remove F_I + F_m; ``platen_mass_t`` / ``machine_friction_kN`` are what
it failed to remove), the thermocouple (depth, time constant: in the kernel),
and sensor noise on force, displacement, vertical load and temperature.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..bearing.constants import (
    ELASTIC_STIFFNESS_N_MM,
    PRESSURE_MPA,
    STEEL_CONDUCTIVITY_W_MM_C,
    STEEL_DIFFUSIVITY_MM2_S,
    T0_C,
)
from ..bearing.heat import contact_side_mm
from ..testing_format.laws import scaled_law
from ..testing_format.measured import MeasuredTest
from ..thesis import SPECIMEN
from . import kernels as RK

EMULATED_NOTE = "EMULATED data from the dcfpb virtual test rig (dcfpb lab), not a laboratory measurement"


@dataclass(frozen=True)
class RigConfig:
    """Parameters of the virtual rig; units in the names.  Defaults = nothing planted.

    Friction strengths (temperature, velocity, pressure: 0 = factor absent,
    1 = thesis law eqs 2-4..2-6) scale each factor (see ``dcfpb.testing_format.laws``).
    coupling: weight of the circular yield surface (1) against per-axis (0).
    heat_resolution: weight of the patch-mean surface temperature against the
    plate-centre surface temperature in the friction temperature.
    heat_partition: fraction of the frictional heat entering the plate.
    T0_offset_c: true initial temperature minus the recorded T0_C.
    breakaway: static/kinetic - 1 right after every stick, decaying over
    breakaway_travel_mm of slip.  wear_per_m: relative change of mu per metre
    of accumulated travel (saturating over wear_scale_m).  platen_mass_t,
    machine_friction_kN: inertia and machine friction left in the recorded
    force.  sensor_depth_mm / sensor_tau_s: thermocouple depth below the
    sliding surface (plate centre) and time constant.

    Mechanisms outside the diagnosis catalogue (``dcfpb.lab.unmodelled``; 0 = absent),
    each a factor on mu: patch_mu, a friction patch on the plate, 1 + p exp(-((x - patch_x_mm) /
    patch_width_mm)^2 / 2) at slider position x; direction_asymmetry, 1 + a vx/|v|;
    outward_asymmetry, 1 + b (u . v)/(|u| |v|) (moving out from the centre against back);
    low_speed_rise, 1 + c exp(-|v| / low_speed_v_mm_s); run_in, 1 + r exp(-s / run_in_mm), s the
    travel since the start of the test; hot_softening, 1 - d / (1 + exp(-(T_f - hot_softening_c) /
    hot_softening_width_c)), T_f the rig's friction temperature (degC); cycle_hardening,
    1 + h (1 - exp(-n / cycle_hardening_reversals)), n the velocity reversals since the start of the
    test; waviness, 1 + w sin(2 pi x / waviness_mm) at slider position x on the plate; edge_rise,
    1 + e (|x| / edge_mm)^4; cold_start, 1 + c exp(-max(T_f - T0, 0) / cold_start_c), T0 the plate's
    true initial temperature; long_test_rise, 1 + g max(s - long_test_mm, 0) / 1 m; edge_band,
    1 + e / (1 + exp(-(|x| - edge_band_mm) / edge_band_width_mm)); one_way_rise, 1 + a max(vx/|v|, 0).

    Other forms of catalogue mechanisms (``dcfpb.lab.variants``; defaults = the catalogue-like form):
    wear_stepwise, wear from the travel before the test only (mu constant within a test);
    breakaway_tail, a second breakaway stage + t exp(-slip / breakaway_tail_mm); heat_partition_temp,
    heat partition heat_partition / (1 + c (T_f - T0) / 100 degC), falling as the friction surface heats.
    """

    phi_mm: float = SPECIMEN.phi_mm
    Rs_mm: float = SPECIMEN.Rs_mm
    mu0: float = SPECIMEN.mu0
    law: str = "thesis"
    temperature: float = 1.0
    velocity: float = 1.0
    pressure: float = 1.0
    coupling: float = 1.0
    heat_resolution: float = 0.0
    heat_partition: float = 1.0
    T0_offset_c: float = 0.0
    breakaway: float = 0.0
    breakaway_travel_mm: float = 8.0
    wear_per_m: float = 0.0
    wear_scale_m: float = 20.0
    platen_mass_t: float = 0.0
    machine_friction_kN: float = 0.0
    machine_friction_v_mm_s: float = 10.0
    sensor_depth_mm: float = 0.0
    sensor_tau_s: float = 0.0
    patch_mu: float = 0.0
    patch_x_mm: float = 20.0
    patch_width_mm: float = 15.0
    direction_asymmetry: float = 0.0
    outward_asymmetry: float = 0.0
    low_speed_rise: float = 0.0
    low_speed_v_mm_s: float = 15.0
    run_in: float = 0.0
    run_in_mm: float = 1500.0
    hot_softening: float = 0.0
    hot_softening_c: float = 110.0
    hot_softening_width_c: float = 8.0
    cycle_hardening: float = 0.0
    cycle_hardening_reversals: float = 6.0
    waviness: float = 0.0
    waviness_mm: float = 60.0
    edge_rise: float = 0.0
    edge_mm: float = 100.0
    cold_start: float = 0.0
    cold_start_c: float = 15.0
    long_test_rise: float = 0.0
    long_test_mm: float = 1000.0
    edge_band: float = 0.0
    edge_band_mm: float = 70.0
    edge_band_width_mm: float = 5.0
    one_way_rise: float = 0.0
    wear_stepwise: bool = False
    breakaway_tail: float = 0.0
    breakaway_tail_mm: float = 150.0
    heat_partition_temp: float = 0.0
    plate_thickness_mm: float = 50.0
    k_w_mm_c: float = STEEL_CONDUCTIVITY_W_MM_C
    D_mm2_s: float = STEEL_DIFFUSIVITY_MM2_S
    kf_n_mm: float = ELASTIC_STIFFNESS_N_MM
    hx_mm: float | None = None
    hz0_mm: float = 0.02
    hz_ratio: float = 1.25
    dt_s: float | None = None
    force_noise_kN: float = 0.3
    temperature_noise_c: float = 0.2
    displacement_noise_mm: float = 0.001
    load_noise_frac: float = 5e-4

    def __post_init__(self):
        for name in (
            "phi_mm",
            "Rs_mm",
            "plate_thickness_mm",
            "k_w_mm_c",
            "D_mm2_s",
            "kf_n_mm",
            "hz0_mm",
            "breakaway_travel_mm",
            "wear_scale_m",
            "machine_friction_v_mm_s",
            "patch_width_mm",
            "low_speed_v_mm_s",
            "run_in_mm",
            "hot_softening_width_c",
            "cycle_hardening_reversals",
            "waviness_mm",
            "breakaway_tail_mm",
            "edge_mm",
            "cold_start_c",
            "edge_band_width_mm",
        ):
            if not getattr(self, name) > 0:
                raise ValueError(f"RigConfig.{name}={getattr(self, name)!r}: expected a positive value")
        for name in ("coupling", "heat_resolution"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"RigConfig.{name}={getattr(self, name)!r}: expected a weight in [0, 1]")
        if not 0 <= self.heat_partition <= 1:
            raise ValueError(f"RigConfig.heat_partition={self.heat_partition!r}: expected a fraction in [0, 1]")
        if not 0 <= self.sensor_depth_mm <= self.plate_thickness_mm:
            raise ValueError(f"RigConfig.sensor_depth_mm={self.sensor_depth_mm!r}: expected 0..plate_thickness_mm")
        for name in ("patch_mu", "direction_asymmetry", "outward_asymmetry", "waviness"):
            if not -1 < getattr(self, name) < 1:
                raise ValueError(f"RigConfig.{name}={getattr(self, name)!r}: expected a value in (-1, 1)")
        if not self.long_test_mm >= 0:
            raise ValueError(f"RigConfig.long_test_mm={self.long_test_mm!r}: expected a travel >= 0 (mm)")
        if not self.edge_band_mm >= 0:
            raise ValueError(f"RigConfig.edge_band_mm={self.edge_band_mm!r}: expected a position >= 0 (mm)")
        for name in (
            "low_speed_rise",
            "run_in",
            "edge_rise",
            "cold_start",
            "long_test_rise",
            "edge_band",
            "one_way_rise",
        ):
            if getattr(self, name) < 0:
                raise ValueError(f"RigConfig.{name}={getattr(self, name)!r}: expected a value >= 0")
        # mu stays positive: neither the hot softening nor a (negative) cycle hardening removes all of it
        if not 0 <= self.hot_softening < 1:
            raise ValueError(f"RigConfig.hot_softening={self.hot_softening!r}: expected a value in [0, 1)")
        if not self.cycle_hardening > -1:
            raise ValueError(f"RigConfig.cycle_hardening={self.cycle_hardening!r}: expected a value > -1")
        if not self.hot_softening_c > -273.15:
            raise ValueError(
                f"RigConfig.hot_softening_c={self.hot_softening_c!r}: expected a temperature above absolute zero (degC)"
            )
        if self.hz_ratio < 1:
            raise ValueError(f"RigConfig.hz_ratio={self.hz_ratio!r}: expected >= 1")
        for name in (
            "mu0",
            "breakaway",
            "breakaway_tail",
            "heat_partition_temp",
            "platen_mass_t",
            "machine_friction_kN",
            "sensor_tau_s",
            "force_noise_kN",
            "temperature_noise_c",
            "displacement_noise_mm",
            "load_noise_frac",
            "temperature",
            "velocity",
            "pressure",
        ):
            if getattr(self, name) < 0:
                raise ValueError(f"RigConfig.{name}={getattr(self, name)!r}: expected a value >= 0")

    def replace(self, **kw) -> RigConfig:
        return dataclasses.replace(self, **kw)

    def planted(self) -> dict:
        """The fields that differ from the defaults (what was planted)."""
        ref = RigConfig()
        return {
            f.name: getattr(self, f.name)
            for f in dataclasses.fields(self)
            if getattr(self, f.name) != getattr(ref, f.name)
        }


def z_cells(thickness_mm: float, hz0_mm: float, ratio: float) -> np.ndarray:
    """Cell thicknesses (mm) through the plate: hz0 at the surface, growing geometrically, summing to the thickness."""
    cells = []
    h, total = hz0_mm, 0.0
    while total + h < thickness_mm:
        cells.append(h)
        total += h
        h *= ratio
    rest = thickness_mm - total
    if cells and rest < 0.5 * cells[-1]:
        cells[-1] += rest
    else:
        cells.append(rest)
    return np.asarray(cells)


def plate_grid(extent_x_mm: float, extent_y_mm: float | None, hx_mm: float):
    """(x0, hx, nx, y0, hy, ny): odd cell counts centred on the plate centre covering +-extent."""
    nxh = int(math.ceil(extent_x_mm / hx_mm))
    nx = 2 * nxh + 1
    if extent_y_mm is None:
        return -nxh * hx_mm, hx_mm, nx, 0.0, 1.0, 1
    nyh = int(math.ceil(extent_y_mm / hx_mm))
    return -nxh * hx_mm, hx_mm, nx, -nyh * hx_mm, hx_mm, 2 * nyh + 1


def kernel_inputs(cfg: RigConfig, ux, uy, n_load_n, T0_true_c: float, s0_mm: float, two_d: bool):
    """(par, law, hz) of ``kernels.rig_kernel`` for one test."""
    dt = cfg.dt_s or (0.004 if two_d else 0.002)
    hx = cfg.hx_mm or (15.0 if two_d else 5.0)
    half = contact_side_mm(cfg.phi_mm) / 2.0
    margin = 3 * hx
    ex = 0.5 * float(np.max(np.abs(ux))) + half + margin
    ey = 0.5 * float(np.max(np.abs(uy))) + 0.5 * cfg.phi_mm + margin if two_d else None
    if two_d:
        ex = 0.5 * float(np.max(np.abs(ux))) + 0.5 * cfg.phi_mm + margin
    x0, hx, nx, y0, hy, ny = plate_grid(ex, ey, hx)
    area = math.pi * cfg.phi_mm**2 / 4.0
    n_ref = float(np.mean(n_load_n))
    par = np.zeros(RK.N_RPAR)
    par[RK.R_MU0] = cfg.mu0
    par[RK.R_N_REF] = n_ref
    par[RK.R_SIGMA_REF] = n_ref / area
    par[RK.R_RS] = cfg.Rs_mm
    par[RK.R_KF] = cfg.kf_n_mm
    par[RK.R_USE_P] = float(cfg.pressure > 0)
    par[RK.R_USE_V] = float(cfg.velocity > 0)
    par[RK.R_USE_T] = float(cfg.temperature > 0)
    par[RK.R_COUPLING] = cfg.coupling
    par[RK.R_HEAT_RES] = cfg.heat_resolution
    par[RK.R_HEAT_PART] = cfg.heat_partition
    par[RK.R_HALF] = half
    par[RK.R_BREAK] = cfg.breakaway
    par[RK.R_BREAK_MM] = cfg.breakaway_travel_mm
    par[RK.R_WEAR] = cfg.wear_per_m
    par[RK.R_WEAR_M] = cfg.wear_scale_m
    par[RK.R_S0] = s0_mm
    par[RK.R_DT] = dt
    par[RK.R_T0] = T0_true_c
    par[RK.R_K] = cfg.k_w_mm_c
    par[RK.R_D] = cfg.D_mm2_s
    par[RK.R_SLIDER_FRAC] = 0.5
    par[RK.R_SENSOR_Z] = cfg.sensor_depth_mm
    par[RK.R_SENSOR_TAU] = cfg.sensor_tau_s
    par[RK.R_X0], par[RK.R_HX], par[RK.R_NX] = x0, hx, nx
    par[RK.R_Y0], par[RK.R_HY], par[RK.R_NY] = y0, hy, ny
    par[RK.R_RADIUS] = 0.5 * cfg.phi_mm
    par[RK.R_PATCH], par[RK.R_PATCH_X], par[RK.R_PATCH_W] = cfg.patch_mu, cfg.patch_x_mm, cfg.patch_width_mm
    par[RK.R_DIR], par[RK.R_OUT] = cfg.direction_asymmetry, cfg.outward_asymmetry
    par[RK.R_LOWV], par[RK.R_LOWV_MM_S] = cfg.low_speed_rise, cfg.low_speed_v_mm_s
    par[RK.R_RUNIN], par[RK.R_RUNIN_MM] = cfg.run_in, cfg.run_in_mm
    par[RK.R_HOT], par[RK.R_HOT_C], par[RK.R_HOT_W] = cfg.hot_softening, cfg.hot_softening_c, cfg.hot_softening_width_c
    par[RK.R_CYC], par[RK.R_CYC_N] = cfg.cycle_hardening, cfg.cycle_hardening_reversals
    par[RK.R_WAVE], par[RK.R_WAVE_MM] = cfg.waviness, cfg.waviness_mm
    par[RK.R_WEAR_STEP] = float(cfg.wear_stepwise)
    par[RK.R_BREAK_TAIL], par[RK.R_BREAK_TAIL_MM] = cfg.breakaway_tail, cfg.breakaway_tail_mm
    par[RK.R_HEAT_PART_T] = cfg.heat_partition_temp
    par[RK.R_EDGE], par[RK.R_EDGE_MM] = cfg.edge_rise, cfg.edge_mm
    par[RK.R_COLD], par[RK.R_COLD_C] = cfg.cold_start, cfg.cold_start_c
    par[RK.R_LONG], par[RK.R_LONG_MM] = cfg.long_test_rise, cfg.long_test_mm
    par[RK.R_BAND], par[RK.R_BAND_MM], par[RK.R_BAND_W] = cfg.edge_band, cfg.edge_band_mm, cfg.edge_band_width_mm
    par[RK.R_ONE_WAY] = cfg.one_way_rise
    law = scaled_law(cfg.law, cfg.pressure, cfg.velocity, cfg.temperature).as_array()
    return par, law, z_cells(cfg.plate_thickness_mm, cfg.hz0_mm, cfg.hz_ratio)


def strength_value(what: str, strength, levels: dict) -> float:
    """A planted mechanism's rig-field value: the value of a strength label in ``levels``, or a number."""
    if isinstance(strength, str):
        if strength not in levels:
            raise ValueError(f"{what}={strength!r}: expected one of {list(levels)} or a number")
        return levels[strength]
    return float(strength)


def _imposed_motion(time_s, ux_mm, uy_mm):
    """(t, ux, uy, two_d) of the imposed displacement; a y history of zeros is a 1D test."""
    t = np.asarray(time_s, dtype=float)
    ux = np.asarray(ux_mm, dtype=float)
    two_d = uy_mm is not None and bool(np.any(np.asarray(uy_mm) != 0))
    uy = np.asarray(uy_mm, dtype=float) if two_d else np.zeros_like(ux)
    if uy.size != ux.size or t.size != ux.size:
        raise ValueError(f"run_rig: time_s, ux_mm, uy_mm need equal lengths, got {t.size}, {ux.size}, {uy.size}")
    return t, ux, uy, two_d


def _recording_stride(t: np.ndarray, record_dt_s: float | None) -> tuple[float, int]:
    """(rig step dt, k): the recording keeps every k-th rig step."""
    dt = float(np.median(np.diff(t)))
    k = 1 if record_dt_s is None else max(1, int(round(record_dt_s / dt)))
    if record_dt_s is not None and abs(k * dt - record_dt_s) > 1e-6 * record_dt_s:
        raise ValueError(f"record_dt_s={record_dt_s} s must be a multiple of the rig step {dt:g} s")
    return dt, k


def _residual_machine_force(cfg: RigConfig, ux, uy, dt: float, idx) -> np.ndarray:
    """Platen inertia + machine friction left in the recorded force (kN), eq 2-3 not fully applied."""
    vx, vy = np.gradient(ux, dt), np.gradient(uy, dt)
    ax, ay = np.gradient(vx, dt)[idx], np.gradient(vy, dt)[idx]
    vx, vy = vx[idx], vy[idx]
    soft = cfg.machine_friction_kN / np.sqrt(vx**2 + vy**2 + cfg.machine_friction_v_mm_s**2)
    return np.stack([cfg.platen_mass_t * ax * 1e-3 + soft * vx, cfg.platen_mass_t * ay * 1e-3 + soft * vy], axis=1)


def _sensor_readings(cfg: RigConfig, fb, f_extra, n_load, ux, uy, h, idx, seed, two_d: bool):
    """(force, vertical load, displacement, temperature) as the sensors record them, noise included."""
    # one generator drawn in this order: a test's noise depends on its seed only
    rng = np.random.default_rng(seed)
    f_rec = fb + f_extra + rng.normal(0.0, 1.0, fb.shape) * cfg.force_noise_kN
    n_rec = n_load[idx] / 1e3 * (1.0 + rng.normal(0.0, 1.0, idx.size) * cfg.load_noise_frac)
    u_rec = np.stack([ux[idx], uy[idx]], axis=1) + rng.normal(0.0, 1.0, (idx.size, 2)) * cfg.displacement_noise_mm
    t_rec = h[:, RK.C_TS] + rng.normal(0.0, 1.0, idx.size) * cfg.temperature_noise_c
    if not two_d:
        f_rec[:, 1] = 0.0
        u_rec[:, 1] = 0.0
    return f_rec, n_rec, u_rec, t_rec


def _rig_truth(h, fb, f_extra, ux, uy, s0_mm: float) -> dict:
    """The noise-free rig histories on the recording grid and the travel at the end of the test (wear)."""
    travel = s0_mm + float(np.sum(np.hypot(np.diff(ux), np.diff(uy))))
    return {
        "Fb_kN": fb,
        "F_extra_kN": f_extra,
        "mu": h[:, RK.C_MU],
        "T_friction_C": h[:, RK.C_TF],
        "T_centre_C": h[:, RK.C_TC],
        "T_patch_C": h[:, RK.C_TPATCH],
        "T_sensor_C": h[:, RK.C_TS],
        "q_w_mm2": h[:, RK.C_Q],
        "sliding": h[:, RK.C_SLIDE],
        "wear": h[:, RK.C_WEAR],
        "breakaway": h[:, RK.C_BREAK],
        "unmodelled": h[:, RK.C_EXTRA],
        "travel_end_mm": travel,
    }


def run_rig(
    time_s,
    ux_mm,
    uy_mm=None,
    cfg: RigConfig | None = None,
    pressure_mpa: float = PRESSURE_MPA,
    T0_recorded_c: float = T0_C,
    s0_mm: float = 0.0,
    test_id: str = "T",
    specimen: str = "",
    order: int | None = None,
    seed: int | None = 0,
    record_dt_s: float | None = None,
    record_sensor_depth: bool = False,
    extra_attrs: dict | None = None,
    return_truth: bool = False,
):
    """Run the virtual rig on an imposed displacement (mm) at uniform ``time_s`` (the rig's step) and record it.

    The recording is point-sampled every ``record_dt_s`` (default: every step).
    s0_mm: accumulated travel of the specimen before this test (wear).  Returns a
    ``MeasuredTest`` (forces kN, labelled EMULATED); with ``return_truth`` also a dict
    of the noise-free rig histories on the recording grid.
    """
    cfg = cfg or RigConfig()
    t, ux, uy, two_d = _imposed_motion(time_s, ux_mm, uy_mm)
    dt, k = _recording_stride(t, record_dt_s)
    area = math.pi * cfg.phi_mm**2 / 4.0
    n_load = np.full(ux.size, pressure_mpa * area)
    T0_true = T0_recorded_c + cfg.T0_offset_c
    par, law, hz = kernel_inputs(cfg.replace(dt_s=dt), ux, uy, n_load, T0_true, s0_mm, two_d)
    hist, _ = RK.rig_kernel(ux, uy, n_load, par, law, hz)
    idx = np.arange(0, ux.size, k)
    h = hist[idx]
    fb = np.stack([h[:, RK.C_FX], h[:, RK.C_FY]], axis=1) / 1e3  # kN
    f_extra = _residual_machine_force(cfg, ux, uy, dt, idx)
    f_rec, n_rec, u_rec, t_rec = _sensor_readings(cfg, fb, f_extra, n_load, ux, uy, h, idx, seed, two_d)
    attrs = {
        "emulated": 1,
        "source": EMULATED_NOTE,
        "title": f"EMULATED test {test_id}",
        "rig_dt_s": dt,
        "pressure_mpa_nominal": pressure_mpa,
    }
    attrs.update(extra_attrs or {})
    test = MeasuredTest(
        test_id=test_id,
        time_s=t[idx] - t[0],
        ux_mm=u_rec[:, 0],
        uy_mm=u_rec[:, 1],
        Fx_kN=f_rec[:, 0],
        Fy_kN=f_rec[:, 1],
        N_kN=n_rec,
        slider_diameter_mm=cfg.phi_mm,
        Rs_mm=cfg.Rs_mm,
        T0_C=T0_recorded_c,
        specimen=specimen,
        T_sensor_C=t_rec,
        sensor_depth_mm=cfg.sensor_depth_mm if record_sensor_depth else None,
        order=order,
        mu0=cfg.mu0,
        attrs=attrs,
    )
    if not return_truth:
        return test
    return test, _rig_truth(h, fb, f_extra, ux, uy, s0_mm)
