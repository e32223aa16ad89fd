"""Where the gap lies, axis by axis: the friction residual against every variable a bearing engineer would look at.

The friction residual of a sample is the force residual (measured - model, kN)
projected on the model's friction force F_f = F - N u / (2 Rs) (eq 2-2): a
least-squares coefficient c = sum(r . F_f) / sum(|F_f|^2) over a set of
samples is the relative excess of the measured friction coefficient over the
model's (mu_meas / mu_model - 1).  Axes (``AXES``): slider position x on the
plate, sliding direction (sign of v), moving out from the centre or back
(sign of u . v), |v|, model contact temperature, travel since the test start,
accumulated travel of the specimen, time since the test start, cycle number,
model force level and travel since the last reversal.

Statistic of an axis: the share of the baseline gap^2 (the fitted objective,
``dcfpb.diagnosis.metrics``) that a mu multiplier, piecewise constant in the
axis's bins and fitted on the calibration tests of every fold, removes from the
held-out tests (``share_of_gap``).  Its dependence beyond noise is the
increment over a constant multiplier, tested against a null that keeps each
test's residual as it is (autocorrelation, noise, cycle structure) but breaks its
alignment with the axis: every test's residual is shifted circularly by its own
random lag (10-90 % of its length), ``N_PERM`` times.  p-values are family-wise
over all axes (maximum of the increments over the axes under the null,
Westfall-Young), significant at ``ALPHA`` = 0.05.  A shifted residual keeps its slow trends,
so the test is conservative for axes that trend through a test (temperature,
travel, time): a dependence on them must be told apart across tests and cycles.
The statistic reads the force channel alone (the sensor temperature trends
slowly through a test and carries no alignment a circular shift could break);
the data-driven correction itself (``share``) is fitted and scored on the force
and sensor-temperature channels of the gap, as every catalogue effect is: a
friction multiplier scales the frictional heat flux, and the sensor
temperature is linear in that flux.
Axes are ranked by their share (significant ones first);
a second axis enters the data-driven correction when it is significant once
the first is accounted for and adds at least ``PAIR_GAIN`` of held-out shrinkage
(the rule by which a second catalogue effect is called for).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..bearing.friction import ROW_TEMPERATURE, log_slope
from ..testing_format.laws import scaled_law
from ..testing_format.sensor import sensor_rise_rows

MAX_BLOCKS = 3000  # samples per test are averaged in blocks to at most this many (statistic and null)
N_PERM = 199  # circular-shift permutations of the null
ALPHA = 0.05  # family-wise significance over all axes
PAIR_GAIN = 0.10  # a second axis must add this much held-out shrinkage (same as a second effect)
N_BINS = 8  # quantile bins of a continuous axis (4 in a two-axis correction)
N_BINS_PAIR = 4
SEED = 8

# name: (label, unit, kind); kind "cont" = quantile bins, "sign" = two classes, "cycle" = 1, 2, 3, >= 4
AXES = {
    "position": ("slider position x on the plate", "mm", "cont"),
    "direction": ("sliding direction (sign of v)", "", "sign"),
    "out_back": ("moving out from the centre (+) or back (-) (sign of u . v)", "", "sign"),
    "speed": ("|v|", "mm/s", "cont"),
    "temperature": ("model contact temperature", "degC", "cont"),
    "travel_test": ("travel since the test start", "mm", "cont"),
    "travel_specimen": ("accumulated travel of the specimen", "m", "cont"),
    "time": ("time since the test start", "s", "cont"),
    "cycle": ("cycle number", "", "cycle"),
    "force": ("model force level |F|", "kN", "cont"),
    "since_reversal": ("travel since the last reversal", "mm", "cont"),
}


def _dominant(case) -> int:
    t = case.test
    return 0 if np.ptp(t.ux_mm) >= np.ptp(t.uy_mm) else 1


def axis_values(case, pred) -> dict[str, np.ndarray]:
    """{axis: value per measurement sample} of one test (model quantities from ``pred``, the baseline)."""
    t = case.test
    comp = _dominant(case)
    u = np.stack([t.ux_mm, t.uy_mm], axis=1)
    v = case.v
    since = case.since_reversal_mm[case.idx]
    rev = np.flatnonzero(np.diff(since) < 0) + 1
    cyc = np.zeros(t.n, dtype=int)
    for r in rev:
        cyc[r:] += 1
    travel = case.travel_total_mm[case.idx]
    return {
        "position": 0.5 * u[:, comp],
        "direction": np.where(v[:, comp] >= 0, 1.0, -1.0),
        "out_back": np.where(np.sum(u * v, axis=1) >= 0, 1.0, -1.0),
        "speed": np.hypot(v[:, 0], v[:, 1]),
        "temperature": np.nan_to_num(pred.T_contact_C, nan=case.T0_c),
        "travel_test": travel - case.travel_before_mm,
        "travel_specimen": travel * 1e-3,
        "time": t.time_s - t.time_s[0],
        "cycle": np.minimum(1 + cyc // 2, 4).astype(float),
        "force": np.hypot(pred.F_kN[:, 0], pred.F_kN[:, 1]),
        "since_reversal": since,
    }


def temperature_row(predictor):
    """The baseline's temperature factor (law row, eq 2-6) at its strength, or None when mu has no temperature
    dependence (model constant, temperature off)."""
    b = predictor.baseline
    s = b.settings()
    if b.model == "constant" or s.temperature <= 0:
        return None
    return scaled_law(b.law, max(s.pressure, 0), max(s.velocity, 0), s.temperature).as_array()[ROW_TEMPERATURE]


def friction_force(case, pred) -> np.ndarray:
    """Model friction force F - N u / (2 Rs) (kN, n x 2): the regressor of the friction residual."""
    t = case.test
    kp = t.N_kN / (2.0 * case.Rs_mm)
    return pred.F_kN - np.stack([kp * t.ux_mm, kp * t.uy_mm], axis=1)


@dataclass
class Binning:
    """Bins of one axis over all tests: edges (continuous) or class values, labels, per-test bin index."""

    axis: str
    kind: str
    edges: np.ndarray
    labels: list
    index: list  # per test, block -> bin

    @property
    def k(self) -> int:
        return len(self.labels)


def _fmt(x):
    return f"{x:.3g}"


def make_binning(axis: str, values: list[np.ndarray], n_bins: int) -> Binning:
    kind = AXES[axis][2]
    allv = np.concatenate(values)
    if kind == "sign":
        edges = np.array([0.0])
        labels = ["-", "+"]
        index = [(v >= 0).astype(int) for v in values]
    elif kind == "cycle":
        edges = np.array([1.5, 2.5, 3.5])
        labels = ["1", "2", "3", ">=4"]
        index = [np.searchsorted(edges, v) for v in values]
    else:
        q = np.unique(np.quantile(allv, np.linspace(0, 1, n_bins + 1)[1:-1]))
        edges = q
        lo = np.concatenate([[allv.min()], q])
        hi = np.concatenate([q, [allv.max()]])
        labels = [f"{_fmt(a)}-{_fmt(b)}" for a, b in zip(lo, hi, strict=False)]
        index = [np.searchsorted(edges, v, side="right") for v in values]
    return Binning(axis, kind, edges, labels, index)


class AxisAnalysis:
    """The per-axis statistics of one diagnosis: axis values, bins and the friction regressor, prepared once."""

    def __init__(self, predictor, base_preds, gaps_before, fold_list, weight: float):
        self.cases = predictor.cases
        self.fold_list = fold_list
        self.held = sorted({i for _, h in fold_list for i in h})
        self.gap0 = np.asarray(gaps_before, dtype=float)
        self.m, self.F, self.w, vals, self.cycle_block = [], [], [], {a: [] for a in AXES}, []
        self.F_samples = []
        for case, pred in zip(predictor.cases, base_preds, strict=False):
            n = case.test.n
            m = max(1, int(math.ceil(n / MAX_BLOCKS)))
            self.m.append(m)
            self.F_samples.append(friction_force(case, pred))
            self.F.append(self._blocks(self.F_samples[-1], m))
            wt = weight if (case.T_meas is not None and pred.T_sensor_C is not None and weight > 0) else 0.0
            self.w.append(1.0 / (case.F_scale**2 * n * (1.0 + wt)))
            av = axis_values(case, pred)
            mid = np.arange(self.F[-1].shape[0]) * m + (m - 1) // 2
            mid = np.minimum(mid, n - 1)
            for a in AXES:
                vals[a].append(av[a][mid])
            self.cycle_block.append(av["cycle"][mid].astype(int))
        self.values = vals
        self.den = [np.sum(f * f, axis=1) * m for f, m in zip(self.F, self.m, strict=False)]
        self.binnings = {a: make_binning(a, vals[a], N_BINS) for a in AXES}
        self.rng_seed = SEED
        self.base_preds = list(base_preds)
        # weight of the sensor-temperature channel of each test in its gap^2 (0 without one), and the block of
        # every analysis step (its flux heats the sensor from there on)
        self.temperature_row = temperature_row(predictor)
        self.wT, self.step_block = [], []
        for case, pred, m, f in zip(predictor.cases, base_preds, self.m, self.F, strict=False):
            has_t = case.T_meas is not None and pred.T_sensor_C is not None and weight > 0
            self.wT.append(weight / (case.T_scale**2 * case.test.n * (1.0 + weight)) if has_t else 0.0)
            j = np.arange(case.ux.size)
            self.step_block.append(
                np.minimum(np.minimum((j + case.k - 1) // case.k, case.test.n - 1) // m, f.shape[0] - 1)
            )

    @staticmethod
    def _blocks(x, m):
        n = x.shape[0] // m * m if x.shape[0] >= m else x.shape[0]
        if m == 1:
            return np.asarray(x, dtype=float)
        head = x[:n].reshape(-1, m, x.shape[1]).mean(axis=1)
        if n < x.shape[0]:
            head = np.vstack([head, x[n:].mean(axis=0, keepdims=True)])
        return head

    def residual_blocks(self, preds) -> list[np.ndarray]:
        """Block-averaged force residual (kN, nb x 2) of every test for predictions ``preds``."""
        return [self._blocks(c.F_meas - p.F_kN, m) for c, p, m in zip(self.cases, preds, self.m, strict=False)]

    # ---------------------------------------------------------------- the statistic
    def _sums(self, R, index, k, F=None):
        """Per test: (numerator, denominator) per bin of the friction regression (weighted); ``F``: the friction
        force blocks to regress on (default the baseline's)."""
        num = np.zeros((len(R), k))
        den = np.zeros((len(R), k))
        dens = self.den if F is None else [np.sum(f * f, axis=1) * m for f, m in zip(F, self.m, strict=False)]
        for i, (r, f, m, d, idx) in enumerate(zip(R, F or self.F, self.m, dens, index, strict=False)):
            num[i] = np.bincount(idx, np.sum(r * f, axis=1) * m, minlength=k) * self.w[i]
            den[i] = np.bincount(idx, d, minlength=k) * self.w[i]
        return num, den

    def _explained(self, num, den):
        """Held-out explained gap^2 per test (array over tests; 0 for tests never held out)."""
        out = np.zeros(num.shape[:-2] + (num.shape[-2],))
        for cal, held in self.fold_list:
            cn = num[..., cal, :].sum(axis=-2)
            cd = den[..., cal, :].sum(axis=-2)
            c = np.divide(cn, cd, out=np.zeros_like(cn), where=cd > 0)
            for h in held:
                out[..., h] = np.sum(2.0 * c * num[..., h, :] - c * c * den[..., h, :], axis=-1)
        return out

    def _index(self, axes, pair=False):
        if not axes:
            return [np.zeros(f.shape[0], dtype=int) for f in self.F], 1
        if len(axes) == 1 and not pair:
            b = self.binnings[axes[0]]
            return b.index, b.k
        bs = [make_binning(a, self.values[a], N_BINS_PAIR) if AXES[a][2] == "cont" else self.binnings[a] for a in axes]
        idx = [np.zeros(f.shape[0], dtype=int) for f in self.F]
        k = 1
        for b in bs:
            idx = [i * b.k + j for i, j in zip(idx, b.index, strict=False)]
            k *= b.k
        return idx, k

    # ---------------------------------------------------------------- the correction on both channels
    def _heat_feedback(self, i, case, p, idx_i, k, F_f, per_unit) -> np.ndarray | None:
        """(blocks, k, 2) force change per unit multiplier of each bin through its frictional heat (kN).

        The bin's extra friction adds the flux c_j q 1_j under the slider (eq 2-19); the friction surface warms
        by c_j times its conduction response G_j (eq 2-18, semi-infinite plate), and the friction everywhere
        after moves by F_f d(ln beta)/dT G_j (eq 2-6): linear in c_j, the way the model's own friction answers
        its heat.  ``F_f``: the friction force (samples) it acts on; ``per_unit``: per bin, the flux of the run
        per unit multiplier (1, or 1 / (1 + c_j) around a corrected run).  None without temperature dependence.
        """
        if self.temperature_row is None or p.q_slider_W_mm2 is None:
            return None
        kappa = log_slope(self.temperature_row, p.T_contact_C)
        if not np.any(kappa):
            return None
        bins = idx_i[self.step_block[i]]
        rows = np.zeros((k, bins.size))
        rows[bins, np.arange(bins.size)] = p.q_slider_W_mm2 * per_unit[bins]
        G = sensor_rise_rows(rows, case.dt_m, 0.0, None)[:, case.idx]  # (k, samples), degC per unit multiplier
        fb = F_f[:, None, :] * (kappa[None, :] * G).T[:, :, None]
        return self._blocks(fb.reshape(fb.shape[0], -1), self.m[i]).reshape(-1, k, 2)

    def normal_equations(self, preds, axes, c=None) -> tuple[np.ndarray, np.ndarray]:
        """Per test (b (k), A (k, k)) of the correction's least squares on the gap^2 of ``preds``.

        Force: the multiplier c_j of bin j adds c_j F_f there, and through the heat of that extra friction it
        warms the friction surface and moves the friction after it (``_heat_feedback``).  Sensor temperature:
        the friction heat flux scales with mu, so the same multiplier adds c_j times the sensor's (linear)
        conduction response to the flux of the bin's steps -- the correction is scored on the same channels,
        with the same weights, as a catalogue effect, which changes both.

        ``c``: the multipliers ``preds`` were run with (a Gauss-Newton step): the equations are then those of
        the increment, linearised around those runs (their own friction force and fluxes per unit multiplier);
        None: around the baseline's friction force.
        """
        idx, k = self._index(list(axes), pair=len(axes) > 1)
        R = self.residual_blocks(preds)
        per_unit = np.ones(k) if c is None else 1.0 / (1.0 + np.asarray(c, dtype=float))
        if c is None:
            F_b, F_s = self.F, self.F_samples
        else:
            F_s = [friction_force(case, p) for case, p in zip(self.cases, preds, strict=False)]
            F_b = [self._blocks(f, m) * per_unit[ix][:, None] for f, m, ix in zip(F_s, self.m, idx, strict=False)]
        b, den = self._sums(R, idx, k, None if c is None else F_b)
        A = np.zeros((len(preds), k, k))
        A[:, np.arange(k), np.arange(k)] = den
        for i, (case, p) in enumerate(zip(self.cases, preds, strict=False)):
            wm = self.w[i] * self.m[i]
            fb = self._heat_feedback(i, case, p, idx[i], k, F_s[i], per_unit)
            if fb is None:
                continue
            # columns of the force channel: the bin's own friction plus the feedback of its heat
            C = fb
            C[np.arange(idx[i].size), idx[i], :] += F_b[i]
            Cm = C.transpose(1, 0, 2).reshape(k, -1)  # (k, blocks x 2): one matrix product for b and A
            b[i] = wm * (Cm @ R[i].reshape(-1))
            A[i] = wm * (Cm @ Cm.T)
        for i, (case, p) in enumerate(zip(self.cases, preds, strict=False)):
            if self.wT[i] <= 0 or p.q_centre_W_mm2 is None or p.T_sensor_C is None:
                continue
            bins = idx[i][self.step_block[i]]
            rows = np.zeros((k, bins.size))
            rows[bins, np.arange(bins.size)] = p.q_centre_W_mm2 * per_unit[bins]
            plate = float(case.plate_mm) if case.plate_mm else None
            G = self._blocks(sensor_rise_rows(rows, case.dt_m, p.sensor_depth_mm, plate)[:, case.idx].T, self.m[i])
            rT = self._blocks((case.T_meas - p.T_sensor_C)[:, None], self.m[i])[:, 0]
            b[i] += self.wT[i] * self.m[i] * (G.T @ rT)
            A[i] += self.wT[i] * self.m[i] * (G.T @ G)
        return b, A

    def step_bins(self, axes) -> tuple[list[np.ndarray], int]:
        """(per test: the correction's bin of every analysis step, number of bins) along ``axes``."""
        idx, k = self._index(list(axes), pair=len(axes) > 1)
        return [ix[sb] for ix, sb in zip(idx, self.step_block, strict=False)], k

    @staticmethod
    def solve(A, b) -> np.ndarray:
        """The multipliers of the normal equations (A, b) summed over calibration tests; bins without a sample
        stay at 1 (a tiny ridge keeps the system regular)."""
        ridge = 1e-9 * max(float(np.max(np.diag(A))), 1e-300)
        return np.linalg.solve(A + ridge * np.eye(A.shape[0]), b)

    def explained_by_fold(self, eqs_per_fold) -> np.ndarray:
        """Held-out explained gap^2 per test: per fold, the correction solved on its calibration tests.

        ``eqs_per_fold``: per fold, the normal equations (b, A) of every test under that fold's prediction.
        """
        out = np.zeros(len(self.cases))
        for (cal, held), (b, A) in zip(self.fold_list, eqs_per_fold, strict=False):
            c = self.solve(A[cal].sum(axis=0), b[cal].sum(axis=0))
            for h in held:
                out[h] = float(2.0 * c @ b[h] - c @ A[h] @ c)
        return out

    def share(self, axes, preds=None, gaps_after=None) -> tuple[float, np.ndarray]:
        """(share of the baseline gap^2 removed on held-out tests, held-out gap after per test) of the correction
        along ``axes`` fitted on the residual of ``preds`` (default the baseline's)."""
        eqs = self.normal_equations(self.base_preds if preds is None else preds, axes)
        e = self.explained_by_fold([eqs] * len(self.fold_list))
        return self.after_gaps(e, gaps_after)

    def after_gaps(self, e, gaps_after=None) -> tuple[float, np.ndarray]:
        """(share of the baseline gap^2 removed on held-out tests, held-out gap after per test) of explained e."""
        g = self.gap0 if gaps_after is None else np.asarray(gaps_after, dtype=float)
        after = np.sqrt(np.maximum(g**2 - e, 0.0))
        h = self.held
        return float(np.sum(e[h]) / max(float(np.sum(self.gap0[h] ** 2)), 1e-300)), after

    def shrink(self, after) -> float:
        """Held-out shrinkage 1 - mean gap after / mean gap before (as the ranking's)."""
        h = self.held
        g = float(np.mean(self.gap0[h]))
        return float(1.0 - np.mean(after[h]) / g) if g > 0 else math.nan

    def permutation_test(self, R, axes=None):
        """({axis: (share, increment over a constant, family-wise p)}, constant share, constant p) of residual R."""
        axes = list(AXES) if axes is None else list(axes)
        rng = np.random.default_rng(self.rng_seed)
        nb = [r.shape[0] for r in R]
        shifts = [rng.integers(max(1, n // 10), max(2, 9 * n // 10), size=N_PERM) for n in nb]
        # products r . F for the observed residual and every shifted one: (P + 1, nb) per test
        prods = []
        for r, f, m, s in zip(R, self.F, self.m, shifts, strict=False):
            # row k: the residual shifted circularly by s_k, as windows of the residual written twice
            start = np.concatenate([[0], s])
            rx = np.lib.stride_tricks.sliding_window_view(np.concatenate([r[:, 0], r[:, 0]]), r.shape[0])[start]
            ry = np.lib.stride_tricks.sliding_window_view(np.concatenate([r[:, 1], r[:, 1]]), r.shape[0])[start]
            prods.append((rx * f[:, 0] + ry * f[:, 1]) * m)
        P = N_PERM + 1
        # the bin sums of the constant and of every axis, for all shifts at once: per test one product of its
        # (P, nb) products with the (nb, bins of all axes) weighted bin-membership matrix
        parts = [(None, 1)] + [(a, self.binnings[a].k) for a in axes]
        offs = np.concatenate([[0], np.cumsum([k for _, k in parts])])
        num = np.zeros((P, len(R), int(offs[-1])))
        den = np.zeros((len(R), int(offs[-1])))
        for i, (p, d) in enumerate(zip(prods, self.den, strict=False)):
            H = np.zeros((p.shape[1], int(offs[-1])))
            rows = np.arange(p.shape[1])
            for (a, _), o in zip(parts, offs, strict=False):
                H[rows, o + (0 if a is None else self.binnings[a].index[i])] = self.w[i]
            num[:, i] = p @ H
            den[i] = d @ H
        norm = max(float(np.sum(self.gap0[self.held] ** 2)), 1e-300)

        def stat(j):
            sl = slice(offs[j], offs[j + 1])
            return self._explained(num[:, :, sl], den[:, sl])[:, self.held].sum(axis=1) / norm

        const = stat(0)
        out = {}
        incs = []
        for j, a in enumerate(axes, 1):
            s = stat(j)
            incs.append(s - const)
            out[a] = [float(s[0]), float(s[0] - const[0])]
        if axes:
            inc = np.array(incs)  # (axes, P)
            null_max = inc[:, 1:].max(axis=0)
            for a, row in zip(axes, inc, strict=False):
                out[a].append(float((1 + np.sum(null_max >= row[0])) / P))
        p_const = float((1 + np.sum(const[1:] >= const[0])) / P)
        return {a: tuple(v) for a, v in out.items()}, float(const[0]), p_const

    def corrected(self, R, axes) -> list[np.ndarray]:
        """Residual minus the multiplier correction along ``axes`` fitted on all tests (for conditional tests)."""
        idx, k = self._index(list(axes), pair=len(axes) > 1)
        num, den = self._sums(R, idx, k)
        c = np.divide(num.sum(axis=0), den.sum(axis=0), out=np.zeros(k), where=den.sum(axis=0) > 0)
        return [r - c[ix][:, None] * f for r, f, ix in zip(R, self.F, idx, strict=False)]

    # ---------------------------------------------------------------- shapes and words
    def shape(self, R, axis) -> dict:
        """Relative friction excess per bin (all tests) with its spread over test-cycle blocks."""
        b = self.binnings[axis]
        num, den = self._sums(R, b.index, b.k)
        tot_d = den.sum(axis=0)
        c = np.divide(num.sum(axis=0), tot_d, out=np.full(b.k, np.nan), where=tot_d > 0)
        lo, hi, mean_x = [], [], []
        for k in range(b.k):
            xs = [v[ix == k] for v, ix in zip(self.values[axis], b.index, strict=False)]
            xs = np.concatenate(xs) if xs else np.zeros(0)
            lo.append(float(xs.min()) if xs.size else math.nan)
            hi.append(float(xs.max()) if xs.size else math.nan)
            mean_x.append(float(xs.mean()) if xs.size else math.nan)
        blocks = {k: [] for k in range(b.k)}
        for r, f, ix, cy in zip(R, self.F, b.index, self.cycle_block, strict=False):
            # samples grouped by (bin, cycle) with a stable sort: each group is a slice holding its samples in
            # their original order, so its sums are those of the boolean selection of the group
            order = np.lexsort((cy, ix))
            p = np.sum(r * f, axis=1)[order]
            d = np.sum(f * f, axis=1)[order]
            ks, cs = ix[order], cy[order]
            cut = np.flatnonzero((np.diff(ks) != 0) | (np.diff(cs) != 0)) + 1
            for a, e in zip([0, *cut.tolist()], [*cut.tolist(), ks.size], strict=True):
                if e - a >= 3 and d[a:e].sum() > 0:
                    blocks[int(ks[a])].append(p[a:e].sum() / d[a:e].sum())
        q10 = [float(np.percentile(blocks[k], 10)) if blocks[k] else math.nan for k in range(b.k)]
        q90 = [float(np.percentile(blocks[k], 90)) if blocks[k] else math.nan for k in range(b.k)]
        return {
            "axis": axis,
            "label": AXES[axis][0],
            "unit": AXES[axis][1],
            "bins": b.labels,
            "lo": lo,
            "hi": hi,
            "x_mean": mean_x,
            "mu_excess": [float(x) for x in c],
            "weight": [float(x) for x in tot_d / max(tot_d.sum(), 1e-300)],
            "spread_p10": q10,
            "spread_p90": q90,
            "n_blocks": [len(blocks[k]) for k in range(b.k)],
        }


def _pct(x):
    return f"{x:+.1%}".replace("+-", "-")


def describe_shape(shape: dict) -> tuple[str, str]:
    """(where, words): the range of the axis where the friction excess is high, and a sentence about it."""
    c = np.asarray(shape["mu_excess"], dtype=float)
    w = np.asarray(shape["weight"], dtype=float)
    ok = np.isfinite(c)
    label, unit = shape["label"], shape["unit"]
    if shape["axis"] in ("direction", "out_back"):
        names = {
            "direction": ("sliding in -x", "sliding in +x"),
            "out_back": ("moving back toward the centre", "moving out from the centre"),
        }[shape["axis"]]
        hi = int(np.nanargmax(c))
        where = names[hi]
        words = (
            f"the measured friction differs from the model's by about {_pct(c[1])} when {names[1]} and "
            f"{_pct(c[0])} when {names[0]}"
        )
        return where, words
    mid = 0.5 * (np.nanmax(c) + np.nanmin(c))
    high = ok & (c >= mid)
    runs, start = [], None
    for k in range(c.size + 1):
        if k < c.size and high[k]:
            start = k if start is None else start
        elif start is not None:
            runs.append((start, k - 1))
            start = None
    u = f" {unit}" if unit else ""
    span = max(float(np.nanmax(shape["hi"]) - np.nanmin(shape["lo"])), 1e-12)
    dec = max(0, 1 - int(math.floor(math.log10(span))))

    def num(x):
        t = f"{x:.{dec}f}"
        return "0" if float(t) == 0 else t

    parts = [f"between {num(shape['lo'][a])} and {num(shape['hi'][b])}{u}" for a, b in runs]
    where = f"{label} is " + " or ".join(parts)
    ch = float(np.sum(c[high] * w[high]) / max(np.sum(w[high]), 1e-300))
    low = ok & ~high
    cl = float(np.sum(c[low] * w[low]) / max(np.sum(w[low]), 1e-300)) if low.any() else math.nan
    words = (
        f"the measured friction differs from the model's by about {_pct(ch)} whenever the {where}, "
        f"and by {_pct(cl)} elsewhere"
    )
    return where, words
