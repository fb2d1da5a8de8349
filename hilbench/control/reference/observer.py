"""Extended Kalman filter on position, heading, velocities and biases (thesis 4.6, 5.2.1).

State x = [N, E, D, psi, u, v, w, r, b_N, b_E, b_D, b_psi]: NED position and continuous
heading, BODY velocities, and NED force biases, propagated with the 4-DOF control plant
(`model.py`); the position kinematics use the full R(Theta) with the IMU's roll and pitch
(a trimmed vehicle's surge has a vertical component). Every sensor measures states
directly (after signal processing), so H is a row selection and only the prediction is
linearised.

Each sensor is fused at its own measurement time t, not at its arrival: the filter predicts
to t and updates. A message that arrives late (HiPAP's acoustic and processing delay, ~1 s)
is fused at its t by rolling back to the posterior just before t and replaying every later
observation (an exact out-of-sequence update within `history_window`). Without a position
reference, the same filter dead-reckons on DVL and compass.

The sums of the time and measurement updates run compiled (`observer_kernels.py`); the numpy
versions here (`f_readable`, `F_readable`, `_predict_readable`, `_update_readable`, all
selected by `readable=True`) are their oracles, which the tests hold them to.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from operator import itemgetter

import numpy as np

from hilbench.control.reference import observer_kernels as kernels
from hilbench.control.reference.config import ObserverConfig
from hilbench.control.reference.model import R4, ControlPlant4
from hilbench.control.reference.signal_processing import mahalanobis_squared
from hilbench.frames import Rzyx, skew

N, E, D, PSI, U, V, W, R, BN, BE, BD, BPSI = range(12)
NX = 12
POSITION = (N, E)
HEADING_AND_RATE = (PSI, R)
LINEAR_VELOCITY = (U, V, W)
_EYE = np.eye(NX)
_EYE.flags.writeable = False
_SKEW_Z = skew(np.array([0.0, 0.0, 1.0]))  # dR/dpsi = S(e_z) R
_first = itemgetter(0)  # (t, tau) -> t: bisect the force schedule without a list of times


@dataclass(frozen=True)
class Observation:
    """One processed measurement: z observes x[rows] with covariance R_z."""

    kind: str  # "position" | "depth" | "heading" | "velocity"
    t: float  # s, time of measurement
    rows: tuple[int, ...]
    z: np.ndarray
    R_z: np.ndarray
    gate: float | None = None  # squared-Mahalanobis limit; None accepts everything


@dataclass
class _Entry:
    obs: Observation
    accepted: bool
    x: np.ndarray  # posterior after obs, at obs.t
    P: np.ndarray


@dataclass
class Innovation:
    value: np.ndarray
    d2: float
    accepted: bool


@dataclass
class KalmanObserver:
    plant: ControlPlant4
    cfg: ObserverConfig
    x: np.ndarray = field(default_factory=lambda: np.zeros(NX))
    P: np.ndarray = field(default_factory=lambda: np.eye(NX))
    t: float = 0.0
    _taus: list[tuple[float, np.ndarray]] = field(default_factory=list)
    _entries: list[_Entry] = field(default_factory=list)
    _base: tuple[float, np.ndarray, np.ndarray] | None = None
    last_innovation: dict[str, Innovation] = field(default_factory=dict)
    attitude: tuple[float, float] = (0.0, 0.0)  # roll, pitch: measured, an input to the model
    readable: bool = False  # the numpy oracle instead of the compiled kernels (for tests)
    # the velocity's process noise while a DVL aids it, or not (set by the system each period)
    velocity_aided: bool = True
    _Qc: tuple[ObserverConfig, bool, np.ndarray, np.ndarray] | None = None  # cfg, aided, Qc, diag
    # the last rotation (roll, pitch, psi) -> R: f_readable and F_readable of one sub-step
    # ask for the same one
    _rotation: tuple[tuple[float, float, float], np.ndarray] | None = None
    _plant_array: tuple[ControlPlant4, np.ndarray] | None = None  # kernels.pack_plant
    _index: dict[tuple[int, ...], tuple[np.ndarray, tuple[np.ndarray, ...]]] = field(
        default_factory=dict
    )  # rows -> (rows as an int array, np.ix_(rows, rows)): the few row sets, built once

    def start(self, t: float, x0: np.ndarray, P0_diag: np.ndarray) -> None:
        self.t, self.x, self.P = t, x0.astype(float).copy(), np.diag(P0_diag.astype(float))
        self._entries.clear()
        self._base = (t, self.x.copy(), self.P.copy())
        self._taus = [(t, np.zeros(4))]

    # --- model -----------------------------------------------------------------------------

    def rotation(self, psi: float) -> np.ndarray:
        """R(Theta) BODY -> NED with the measured roll and pitch (thesis eq. 3.3); read-only."""
        key = (self.attitude[0], self.attitude[1], float(psi))
        if self._rotation is None or self._rotation[0] != key:
            R = Rzyx(*key)
            R.flags.writeable = False
            self._rotation = (key, R)
        return self._rotation[1]

    def f(self, x: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """x_dot of the control plant (model.py), biases constant: `kernels.x_dot`."""
        out = np.empty(NX)
        kernels.x_dot(_vec(x), _vec(tau), self._plant(), self._kernel_rotation(x), out)
        return out

    def F(self, x: np.ndarray) -> np.ndarray:
        """Jacobian df/dx of `f`: `kernels.jacobian`."""
        out = np.empty((NX, NX))
        kernels.jacobian(_vec(x), self._plant(), self._kernel_rotation(x), out)
        return out

    def _kernel_rotation(self, x: np.ndarray) -> np.ndarray:
        R = np.empty((3, 3))
        kernels.rotation(*self._roll_pitch(), float(x[PSI]), R)
        return R

    def _roll_pitch(self) -> tuple[float, float]:
        return float(self.attitude[0]), float(self.attitude[1])

    def _plant(self) -> np.ndarray:
        """The plant as the kernels' flat array, kept while the plant is."""
        if self._plant_array is None or self._plant_array[0] is not self.plant:
            self._plant_array = (self.plant, kernels.pack_plant(self.plant))
        return self._plant_array[1]

    def f_readable(self, x: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """x_dot of the control plant (model.py), biases constant: the oracle of `f`."""
        psi, nu, b = x[PSI], x[U : R + 1], x[BN:]
        dx = np.zeros(NX)
        dx[N : D + 1] = self.rotation(psi) @ nu[:3]
        dx[PSI] = nu[3]  # psi_dot = r at small roll and pitch
        b_body = R4(psi).T @ b
        dx[U : R + 1] = (
            tau - self.plant.damping(nu) + b_body + self.plant.restoring()
        ) / self.plant.m
        return dx

    def F_readable(self, x: np.ndarray) -> np.ndarray:
        """Jacobian df/dx of `f_readable`: the oracle of `F`."""
        psi = float(x[PSI])
        c, s = math.cos(psi), math.sin(psi)
        bn, be = float(x[BN]), float(x[BE])
        m, p = self.plant.m, self.plant
        out = np.zeros((NX, NX))
        Rot = self.rotation(psi)
        out[N : D + 1, U : W + 1] = Rot
        out[N : D + 1, PSI] = _SKEW_Z @ Rot @ x[U : W + 1]  # dR/dpsi
        out[PSI, R] = 1.0
        nu = x[U : R + 1].tolist()
        d_l, d_nl, m = p.d_l.tolist(), p.d_nl.tolist(), m.tolist()  # floats: no numpy scalars
        for j in range(4):
            out[U + j, U + j] = -(d_l[j] + 2.0 * d_nl[j] * abs(nu[j])) / m[j]
        out[U, PSI] = (-s * bn + c * be) / m[0]
        out[U, BN], out[U, BE] = c / m[0], s / m[0]
        out[V, PSI] = (-c * bn - s * be) / m[1]
        out[V, BN], out[V, BE] = -s / m[1], c / m[1]
        out[W, BD] = 1.0 / m[2]
        out[R, BPSI] = 1.0 / m[3]
        return out

    def Q_rate(self) -> np.ndarray:
        """Continuous process-noise intensity (per second), kept while the config is."""
        return self._Q_rates()[2]

    def _Q_rates(self) -> tuple[ObserverConfig, bool, np.ndarray, np.ndarray]:
        if self._Qc is None or self._Qc[0] is not self.cfg or self._Qc[1] != self.velocity_aided:
            Qc = self._Q_rate()
            diagonal = np.diag(Qc).copy()  # what the kernel adds
            self._Qc = (self.cfg, self.velocity_aided, Qc, diagonal)
        return self._Qc

    def _Q_rate(self) -> np.ndarray:
        q = np.zeros(NX)
        q[N : PSI + 1] = 1e-6
        q_force = self.cfg.q_force if self.velocity_aided else self.cfg.q_force_unaided
        q[U : R + 1] = (np.asarray(q_force) / self.plant.m) ** 2
        if self.cfg.bias_estimation:
            q[BN:] = np.asarray(self.cfg.q_bias) ** 2
        return np.diag(q)

    # --- time update -----------------------------------------------------------------------

    def set_tau(self, t: float, tau: np.ndarray) -> None:
        """The generalised force commanded from time t on (BODY, surge/sway/heave/yaw)."""
        self._taus.append((t, np.asarray(tau, dtype=float).copy()))

    def _tau_at(self, t: float) -> tuple[np.ndarray, float]:
        """The force in effect at t and the time it is next changed (inf if never)."""
        taus = self._taus
        k = max(bisect.bisect_right(taus, t, key=_first) - 1, 0)
        t_next = taus[k + 1][0] if k + 1 < len(taus) else math.inf
        return taus[k][1], t_next

    def predict_to(self, t_target: float) -> None:
        """Propagate x and P to t_target (Euler sub-steps; Phi = I + F dt), one stretch of
        constant force at a time."""
        while self.t < t_target - 1e-12:
            tau, t_change = self._tau_at(self.t)
            if self.readable:
                self._predict_readable(t_target, t_change, tau)
                continue
            # the kernel works in place: on copies, so that no array handed out before (a
            # posterior kept for replay, a caller's) changes, as with the readable version
            x, P = self.x.copy(), self.P.copy()
            self.t = kernels.predict(
                x, P, self.t, t_target, t_change, tau, self._plant(), *self._roll_pitch(),
                self.cfg.max_prediction_step, self._Q_rates()[3],
            )  # fmt: skip
            self.x, self.P = x, P
        if not self.cfg.bias_estimation:
            self.x[BN:] = 0.0

    def _predict_readable(self, t_target: float, t_change: float, tau: np.ndarray) -> None:
        """`kernels.predict` in numpy: sub-steps towards t_target while tau holds."""
        Qc = self.Q_rate()
        while self.t < t_target - 1e-12:
            dt = min(self.cfg.max_prediction_step, t_target - self.t, t_change - self.t)
            if dt <= 1e-12:  # within round-off of the change: a whole step
                dt = min(self.cfg.max_prediction_step, t_target - self.t)
            Phi = _EYE + self.F_readable(self.x) * dt
            self.x = self.x + self.f_readable(self.x, tau) * dt
            self.P = Phi @ self.P @ Phi.T + Qc * dt
            self.t += dt
            if self.t >= t_change:
                return

    # --- measurement update ----------------------------------------------------------------

    def _rows(self, rows: tuple[int, ...]) -> tuple[np.ndarray, tuple[np.ndarray, ...]]:
        index = self._index.get(rows)
        if index is None:
            index = (np.array(rows, dtype=np.int64), np.ix_(rows, rows))
            self._index[rows] = index
        return index

    def _update(self, obs: Observation) -> bool:
        """Gate and fuse obs at the filter's time (kernels.innovation, kernels.update)."""
        if self.readable:
            return self._update_readable(obs)
        rows = self._rows(obs.rows)[0]
        z, R_z = _vec(obs.z), _vec(obs.R_z)
        innov = np.empty(len(rows))
        d2 = kernels.innovation(_vec(self.x), _vec(self.P), rows, z, R_z, innov)
        accepted = obs.gate is None or d2 <= obs.gate
        self.last_innovation[obs.kind] = Innovation(innov, d2, accepted)
        if not accepted:
            return False
        x, P = self.x.copy(), self.P.copy()  # in place on copies, as in predict_to
        kernels.update(x, P, rows, innov, R_z)
        self.x, self.P = x, P
        return True

    def _update_readable(self, obs: Observation) -> bool:
        """`_update` in numpy."""
        rows, block = self._rows(obs.rows)
        innov = obs.z - self.x[rows]
        S = self.P[block] + obs.R_z
        d2 = mahalanobis_squared(innov, S)
        accepted = obs.gate is None or d2 <= obs.gate
        self.last_innovation[obs.kind] = Innovation(innov, d2, accepted)
        if not accepted:
            return False
        K = np.linalg.solve(S, self.P[rows, :]).T
        I_KH = _EYE.copy()
        for c, row in enumerate(rows):  # I - K H, H selecting `rows`: a column of K each
            I_KH[:, row] -= K[:, c]
        self.x = self.x + K @ innov
        self.P = I_KH @ self.P @ I_KH.T + K @ obs.R_z @ K.T  # Joseph form
        return True

    def fuse(self, obs: Observation) -> bool:
        """Fuse one observation at its time t; returns whether it passed its gate."""
        if obs.t >= self.t:
            self.predict_to(obs.t)
            accepted = self._record(obs)
        else:
            accepted = self._fuse_late(obs)
        self._prune()
        return accepted

    def _record(self, obs: Observation) -> bool:
        accepted = self._update(obs)
        self._entries.append(_Entry(obs, accepted, self.x.copy(), self.P.copy()))
        return accepted

    def _fuse_late(self, obs: Observation) -> bool:
        """Roll back to the posterior just before obs.t and replay (out-of-sequence update)."""
        assert self._base is not None
        if obs.t < self._base[0]:
            return False  # older than the history window: dropped
        t_now = self.t
        k = bisect.bisect_right([e.obs.t for e in self._entries], obs.t)
        replay = [obs] + [e.obs for e in self._entries[k:]]
        prev = (
            (self._entries[k - 1].obs.t, self._entries[k - 1].x, self._entries[k - 1].P)
            if k > 0
            else self._base
        )
        self.t, self.x, self.P = prev[0], prev[1].copy(), prev[2].copy()
        del self._entries[k:]
        accepted = self._replay_one(replay[0])
        for later in replay[1:]:
            self._replay_one(later)
        self.predict_to(t_now)
        return accepted

    def _replay_one(self, obs: Observation) -> bool:
        self.predict_to(obs.t)
        return self._record(obs)

    def _prune(self) -> None:
        horizon = self.t - self.cfg.history_window
        while len(self._entries) > 1 and self._entries[0].obs.t < horizon:
            e = self._entries.pop(0)
            self._base = (e.obs.t, e.x, e.P)
        while len(self._taus) > 1 and self._taus[1][0] <= (self._base[0] if self._base else 0):
            self._taus.pop(0)

    # --- read-out --------------------------------------------------------------------------

    @property
    def eta4(self) -> np.ndarray:
        return self.x[N : PSI + 1].copy()

    @property
    def nu4(self) -> np.ndarray:
        return self.x[U : R + 1].copy()

    @property
    def bias(self) -> np.ndarray:
        return self.x[BN:].copy()

    def position_std(self) -> float:
        return float(math.sqrt(self.P[N, N] + self.P[E, E]))


def _vec(a: np.ndarray) -> np.ndarray:
    """a as C-contiguous float64, the one layout the kernels are compiled for (no copy when
    it already is)."""
    return np.ascontiguousarray(a, dtype=np.float64)
