"""A complete, minimal user control system: what `module:Class` in a test case can name.

    control:
      module: "hilbench.control.example:MinimalDP"

It holds the position and heading it has when it starts, with a PD law on the raw HiPAP,
pressure, compass and DVL readings and a least-squares thrust allocation. No observer, no
filtering, no alarms: a starting point, and a system that a good test case should catch
misbehaving (a HiPAP wild point goes straight into its thrust).
"""

from __future__ import annotations

import math

import numpy as np

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
)
from hilbench.frames import Rzyx, wrap_pi
from hilbench.sensors.messages import DepthReading, DvlReading, HipapFix, ImuReading

KP = np.array([60.0, 60.0, 80.0, 20.0])  # N/m, N/m, N/m, N m/rad: surge, sway, heave, yaw
KD = np.array([350.0, 350.0, 200.0, 60.0])  # N s/m, ..., N m s/rad


class MinimalDP:
    def reset(self, config: ControlConfig) -> None:
        self.ids = [th.id for th in config.thrusters]
        cols = [
            np.concatenate([th.direction, np.cross(th.position, th.direction)])
            for th in config.thrusters
        ]
        self.T_pinv = np.linalg.pinv(np.array(cols).T[[0, 1, 2, 5], :])  # tau = T f
        self.f_max = np.array([th.max_thrust_forward for th in config.thrusters])
        self.f_min = -np.array([th.max_thrust_reverse for th in config.thrusters])
        self.eta = np.full(4, math.nan)  # north, east, depth, heading
        self.rate = np.zeros(4)
        self.setpoint: np.ndarray | None = None
        dvl = [s for s in config.sensors if s.kind == "dvl"]
        self.R_dvl = Rzyx(*dvl[0].orientation) if dvl else np.eye(3)  # DVL frame -> BODY

    def step(self, inp: ControlInput) -> ControlOutput:
        for m in inp.measurements:
            if not m.valid:
                continue
            if isinstance(m, HipapFix):
                self.eta[:2] = m.north, m.east
            elif isinstance(m, DepthReading):
                self.eta[2] = m.depth
            elif isinstance(m, ImuReading):
                self.eta[3], self.rate[3] = m.heading, m.r
            elif isinstance(m, DvlReading) and m.bottom_lock:
                self.rate[:3] = self.R_dvl @ np.array([m.u_b, m.v_b, m.w_b])
        for cmd in inp.commands:
            if cmd.kind == "setpoint" and self.setpoint is not None:
                for i, key in enumerate(("north", "east", "depth", "heading")):
                    self.setpoint[i] = cmd.payload.get(key, self.setpoint[i])
        if np.isnan(self.eta).any():  # not every sensor heard from yet
            return ControlOutput({i: 0.0 for i in self.ids}, ControlStatus(mode="idle"))
        if self.setpoint is None:
            self.setpoint = self.eta.copy()
        e = self.eta - self.setpoint
        e[3] = wrap_pi(e[3])
        c, s = math.cos(self.eta[3]), math.sin(self.eta[3])
        e_body = np.array([c * e[0] + s * e[1], -s * e[0] + c * e[1], e[2], e[3]])
        tau = -KP * e_body - KD * self.rate
        f = np.clip(self.T_pinv @ tau, self.f_min, self.f_max)
        limit = np.where(f >= 0, self.f_max, -self.f_min)
        # the command is a shaft-speed command, so bollard thrust is c|c| T_max (docs/thrusters.md)
        commands = {
            i: float(np.sign(fi) * math.sqrt(abs(fi) / li))
            for i, fi, li in zip(self.ids, f, limit, strict=True)
        }
        eta6 = np.array([*self.eta[:3], 0.0, 0.0, self.eta[3]])
        return ControlOutput(commands, ControlStatus(mode="dp", eta_hat=eta6))
