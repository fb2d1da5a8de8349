"""PID with feed-forward in the level frame, gains by pole placement, conditional integration.

Per DOF (surge, sway, heave, yaw), in the heading-aligned level frame (x along the heading
in the horizontal plane, z down), the law (Fossen 2011 eq. 12.150 in form):

    tau = M a_d + D(nu_d) nu_d + g_ff - Kp e - Kd (nu_hat - nu_d) - Ki z

with e = eta_hat - eta_d (NED, rotated into the level frame; heading wrapped), the integral
z of e kept in NED (a current stays compensated while the vehicle turns) and g_ff = B - W in
heave (the known net buoyancy fed forward: the vehicle holds depth before any integral has
built up).

Tuning places all three closed-loop poles of M s^3 + (D_L + Kd) s^2 + Kp s + Ki at
(s + a)(s^2 + 2 zeta omega s + omega^2), a = share * omega:

    Kd = M (2 zeta omega + a) - D_L,  Kp = M (omega^2 + 2 zeta omega a),  Ki = M a omega^2.

Anti-windup by conditional integration: a DOF integrates only while its error is inside the
integral zone, at a rate tapered by 1 - (e / zone)^2 (a large error is a transient or a
disturbance beyond the vehicle, neither to
be remembered) and not while the allocation could not deliver it and the error would push
the integral further the same way, nor after a thruster is dropped until every error is back
inside a tenth of its zone or has stopped falling for 3 s (the excursion between the loss
and its detection, and the reallocation's transient, are no steady disturbance; integrating
them overshoots the recovery; an error that stops falling is a disturbance again). The
integral's force is bounded by `integral_share` of the weaker direction's thrust capacity of
the DOF, so that at least the rest is left for the feedback.
"""

from __future__ import annotations

import math

import numpy as np

from hilbench.control.altref.config import Controller
from hilbench.frames import Vec3


def pole_placement_gains(
    M: Vec3, D_L: Vec3, omega: Vec3, zeta: float, share: float
) -> tuple[Vec3, Vec3, Vec3]:
    a = share * omega
    Kd = np.maximum(M * (2.0 * zeta * omega + a) - D_L, 0.0)
    Kp = M * (omega**2 + 2.0 * zeta * omega * a)
    Ki = M * a * omega**2
    return Kp, Kd, Ki


def rot2(psi: float) -> np.ndarray:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s], [s, c]])


