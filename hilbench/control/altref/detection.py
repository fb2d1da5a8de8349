"""Thruster failure detection: a windowed least-squares effectiveness test per thruster.

The contract gives no thruster feedback, so a failure shows only as motion that the
commanded thrust does not explain. The DVL's water track nu_r is the velocity through the
water, in which the current's force is simply the damping of nu_r (the relative-velocity
model, Fossen 2011 eq. 10.1: M nu_r_dot + D(nu_r) nu_r = tau + w), so the test works with
or without bottom lock. Filtered by F(s) = 1 / (T_f s + 1) so that nothing is
differentiated (F[M nu_dot] = M (nu - F[nu]) / T_f), the residual in X, Y, N is

    r = M (nu_r - F[nu_r]) / T_f + F[D(nu_r) nu_r] - sum_i F[T_i f_i],

with f_i the command's thrust behind the shaft lag. What is left of the unmodelled forces
(umbilical, model error) is slow: the baseline, the mean residual over a span that ends
`baseline_gap` ago, is subtracted. A lost, reversed or stuck thruster i then leaves
dr ~ -alpha_i F[T_i f_i] (lost: alpha = 1; reversed: 2; stuck: more while the controller
leans on it). Over the last `window` seconds, for every thruster alone (one fault at a
time: with redundant thrusters a joint fit is not identifiable),

    alpha_i = -<dr, F_i> / <F_i, F_i>,  explained_i = <dr, F_i>^2 / (<F_i, F_i> <dr, dr>)

and thruster i is declared failed when alpha_i is within [missing_min, missing_max], it
explains at least `explained_min` of the residual's energy and `margin` more than any rival,
the residual is above the noise (`residual_min` N RMS) and the thruster was asked for at
least `impulse_min` N s. A yaw moment counts as a force at the arm `arm`.

A power trip takes every thruster at once, which no single-fault hypothesis should claim; yet
when one horizontal thruster carries most of the load, its loss and the loss of all look
alike in X, Y, N. The heave channel tells them apart: the vertical thrusters (which hold the
net buoyancy) go too. When the heave residual shows at least half of the expected vertical
thrust missing (and that thrust is above `supply_heave_min`), nothing is declared.
While the allocation cannot deliver the demand, or a thruster runs above
`load_max` of its limit (where the bollard thrust model is worst: inflow, saturation), only a
thruster working against its command is declared (alpha >= `strained_missing_min`: reversed
2, stuck more; a model shortfall at full load is well under 1).

No evidence is taken without a fresh water track, while manoeuvring (a DP move or a path),
nor until a baseline of `baseline_min` seconds has been gathered after any of these
(and after a declaration, `after_declaration` seconds of the reallocation's transient);
two thrusters with the same column in X, Y, N (Minerva's vertical pair has none there) can
never be told apart and are never declared.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from hilbench.control.altref.config import Detection
from hilbench.frames import Vec3


class FailureDetector:
    def __init__(self, tuning: Detection, T: np.ndarray, M: Vec3, D_L: Vec3, D_NL: Vec3) -> None:
        self.k = tuning
        # X, Y, N (the fit) and Z (only to see a supply loss, which takes heave too)
        self.T3 = T[[0, 1, 3, 2], :].copy()
        self.T3[2] /= tuning.arm
        self.M = M[[0, 1, 3, 2]]
        self.D_L = D_L[[0, 1, 3, 2]]
        self.D_NL = D_NL[[0, 1, 3, 2]]
        self.n = T.shape[1]
        self.samples: deque[tuple[float, Vec3, np.ndarray]] = deque()
        self.restart(0.0)
        self.last = {"alpha": np.zeros(self.n), "explained": np.zeros(self.n)}
        self.strained = False

    def restart(self, t: float, hold: float = 0.0) -> None:
        """Start afresh: nothing before t + hold counts (hold: a transient to wait out)."""
        self.quiet_since = t + hold
        self.nu_f: Vec3 | None = None
        self.nu_a = np.zeros(4)
        self.damp_f = np.zeros(4)
        self.thrust_f = np.zeros((4, self.n))
        self.f_lag = np.zeros(self.n)
        self.samples.clear()

    def step(
        self,
        t: float,
        dt: float,
        nu_r: Vec3 | None,
        f_cmd: Vec3,
        healthy: np.ndarray,
        quiet: bool,
        strained: bool = False,
    ) -> int | None:
        """Book one period; the index of a thruster judged failed, or None. strained: the
        allocation falls short or a thruster runs near its limit, where only a thruster
        working against its command (alpha >= strained_missing_min) is declared."""
        if nu_r is None or not quiet or dt <= 0:
            self.restart(t)
            return None
        self.strained = strained
        k = self.k
        a_thr = 1.0 - math.exp(-dt / k.thruster_time_constant)
        self.f_lag += a_thr * (np.where(healthy, f_cmd, 0.0) - self.f_lag)
        a = 1.0 - math.exp(-dt / k.filter_time_constant)
        damping = self.D_L * nu_r + self.D_NL * np.abs(nu_r) * nu_r
        per_thruster = self.T3 * self.f_lag  # 3 x n
        if self.nu_f is None:
            self.nu_f = nu_r.copy()
            self.nu_a = nu_r.copy()
            self.damp_f = damping.copy()
            self.thrust_f = per_thruster.copy()
        # the DVL's noise, differentiated, would swamp a small thruster: a short pre-filter
        self.nu_a += (1.0 - math.exp(-dt / k.velocity_prefilter)) * (nu_r - self.nu_a)
        self.nu_f = self.nu_f + a * (self.nu_a - self.nu_f)
        self.damp_f += a * (damping - self.damp_f)
        self.thrust_f += a * (per_thruster - self.thrust_f)
        scale = np.array([1.0, 1.0, 1.0 / k.arm, 1.0])
        r = (self.M * (self.nu_a - self.nu_f) / k.filter_time_constant + self.damp_f) * scale
        r -= self.thrust_f.sum(axis=1)
        if t < self.quiet_since:
            return None
        self.samples.append((t, r, self.thrust_f.copy()))
        while self.samples and self.samples[0][0] < t - k.baseline_gap - k.baseline_span:
            self.samples.popleft()
        if t - self.quiet_since < k.baseline_gap + k.baseline_min:
            return None
        return self._judge(t, dt, healthy)

    def _judge(self, t: float, dt: float, healthy: np.ndarray) -> int | None:
        k = self.k
        base = [s[1] for s in self.samples if s[0] < t - k.baseline_gap]
        recent = [s for s in self.samples if s[0] >= t - k.window]
        if len(base) < 5 or len(recent) < 5:
            return None
        dr4 = np.array([s[1] for s in recent]) - np.mean(base, axis=0)  # m x 4
        F4 = np.array([s[2] for s in recent])  # m x 4 x n
        if self._supply_lost(dr4[:, 3], F4[:, 3, :], healthy):
            return None
        dr, F = dr4[:, :3], F4[:, :3, :]
        rr = float(np.sum(dr * dr))
        cross = np.einsum("mj,mji->i", dr, F)
        ff = np.einsum("mji,mji->i", F, F)
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha = np.where(ff > 0, -cross / ff, 0.0)
            explained = np.where((ff > 0) & (rr > 0), cross**2 / (ff * rr), 0.0)
        explained = np.where(healthy, explained, 0.0)
        self.last = {"alpha": alpha, "explained": explained}
        best = int(np.argmax(explained))
        rival = float(np.max(np.delete(explained, best))) if self.n > 1 else 0.0
        lowest = k.strained_missing_min if self.strained else k.missing_min
        impulse = float(np.sqrt(ff[best] / len(recent))) * len(recent) * dt
        rms = math.sqrt(rr / len(recent))
        if (
            lowest <= alpha[best] <= k.missing_max
            and explained[best] >= k.explained_min
            and explained[best] - rival >= k.margin
            and rms >= k.residual_min
            and impulse >= k.impulse_min
        ):
            return best
        return None

    def _supply_lost(self, dr_z: np.ndarray, F_z: np.ndarray, healthy: np.ndarray) -> bool:
        """Heave thrust missing together with the horizontal: a supply loss (every thruster at
        once; the contract carries no power status), which no single thruster explains."""
        Fz = np.where(healthy, F_z, 0.0).sum(axis=1)
        ff = float(np.dot(Fz, Fz))
        rr = float(np.dot(dr_z, dr_z))
        if ff <= 0 or rr <= 0 or math.sqrt(ff / len(Fz)) < self.k.supply_heave_min:
            return False
        cross = float(np.dot(dr_z, Fz))
        return -cross / ff >= 0.5 and cross**2 / (ff * rr) >= 0.5
