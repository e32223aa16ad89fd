"""Model prediction of a measured test for given ``Settings``: library runs + measurement-side corrections.

``Predictor`` prepares every test once (analysis step, path on that step,
travel, reversals, smoothed platen velocity/acceleration, plate-centre
cover) and caches library runs (the kernel of ``dcfpb.bearing.simulate.simulate_orbit``) by their
model-side settings, so fitting measurement-side effects costs no new runs.

Prediction of the measured force: the library bearing force (eq 2-2)
blended over the coupled/per-axis and precise/simplified runs by the
``coupling`` / ``heat_resolution`` weights, plus M a + F_m v/|v| when
``rig_inertia_friction`` is on.  Prediction of the sensor temperature: T0 +
the conduction response (``dcfpb.testing_format.sensor``, eq 2-18 at depth 0) to
the flux the plate-centre point receives (eq 2-19): the contact temperature
of the simplified model when ``sensor_depth_mm`` = 0.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import savgol_filter

from ..bearing import kernels as K
from ..bearing.bounds import check_steps
from ..bearing.heat import contact_side_mm
from ..bearing.model import BearingModel
from ..bearing.mu0_source import model_for_mu_n
from ..bearing.simulate import orbit_history
from ..thesis import SPECIMEN
from .baseline import Baseline
from .effects import Settings
from .laws import scaled_law
from .measured import MeasuredTest
from .sensor import sensor_temperature_rise

V_SIGN_MM_S = 2.0  # velocity below which machine friction v/|v| is smoothed (mm/s)
SMOOTH_WINDOW_S = 0.08  # Savitzky-Golay window for platen velocity/acceleration (s)
CACHE_PER_TEST = 400


_EMPTY = np.zeros(0)


def orbit_arrays(ux, uy, dt_s: float, model: BearingModel, N_n=None, mu_factor=None) -> np.ndarray:
    """History array of ``bearing.simulate.simulate_orbit`` (kernel columns ``kernels.H_*``) without the Dataset.

    Skipping the xarray wrapper makes the many short runs of a fit several times faster.
    """
    return orbit_history(ux, uy, dt_s, model, N_n=N_n, mu_factor=mu_factor)[0]


class DiagnosisInputError(ValueError):
    """A test cannot be diagnosed with the baseline (missing geometry, mu0, ...)."""


@dataclass
class Prediction:
    """Predicted measurement of one test on its sample times: F (n, 2) kN, sensor T, contact T, mu.

    ``q_centre_W_mm2`` (analysis grid) and ``sensor_depth_mm`` are what the sensor temperature was computed
    from: a friction multiplier scales that flux, so its effect on the sensor channel follows linearly.
    ``q_slider_W_mm2`` (analysis grid) is the flux under the slider (eq 2-19), which heats the friction surface:
    through it a friction multiplier also changes the contact temperature, and so the friction itself.
    """

    F_kN: np.ndarray
    T_sensor_C: np.ndarray | None
    T_contact_C: np.ndarray
    mu: np.ndarray
    q_centre_W_mm2: np.ndarray | None = None
    sensor_depth_mm: float = 0.0
    q_slider_W_mm2: np.ndarray | None = None


def _savgol(u, dt, deriv):
    n = u.size
    w = max(5, int(round(SMOOTH_WINDOW_S / dt)) | 1)
    if w >= n:
        w = n - 1 if (n - 1) % 2 == 1 else n - 2
    if w < 5:
        return np.gradient(u, dt) if deriv == 1 else np.gradient(np.gradient(u, dt), dt)
    return savgol_filter(u, w, 3, deriv=deriv, delta=dt)


def travel_since_reversal(ux, uy, dt, v=None) -> np.ndarray:
    """Imposed travel (mm) since the start or the last reversal (velocity direction turning > 90 deg).

    ``v``: the smoothed velocity (n, 2) of (ux, uy) when the caller has it already.
    """
    vx, vy = (_savgol(ux, dt, 1), _savgol(uy, dt, 1)) if v is None else (v[:, 0], v[:, 1])
    step = np.hypot(np.diff(ux, prepend=ux[0]), np.diff(uy, prepend=uy[0]))
    vmin = 1e-3 * max(float(np.max(np.hypot(vx, vy))), 1e-9)
    sp = np.hypot(vx, vy)
    # a sample moves when its speed exceeds vmin; near vmin the speed is taken as math.hypot gives it
    for i in np.flatnonzero(np.abs(sp - vmin) <= 1e-9 * vmin):
        sp[i] = math.hypot(vx[i], vy[i])
    mv = np.flatnonzero(sp > vmin)
    # a reversal: a moving sample whose velocity turns > 90 deg from the previous moving sample's
    turn = vx[mv[1:]] * vx[mv[:-1]] + vy[mv[1:]] * vy[mv[:-1]] < 0.0
    starts = [0, *mv[1:][turn].tolist(), ux.size]
    out = np.zeros(ux.size)
    for a, b in zip(starts[:-1], starts[1:], strict=False):
        out[a:b] = np.cumsum(step[a:b])  # travel summed step by step from the reset
    return out


class TestCase:
    """One measured test prepared for the model: analysis grid, path, loads, scales."""

    def __init__(self, test: MeasuredTest, baseline: Baseline, mu0: float, travel_before_mm: float):
        self.test = test
        phi = test.slider_diameter_mm or baseline.phi_mm
        rs = test.Rs_mm or baseline.Rs_mm
        if phi is None:
            raise DiagnosisInputError(
                f"{test.source_path}: no slider_diameter_mm attribute and no 'phi' in the baseline"
            )
        if rs is None:
            raise DiagnosisInputError(f"{test.source_path}: no Rs_mm attribute and no 'Rs' in the baseline")
        self.phi_mm, self.Rs_mm, self.mu0 = float(phi), float(rs), float(mu0)
        self.T0_c = test.T0_C if test.T0_C is not None else 20.0
        self.two_d = test.is_2d
        dt = test.dt_s
        check_steps(
            (test.n - 1) * dt / baseline.dt_max_s + 1,
            f"{test.source_path}: DT {dt:g} s at dt_max_s {baseline.dt_max_s:g} s",
        )
        self.k = max(1, int(math.ceil(dt / baseline.dt_max_s - 1e-9)))
        self.dt_m = dt / self.k
        n = test.n
        self.idx = np.arange(n) * self.k
        tm = np.arange((n - 1) * self.k + 1) * self.dt_m
        if self.k > 1:
            self.ux = CubicSpline(test.time_s, test.ux_mm)(tm)
            self.uy = CubicSpline(test.time_s, test.uy_mm)(tm) if self.two_d else np.zeros_like(tm)
        else:
            self.ux, self.uy = test.ux_mm.copy(), (test.uy_mm.copy() if self.two_d else np.zeros(n))
        area = math.pi * self.phi_mm**2 / 4.0
        n_mean = float(np.mean(test.N_kN)) * 1e3
        self.pressure_mpa = n_mean / area
        varies = (np.max(test.N_kN) - np.min(test.N_kN)) > 0.01 * np.mean(test.N_kN)
        self.N_n = np.interp(tm, test.time_s, test.N_kN * 1e3) if varies else None
        self.half_mm = contact_side_mm(self.phi_mm) / 2.0
        # the library's simplified model heats its centre point within sqrt(pi) phi / 4 of the slider centre
        self.centre_cover = (0.25 * (self.ux**2 + self.uy**2)) <= self.half_mm**2 * (1.0 + 1e-12)
        path = np.hypot(np.diff(self.ux, prepend=self.ux[0]), np.diff(self.uy, prepend=self.uy[0]))
        self.travel_total_mm = travel_before_mm + np.cumsum(path)
        self.travel_before_mm = travel_before_mm
        # platen velocity / acceleration on the measurement grid (smoothed: measured displacement is noisy)
        self.v = np.stack([_savgol(test.ux_mm, dt, 1), _savgol(test.uy_mm, dt, 1)], axis=1)
        # without resampling the analysis path is the measured one (a 1D test's uy is zero in both): same velocity
        self.since_reversal_mm = travel_since_reversal(self.ux, self.uy, self.dt_m, self.v if self.k == 1 else None)
        self.a = np.stack([_savgol(test.ux_mm, dt, 2), _savgol(test.uy_mm, dt, 2)], axis=1)
        # platen speed (mm/s, kept off zero) of the machine-friction term: the same for every prediction
        self.platen_speed = np.sqrt(np.sum(self.v**2, axis=1) + V_SIGN_MM_S**2)
        self.F_meas = np.stack([test.Fx_kN, test.Fy_kN], axis=1)
        self.F_scale = float(np.sqrt(np.mean(np.sum(self.F_meas**2, axis=1))))
        self.T_meas = test.T_sensor_C
        if self.T_meas is not None:
            ref = float(np.median(self.T_meas[: max(3, n // 100)]))
            self.T_scale = max(float(np.sqrt(np.mean((self.T_meas - ref) ** 2))), 5.0)
        self.plate_mm = test.attrs.get("plate_thickness_mm")
        self.cache: OrderedDict = OrderedDict()
        self.sensor_cache: OrderedDict = OrderedDict()
        self.extent_mm = 0.5 * float(np.max(np.hypot(self.ux, self.uy))) + self.half_mm + 25.0

    # ------------------------------------------------------------------ library runs
    def model(self, s: Settings, kind: str, coupled: bool, law: str) -> BearingModel:
        constant = kind == "constant"
        return BearingModel(
            phi_mm=self.phi_mm,
            Rs_mm=self.Rs_mm,
            mu0=self.mu0,
            model=kind,
            pressure_mpa=self.pressure_mpa,
            T0_c=self.T0_c + s.T0_offset_c,
            law=law if constant else scaled_law(law, max(s.pressure, 0), max(s.velocity, 0), max(s.temperature, 0)),
            pressure_dep=s.pressure > 0,
            velocity_dep=s.velocity > 0,
            temperature_dep=s.temperature > 0,
            coupling=coupled,
            heat_partition=min(max(s.heat_partition, 0.0), 1.0),
            heat_partition_per_100c=s.heat_partition_per_100c,
            grid_extent_mm=self.extent_mm,
        )

    def mu_factor(self, s: Settings):
        f = None
        if s.breakaway != 0.0:
            f = 1.0 + s.breakaway * np.exp(-self.since_reversal_mm / max(s.breakaway_travel_mm, 1e-6))
        if s.wear_per_m != 0.0:
            # stepwise: the surface changes between tests, so only the travel before this one counts
            travel_mm = np.full(self.ux.size, self.travel_before_mm) if s.wear_stepwise else self.travel_total_mm
            w = np.maximum(1.0 + s.wear_per_m * travel_mm * 1e-3, 0.05)
            f = w if f is None else f * w
        return f

    def run(self, s: Settings, kind: str, coupled: bool, law: str, extra=None):
        """(F kN (n, 2), contact T, mu, plate-centre flux, slider flux on the analysis grid) of one library run,
        cached; ``extra``: a further friction multiplier per analysis step (not cached)."""
        key = (s.model_key(), kind, coupled)
        hit = self.cache.get(key) if extra is None else None
        if hit is not None:
            self.cache.move_to_end(key)
            return hit
        m = self.model(s, kind, coupled, law)
        factor = self.mu_factor(s)
        if extra is not None:
            factor = np.asarray(extra, dtype=float) if factor is None else factor * extra
        h = orbit_arrays(self.ux, self.uy if self.two_d else None, self.dt_m, m, N_n=self.N_n, mu_factor=factor)
        # the sample times are every k-th analysis step (self.idx): a strided view, then only the columns kept
        rows = h[:: self.k]
        F = rows[:, K.H_FX : K.H_FY + 1] / 1e3
        q_s = h[:, K.H_Q].copy()
        out = (F, rows[:, K.H_T].copy(), rows[:, K.H_MU].copy(), q_s * self.centre_cover, q_s)
        if extra is not None:
            return out
        self.cache[key] = out
        if len(self.cache) > CACHE_PER_TEST:
            self.cache.popitem(last=False)
        return out


class Predictor:
    """Predictions of a set of tests under one baseline (mu0 per slider size, travel along the sequence)."""

    def __init__(self, tests: list[MeasuredTest], baseline: Baseline):
        self.baseline = baseline
        self.kind = baseline.model
        mu0_cache: dict = {}
        ordered = sorted(range(len(tests)), key=lambda i: (tests[i].order if tests[i].order is not None else 10**9, i))
        before = {}
        acc: dict = {}
        for i in ordered:
            t = tests[i]
            spec = t.specimen or "?"
            if "travel_before_m" in t.attrs:
                before[i] = float(t.attrs["travel_before_m"]) * 1e3
            elif t.order is not None:
                before[i] = acc.get(spec, 0.0)
            else:
                before[i] = 0.0
            acc[spec] = before[i] + float(np.sum(np.hypot(np.diff(t.ux_mm), np.diff(t.uy_mm))))
        self.cases = []
        for i, t in enumerate(tests):
            self.cases.append(TestCase(t, baseline, self._mu0(t, mu0_cache), before[i]))

    def _mu0(self, test: MeasuredTest, cache: dict) -> float:
        b = self.baseline
        if b.mu0 is not None:
            return b.mu0
        if b.mu_n is not None:
            phi = test.slider_diameter_mm or b.phi_mm
            key = (phi, b.model)
            if key not in cache:
                if b.model == "constant":
                    cache[key] = b.mu_n
                else:
                    # the baseline's mu_n is matched by the model itself (T05 calibration, baseline.py)
                    cache[key] = model_for_mu_n(
                        b.mu_n,
                        mu0_source="calibrated",
                        phi_mm=phi,
                        model=b.model,
                        Rs_mm=test.Rs_mm or b.Rs_mm or SPECIMEN.Rs_mm,
                        law=b.law,
                    ).mu0
            return cache[key]
        if test.mu0 is not None:
            return test.mu0
        raise DiagnosisInputError(f"{test.source_path}: no mu0/mu_n in the baseline and no mu0 attribute in the test")

    def __len__(self):
        return len(self.cases)

    def predict(self, i: int, s: Settings, extra=None) -> Prediction:
        """Prediction of test i under settings s; ``extra``: a further friction multiplier per analysis step (a
        data-driven correction run through the model, with its heat), not cached."""
        c = self.cases[i]
        kinds = (
            [("constant", 1.0)]
            if self.kind == "constant"
            else [(k, w) for k, w in (("simplified", 1.0 - s.heat_resolution), ("precise", s.heat_resolution)) if w > 0]
        )
        couplings = [(True, s.coupling), (False, 1.0 - s.coupling)] if c.two_d else [(True, 1.0)]
        F = 0.0
        T = 0.0
        mu = 0.0
        q = 0.0
        q_slider = 0.0
        for kind, wk in kinds:
            for coupled, wc in couplings:
                w = wk * wc
                if w <= 0:
                    continue
                f, t, m, qc, qs = c.run(s, kind, coupled, self.baseline.law, extra)
                F = F + w * f
                T = T + w * t
                mu = mu + w * m
                q = q + w * qc
                q_slider = q_slider + w * qs
        if s.platen_mass_t != 0.0 or s.machine_friction_kN != 0.0:
            F = F + s.platen_mass_t * c.a * 1e-3 + s.machine_friction_kN * c.v / c.platen_speed[:, None]
        t_sens = None
        depth = 0.0
        if c.T_meas is not None:
            plate = float(c.plate_mm) if c.plate_mm else None
            depth = max(s.sensor_depth_mm, 0.0) if plate is None else min(max(s.sensor_depth_mm, 0.0), plate)
            # the sensor rise depends on the runs' flux and the depth only: cached (measurement-side fits reuse it)
            key = (s.model_key(), s.coupling, s.heat_resolution, depth)
            rise = c.sensor_cache.get(key) if extra is None else None
            if rise is None:
                rise = sensor_temperature_rise(q, c.dt_m, depth, plate)[c.idx]
                if extra is None:
                    c.sensor_cache[key] = rise
                    if len(c.sensor_cache) > CACHE_PER_TEST:
                        c.sensor_cache.popitem(last=False)
            t_sens = c.T0_c + s.T0_offset_c + rise
        return Prediction(
            F_kN=np.asarray(F),
            T_sensor_C=t_sens,
            T_contact_C=np.asarray(T),
            mu=np.asarray(mu),
            q_centre_W_mm2=np.asarray(q) if t_sens is not None else None,
            sensor_depth_mm=depth,
            q_slider_W_mm2=np.asarray(q_slider),
        )
