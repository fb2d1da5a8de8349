"""Thrust allocation: tau (surge, sway, heave, yaw) -> thrust per thruster -> command.

tau = T f with T the thrust configuration matrix, column i = [d_i; r_i x d_i] (Fossen 2011
eq. 11.14), built from the thruster positions and directions, never typed in.

When the healthy thrusters span the controlled DOFs, f is the weighted pseudo-inverse
solution  f = W^-1 T^T (T W^-1 T^T)^-1 tau  (Fossen 2011 eq. 11.28), the least weighted
thrust that meets tau exactly. A thruster driven past its limit is clamped there, its share
subtracted from tau, and the rest re-solved (redistribution). When the remaining thrusters
cannot meet every DOF (Minerva after losing a horizontal thruster: two thrusters, three
horizontal DOFs), the DOFs are met in a weighted least-squares sense with the priority
weights Q (position before heading by default):  f = argmin |Q^1/2 (T f - tau)|^2 + eps |f|^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hilbench.control.contract import ThrusterInfo
from hilbench.control.reference.model import DOF4

RANK_TOL = 1e-9
EPS_REGULARISATION = 1e-6


def thrust_configuration_matrix(thrusters: tuple[ThrusterInfo, ...]) -> np.ndarray:
    """6 x r matrix T: column i = [d_i; r_i x d_i] (BODY, about the body origin)."""
    cols = []
    for th in thrusters:
        d = np.asarray(th.direction, dtype=float)
        d = d / np.linalg.norm(d)
        cols.append(np.concatenate([d, np.cross(np.asarray(th.position, dtype=float), d)]))
    return np.array(cols).T


def weighted_pseudo_inverse(T: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """T_w^+ = W^-1 T^T (T W^-1 T^T)^-1 (Fossen 2011 eq. 11.28)."""
    W_inv = np.diag(1.0 / weights)
    return np.asarray(W_inv @ T.T @ np.linalg.inv(T @ W_inv @ T.T))


def priority_least_squares(
    T: np.ndarray, tau: np.ndarray, weights: np.ndarray, priority: np.ndarray
) -> np.ndarray:
    """f minimising (T f - tau)^T Q (T f - tau) + eps f^T W f (an infeasible demand)."""
    Q = np.diag(priority)
    A = T.T @ Q @ T + EPS_REGULARISATION * np.diag(weights)
    return np.asarray(np.linalg.solve(A, T.T @ Q @ tau))


def spans_all_dofs(T: np.ndarray) -> bool:
    """Whether the thrusters (columns of T) can meet any demand in the DOFs (rows) exactly."""
    if T.shape[1] < T.shape[0]:
        return False
    return int(np.linalg.matrix_rank(T, tol=RANK_TOL)) == T.shape[0]


@dataclass
class Allocation:
    thrust: np.ndarray  # N per thruster (0 for a failed one)
    tau_achieved: np.ndarray  # T f, surge/sway/heave/yaw
    saturated: np.ndarray  # per DOF: the demand was not met


@dataclass
class ThrustAllocator:
    thrusters: tuple[ThrusterInfo, ...]
    weights: np.ndarray
    priority: np.ndarray
    command_law: str = "quadratic"
    reallocate_on_failure: bool = True
    failed: set[str] = field(default_factory=set)

    def __post_init__(self) -> None:
        self.T6 = thrust_configuration_matrix(self.thrusters)
        self.T = self.T6[list(DOF4), :]
        self.f_max = np.array([th.max_thrust_forward for th in self.thrusters])
        self.f_min = -np.array([th.max_thrust_reverse for th in self.thrusters])
        self.ids = [th.id for th in self.thrusters]
        self._pinv: dict[tuple[int, ...], np.ndarray | None] = {}

    def set_failed(self, thruster_id: str, failed: bool) -> None:
        if thruster_id not in self.ids:
            raise ValueError(f"unknown thruster {thruster_id!r}; known are {self.ids}")
        (self.failed.add if failed else self.failed.discard)(thruster_id)

    def healthy(self) -> list[int]:
        if not self.reallocate_on_failure:
            return list(range(len(self.ids)))
        return [i for i, tid in enumerate(self.ids) if tid not in self.failed]

    def solve(self, free: list[int], tau: np.ndarray) -> np.ndarray:
        key = tuple(free)
        if key not in self._pinv:  # the sets of free thrusters are few: keep their inverses
            T, w = self.T[:, free], self.weights[free]
            self._pinv[key] = weighted_pseudo_inverse(T, w) if spans_all_dofs(T) else None
        pinv = self._pinv[key]
        if pinv is not None:
            return np.asarray(pinv @ tau)
        return priority_least_squares(self.T[:, free], tau, self.weights[free], self.priority)

    def allocate(self, tau: np.ndarray) -> Allocation:
        """Saturating, redistributing allocation of tau (surge, sway, heave, yaw)."""
        f = np.zeros(len(self.ids))
        free = self.healthy()
        remaining = np.asarray(tau, dtype=float).copy()
        while free:
            f_free = self.solve(free, remaining)
            over = [
                (i, fi)
                for i, fi in zip(free, f_free, strict=True)
                if fi > self.f_max[i] or fi < self.f_min[i]
            ]
            if not over:
                f[free] = f_free
                break
            for i, fi in over:  # clamp the violators, redistribute the rest of tau
                f[i] = min(max(fi, self.f_min[i]), self.f_max[i])
                remaining -= self.T[:, i] * f[i]
            free = [i for i in free if i not in {j for j, _ in over}]
        achieved = self.T @ f
        saturated = np.abs(achieved - tau) > 1e-3 * np.maximum(np.abs(tau), 1.0)
        return Allocation(f, achieved, saturated)

    def command(self, thrust: np.ndarray) -> dict[str, float]:
        """Normalised commands in [-1, 1]: c = sqrt(f / f_max) (quadratic) or f / f_max (linear)."""
        out: dict[str, float] = {}
        for i, tid in enumerate(self.ids):
            f = float(thrust[i])
            limit = self.f_max[i] if f >= 0 else -self.f_min[i]
            ratio = min(abs(f) / limit, 1.0) if limit > 0 else 0.0
            c = math.sqrt(ratio) if self.command_law == "quadratic" else ratio
            out[tid] = math.copysign(c, f) if c > 0 else 0.0
        return out

    def thrust_of_command(self, commands: dict[str, float]) -> np.ndarray:
        """Expected thrust for given commands (inverse of `command`)."""
        f = np.zeros(len(self.ids))
        for i, tid in enumerate(self.ids):
            c = commands.get(tid, 0.0)
            mag = c * c if self.command_law == "quadratic" else abs(c)
            f[i] = mag * (self.f_max[i] if c >= 0 else -self.f_min[i]) * (1 if c >= 0 else -1)
        return f
