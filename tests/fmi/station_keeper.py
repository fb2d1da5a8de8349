"""A small DP station keeper as a pythonfmu co-simulation slave: the controller FMU of the
FMI tests (built once a session by tests/fmi/conftest.py), named by hilbench's convention
(hilbench.fmi.variables) so that it needs no `variables:` mapping.

Observer: a complementary filter, dead reckoning on the DVL's bottom velocity (rotated by
its mounting and the IMU heading, lever arm r x r_dvl removed) and corrected by HiPAP fixes
at their measurement time (latency from sensor.hipap.age), wild points gated. Guidance: a
reference that moves toward the setpoint at `speed`. Control: PID per axis in BODY
(Fossen 2011 eq. 12.153, without feedforward), allocation by the pseudo-inverse of the
thruster configuration and thrust f = c |c| T_max inverted to c (docs/control.md).

Installation data (thruster configuration, sensor lever arms) is in station_keeper.json,
a resource of the FMU written by the test from the vessel fixture.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

CONFIG = "station_keeper.json"
SENSORS = {
    "hipap": ("north", "east", "valid", "new", "age"),
    "pressure": ("depth", "valid", "new"),
    "imu": ("heading", "r", "valid", "new"),
    "dvl": ("u", "v", "w", "bottom_lock", "valid", "new"),
}
FLAGS = {"valid", "new", "bottom_lock"}
GAINS = {  # start values; the test case may set them (control.parameters)
    "kp_xy": 60.0, "kd_xy": 420.0, "ki_xy": 1.5,
    "kp_z": 120.0, "kd_z": 600.0, "ki_z": 6.0,
    "kp_psi": 20.0, "kd_psi": 60.0, "ki_psi": 0.5,
    "speed": 0.35, "observer_gain": 0.25, "gate": 2.5, "fix_timeout": 3.0,
}  # fmt: skip


def wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class StationKeeper(Fmi2Slave):
    author = "hilbench tests"
    description = "PID station keeper with a DVL/HiPAP complementary filter"

    def __init__(self, **kwargs: object) -> None:
        super().__init__(**kwargs)
        cfg = json.loads((Path(str(self.resources)) / CONFIG).read_text())
        self.ids: list[str] = cfg["thrusters"]
        self.B_pinv = np.linalg.pinv(np.array(cfg["B"]))  # [X, Y, Z, N] per N of thrust
        self.f_fwd = np.array(cfg["max_forward"])
        self.f_rev = np.array(cfg["max_reverse"])
        self.arm_hipap = cfg["hipap_position"]
        self.arm_pressure_z = cfg["pressure_position"][2]
        self.arm_dvl = cfg["dvl_position"]
        self.dvl_yaw = cfg["dvl_yaw"]
        self.v: dict[str, float | int | bool] = {}
        for sensor, fields in SENSORS.items():
            for f in fields:
                kind = Boolean if f in FLAGS else Real
                self._var(
                    kind, f"sensor.{sensor}.{f}", Fmi2Causality.input, False if f in FLAGS else 0.0
                )
        self._var(Integer, "cmd.mode", Fmi2Causality.input, 0)
        for key in ("north", "east", "depth", "heading"):
            self._var(Real, f"cmd.setpoint.{key}", Fmi2Causality.input, 0.0)
        for name, value in GAINS.items():
            self._var(Real, name, Fmi2Causality.parameter, value, Fmi2Variability.tunable)
        for tid in self.ids:
            self._var(Real, f"cmd.thruster.{tid}", Fmi2Causality.output, 0.0)
        for x in ("north", "east", "down", "yaw", "u", "v", "w", "r"):
            self._var(Real, f"cs.estimate.{x}", Fmi2Causality.output, 0.0)
        self._var(Boolean, "cs.alarm.position_lost", Fmi2Causality.output, False)
        self._var(Real, "innovation", Fmi2Causality.output, 0.0)  # logged as cs.signal.innovation
        self.x = np.zeros(3)  # north, east, down of the body origin
        self.nu = np.zeros(4)  # u, v, w, r
        self.psi = 0.0
        self.ref = np.full(4, math.nan)  # north, east, depth, heading the PID tracks
        self.integral = np.zeros(4)
        self.history: list[tuple[float, float, float]] = []  # (t, north, east)
        self.have_fix = self.have_depth = False
        self.rejected = 0
        self.last_fix = -math.inf

    def _var(self, kind: type, name: str, causality: Fmi2Causality, start: object,
             variability: Fmi2Variability | None = None) -> None:  # fmt: skip
        self.v[name] = start  # type: ignore[assignment]
        kwargs = {"causality": causality}
        if variability is not None:
            kwargs["variability"] = variability
        elif kind is not Real:  # FMI 2.0: only a Real may be continuous
            kwargs["variability"] = Fmi2Variability.discrete
        self.register_variable(
            kind(
                name,
                **kwargs,
                getter=lambda: self.v[name],
                setter=lambda value: self.v.__setitem__(name, value),
            ),
            nested=False,
        )

    def do_step(self, current_time: float, step_size: float) -> bool:
        v, t, h = self.v, current_time, step_size
        self._observe(t, h)
        dp = v["cmd.mode"] == 1 and self.have_fix and self.have_depth
        if not dp:
            self.ref[:] = math.nan
            self.integral[:] = 0.0
            tau = np.zeros(4)
        else:
            tau = self._control(h)
        f = self.B_pinv @ tau
        c = np.where(f >= 0, np.sqrt(np.abs(f) / self.f_fwd), -np.sqrt(np.abs(f) / self.f_rev))
        for tid, value in zip(self.ids, np.clip(c, -1.0, 1.0), strict=True):
            v[f"cmd.thruster.{tid}"] = float(value)
        for name, value in zip(("north", "east", "down"), self.x, strict=True):
            v[f"cs.estimate.{name}"] = float(value)
        v["cs.estimate.yaw"] = self.psi
        for name, value in zip(("u", "v", "w", "r"), self.nu, strict=True):
            v[f"cs.estimate.{name}"] = float(value)
        # lost: no accepted fix for fix_timeout s since the first one
        v["cs.alarm.position_lost"] = self.have_fix and t - self.last_fix > float(v["fix_timeout"])
        return True

    def _observe(self, t: float, h: float) -> None:
        v = self.v
        if v["sensor.imu.valid"]:
            self.psi, self.nu[3] = float(v["sensor.imu.heading"]), float(v["sensor.imu.r"])
        if v["sensor.dvl.valid"] and v["sensor.dvl.bottom_lock"]:
            c, s = math.cos(self.dvl_yaw), math.sin(self.dvl_yaw)
            ud, vd = float(v["sensor.dvl.u"]), float(v["sensor.dvl.v"])
            r = self.nu[3]
            # v_b = R_bs v_dvl - omega x r_dvl, omega = (0, 0, r)
            self.nu[0] = c * ud - s * vd + r * self.arm_dvl[1]
            self.nu[1] = s * ud + c * vd - r * self.arm_dvl[0]
            self.nu[2] = float(v["sensor.dvl.w"])
        cp, sp = math.cos(self.psi), math.sin(self.psi)
        self.x[0] += h * (cp * self.nu[0] - sp * self.nu[1])
        self.x[1] += h * (sp * self.nu[0] + cp * self.nu[1])
        self.x[2] += h * self.nu[2]
        self.history = [e for e in self.history if e[0] > t - 5.0]
        self.history.append((t, self.x[0], self.x[1]))
        if v["sensor.hipap.new"] and v["sensor.hipap.valid"]:
            t_m = t - float(v["sensor.hipap.age"])
            _, n_m, e_m = min(self.history, key=lambda e: abs(e[0] - t_m))
            ax, ay = self.arm_hipap[0], self.arm_hipap[1]
            zn = float(v["sensor.hipap.north"]) - (cp * ax - sp * ay)
            ze = float(v["sensor.hipap.east"]) - (sp * ax + cp * ay)
            dn, de = zn - n_m, ze - e_m
            v["innovation"] = math.hypot(dn, de)
            if not self.have_fix or self.rejected >= 5:
                self.x[0] += dn
                self.x[1] += de
                self.have_fix, self.rejected = True, 0
                self.last_fix = t
            elif math.hypot(dn, de) < v["gate"]:
                k = float(v["observer_gain"])
                self.x[0] += k * dn
                self.x[1] += k * de
                self.rejected = 0
                self.last_fix = t
            else:
                self.rejected += 1  # a wild point (thesis 5.4)
        if v["sensor.pressure.new"] and v["sensor.pressure.valid"]:
            z = float(v["sensor.pressure.depth"]) - self.arm_pressure_z
            self.x[2] = z if not self.have_depth else self.x[2] + 0.3 * (z - self.x[2])
            self.have_depth = True

    def _control(self, h: float) -> np.ndarray:
        v = self.v
        setpoint = [float(v[f"cmd.setpoint.{k}"]) for k in ("north", "east", "depth", "heading")]
        here = [self.x[0], self.x[1], self.x[2], self.psi]
        setpoint = [here[i] if math.isnan(s) else s for i, s in enumerate(setpoint)]
        if math.isnan(self.ref[0]):
            self.ref[:] = here
        # the reference moves toward the setpoint at `speed` (horizontal), 0.2 m/s in depth
        step = np.array(setpoint[:2]) - self.ref[:2]
        dist = float(np.hypot(*step))
        move = min(dist, float(v["speed"]) * h)
        if dist > 0:
            self.ref[:2] += step * move / dist
        self.ref[2] += float(np.clip(setpoint[2] - self.ref[2], -0.2 * h, 0.2 * h))
        self.ref[3] = setpoint[3]
        cp, sp = math.cos(self.psi), math.sin(self.psi)
        en, ee = self.x[0] - self.ref[0], self.x[1] - self.ref[1]
        e = np.array([cp * en + sp * ee, -sp * en + cp * ee, self.x[2] - self.ref[2],
                      wrap(self.psi - self.ref[3])])  # fmt: skip
        kp = np.array([v["kp_xy"], v["kp_xy"], v["kp_z"], v["kp_psi"]], dtype=float)
        kd = np.array([v["kd_xy"], v["kd_xy"], v["kd_z"], v["kd_psi"]], dtype=float)
        ki = np.array([v["ki_xy"], v["ki_xy"], v["ki_z"], v["ki_psi"]], dtype=float)
        near = np.abs(e) < np.array([1.0, 1.0, 1.0, 0.2])  # integrate near the reference only
        self.integral += np.where(near, e * h, 0.0)
        self.integral = np.clip(
            self.integral, -200.0 / np.maximum(ki, 1e-9), 200.0 / np.maximum(ki, 1e-9)
        )
        return -(kp * e + kd * self.nu + ki * self.integral)  # type: ignore[no-any-return]
