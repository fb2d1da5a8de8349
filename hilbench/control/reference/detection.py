"""Thruster failure detection: commanded versus observed response.

The control system has no thruster feedback, only its own commands and the vessel's motion.
A generalised-momentum residual (De Luca's disturbance observer, in the 4-DOF plant)

    r = K_o [ M nu_hat - M nu_hat(0) - integral( tau_exp + g_w - D(nu_hat) nu_hat + r ) dt ]

converges with time constant 1/K_o to the force the model does not explain. Its slow part
(current, umbilical) is removed with a long low-pass; what remains after a thruster stops is
a step of -T_i f_i. Over a forgetting window the missing fraction alpha_i of every thruster's
expected force (T_i f_i, lagged by the same 1/K_o) is fitted jointly by least squares,

    min_alpha  sum_t | r_hp(t) + sum_i alpha_i phi_i(t) |_W^2,

and a thruster whose commanded impulse is large enough and alpha_i above `failure_ratio` is
declared failed (latched until the operator clears it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hilbench.control.reference.allocation import ThrustAllocator
from hilbench.control.reference.config import AlarmConfig
from hilbench.control.reference.model import ControlPlant4
from hilbench.control.reference.observer import KalmanObserver

K_OBSERVER = 1.0  # 1/s, residual bandwidth
SLOW_TIME_CONSTANT = 60.0  # s, the environment's force as seen by the residual
SETTLE_TIME = 20.0  # s after start: the slow part tracks fast, no decisions
SETTLE_TIME_CONSTANT = 2.0  # s
MIN_EXPLAINED = 0.5  # fraction of the residual's energy the failure hypothesis must explain
MOMENT_ARM = 0.5  # m, weights a yaw moment against a force in the fit
REGULARISATION = 1e-3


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
    _G: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    _h: np.ndarray = field(default_factory=lambda: np.zeros(0))
    _impulse: np.ndarray = field(default_factory=lambda: np.zeros(0))
    _rr: float = 0.0
    explained: float = 0.0
    _elapsed: float = 0.0

    def _size(self) -> None:
        n = len(self.allocator.ids)
        if self._G.shape != (n, n):
            self._phi, self._G = np.zeros((4, n)), np.zeros((n, n))
            self._h, self._impulse, self.alpha = np.zeros(n), np.zeros(n), np.zeros(n)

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
        self, t: float, dt: float, commands: dict[str, float], observer: KalmanObserver
    ) -> None:
        self._size()
        if dt <= 0:
            return
        thrust = self.allocator.thrust_of_command(commands)
        self.residual(dt, self.allocator.T @ thrust, observer.nu4)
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

    def fit(self, dt: float, r_hp: np.ndarray, thrust: np.ndarray) -> None:
        forget = math.exp(-dt / self.cfg.failure_window)
        w = np.array([1.0, 1.0, 1.0, 1.0 / MOMENT_ARM**2])
        self._G = forget * self._G + (self._phi.T * w) @ self._phi * dt
        self._h = forget * self._h - (self._phi.T * w) @ r_hp * dt
        self._impulse = forget * self._impulse + np.abs(thrust) * dt
        self._rr = forget * self._rr + float(r_hp @ (w * r_hp)) * dt
        scale = max(float(np.trace(self._G)), 1e-9)
        n = len(self.alpha)
        self.alpha = np.linalg.solve(self._G + REGULARISATION * scale * np.eye(n), self._h)
        left = self._rr - 2.0 * self.alpha @ self._h + self.alpha @ self._G @ self.alpha
        self.explained = 1.0 - left / self._rr if self._rr > 0 else 0.0

    def restart(self) -> None:
        """Forget the evidence and let the slow part settle again (after a reallocation the
        failed thruster's force leaves the regressors but not yet the residual)."""
        self._elapsed = 0.0
        self._G[:], self._h[:], self._impulse[:], self._rr = 0.0, 0.0, 0.0, 0.0

    def decide(self) -> None:
        for i, tid in enumerate(self.allocator.ids):
            if tid in self.allocator.failed or tid in self.detected:
                continue
            enough = self._impulse[i] >= self.cfg.failure_min_impulse
            explained = self.explained >= MIN_EXPLAINED
            if enough and explained and self.alpha[i] > self.cfg.failure_ratio:
                self.detected.add(tid)
                self.allocator.set_failed(tid, True)
                self.restart()
                return

    def clear(self, thruster_id: str) -> None:
        self.detected.discard(thruster_id)

    def signals(self) -> dict[str, float]:
        out = {
            f"residual.{n}": float(v)
            for n, v in zip(("surge", "sway", "heave", "yaw"), self.r - self.r_slow, strict=True)
        }
        for tid, a in zip(self.allocator.ids, self.alpha, strict=False):
            out[f"thrust_missing.{tid}"] = float(a)
        out["thrust_missing.explained"] = float(self.explained)
        return out
