"""Translational navigation: fixed-gain complementary filters in NED, latency-compensated.

State: p (NED position of the body origin), v (NED velocity over ground), b (NED
acceleration bias: the current's and umbilical's force per unit mass the model lacks), v_c
(NED current). The model (thesis eq. 3.18 reduced to the translational DOFs, diagonal,
Coriolis neglected at DP speeds; Fossen 2011 eq. 7.190's low-speed model):

    v_dot = R(Theta) M^-1 (tau - D_L nu_r - D_NL |nu_r| nu_r) + g_net + b,
    nu_r = R^T (v - v_c)

is the high-frequency part; the sensors are the low-frequency part:

- velocity aiding, each DVL sample: bottom track gives v = R nu_b; water track alone gives
  v = R nu_r + v_c. The model velocity is blended toward it and the bias learns what the
  model lacks (so that without the DVL the model carries on from a good state);
- position fixes (HiPAP north/east, pressure depth): the innovation is taken against the
  estimate *at the fix's own measurement time* (kept in a short history), and the correction
  computed there is carried to now through the double-integrator transition
  (dp_now = dp + dv delta + 1/2 db delta^2), so the ~1 s acoustic and processing delay of
  the HiPAP is no phase lag in the loop.

Per axis the fix gains are those of a first-order filter (time constant T_p) while a DVL
aids the velocity and, with the water track only, a second-order one that also estimates
the current; without any DVL, a third-order observer with poles at -omega
(L = [3 omega, 3 omega^2, omega^3] T_fix, pole placement as Fossen 2011 section 11.3.3).
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from hilbench.frames import Mat3, Vec3

Aiding = str  # "bottom" | "water" | "none"
HISTORY = 6.0  # s of past estimates kept for delayed fixes


class TranslationFilter:
    def __init__(self, M: Vec3, D_L: Vec3, D_NL: Vec3, g_net: float) -> None:
        self.M, self.D_L, self.D_NL = M, D_L, D_NL
        self.g_net = g_net  # m/s^2 down: (W - B) / M_z
        self.p: Vec3 = np.full(3, math.nan)
        self.v: Vec3 = np.zeros(3)
        self.b: Vec3 = np.zeros(3)
        self.v_c: Vec3 = np.zeros(3)
        self.t = 0.0
        self.history: deque[tuple[float, Vec3, Vec3]] = deque()

    @property
    def horizontal_known(self) -> bool:
        return not math.isnan(self.p[0])

    @property
    def depth_known(self) -> bool:
        return not math.isnan(self.p[2])

    def model_acceleration(self, tau: Vec3, R: Mat3) -> Vec3:
        nu_r = R.T @ (self.v - self.v_c)
        damping = self.D_L * nu_r + self.D_NL * np.abs(nu_r) * nu_r
        a = R @ ((tau - damping) / self.M) + self.b
        a[2] += self.g_net
        return a

    def predict(self, t: float, tau: Vec3, R: Mat3) -> None:
        """Advance to t with the allocated force tau (BODY, translational)."""
        dt = t - self.t
        if dt > 0:
            self.v = self.v + self.model_acceleration(tau, R) * dt
            self.p = self.p + self.v * dt
        self.t = t
        self.history.append((t, self.p.copy(), self.v.copy()))
        while self.history and self.history[0][0] < t - HISTORY:
            self.history.popleft()

    def aid_velocity(self, v_meas: Vec3, axes: slice, blend: float, T_b: float) -> None:
        """One DVL sample: blend the velocity toward it, learn the bias from the remainder."""
        e = v_meas[axes] - self.v[axes]
        self.v[axes] += blend * e
        self.b[axes] += e / T_b

    def learn_current(self, v_c_meas: Vec3, gain: float) -> None:
        self.v_c[:2] += gain * (v_c_meas[:2] - self.v_c[:2])

    def at(self, t_m: float) -> tuple[Vec3, Vec3]:
        """(p, v) at a past time, linearly between stored steps."""
        if not self.history or t_m >= self.history[-1][0]:
            dt = t_m - self.t
            return self.p + self.v * dt, self.v.copy()
        prev = self.history[0]
        if t_m <= prev[0]:
            return prev[1].copy(), prev[2].copy()
        for item in self.history:
            if item[0] >= t_m:
                w = (t_m - prev[0]) / max(item[0] - prev[0], 1e-9)
                return prev[1] + w * (item[1] - prev[1]), prev[2] + w * (item[2] - prev[2])
            prev = item
        return self.p.copy(), self.v.copy()

    def initialise(self, axes: list[int], z: Vec3) -> None:
        for i, value in zip(axes, z, strict=True):
            self.p[i] = value
        self.history.clear()

    def correct(self, t_m: float, axes: list[int], dp: Vec3, dv: Vec3, db: Vec3, dvc: Vec3) -> None:
        """Apply corrections computed at t_m, carried to now and to the stored history."""
        delta = max(self.t - t_m, 0.0)
        for k, i in enumerate(axes):
            self.p[i] += dp[k] + dv[k] * delta + 0.5 * db[k] * delta**2
            self.v[i] += dv[k] + db[k] * delta
            self.b[i] += db[k]
            self.v_c[i] += dvc[k]
        fixed = []
        for t_k, p_k, v_k in self.history:
            if t_k >= t_m:
                s = t_k - t_m
                for k, i in enumerate(axes):
                    p_k[i] += dp[k] + dv[k] * s + 0.5 * db[k] * s**2
                    v_k[i] += dv[k] + db[k] * s
            fixed.append((t_k, p_k, v_k))
        self.history = deque(fixed)


def fix_gains(aiding: Aiding, T_p: float, omega: float, T_fix: float) -> tuple[float, ...]:
    """(L_p, L_v, L_b, L_c) per fix for the aiding at hand (module docstring)."""
    if aiding == "bottom":
        return (1.0 - math.exp(-T_fix / T_p), 0.0, 0.0, 0.0)
    if aiding == "water":
        w = 1.0 / T_p
        return (min(1.0, 2.0 * w * T_fix), 0.0, 0.0, w * w * T_fix)
    return (
        min(1.0, 3.0 * omega * T_fix),
        3.0 * omega**2 * T_fix,
        omega**3 * T_fix,
        0.0,
    )