class PidController:
    def __init__(
        self,
        tuning: Controller,
        M: Vec3,
        D_L: Vec3,
        D_NL: Vec3,
        capacity: Vec3,
        g_ff: float,
    ) -> None:
        self.t = tuning
        self.M, self.D_L, self.D_NL = M, D_L, D_NL
        Kp, Kd, Ki = pole_placement_gains(
            M, D_L, np.array(tuning.bandwidth), tuning.damping_ratio, tuning.integral_pole
        )
        self.Kp = np.array(tuning.Kp) if tuning.Kp is not None else Kp
        self.Kd = np.array(tuning.Kd) if tuning.Kd is not None else Kd
        self.Ki = np.array(tuning.Ki) if tuning.Ki is not None else Ki
        self.bound = tuning.integral_share * capacity  # N, N, N, N m
        zone = np.array(tuning.integral_zone, dtype=float)
        zone[3] = math.radians(zone[3])
        self.zone = zone
        self.g_ff = g_ff
        self.z = np.zeros(4)  # integral of e: NED north, east, down; heading
        self.unmet = np.zeros(4)  # the allocation's shortfall last period, level frame
        self.recovering = False  # a thruster was dropped: its transient is not a disturbance
        self.recovery_best = math.inf  # smallest normalised error since the recovery began
        self.recovery_stalled = 0.0  # s since it last fell

    def reset_integral(self) -> None:
        self.z = np.zeros(4)

    def start_recovery(self) -> None:
        self.recovering, self.recovery_best, self.recovery_stalled = True, math.inf, 0.0

    def _recover(self, e_level: Vec3, dt: float) -> None:
        """The recovery ends in the band, or once the error stops falling (a stuck thruster
        keeps pushing: what is left then is a disturbance, and the integral must take it)."""
        size = float(np.max(np.abs(e_level) / self.zone))
        if size < self.recovery_best - 1e-3:
            self.recovery_best, self.recovery_stalled = size, 0.0
        else:
            self.recovery_stalled += dt
        if size < self.t.recovery_band or self.recovery_stalled > self.t.recovery_stall:
            self.recovering = False

    def integral_force(self, psi: float) -> Vec3:
        """Ki z in the level frame, bounded."""
        f = np.zeros(4)
        f[:2] = rot2(psi).T @ (self.Ki[:2] * self.z[:2])
        f[2:] = self.Ki[2:] * self.z[2:]
        h_max = float(min(self.bound[0], self.bound[1]))
        f[2:] = np.clip(f[2:], -self.bound[2:], self.bound[2:])
        return np.concatenate([np.clip(f[:2], -h_max, h_max), f[2:]])

    def integrate(
        self, e_level: Vec3, psi: float, dt: float, hold: np.ndarray, along: Vec3 | None
    ) -> None:
        """One period of conditional integration. hold: per DOF, the reference is moving
        it; along: the horizontal direction of motion (NED unit vector) of a move, whose
        error is tracking lag, while the error across it is a disturbance (a cross
        current) and is integrated."""
        if self.recovering:
            self._recover(e_level, dt)
        if dt <= 0 or self.recovering:
            return
        e_level = np.array(e_level, dtype=float)
        if along is not None:
            e_ned = rot2(psi) @ e_level[:2]
            e_ned -= float(np.dot(e_ned, along)) * along
            e_level[:2] = rot2(psi).T @ e_ned
        elif hold[0] or hold[1]:
            e_level[:2] = 0.0
        e_level[2:] = np.where(hold[2:], 0.0, e_level[2:])
        inside = np.abs(e_level) < self.zone
        pushing = np.sign(self.unmet) == -np.sign(e_level)  # -Kp e adds to the shortfall
        allowed = inside & ~((np.abs(self.unmet) > 0) & pushing)
        # tapered zone: full rate near the setpoint, none at the zone's edge, so a transient
        # excursion adds little while a steady offset well inside is integrated at once
        taper = np.clip(1.0 - (e_level / self.zone) ** 2, 0.0, 1.0)
        de = np.where(allowed, e_level * taper, 0.0) * dt
        dz = np.zeros(4)
        dz[:2] = rot2(psi) @ de[:2]
        dz[2:] = de[2:]
        self.z += dz
        limit = np.divide(self.bound, self.Ki, out=np.full(4, np.inf), where=self.Ki > 0)
        # in NED the integral turns with the vehicle: the smaller horizontal bound on its norm
        h = float(np.hypot(*(self.Ki[:2] * self.z[:2])))
        h_max = float(min(self.bound[0], self.bound[1]))
        if h > h_max and h > 0:
            self.z[:2] *= h_max / h
        self.z[2:] = np.clip(self.z[2:], -limit[2:], limit[2:])

    def law(
        self,
        eta_hat: Vec3,
        nu_hat: Vec3,
        eta_d: Vec3,
        nu_d_ned: Vec3,
        a_d_ned: Vec3,
    ) -> tuple[Vec3, Vec3]:
        """(tau in the level frame [X, Y, Z, N], e in the level frame)."""
        psi = float(eta_hat[3])
        R2 = rot2(psi)
        e = np.zeros(4)
        e[:2] = R2.T @ (eta_hat[:2] - eta_d[:2])
        e[2] = eta_hat[2] - eta_d[2]
        e[3] = math.remainder(float(eta_hat[3] - eta_d[3]), 2.0 * math.pi)
        nu_d = np.zeros(4)
        nu_d[:2] = R2.T @ nu_d_ned[:2]
        nu_d[2:] = nu_d_ned[2:]
        a_d = np.zeros(4)
        a_d[:2] = R2.T @ a_d_ned[:2]
        a_d[2:] = a_d_ned[2:]
        damping = self.D_L * nu_d + self.D_NL * np.abs(nu_d) * nu_d
        tau = self.M * a_d + damping - self.Kp * e - self.Kd * (nu_hat - nu_d)
        tau -= self.integral_force(psi)
        tau[2] += self.g_ff
        return tau, e
