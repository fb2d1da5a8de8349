"""AltDP: the control period, operator commands, modes and status.

One period:

1. operator commands (mode, setpoint, waypoints, thruster declared failed or repaired);
2. the navigation model is carried to now with last period's delivered force;
3. every message in arrival order: health bookkeeping (timeout, freeze), then fusion at its
   own measurement time (heading, DVL velocity, depth, gated HiPAP fix);
4. alarms and the mode;
5. guidance, the PID, the allocation; the delivered force is the model's input next period;
6. the failure detector books the period.

Modes: `idle` (until heading, depth and position are known, or on command), `manual` (no
joystick in the contract: zero thrust), `dp`, `path`, `dp_degraded` / `path_degraded` (the
HiPAP lost and the position dead reckoned, or a thruster failed), `heading_depth_hold`
(the position reference lost longer than the dead-reckoning limit of the velocity aiding
at hand: no horizontal thrust, heading and depth held).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hilbench.control.altref.alarms import AlarmBoard, alarm_names
from hilbench.control.altref.allocation import Allocator
from hilbench.control.altref.config import AltTuning, tuning_from
from hilbench.control.altref.controller import PidController, rot2
from hilbench.control.altref.detection import FailureDetector
from hilbench.control.altref.gate import FixGate
from hilbench.control.altref.guidance import DpReference, PathTracker
from hilbench.control.altref.heading import HeadingFilter
from hilbench.control.altref.monitor import SensorHealth, make_health
from hilbench.control.altref.mounting import Mount, dvl_bottom, dvl_water
from hilbench.control.altref.navigation import TranslationFilter, fix_gains
from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
    OperatorCommand,
    SensorMounting,
)
from hilbench.frames import Mat3, Rzyx, Vec3
from hilbench.sensors.messages import DepthReading, DvlReading, HipapFix, ImuReading

DOFS = [0, 1, 2, 5]  # surge, sway, heave, yaw of the 6-DOF model
AIDING = ("bottom", "water", "none")


class AltDP:
    """A second known-good DP system (hilbench.control.altref, docs/altref.md)."""

    def reset(self, config: ControlConfig) -> None:
        self.config = config
        self.tuning: AltTuning = tuning_from(config.parameters)
        k = self.tuning
        v = config.vessel
        M6 = np.diag(np.asarray(v.M_RB, dtype=float) + np.asarray(v.M_A, dtype=float))
        self.M = M6[DOFS]
        self.D_L = np.diag(np.asarray(v.D_L, dtype=float))[DOFS]
        self.D_NL = np.asarray(v.D_NL, dtype=float)[DOFS]
        self.net_down = float(v.W - v.B)  # N, net weight (positive: sinks)
        self.mounts = {kind: self._mount(kind) for kind in ("hipap", "pressure", "imu", "dvl")}
        self.hipap_name = self._name_of("hipap")
        self.imu_name = self._name_of("imu")
        a = k.alarms
        self.health: dict[str, SensorHealth] = {
            s.name: make_health(s, a.timeout_periods, a.timeout_min, a.freeze_repeats)
            for s in config.sensors
        }
        n = k.navigation
        self.heading = HeadingFilter(
            float(self.M[3]),
            float(self.D_L[3]),
            float(self.D_NL[3]),
            n.heading_time_constant,
            n.yaw_rate_filter,
        )
        self.nav = TranslationFilter(
            self.M[:3], self.D_L[:3], self.D_NL[:3], self.net_down / float(self.M[2])
        )
        self.gate = FixGate(k.gate)
        self.allocator = Allocator(
            config.thrusters, np.array(k.allocation.priority), k.allocation.regularisation
        )
        self.capacity = self.allocator.capacity()
        self.controller = PidController(
            k.controller, self.M, self.D_L, self.D_NL, self.capacity, -self.net_down
        )
        self.detector = FailureDetector(k.detection, self.allocator.T, self.M, self.D_L, self.D_NL)
        self.reference = DpReference(k.guidance)
        self.board = AlarmBoard(alarm_names(config.sensors, config.thrusters))
        self.mode = "idle"  # commanded
        self.active = "idle"  # in force last period
        self.setpoint: np.ndarray | None = None
        self.path: PathTracker | None = None
        self.t_last: float | None = None
        self.tau = np.zeros(4)  # delivered, BODY X Y Z N
        self.f = np.zeros(len(config.thrusters))
        self.last_accept = -math.inf
        self.t_fix: dict[str, float] = {}
        self.fix_period: dict[str, float] = {}
        self.wild_until = -math.inf
        self.t_bottom = -math.inf
        self.t_water = -math.inf
        self.nu_r: Vec3 | None = None
        self.reference_started = False
        self.failed_declared: dict[str, bool] = {th.id: False for th in config.thrusters}
        self.signals: dict[str, float] = {}
        self.unmet = np.zeros(4)
        self.e = np.zeros(4)

    # -- configuration helpers -------------------------------------------------------
    def _mounting(self, kind: str) -> SensorMounting | None:
        return next((s for s in self.config.sensors if s.kind == kind), None)

    def _mount(self, kind: str) -> Mount:
        return Mount(self._mounting(kind))

    def _name_of(self, kind: str) -> str | None:
        m = self._mounting(kind)
        return m.name if m is not None else None

    # -- one period ------------------------------------------------------------------
    def step(self, inp: ControlInput) -> ControlOutput:
        t = inp.t
        dt = self.config.control_period if self.t_last is None else max(t - self.t_last, 0.0)
        if self.t_last is None:
            for h in self.health.values():
                h.started = t
        self.t_last = t
        for cmd in inp.commands:
            self._command(cmd)
        R = self._R(t)
        if self.nav.horizontal_known or self.nav.depth_known:
            self.nav.predict(t, self.tau[:3], R)
        else:
            self.nav.t = t
        for m in inp.measurements:
            self._measurement(m, t)
        imu_ok = self._usable(self.imu_name, t)
        self.heading.predict(t, dt, float(self.tau[3]), imu_ok)
        aiding = self._aiding(t)
        self._alarms(t, aiding)
        commands = self._control(t, dt, aiding)
        return ControlOutput(commands, self._status(t, aiding))

    def _R(self, t: float) -> Mat3:
        psi = self.heading.heading_at(t) if self.heading.known else 0.0
        return Rzyx(self.heading.roll, self.heading.pitch, psi)

    def _usable(self, name: str | None, t: float) -> bool:
        if name is None:
            return False
        h = self.health[name]
        return not h.lost(t) and not h.frozen

    def _aiding(self, t: float) -> str:
        fresh = self.tuning.navigation.dvl_fresh
        if t - self.t_bottom <= fresh:
            return "bottom"
        if t - self.t_water <= fresh:
            return "water"
        return "none"

    # -- operator commands -----------------------------------------------------------
    def _command(self, cmd: OperatorCommand) -> None:
        p = cmd.payload
        if cmd.kind == "mode":
            mode = str(p.get("mode", "idle"))
            if mode != self.mode or mode != "dp":
                self.reference_started = False
                self.controller.reset_integral()
            if mode != "path":
                self.path = None
            self.mode = mode
        elif cmd.kind == "setpoint":
            base = self.setpoint if self.setpoint is not None else self._eta4()
            new = np.array(base, dtype=float)
            for i, key in enumerate(("north", "east", "depth", "heading")):
                if key in p and p[key] is not None:
                    new[i] = float(p[key])
            self.setpoint = new
            if self.mode == "path":
                self.mode, self.path = "dp", None
        elif cmd.kind == "waypoints":
            points = [list(pt) for pt in p.get("points", [])]
            self.path = PathTracker(self.tuning.guidance, points, float(p.get("speed", 0.3)))
            self.mode = "path"
        elif cmd.kind == "thruster_failed":
            tid = str(p.get("id"))
            if tid in self.failed_declared:
                failed = bool(p.get("failed", True))
                self._set_failed(tid, failed)

    def _set_failed(self, tid: str, failed: bool) -> None:
        i = self.allocator.ids.index(tid)
        self.allocator.healthy[i] = not failed
        self.failed_declared[tid] = failed
        self.controller.start_recovery()
        self.detector.restart(self.t_last or 0.0, self.tuning.detection.after_declaration)

    def _eta4(self) -> np.ndarray:
        psi = self.heading.heading_at(self.t_last or 0.0) if self.heading.known else 0.0
        return np.array([self.nav.p[0], self.nav.p[1], self.nav.p[2], psi], dtype=float)

    # -- sensors -----------------------------------------------------------------------
    def _measurement(self, m: Any, t: float) -> None:
        h = self.health.get(m.sensor)
        if h is None or not h.observe(m):
            return
        if isinstance(m, ImuReading):
            self.heading.update(m, self.mounts["imu"].R_bs)
        elif isinstance(m, DvlReading):
            self._dvl(m)
        elif isinstance(m, DepthReading):
            self._depth(m)
        elif isinstance(m, HipapFix):
            self._hipap(m)

    def _dvl(self, m: DvlReading) -> None:
        n = self.tuning.navigation
        mount = self.mounts["dvl"]
        omega = self.heading.omega
        R = self._R(m.t)
        bottom, water = dvl_bottom(m), dvl_water(m)
        nu_b = mount.body_velocity(bottom, omega) if bottom is not None else None
        nu_r = mount.body_velocity(water, omega) if water is not None else None
        if nu_r is not None:
            self.nu_r = np.array([nu_r[0], nu_r[1], omega[2], nu_r[2]])
            self.t_water = m.t_arrival
        if nu_b is not None:
            self.t_bottom = m.t_arrival
            v_meas = R @ nu_b
            self.nav.aid_velocity(v_meas, slice(0, 3), n.velocity_blend, n.force_bias_time_constant)
            if nu_r is not None:
                period = 1.0 / max(self._rate("dvl"), 0.1)
                self.nav.learn_current(R @ (nu_b - nu_r), period / n.current_time_constant)
        elif nu_r is not None:
            v_meas = R @ nu_r + self.nav.v_c
            self.nav.aid_velocity(v_meas, slice(0, 3), n.velocity_blend, n.force_bias_time_constant)

    def _rate(self, kind: str) -> float:
        s = self._mounting(kind)
        return s.rate if s is not None and s.rate > 0 else 1.0

    def _period_of(self, name: str, t_m: float, nominal: float) -> float:
        last = self.t_fix.get(name)
        self.t_fix[name] = t_m
        if last is None:
            return nominal
        return min(max(t_m - last, 0.05), 5.0)

    def _depth(self, m: DepthReading) -> None:
        R = self._R(m.t)
        z = m.depth - float((R @ self.mounts["pressure"].r)[2])
        T_fix = self._period_of(m.sensor, m.t, 1.0 / self._rate("pressure"))
        if not self.nav.depth_known:
            self.nav.initialise([2], np.array([z]))
            return
        p_at, _ = self.nav.at(m.t)
        e = z - p_at[2]
        n = self.tuning.navigation
        vertical = "none" if self._aiding(m.t_arrival) == "none" else "bottom"
        L = fix_gains(vertical, n.depth_time_constant, n.unaided_bandwidth[1], T_fix)
        zero = np.zeros(1)
        self.nav.correct(
            m.t, [2], np.array([L[0] * e]), np.array([L[1] * e]), np.array([L[2] * e]), zero
        )

    def _hipap(self, m: HipapFix) -> None:
        if not self.heading.known:
            return
        R = self._R(m.t)
        p = self.mounts["hipap"].origin_position(np.array([m.north, m.east, m.depth]), R)
        z = p[:2]
        T_fix = self._period_of(m.sensor, m.t, 1.0 / self._rate("hipap"))
        if not self.nav.horizontal_known:
            self.nav.initialise([0, 1], z)
            self.last_accept = m.t_arrival
            return
        p_at, _ = self.nav.at(m.t)
        e = z - p_at[:2]
        aiding = self._aiding(m.t_arrival)
        rate = self.tuning.gate.dead_reckoning_drift[AIDING.index(aiding)]
        age = max(m.t_arrival - self.last_accept, 0.0)
        verdict = self.gate.judge(
            e, m.expected_accuracy, rate, age, T_fix, level_test=aiding == "bottom"
        )
        self.signals.update(
            {
                "innovation.hipap.north": float(e[0]),
                "innovation.hipap.east": float(e[1]),
                "innovation.hipap.level": verdict.level,
            }
        )
        if verdict.wild:
            self.wild_until = m.t_arrival + self.tuning.alarms.wild_point_hold
        if not verdict.accept:
            return
        self.last_accept = m.t_arrival
        n = self.tuning.navigation
        T_p = n.water_time_constant if aiding == "water" else n.position_time_constant
        L = fix_gains(aiding, T_p, n.unaided_bandwidth[0], T_fix)
        self.nav.correct(m.t, [0, 1], L[0] * e, L[1] * e, L[2] * e, L[3] * e)

    # -- alarms and mode ---------------------------------------------------------------
    def _alarms(self, t: float, aiding: str) -> None:
        b = self.board
        for name, h in self.health.items():
            b.set(f"sensor_lost_{name}", h.lost(t))
            b.set(f"sensor_frozen_{name}", h.frozen and not h.lost(t))
        if self.hipap_name is not None:
            timeout = self.health[self.hipap_name].timeout
            lost = t - self.last_accept > timeout or not self._usable(self.hipap_name, t)
        else:
            lost = True
        self.hipap_lost = (lost and self.nav.horizontal_known) or (
            self.hipap_name is not None and self.health[self.hipap_name].lost(t)
        )
        b.set("hipap_lost", self.hipap_lost)
        b.set("position_reference_lost", self.hipap_lost)
        b.set("hipap_wild_point", t < self.wild_until)
        b.set("hipap_drift", self.gate.drifting)
        for tid, failed in self.failed_declared.items():
            b.set(f"thruster_failure_{tid}", failed)
        on = self.active not in ("idle", "manual")
        a = self.tuning.alarms
        b.set("position_error", on and float(np.hypot(*self.e[:2])) > a.position_error)
        b.set("heading_error", on and abs(self.e[3]) > math.radians(a.heading_error))

    def _active_mode(self, t: float, aiding: str) -> str:
        ready = self.nav.horizontal_known and self.nav.depth_known and self.heading.known
        if not ready or self.mode in ("idle", "manual"):
            return self.mode if ready else "idle"
        limit = self.tuning.alarms.dead_reckoning_limit[AIDING.index(aiding)]
        if self.hipap_lost and t - self.last_accept > limit:
            return "heading_depth_hold"
        degraded = self.hipap_lost or any(self.failed_declared.values())
        base = "path" if self.mode == "path" and self.path is not None else "dp"
        return f"{base}_degraded" if degraded else base

    # -- guidance, control, allocation ---------------------------------------------------
    def _control(self, t: float, dt: float, aiding: str) -> dict[str, float]:
        active = self._active_mode(t, aiding)
        if active != self.active and active == "idle":
            self.controller.reset_integral()
        self.active = active
        if active in ("idle", "manual"):
            self.reference_started = False
            self.tau = np.zeros(4)
            self.f = np.zeros(len(self.allocator.ids))
            self.detector.restart(t)
            return {tid: 0.0 for tid in self.allocator.ids}
        eta = self._eta4()
        if self.setpoint is None:
            self.setpoint = eta.copy()
        if not self.reference_started:
            self.reference.start(eta)
            self.reference_started = True
        on_path = self.path is not None and self.mode == "path"
        if on_path:
            assert self.path is not None
            self.path.step(eta[:3], dt)
            p_d, v_d, a_d, _ = self.path.desired()
            self.reference.ne.start(p_d[:2])
            self.reference.ne.v, self.reference.ne.a = v_d[:2].copy(), a_d[:2].copy()
            target = np.array([p_d[0], p_d[1], p_d[2], self.path.heading()])
            self.reference.d.step(target[2:3], dt)
            self.reference.psi.step(target[3:4], dt)
            if self.path.done:
                self.setpoint = np.array([p_d[0], p_d[1], p_d[2], self.reference.psi.x[0]])
                self.mode, self.path = "dp", None
        else:
            self.reference.step(self.setpoint, dt)
        x_d, v_d4, a_d4 = self.reference.desired()
        psi = float(eta[3])
        v_level = rot2(psi).T @ self.nav.v[:2]
        nu_hat = np.array([v_level[0], v_level[1], self.nav.v[2], self.heading.yaw_rate])
        tau_level, e = self.controller.law(eta, nu_hat, x_d, v_d4, a_d4)
        self.e = e
        moving = on_path or self.reference.moving
        hold_h = active == "heading_depth_hold"
        ne_moving = on_path or self.reference.ne.moving
        hold = np.array(
            [
                ne_moving or hold_h,
                ne_moving or hold_h,
                self.reference.d.moving,
                self.reference.psi.moving,
            ]
        )
        speed = float(np.hypot(*v_d4[:2]))
        along = v_d4[:2] / speed if ne_moving and speed > 1e-3 and not hold_h else None
        self.controller.integrate(e, psi, dt, hold, along)
        if hold_h:
            tau_level[:2] = 0.0
        R_tilt = Rzyx(self.heading.roll, self.heading.pitch, 0.0)
        tau_body = np.concatenate([R_tilt.T @ tau_level[:3], tau_level[3:]])
        f, delivered = self.allocator.allocate(tau_body)
        unmet = tau_body - delivered
        significant = np.abs(unmet) > 0.02 * np.maximum(self.capacity, 1e-9)
        self.unmet = np.where(significant, unmet, 0.0)
        self.controller.unmet = self.unmet
        self.tau, self.f = delivered, f
        self._detect(t, dt, moving or hold_h)
        self.signals.update(
            {
                **{
                    f"tau_cmd.{k}": float(x)
                    for k, x in zip(("surge", "sway", "heave", "yaw"), tau_body, strict=True)
                },
                **{
                    f"desired.{k}": float(x)
                    for k, x in zip(("north", "east", "down", "yaw"), x_d, strict=True)
                },
                **{
                    f"error.{k}": float(x)
                    for k, x in zip(("surge", "sway", "heave", "yaw"), e, strict=True)
                },
                **{
                    f"integral.{k}": float(x)
                    for k, x in zip(
                        ("surge", "sway", "heave", "yaw"),
                        self.controller.integral_force(psi),
                        strict=True,
                    )
                },
            }
        )
        return self.allocator.commands(f)

    def _detect(self, t: float, dt: float, manoeuvring: bool) -> None:
        k = self.tuning.detection
        fresh = t - self.t_water <= self.tuning.navigation.dvl_fresh
        saturated = bool(np.any(self.unmet[[0, 1, 3]] != 0))
        limit = np.where(self.f >= 0, self.allocator.f_max, -self.allocator.f_min)
        loaded = bool(np.any(np.abs(self.f) > k.load_max * limit))
        strained = saturated or loaded
        quiet = k.enabled and not manoeuvring
        nu_r = self.nu_r if fresh else None
        idx = self.detector.step(
            t, dt, nu_r, self.f, self.allocator.healthy.copy(), quiet, strained
        )
        for i, tid in enumerate(self.allocator.ids):
            self.signals[f"thrust_missing.{tid}"] = float(self.detector.last["alpha"][i])
        if idx is not None:
            self._set_failed(self.allocator.ids[idx], True)

    # -- status ------------------------------------------------------------------------
    def _status(self, t: float, aiding: str) -> ControlStatus:
        eta4 = self._eta4()
        R = self._R(t)
        nu = R.T @ self.nav.v
        eta6 = np.array([eta4[0], eta4[1], eta4[2], self.heading.roll, self.heading.pitch, eta4[3]])
        nu6 = np.array([nu[0], nu[1], nu[2], *self.heading.omega[:2], self.heading.yaw_rate])
        signals = dict(self.signals)
        signals["aiding"] = float(AIDING.index(aiding))
        signals["current.north"] = float(self.nav.v_c[0])
        signals["current.east"] = float(self.nav.v_c[1])
        signals["position_reference_age"] = float(t - self.last_accept)
        return ControlStatus(
            mode=self.active,
            eta_hat=np.nan_to_num(eta6),
            nu_hat=np.nan_to_num(nu6),
            alarms=self.board.snapshot(),
            signals={k: v for k, v in signals.items() if math.isfinite(v)},
        )
