"""Thrust allocation: box-constrained weighted least squares by active-set clamping.

tau = T f with T (4 x r) from the thrusters' BODY positions and directions, column
i = [d_i; (r_i x d_i)_z] in X, Y, Z, N (Fossen 2011 eq. 12.224). The allocation solves

    min_f || W (T f - tau) ||^2 + eps || f ||^2,   f_min <= f <= f_max

by repeated solution: solve the regularised least squares for the free thrusters, clamp
every one beyond its limit at the limit, move its force to the right-hand side, and solve
again (at most r rounds). When the healthy thrusters can meet tau, the solution is the
minimum-norm one and W does not matter; when they cannot (saturation, or a lost thruster
leaving fewer columns than DOFs) W decides what is given up: heading and depth before
horizontal position (with position first, a Minerva without its lateral thruster makes a yaw
moment with every surge force and spins). eps is tiny, relative to the mean column norm.

Commands: the command is a shaft-speed command, bollard thrust c |c| T_max
(docs/thrusters.md), so c = sign(f) sqrt(|f| / T_max) per direction.
"""

from __future__ import annotations

import math

import numpy as np

from hilbench.control.contract import ThrusterInfo
from hilbench.frames import Vec3


def configuration_matrix(thrusters: tuple[ThrusterInfo, ...]) -> np.ndarray:
    cols = []
    for th in thrusters:
        d = np.asarray(th.direction, dtype=float)
        m = np.cross(np.asarray(th.position, dtype=float), d)
        cols.append([d[0], d[1], d[2], m[2]])
    return np.array(cols, dtype=float).T


class Allocator:
    def __init__(self, thrusters: tuple[ThrusterInfo, ...], priority: Vec3, eps: float) -> None:
        self.ids = [th.id for th in thrusters]
        self.T = configuration_matrix(thrusters)
        self.f_max = np.array([th.max_thrust_forward for th in thrusters], dtype=float)
        self.f_min = -np.array([th.max_thrust_reverse for th in thrusters], dtype=float)
        self.W = np.diag(np.sqrt(np.asarray(priority, dtype=float)))
        scale = float(np.mean(np.linalg.norm(self.T, axis=0))) or 1.0
        self.eps = math.sqrt(eps) * scale
        self.healthy = np.ones(len(self.ids), dtype=bool)

    def capacity(self) -> Vec3:
        """Per DOF, the weaker direction's thrust if every thruster pushed its best."""
        pos = np.where(self.T > 0, self.T * self.f_max, self.T * self.f_min).sum(axis=1)
        neg = np.where(self.T > 0, self.T * self.f_min, self.T * self.f_max).sum(axis=1)
        return np.minimum(np.abs(pos), np.abs(neg))

    def allocate(self, tau: Vec3) -> tuple[Vec3, Vec3]:
        """(thrust per thruster in N, delivered tau)."""
        n = len(self.ids)
        f = np.zeros(n)
        free = self.healthy.copy()
        fixed = np.zeros(n)
        for _ in range(n + 1):
            if not free.any():
                break
            rhs = tau - self.T @ fixed
            A = np.vstack([self.W @ self.T[:, free], self.eps * np.eye(int(free.sum()))])
            b = np.concatenate([self.W @ rhs, np.zeros(int(free.sum()))])
            sol = np.linalg.lstsq(A, b, rcond=None)[0]
            f = fixed.copy()
            f[free] = sol
            over = free & ((f > self.f_max) | (f < self.f_min))
            if not over.any():
                break
            fixed[over] = np.clip(f[over], self.f_min[over], self.f_max[over])
            free &= ~over
            f = fixed.copy() if not free.any() else f
        f = np.clip(np.where(self.healthy, f, 0.0), self.f_min, self.f_max)
        return f, self.T @ f

    def commands(self, f: Vec3) -> dict[str, float]:
        out = {}
        for i, tid in enumerate(self.ids):
            limit = self.f_max[i] if f[i] >= 0 else -self.f_min[i]
            c = math.copysign(math.sqrt(abs(f[i]) / limit), f[i]) if limit > 0 else 0.0
            out[tid] = max(-1.0, min(1.0, c)) if self.healthy[i] else 0.0
        return out
