"""Thruster failure detection: commanded versus observed response.

The control system has no thruster feedback, only its own commands and the vessel's motion.
A generalised-momentum residual (De Luca's disturbance observer, in the 4-DOF plant)

    r = K_o [ M nu_hat - M nu_hat(0) - integral( tau_exp + g_w - D(nu_hat) nu_hat + r ) dt ]

converges with time constant 1/K_o to the force the model does not explain. tau_exp includes
the observer's NED bias, slowed and rotated into BODY (a current's force turns with the
vessel); what is left of the slow part is removed with a long low-pass. Without DVL bottom
lock the observer's velocity is only its model's, driven by the commanded thrust, and would
hide the loss: the residual then runs on the DVL's water-track velocity nu_r, in the
relative-velocity model where the current's force is the damping of nu_r. What remains after a
thruster stops is a step of -T_i f_i. Over a forgetting window, one hypothesis per thruster
(a single fault) fits the missing fraction alpha_i of that thruster's expected force
phi_i = T_i f_i (lagged by the same 1/K_o) by least squares,

    min_alpha_i  sum_t | r_hp(t) + alpha_i phi_i(t) |_W^2,

and the best hypothesis is declared a failure (latched until the operator clears it) when
the thruster was commanded enough, alpha_i exceeds `failure_ratio`, it explains at least
half of the residual's energy and clearly more than any rival. A joint fit of all alphas is
not identifiable with redundant thrusters (SF 30k: T_1 + T_2 = T_3 + T_4); two thrusters with
the same column (Minerva's vertical pair, in the 4 controlled DOFs) cannot be told apart.

The residual is only as good as the velocity it runs on. No evidence is taken, and the slow
part tracks fast again (SETTLE_TIME), while the model at speed is poor (manoeuvring), while
the loop is open (idle, manual: the current may turn unseen by the 60 s slow part), and while
no DVL aids the velocity (nu_hat is then the model's own, propagated on the commanded
thrust). When the velocity changes source (bottom track lost or back, water track) the
momentum starts again: the observer's nu_hat and bias jump as it re-converges, and that jump
is no missing thrust.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hilbench.control.reference.allocation import ThrustAllocator
from hilbench.control.reference.config import AlarmConfig
from hilbench.control.reference.model import R4, ControlPlant4
from hilbench.control.reference.observer import KalmanObserver

K_OBSERVER = 1.0  # 1/s, residual bandwidth
SLOW_TIME_CONSTANT = 60.0  # s, the environment's force as seen by the residual
SETTLE_TIME = 20.0  # s after start or a hold: the slow part tracks fast, no decisions
SETTLE_TIME_CONSTANT = 2.0  # s
MIN_EXPLAINED = 0.5  # fraction of the residual's energy the failure hypothesis must explain
MIN_MARGIN = 0.2  # ... and by how much more than the next-best hypothesis
MAX_MISSING = 1.5  # alpha above this is no loss (noise, or another fault) and no rival
MOMENT_ARM = 1.0  # m, weights a yaw moment against a force in the fit

# what the residual's velocity is: DVL bottom track fused into nu_hat, the DVL's water track
# nu_r, or nu_hat without any velocity measurement (the model's prediction)
BOTTOM_TRACK, WATER_TRACK, MODEL_ONLY = "bottom_track", "water_track", "model_only"


_FIT_WEIGHTS = np.array([1.0, 1.0, 1.0, 1.0 / MOMENT_ARM**2])  # force vs moment in the fit
_FIT_WEIGHTS.flags.writeable = False
_RESIDUAL_NAMES = ("residual.surge", "residual.sway", "residual.heave", "residual.yaw")


@dataclass
class ThrusterMonitor:
    allocator: ThrustAllocator
    plant: ControlPlant4
    cfg: AlarmConfig
    detected: set[str] = field(default_factory=set)
    r: np.ndarray = field(default_factory=lambda: np.zeros(4))
    integral: np.ndarray = field(default_factory=lambda: np.zeros(4))
    p0: np.ndarray | None = None
    r_slow: np.ndarray = field(default_factory=lambda: np.zeros(4))
    alpha: np.ndarray = field(default_factory=lambda: np.zeros(0))
    _phi: np.ndarray = field(default_factory=lambda: np.zeros((4, 0)))
    _G: np.ndarray = field(default_factory=lambda: np.zeros(0))  # sum |phi_i|_W^2 per thruster
    _h: np.ndarray = field(default_factory=lambda: np.zeros(0))
    _impulse: np.ndarray = field(default_factory=lambda: np.zeros(0))
    _rr: float = 0.0
    explained: float = 0.0
    shares: np.ndarray = field(default_factory=lambda: np.zeros(0))
    b_slow: np.ndarray | None = None  # NED, the environment's force as the detector assumes it
    c_lag: dict[str, float] = field(default_factory=dict)  # the commands as the shafts follow
    _elapsed: float = 0.0
    source: str = BOTTOM_TRACK  # the velocity the residual runs on
    _missing_names: tuple[list[str], list[str]] | None = None  # ids, their signal names

    def _size(self) -> None:
        n = len(self.allocator.ids)
        if self._G.shape != (n,):
            self._phi, self._G = np.zeros((4, n)), np.zeros(n)
            self._h, self._impulse, self.alpha = np.zeros(n), np.zeros(n), np.zeros(n)
            self.shares = np.zeros(n)

    def residual(self, dt: float, tau_expected: np.ndarray, nu: np.ndarray) -> None:
        """Advance the generalised-momentum residual r by dt."""
        p = self.plant.m * nu
        if self.p0 is None:
            self.p0 = p.copy()
        self.integral += (
            tau_expected + self.plant.restoring() - self.plant.damping(nu) + self.r
        ) * dt
        self.r = K_OBSERVER * (p - self.p0 - self.integral)

    def update(
        self,
        t: float,
        dt: float,
        commands: dict[str, float],
        observer: KalmanObserver,
        manoeuvring: bool = False,
        nu_r: np.ndarray | None = None,
        velocity_aided: bool = True,
        engaged: bool = True,
    ) -> None:
        """One period. While manoeuvring (a path, a setpoint change under way) the nominal
        model's errors at speed are as large as a thruster's share: no evidence is taken,
        and the residual settles again for SETTLE_TIME afterwards. The same while not
        `engaged` (idle, manual: no closed loop) and while the observer's velocity has no
        aiding (`velocity_aided` false: no DVL).

        `nu_r` is the water-relative velocity (DVL water track) when no bottom-track aided
        velocity exists: the residual then runs on the relative-velocity model
        M nu_r_dot + D(nu_r) nu_r + g = tau (Fossen 2011 eq. 10.1, constant current), in
        which the current's force is the damping of nu_r and no environment force is added.
        """
        self._size()
        if dt <= 0:
            return
        source = WATER_TRACK if nu_r is not None else BOTTOM_TRACK if velocity_aided else MODEL_ONLY
        if source != self.source:
            # another velocity, another momentum: start again. Back on bottom track, nu_hat
            # jumps to the measured velocity and the bias re-converges: M (nu_hat+ - nu_hat-)
            # read as an impulse, and a bias the 60 s slow part has not followed, would be a
            # "missing" force that one thruster's column explains (a false loss).
            self.source = source
            self.p0, self.integral = None, np.zeros(4)
            self.r, self.r_slow = np.zeros(4), np.zeros(4)
            self.b_slow = None
        if manoeuvring or not engaged or source == MODEL_ONLY or self.p0 is None:
            self.restart()  # hold: the settling time runs from the end of the hold
        thrust = self.allocator.thrust_of_command(self.delivered(dt, commands))
        if self.b_slow is None:
            self.b_slow = observer.bias
        # the environment as the observer's NED bias, slowed so that a thruster's loss does
        # not pass into it, and turned into BODY with the heading (a current's force turns
        # with the vessel: in BODY it is not slow)
        settling = self._elapsed < SETTLE_TIME
        tc_b = SETTLE_TIME_CONSTANT if settling else SLOW_TIME_CONSTANT
        self.b_slow = self.b_slow + (1.0 - math.exp(-dt / tc_b)) * (observer.bias - self.b_slow)
        if nu_r is None:
            environment = R4(float(observer.x[3])).T @ self.b_slow
            self.residual(dt, self.allocator.T @ thrust + environment, observer.nu4)
        else:
            self.residual(dt, self.allocator.T @ thrust, nu_r)
        self._elapsed += dt
        settling = self._elapsed < SETTLE_TIME
        tc = SETTLE_TIME_CONSTANT if settling else SLOW_TIME_CONSTANT
        r_hp = self.r - self.r_slow
        self.r_slow += (1.0 - math.exp(-dt / tc)) * r_hp
        a_lag = 1.0 - math.exp(-K_OBSERVER * dt)
        self._phi += a_lag * (self.allocator.T * thrust - self._phi)
        if not self.cfg.failure_detection or settling:
            return  # let the residual and its slow part settle first
        self.fit(dt, r_hp, thrust)
        self.decide()

    def delivered(self, dt: float, commands: dict[str, float]) -> dict[str, float]:
        """The commands as the shafts follow them: n = c n_max behind a first-order lag.

        The thrust a healthy thruster gives while its command ramps lags the command; after a
        loss the controller ramps the healthy ones hard, and without the lag their shortfall
        would read as a partial loss of exactly the thrusters that took over.
        """
        tc = self.cfg.thruster_time_constant
        a = 1.0 - math.exp(-dt / tc) if tc > 0 else 1.0
        for tid, c in commands.items():
            self.c_lag[tid] = self.c_lag.get(tid, c) + a * (c - self.c_lag.get(tid, c))
        return dict(self.c_lag)

    def fit(self, dt: float, r_hp: np.ndarray, thrust: np.ndarray) -> None:
        """Single-fault hypotheses: alpha_i = h_i / G_ii and the share of the residual's energy
        that thruster i alone explains, h_i^2 / (G_ii rr)."""
        forget = math.exp(-dt / self.cfg.failure_window)
        w = _FIT_WEIGHTS
        self._G = forget * self._G + np.einsum("ji,j,ji->i", self._phi, w, self._phi) * dt
        self._h = forget * self._h - (self._phi.T * w) @ r_hp * dt
        self._impulse = forget * self._impulse + np.abs(thrust) * dt
        self._rr = forget * self._rr + float(r_hp @ (w * r_hp)) * dt
        G = np.maximum(self._G, 1e-12)
        self.alpha = self._h / G
        self.shares = self._h**2 / (G * self._rr) if self._rr > 0 else np.zeros_like(G)

    def restart(self) -> None:
        """Forget the evidence and let the slow part settle again (after a reallocation the
        failed thruster's force leaves the regressors but not yet the residual)."""
        self._elapsed = 0.0
        self._G[:], self._h[:], self._impulse[:], self._rr = 0.0, 0.0, 0.0, 0.0
        self.shares[:] = 0.0

    def decide(self) -> None:
        """The best single-fault hypothesis, if it explains the residual and no rival does."""
        candidates = [  # a lost thruster misses at most all of its thrust
            i
            for i, tid in enumerate(self.allocator.ids)
            if tid not in self.allocator.failed
            and tid not in self.detected
            and self.alpha[i] <= MAX_MISSING
        ]
        if not candidates:
            return
        ranked = sorted(candidates, key=lambda i: -self.shares[i])
        best = ranked[0]
        rival = self.shares[ranked[1]] if len(ranked) > 1 else 0.0
        self.explained = float(self.shares[best])
        if (
            self._impulse[best] >= self.cfg.failure_min_impulse
            and self.explained >= MIN_EXPLAINED
            and self.explained - rival >= MIN_MARGIN
            and self.alpha[best] > self.cfg.failure_ratio
        ):
            tid = self.allocator.ids[best]
            self.detected.add(tid)
            self.allocator.set_failed(tid, True)
            self.restart()

    def clear(self, thruster_id: str) -> None:
        self.detected.discard(thruster_id)

    def signals(self) -> dict[str, float]:
        out = dict(zip(_RESIDUAL_NAMES, np.asarray(self.r - self.r_slow).tolist(), strict=True))
        ids = self.allocator.ids
        if self._missing_names is None or self._missing_names[0] != ids:
            self._missing_names = (list(ids), [f"thrust_missing.{tid}" for tid in ids])
        out.update(zip(self._missing_names[1], np.asarray(self.alpha).tolist(), strict=False))
        out["thrust_missing.explained"] = float(self.explained)
        return out
