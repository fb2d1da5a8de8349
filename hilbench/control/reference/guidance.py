"""Guidance: smooth DP setpoints, waypoint tracking and line-of-sight path following.

All vectors are [north, east, down, yaw] in NED. The reference model turns a setpoint step
into a smooth desired trajectory (eta_d, eta_d_dot, eta_d_ddot) the vessel can follow; the
path follower moves a desired point along straight legs at a commanded speed and points the
heading by line of sight.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hilbench.frames import wrap_pi


@dataclass
class Desired:
    """What the controller tracks (NED): position/heading, velocity, acceleration."""

    eta: np.ndarray
    eta_dot: np.ndarray
    eta_ddot: np.ndarray


@dataclass
class ReferenceModel3:
    """Third-order reference model per DOF (Fossen 2011 eq. 12.11):

        eta_d^(3) + (2 Zeta + I) Omega eta_d'' + (2 Zeta + I) Omega^2 eta_d' + Omega^3 eta_d
            = Omega^3 r

    with the velocity and acceleration saturated (horizontal ones as a norm) (Fossen 12.1.2), and
    the heading input taken the short way round.
    """

    omega: np.ndarray
    zeta: np.ndarray
    max_speed: np.ndarray
    max_acceleration: np.ndarray
    x: np.ndarray = field(default_factory=lambda: np.zeros(4))
    v: np.ndarray = field(default_factory=lambda: np.zeros(4))
    a: np.ndarray = field(default_factory=lambda: np.zeros(4))
    sub_step: float = 0.02
    wrap_heading: bool = True  # False only to qualify a test program (a mutant)
    _coeffs: tuple[tuple[np.ndarray, np.ndarray], tuple[list[float], ...]] | None = field(
        default=None, init=False, repr=False, compare=False
    )

    def reset(self, eta: np.ndarray, eta_dot: np.ndarray | None = None) -> None:
        self.x = np.asarray(eta, dtype=float).copy()
        self.v = np.zeros(4) if eta_dot is None else np.asarray(eta_dot, dtype=float).copy()
        self.a = np.zeros(4)

    def jerk(self, r: np.ndarray) -> np.ndarray:
        w, z = self.omega, self.zeta
        return w**3 * (r - self.x) - (2 * z + 1) * w**2 * self.v - (2 * z + 1) * w * self.a

    def saturate(self) -> None:
        speed_ne = math.hypot(self.v[0], self.v[1])
        if speed_ne > self.max_speed[0]:
            self.v[:2] *= self.max_speed[0] / speed_ne
        self.v[2:] = np.clip(self.v[2:], -self.max_speed[2:], self.max_speed[2:])
        accel_ne = math.hypot(self.a[0], self.a[1])
        if accel_ne > self.max_acceleration[0]:
            self.a[:2] *= self.max_acceleration[0] / accel_ne
        self.a[2:] = np.clip(self.a[2:], -self.max_acceleration[2:], self.max_acceleration[2:])

    def _input(self, setpoint: np.ndarray, dt: float) -> tuple[np.ndarray, int, float]:
        """r with its heading taken the short way round (if wrap_heading); n Euler sub-steps
        of h."""
        r = np.asarray(setpoint, dtype=float).copy()
        if self.wrap_heading:
            r[3] = self.x[3] + wrap_pi(r[3] - self.x[3])
        n = max(1, math.ceil(dt / self.sub_step - 1e-9))
        return r, n, dt / n

    def step_readable(self, setpoint: np.ndarray, dt: float) -> Desired:
        """`step` as the equations read (jerk, Euler, saturate): the oracle of `step`."""
        r, n, h = self._input(setpoint, dt)
        for _ in range(n):
            j = self.jerk(r)
            self.x = self.x + h * self.v
            self.v = self.v + h * self.a
            self.a = self.a + h * j
            self.saturate()
        return Desired(self.x.copy(), self.v.copy(), self.a.copy())

    def _coefficients(self) -> tuple[list[float], ...]:
        """w^3, (2 zeta + 1) w^2, (2 zeta + 1) w of `jerk`, computed as it does, kept while
        omega and zeta are the same arrays."""
        key = (self.omega, self.zeta)
        cached = self._coeffs
        if cached is None or cached[0][0] is not key[0] or cached[0][1] is not key[1]:
            w, z = self.omega, self.zeta
            c = (w**3, (2 * z + 1) * w**2, (2 * z + 1) * w)
            cached = (key, tuple(np.asarray(ci, dtype=float).tolist() for ci in c))
            self._coeffs = cached
        return cached[1]

    def step(self, setpoint: np.ndarray, dt: float) -> Desired:
        """Advance over dt; the desired trajectory at its end.

        `step_readable` unrolled to floats (the same operations in the same order, so the
        same numbers to the last bit; tests/control/test_guidance.py checks it): a control
        period's five sub-steps on 4-vectors cost more in numpy calls than in arithmetic.
        """
        r_arr, n, h = self._input(setpoint, dt)
        (w0, w1, w2, w3), (p0, p1, p2, p3), (q0, q1, q2, q3) = self._coefficients()
        r0, r1, r2, r3 = r_arr.tolist()
        x0, x1, x2, x3 = self.x.tolist()
        v0, v1, v2, v3 = self.v.tolist()
        a0, a1, a2, a3 = self.a.tolist()
        vm0, _, vm2, vm3 = self.max_speed.tolist()
        am0, _, am2, am3 = self.max_acceleration.tolist()
        for _ in range(n):
            # jerk: w^3 (r - x) - (2 zeta + 1) w^2 v - (2 zeta + 1) w a
            j0 = w0 * (r0 - x0) - p0 * v0 - q0 * a0
            j1 = w1 * (r1 - x1) - p1 * v1 - q1 * a1
            j2 = w2 * (r2 - x2) - p2 * v2 - q2 * a2
            j3 = w3 * (r3 - x3) - p3 * v3 - q3 * a3
            x0, x1, x2, x3 = x0 + h * v0, x1 + h * v1, x2 + h * v2, x3 + h * v3
            v0, v1, v2, v3 = v0 + h * a0, v1 + h * a1, v2 + h * a2, v3 + h * a3
            a0, a1, a2, a3 = a0 + h * j0, a1 + h * j1, a2 + h * j2, a3 + h * j3
            # saturate: the horizontal norm, then heave and yaw clipped (a NaN stays NaN)
            speed_ne = math.hypot(v0, v1)
            if speed_ne > vm0:
                k = vm0 / speed_ne
                v0, v1 = v0 * k, v1 * k
            v2, v3 = min(max(v2, -vm2), vm2), min(max(v3, -vm3), vm3)
            accel_ne = math.hypot(a0, a1)
            if accel_ne > am0:
                k = am0 / accel_ne
                a0, a1 = a0 * k, a1 * k
            a2, a3 = min(max(a2, -am2), am2), min(max(a3, -am3), am3)
        self.x = np.array([x0, x1, x2, x3])
        self.v = np.array([v0, v1, v2, v3])
        self.a = np.array([a0, a1, a2, a3])
        return Desired(self.x.copy(), self.v.copy(), self.a.copy())


def lawnmower(
    start: tuple[float, float, float],
    heading: float,
    leg_length: float,
    spacing: float,
    legs: int,
    turn: str = "starboard",
) -> list[tuple[float, float, float]]:
    """Waypoints of a lawnmower (boustrophedon) survey, as in the sea trial (thesis fig. 5.1).

    Long legs of `leg_length` along `heading` (rad), joined by short legs of `spacing`
    to starboard (or port), alternating direction: start, end of leg 1, start of leg 2, ...
    """
    if legs < 1 or leg_length <= 0 or spacing <= 0:
        raise ValueError("lawnmower needs legs >= 1, leg_length > 0 and spacing > 0")
    along = np.array([math.cos(heading), math.sin(heading)])
    side = np.array([-along[1], along[0]]) * (1.0 if turn == "starboard" else -1.0)
    p = np.array(start[:2], dtype=float)
    points = [(float(p[0]), float(p[1]), float(start[2]))]
    for k in range(legs):
        direction = along if k % 2 == 0 else -along
        p = p + leg_length * direction
        points.append((float(p[0]), float(p[1]), float(start[2])))
        if k < legs - 1:
            p = p + spacing * side
            points.append((float(p[0]), float(p[1]), float(start[2])))
    return points


@dataclass
class PathFollower:
    """Straight legs between waypoints at a commanded speed, heading by line of sight.

    A desired point moves along the current leg at `speed` (held back when the vessel falls
    behind), so the DP controller tracks position and velocity; the heading follows the LOS
    guidance law psi_d = pi_p - atan(e / Delta) (Fossen 2011 eq. 10.73), with e the
    cross-track error and pi_p the leg's direction.
    """

    waypoints: list[np.ndarray]  # [north, east, down]
    speed: float
    lookahead: float
    acceptance_radius: float
    leg: int = 0
    s: float = 0.0  # m travelled along the current leg by the desired point
    finished: bool = False

    def leg_geometry(self) -> tuple[np.ndarray, np.ndarray, float]:
        p0, p1 = self.waypoints[self.leg], self.waypoints[self.leg + 1]
        delta = p1 - p0
        length = float(np.linalg.norm(delta[:2])) or 1e-9
        return p0, delta / length, length

    def cross_track_error(self, north_east: np.ndarray) -> float:
        """e, positive to starboard of the leg (Fossen 2011 eq. 10.59)."""
        p0, t_hat, _ = self.leg_geometry()
        d = north_east - p0[:2]
        return float(-t_hat[1] * d[0] + t_hat[0] * d[1])

    def along_track(self, north_east: np.ndarray) -> float:
        p0, t_hat, _ = self.leg_geometry()
        return float(t_hat[0] * (north_east[0] - p0[0]) + t_hat[1] * (north_east[1] - p0[1]))

    def step(self, eta_hat: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, float]:
        """Advance; returns the desired [N, E, D], its velocity and the LOS heading."""
        p0, t_hat, length = self.leg_geometry()
        lag = self.s - self.along_track(eta_hat[:2])
        self.s += self.speed * dt * max(0.0, 1.0 - lag / self.lookahead)
        if self.s >= length:
            if self.leg + 2 < len(self.waypoints):
                self.s -= length
                self.leg += 1
                p0, t_hat, length = self.leg_geometry()
            else:
                self.s, self.finished = length, True
        p1 = self.waypoints[self.leg + 1]
        frac = self.s / length
        position = p0 + frac * (p1 - p0)
        speed = 0.0 if self.finished else self.speed
        velocity = speed * np.array([t_hat[0], t_hat[1], (p1[2] - p0[2]) / length])
        pi_p = math.atan2(t_hat[1], t_hat[0])
        e = self.cross_track_error(eta_hat[:2])
        return position, velocity, pi_p - math.atan(e / self.lookahead)
