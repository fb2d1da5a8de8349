"""Nonlinear PID in BODY for surge, sway, heave and yaw (Fossen 2011 eq. 12.150).

    tau = - Kp R^T(psi) e - Kd (nu_hat - nu_d) - Ki R^T(psi) z        (feedback)
          + M R^T a_d + D(nu_d) nu_d - (W - B) e_z                     (feed-forward)
    e = eta_hat - eta_d (heading wrapped),  z_dot = e  (integral in NED)

The integral is kept in NED so a force that is fixed in NED (current, umbilical) stays
compensated while the vessel turns. Anti-windup: |Ki z| is bounded per DOF, and a DOF whose
demand the allocation could not deliver stops integrating further into the saturation.
Gains by pole placement on the nominal model unless given explicitly.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from hilbench.control.reference.config import ControllerConfig
from hilbench.control.reference.guidance import Desired
from hilbench.control.reference.model import R4, ControlPlant4
from hilbench.frames import wrap_pi


@dataclass(frozen=True)
class PidGains:
    Kp: np.ndarray
    Kd: np.ndarray
    Ki: np.ndarray


def pole_placement_gains(plant: ControlPlant4, cfg: ControllerConfig) -> PidGains:
    """Kp = M w^2, Kd = 2 zeta w M - D_L (>= 0), Ki = Kp w / ratio, per DOF."""
    w, z = np.asarray(cfg.bandwidth), np.asarray(cfg.zeta)
    Kp = plant.m * w**2
    Kd = np.maximum(2.0 * z * w * plant.m - plant.d_l, 0.0)
    Ki = Kp * w / cfg.integral_ratio
    return PidGains(
        Kp=np.asarray(cfg.Kp, dtype=float) if cfg.Kp is not None else Kp,
        Kd=np.asarray(cfg.Kd, dtype=float) if cfg.Kd is not None else Kd,
        Ki=np.asarray(cfg.Ki, dtype=float) if cfg.Ki is not None else Ki,
    )


@dataclass
class PidController:
    plant: ControlPlant4
    cfg: ControllerConfig
    gains: PidGains
    z: np.ndarray = field(default_factory=lambda: np.zeros(4))  # NED integral of e
    saturated: np.ndarray = field(default_factory=lambda: np.zeros(4, dtype=bool))
    last_error: np.ndarray = field(default_factory=lambda: np.zeros(4))
    last_tau: np.ndarray = field(default_factory=lambda: np.zeros(4))
    # (t, z) over the last seconds, oldest first: what the integral was before a fault
    history: deque[tuple[float, np.ndarray]] = field(default_factory=deque)
    _bounds: tuple[tuple[object, np.ndarray], tuple[np.ndarray, np.ndarray]] | None = field(
        default=None, init=False, repr=False, compare=False
    )

    def reset_integrator(self) -> None:
        self.z = np.zeros(4)
        self.history.clear()

    def remember(self, t: float, horizon: float) -> None:
        """Keep z's values over the last `horizon` seconds."""
        self.history.append((t, self.z.copy()))
        while len(self.history) > 1 and self.history[0][0] < t - horizon:
            self.history.popleft()

    def rewind_integral(self) -> None:
        """Back to z as it was `horizon` seconds ago (bumpless reconfiguration).

        Between a thruster's loss and its detection the integral winds up against the force
        the dead thruster no longer gives; once the allocation drops that thruster the healthy
        ones deliver tau, and the wound-up part would drive the vessel the other way (SF 30k:
        heading 7 deg past the setpoint, unwinding over the integral's 10 s time constant).
        """
        if self.history:
            self.z = self.history[0][1].copy()
        self.history.clear()

    def error(self, eta_hat: np.ndarray, eta_d: np.ndarray) -> np.ndarray:
        """e = eta_hat - eta_d in NED, the heading error wrapped to [-pi, pi)."""
        e = np.asarray(eta_hat - eta_d, dtype=float)
        if self.cfg.wrap_heading_error:
            e[3] = wrap_pi(e[3])
        return e

    def integrate(self, e: np.ndarray, dt: float, psi: float) -> None:
        """z += e dt, except into saturation; then bound |Ki z| (anti-windup)."""
        if not self.cfg.anti_windup:
            self.z = self.z + e * dt
            return
        # a BODY DOF that saturated last period, and that this increment would push further
        # the same way, freezes the NED axes it drives
        tau_i_change = -(R4(psi).T @ (self.gains.Ki * e))
        frozen_body = self.saturated & (np.sign(tau_i_change) == np.sign(self.last_tau))
        frozen = np.array([frozen_body[0] or frozen_body[1]] * 2 + [frozen_body[2], frozen_body[3]])
        self.z = self.z + np.where(frozen, 0.0, e * dt)
        lower, upper = self._integral_bounds()
        self.z = np.clip(self.z, lower, upper)

    def _integral_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """-+ integral_limit / Ki, kept while the configuration and the gains are the same."""
        key = (self.cfg, self.gains.Ki)
        if (
            self._bounds is None
            or self._bounds[0][0] is not key[0]
            or self._bounds[0][1] is not key[1]
        ):
            limit = np.asarray(self.cfg.integral_limit) / np.maximum(self.gains.Ki, 1e-12)
            self._bounds = (key, (-limit, limit))
        return self._bounds[1]

    def last_tau_i(self, psi: float) -> np.ndarray:
        """The integral action's force in BODY, -Ki R^T z."""
        return -(R4(psi).T @ (self.gains.Ki * self.z))

    def feedforward(self, desired: Desired, psi: float) -> np.ndarray:
        tau = np.zeros(4)
        nu_d = R4(psi).T @ desired.eta_dot
        if self.cfg.acceleration_feedforward:
            tau += self.plant.m * (R4(psi).T @ desired.eta_ddot)
        if self.cfg.damping_feedforward:
            tau += self.plant.damping(nu_d)
        if self.cfg.buoyancy_feedforward:
            tau -= self.plant.restoring()
        return tau

    def step(
        self,
        eta_hat: np.ndarray,
        nu_hat: np.ndarray,
        desired: Desired,
        dt: float,
        integrate: bool = True,
    ) -> np.ndarray:
        """tau (BODY surge, sway, heave, yaw) for this period.

        `integrate=False` holds the integral (a DP setpoint change under way: the tracking
        lag of a move is not a steady disturbance, and integrating it overshoots).
        """
        psi = float(eta_hat[3])
        e = self.error(eta_hat, desired.eta)
        self.last_error = e
        if integrate:
            self.integrate(e, dt, psi)
        nu_d = R4(psi).T @ desired.eta_dot
        tau_p = -self.gains.Kp * (R4(psi).T @ e)
        tau_d = -self.gains.Kd * (nu_hat - nu_d)
        tau = tau_p + tau_d + self.last_tau_i(psi) + self.feedforward(desired, psi)
        self.last_tau = tau
        return tau
