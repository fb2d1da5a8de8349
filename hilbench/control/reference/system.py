"""ReferenceDP: the bundled reference DP control system (the thesis's Njord, 4.6 and 5.2.1).

One control period (`step`):
  1. operator commands (mode, setpoint, waypoints/path, thruster failed, parameter);
  2. every message: health (timeout, freeze), signal processing, observer at its time t;
  3. the observer predicted to now; alarms and the degraded mode;
  4. guidance -> desired trajectory; PID -> tau; allocation -> thruster commands;
  5. the allocated tau goes back to the observer as its known input.

It sees only `ControlConfig` and `ControlInput`: never the simulator's truth.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
    OperatorCommand,
    SensorMounting,
)
from hilbench.control.reference.alarms import AlarmBoard
from hilbench.control.reference.allocation import ThrustAllocator
from hilbench.control.reference.config import (
    ReferenceDPConfig,
    config_from_parameters,
    with_parameter,
)
from hilbench.control.reference.controller import PidController, pole_placement_gains
from hilbench.control.reference.detection import ThrusterMonitor
from hilbench.control.reference.guidance import Desired, PathFollower, ReferenceModel3, lawnmower
from hilbench.control.reference.model import control_plant
from hilbench.control.reference.observer import (
    HEADING_AND_RATE,
    LINEAR_VELOCITY,
    POSITION,
    KalmanObserver,
    Observation,
)
from hilbench.control.reference.observer import D as D_ROW
from hilbench.control.reference.signal_processing import (
    SensorHealth,
    continuous_heading,
    dvl_body_velocity,
    hipap_origin_north_east,
    pressure_origin_depth,
    sensor_value,
)
from hilbench.sensors.messages import (
    AnyMeasurement,
    DepthReading,
    DvlReading,
    HipapFix,
    ImuReading,
)

DOF_NED = ("north", "east", "depth", "heading")
DOF_BODY = ("surge", "sway", "heave", "yaw")
ZERO3 = np.zeros(3)
# status signal names per DOF, built once: desired, desired_rate, error, tau_cmd, bias, integral
_SIGNAL_NAMES = tuple(
    (
        f"desired.{n}",
        f"desired_rate.{n}",
        f"error.{n}",
        f"tau_cmd.{b}",
        f"bias.{n}",
        f"integral.{n}",
    )
    for n, b in zip(DOF_NED, DOF_BODY, strict=True)
)


def _four(a: np.ndarray) -> list[float]:
    """The first four components (surge/north ... yaw/heading) as floats."""
    return np.asarray(a, dtype=float)[:4].tolist()  # type: ignore[no-any-return]


class ReferenceDP:
    """Kalman-filter observer + nonlinear PID + thrust allocation, with alarms."""

    _names_cache: tuple[object, tuple[tuple[str, ...], tuple[tuple[str, str, str], ...]]] | None
    _names_cache = None  # see _sensor_names

    def reset(self, config: ControlConfig) -> None:
        self.config = config
        self.cfg: ReferenceDPConfig = config_from_parameters(config.parameters, config.vessel.name)
        self.plant = control_plant(config.vessel)
        self.mountings: dict[str, SensorMounting] = {s.name: s for s in config.sensors}
        self.alarms = AlarmBoard()
        self.t_prev: float | None = None
        self.requested_mode: str = self.cfg.initial_mode
        self.mode = "idle"
        self.setpoint: dict[str, float] = {}
        self.path: PathFollower | None = None
        self.known: set[str] = set()  # observer components initialised: position/depth/heading
        self.attitude = (0.0, 0.0)  # roll, pitch from the IMU
        self.omega = ZERO3.copy()  # p, q, r from the IMU
        self.rejections_in_row = 0
        self.last_fix_accepted: float | None = None
        self.wild_point_event = False
        self.tau_cmd = np.zeros(4)
        self.water_velocity: np.ndarray | None = None  # nu_r, BODY, without bottom lock
        # arrival of the last DVL message fused (bottom or water track), and its timeout
        self.last_velocity_fix: tuple[float, float] | None = None
        self.desired = Desired(np.zeros(4), np.zeros(4), np.zeros(4))
        self.observer = KalmanObserver(self.plant, self.cfg.observer)
        self._unfinished: tuple[float, float, dict[str, float]] | None = None  # (t, dt, commands)
        self._last_status = ControlStatus()
        self.build_blocks()
        for name in self.alarm_names():
            self.alarms.declare(name)

    # --- construction ----------------------------------------------------------------------

    def build_blocks(self) -> None:
        """(Re)build every configuration-dependent block, keeping the observer's state."""
        cfg = self.cfg
        self.observer.cfg = cfg.observer
        self.health = getattr(self, "health", None) or SensorHealth(
            self.config.sensors,
            cfg.signal.timeout_periods,
            cfg.signal.timeout_min,
            cfg.signal.freeze_samples,
        )
        self.health.detect_timeout = cfg.signal.timeout_detection
        self.health.detect_freeze = cfg.signal.freeze_detection
        g = cfg.guidance
        old_ref = getattr(self, "reference", None)
        self.reference = ReferenceModel3(
            np.asarray(g.omega),
            np.asarray(g.zeta),
            np.asarray(g.max_speed),
            np.asarray(g.max_acceleration),
            wrap_heading=cfg.controller.wrap_heading_error,
        )
        if old_ref is not None:
            self.reference.x, self.reference.v, self.reference.a = old_ref.x, old_ref.v, old_ref.a
        old_pid = getattr(self, "controller", None)
        self.controller = self.make_controller()
        if old_pid is not None:
            self.controller.z = old_pid.z
        failed = getattr(self, "allocator", None)
        weights = np.array([cfg.allocation.weights.get(th.id, 1.0) for th in self.config.thrusters])
        self.allocator = ThrustAllocator(
            self.config.thrusters,
            weights,
            np.asarray(cfg.allocation.dof_priority),
            cfg.allocation.command_law,
            cfg.allocation.reallocate_on_failure,
            set(failed.failed) if failed is not None else set(),
        )
        self.monitor = getattr(self, "monitor", None) or ThrusterMonitor(
            self.allocator, self.plant, cfg.alarms
        )
        self.monitor.allocator, self.monitor.cfg = self.allocator, cfg.alarms

    def make_controller(self) -> PidController:
        """The PID with its gains (a subclass may return a mutated one)."""
        c = self.cfg.controller
        return PidController(self.plant, c, pole_placement_gains(self.plant, c))

    def alarm_names(self) -> list[str]:
        names = [
            "hipap_lost",
            "hipap_wild_point",
            "position_reference_lost",
            "position_error",
            "heading_error",
            "power_limit",
        ]
        for s in self.config.sensors:
            names += [f"sensor_lost_{s.name}", f"sensor_frozen_{s.name}"]
        names += [f"thruster_failure_{th.id}" for th in self.config.thrusters]
        return names

    # --- the control period ----------------------------------------------------------------

    def step(self, inp: ControlInput) -> ControlOutput:
        return ControlOutput(self.step_commands(inp), self.step_status())

    def step_commands(self, inp: ControlInput) -> dict[str, float]:
        """The period's first phase (TwoPhaseStep): commands, fusion, guidance, control and
        allocation, up to the thruster commands."""
        self.step_status()  # a first phase not followed by its second: finish it now
        dt = self.period(inp.t)
        for cmd in inp.commands:
            self.handle_command(cmd, inp.t)
        if self.t_prev is None:
            t0 = min([inp.t, *(m.t for m in inp.measurements)])
            self.observer.start(t0, np.zeros(12), self.initial_variance())
            self.health.start(inp.t)
        self.wild_point_event = False
        self.observer.velocity_aided = self.velocity_aided(inp.t)
        for m in inp.measurements:
            self.process(m)
        self.observer.predict_to(inp.t)
        self.t_prev = inp.t
        self.update_mode(inp.t)
        thrust_cmd = self.control(dt)
        commands = self.allocator.command(thrust_cmd)
        self._unfinished = (inp.t, dt, commands)
        return commands

    def step_status(self) -> ControlStatus:
        """The period's second phase: thruster-failure monitoring and alarms on what the first
        commanded, then the status. Without a first phase pending, the last status again."""
        if self._unfinished is None:
            return self._last_status
        t, dt, commands = self._unfinished
        self._unfinished = None
        known_failures = len(self.monitor.detected)
        aided = self.velocity_aided(t)
        self.monitor.update(
            t,
            dt,
            commands,
            self.observer,
            self.manoeuvring() or self.beyond_capability(),
            self.relative_velocity() if aided else None,
            velocity_aided=aided,
            engaged=self.mode not in ("idle", "manual"),
        )
        newly_failed = len(self.monitor.detected) > known_failures
        if newly_failed and self.cfg.allocation.reallocate_on_failure:
            self.controller.rewind_integral()  # to before the loss: the window of evidence
        self.controller.remember(t, self.cfg.alarms.failure_window)
        self.update_alarms(t, commands)
        self._last_status = self.status()
        return self._last_status

    def relative_velocity(self) -> np.ndarray | None:
        """nu_r (surge, sway, heave, yaw) from the DVL's water track when it has no bottom
        lock, else None: the observer's velocity is then only the model's (no velocity
        aiding), and it follows the commanded, not the delivered, thrust."""
        if self.water_velocity is None:
            return None
        return np.array([*self.water_velocity, float(self.observer.nu4[3])])

    def velocity_aided(self, t: float) -> bool:
        """A DVL message (bottom or water track) was fused within the DVL's timeout: else the
        observer's velocity is only its model's, and a last water track is stale. Kept apart
        from the sensor_lost alarm, which `signal.timeout_detection` may switch off."""
        if self.last_velocity_fix is None:
            return False
        arrival, timeout = self.last_velocity_fix
        return t - arrival <= timeout

    def beyond_capability(self) -> bool:
        """The allocation could not meet the horizontal demand last period: the vehicle is
        pushed off (a current beyond its thrust) and moves through the water fast, where
        the thrust the allocation assumes (bollard, no inflow loss) is most wrong. That
        shortfall is no thruster loss, so the monitor takes no evidence meanwhile."""
        return bool(np.any(self.controller.saturated[:2]))

    def manoeuvring(self) -> bool:
        """On a path, or the reference model still moving the setpoint."""
        speed = float(np.linalg.norm(self.desired.eta_dot[:3]))
        return self.mode.startswith("path") or speed > 0.05 or abs(self.desired.eta_dot[3]) > 0.02

    def period(self, t: float) -> float:
        """The control period: measured from the step times unless told to assume it."""
        if self.t_prev is None or not self.cfg.controller.use_measured_period:
            return self.config.control_period
        return max(t - self.t_prev, 0.0)

    def initial_variance(self) -> np.ndarray:
        """P0: position and heading unknown until their first fix, biases (50 N)^2."""
        return np.array(
            [1e4, 1e4, 1e4, 10.0, 0.25, 0.25, 0.25, 0.05, 2500.0, 2500.0, 2500.0, 100.0]
        )

    # --- operator commands -----------------------------------------------------------------

    def handle_command(self, cmd: OperatorCommand, t: float) -> None:
        p = cmd.payload
        if cmd.kind == "mode":
            self.set_mode(str(p["mode"]))
        elif cmd.kind == "setpoint":
            for key in DOF_NED:
                if key in p:
                    self.setpoint[key] = float(p[key])
            if self.requested_mode == "path":
                self.set_mode("dp")
        elif cmd.kind == "waypoints":
            self.start_path([tuple(map(float, q)) for q in p["points"]], p.get("speed"))
        elif cmd.kind == "path":
            self.start_path(self.expand_pattern(p), p.get("speed"))
        elif cmd.kind == "thruster_failed":
            failed = bool(p.get("failed", True))
            self.allocator.set_failed(str(p["id"]), failed)
            if not failed:
                self.monitor.clear(str(p["id"]))
        elif cmd.kind == "parameter":
            self.cfg = with_parameter(self.cfg, str(p["name"]), p["value"])
            self.build_blocks()
        else:
            raise ValueError(f"unknown operator command {cmd.kind!r}")

    def set_mode(self, mode: str) -> None:
        if mode not in ("dp", "idle", "path", "manual"):
            raise ValueError(f"unknown mode {mode!r}; known: dp, idle, path, manual")
        if mode != self.requested_mode and self.cfg.controller.reset_integrator_on_mode_change:
            self.controller.reset_integrator()
        if mode == "dp" and self.requested_mode in ("idle", "manual"):
            self.hold_here()
        self.requested_mode = mode

    def hold_here(self) -> None:
        """Setpoint at the current estimate; the reference model starts there."""
        eta = self.observer.eta4
        self.setpoint = dict(zip(DOF_NED, map(float, eta), strict=True))
        self.reference.reset(eta)

    def expand_pattern(self, p: dict[str, Any]) -> list[tuple[float, float, float]]:
        """A `path` command's pattern as waypoints (the bench usually sends them expanded)."""
        if "points" in p:
            return [(float(q[0]), float(q[1]), float(q[2])) for q in p["points"]]
        if p.get("pattern") != "lawnmower":
            raise ValueError(f"unknown path pattern {p.get('pattern')!r}; known: lawnmower")
        start = p.get("start", self.desired.eta[:3].tolist())
        if p.get("depth") is not None:
            start = [start[0], start[1], p["depth"]]
        turn = {"right": "starboard", "left": "port"}.get(str(p.get("turn")), p.get("turn"))
        return lawnmower(
            (float(start[0]), float(start[1]), float(start[2])),
            float(p.get("heading", 0.0)),
            float(p.get("leg_length", p.get("length", 0.0))),
            float(p["spacing"]),
            int(p["legs"]),
            str(turn or "starboard"),
        )

    def start_path(self, points: Sequence[Sequence[float]], speed: Any) -> None:
        here = self.desired.eta[:3].copy()
        waypoints = [here] + [np.array(q[:3], dtype=float) for q in points]
        g = self.cfg.guidance
        self.path = PathFollower(
            waypoints,
            float(speed) if speed is not None else g.default_speed,
            g.lookahead,
            g.acceptance_radius,
        )
        self.requested_mode = "path"

    # --- measurements ----------------------------------------------------------------------

    def process(self, m: AnyMeasurement) -> None:
        if not all(math.isfinite(v) for v in (m.t, *sensor_value(m))):
            return  # untrusted input: a non-finite reading is no reading
        self.health.observe(m)
        if not m.valid:
            return
        if self.health.is_frozen(m.sensor) and self.cfg.observer.reject_frozen:
            return
        mount = self.mountings.get(m.sensor)
        if isinstance(m, ImuReading):
            self.fuse_imu(m, mount)
        elif isinstance(m, HipapFix):
            self.fuse_hipap(m, mount)
        elif isinstance(m, DepthReading):
            self.fuse_depth(m, mount)
        elif isinstance(m, DvlReading):
            self.fuse_dvl(m, mount)

    def r_of(self, mount: SensorMounting | None) -> np.ndarray:
        return np.asarray(mount.position, dtype=float) if mount is not None else ZERO3

    def imu_heading(self, m: ImuReading, mount: SensorMounting | None) -> float:
        psi = (
            continuous_heading(m.n_turns, m.phi_c) if self.cfg.signal.unwrap_heading else m.heading
        )
        return psi - (float(mount.orientation[2]) if mount is not None else 0.0)

    def fuse_imu(self, m: ImuReading, mount: SensorMounting | None) -> None:
        self.attitude = (m.roll, m.pitch)
        self.observer.attitude = self.attitude
        self.omega = np.array([m.p, m.q, m.r])
        o = self.cfg.observer
        psi = self.imu_heading(m, mount)
        if "heading" not in self.known:
            self.initialise(
                HEADING_AND_RATE,
                np.array([psi, m.r]),
                m.t,
                "heading",
                np.array([o.sigma_heading, o.sigma_yaw_rate]) ** 2,
            )
            return
        R_z = np.diag([o.sigma_heading**2, o.sigma_yaw_rate**2])
        self.observer.fuse(Observation("heading", m.t, HEADING_AND_RATE, np.array([psi, m.r]), R_z))

    def hipap_north_east(self, m: HipapFix, mount: SensorMounting | None) -> np.ndarray:
        if not self.cfg.signal.hipap_lever_arm_correction:
            return np.array([m.north, m.east])
        n, e = hipap_origin_north_east(
            np.array([m.north, m.east, m.depth]),
            self.r_of(mount),
            *self.attitude,
            float(self.observer.x[3]),
        )
        return np.array([n, e])

    def fuse_hipap(self, m: HipapFix, mount: SensorMounting | None) -> None:
        if "heading" not in self.known:
            return  # the lever-arm correction needs a heading
        z = self.hipap_north_east(m, mount)
        R_z = np.eye(2) * max(self.cfg.observer.sigma_hipap, m.expected_accuracy) ** 2
        if "position" not in self.known:
            self.initialise(POSITION, z, m.t, "position", np.diag(R_z))
            self.last_fix_accepted = m.t_arrival
            return
        gate = self.cfg.signal.wild_point_gate
        if self.rejections_in_row >= self.cfg.signal.wild_point_max_consecutive:
            gate = None  # persistent disagreement: the estimate, not the sensor, has drifted
        accepted = self.observer.fuse(Observation("position", m.t, POSITION, z, R_z, gate))
        if accepted:
            self.rejections_in_row = 0
            self.last_fix_accepted = m.t_arrival
        else:
            self.rejections_in_row += 1
            self.wild_point_event = True

    def fuse_depth(self, m: DepthReading, mount: SensorMounting | None) -> None:
        z = np.array(
            [
                pressure_origin_depth(
                    m.depth, self.r_of(mount), *self.attitude, float(self.observer.x[3])
                )
            ]
        )
        R_z = np.array([[self.cfg.observer.sigma_depth**2]])
        if "depth" not in self.known:
            self.initialise((D_ROW,), z, m.t, "depth", np.diag(R_z))
            return
        self.observer.fuse(Observation("depth", m.t, (D_ROW,), z, R_z))

    def dvl_water_velocity(self, m: DvlReading, mount: SensorMounting | None) -> np.ndarray:
        """Water track nu_r = nu - nu_c (BODY, mounting corrected): the DVL above its range."""
        v = np.array([m.u_w, m.v_w, m.w_w])
        if not self.cfg.signal.dvl_mounting_correction or mount is None:
            return v
        return dvl_body_velocity(v, np.asarray(mount.orientation), self.r_of(mount), self.omega)

    def dvl_velocity(self, m: DvlReading, mount: SensorMounting | None) -> np.ndarray:
        v = np.array([m.u_b, m.v_b, m.w_b])
        if not self.cfg.signal.dvl_mounting_correction or mount is None:
            return v
        return dvl_body_velocity(v, np.asarray(mount.orientation), self.r_of(mount), self.omega)

    def fuse_dvl(self, m: DvlReading, mount: SensorMounting | None) -> None:
        known = m.sensor in self.mountings  # a sensor the configuration names has a timeout
        timeout = self.health.timeout_of(m.sensor) if known else self.cfg.signal.timeout_min
        self.last_velocity_fix = (m.t_arrival, timeout)
        if not m.bottom_lock:
            self.water_velocity = self.dvl_water_velocity(m, mount)
            return
        self.water_velocity = None
        R_z = np.eye(3) * self.cfg.observer.sigma_dvl**2
        z = self.dvl_velocity(m, mount)
        self.observer.fuse(Observation("velocity", m.t, LINEAR_VELOCITY, z, R_z))

    def initialise(
        self, rows: tuple[int, ...], z: np.ndarray, t: float, what: str, variance: np.ndarray
    ) -> None:
        """Set observer components directly from the first measurement of their kind."""
        self.observer.predict_to(max(t, self.observer.t))
        idx = list(rows)
        self.observer.x[idx] = z
        self.observer.P[idx, :] = 0.0
        self.observer.P[:, idx] = 0.0
        self.observer.P[idx, idx] = variance
        self.observer.start(self.observer.t, self.observer.x, np.diag(self.observer.P))
        self.known.add(what)
        if self.known >= {"position", "depth", "heading"}:
            for k, v in zip(DOF_NED, self.observer.eta4, strict=True):
                self.setpoint.setdefault(k, float(v))
            self.reference.reset(self.observer.eta4)
            self.desired = Desired(self.observer.eta4, np.zeros(4), np.zeros(4))

    # --- modes and alarms ------------------------------------------------------------------

    def position_reference_age(self, t: float) -> float:
        """s since the last accepted HiPAP fix arrived (since the start if none was)."""
        if self.last_fix_accepted is None:
            return math.inf if self.t_prev is None else t - self.health.started_at(t)
        return t - self.last_fix_accepted

    def hipap_names(self) -> list[str]:
        return list(self._sensor_names()[0])

    def _sensor_names(self) -> tuple[tuple[str, ...], tuple[tuple[str, str, str], ...]]:
        """The HiPAP sensors' names, and (name, its lost alarm, its frozen alarm) per sensor;
        kept while the configuration's sensors are the same."""
        sensors = self.config.sensors
        cached = self._names_cache
        if cached is None or cached[0] is not sensors:
            hipaps = tuple(s.name for s in sensors if s.kind == "hipap")
            alarms = tuple(
                (s.name, f"sensor_lost_{s.name}", f"sensor_frozen_{s.name}") for s in sensors
            )
            cached = self._names_cache = (sensors, (hipaps, alarms))
        return cached[1]

    def hipap_lost(self, t: float) -> bool:
        names = self._sensor_names()[0]
        timeout = max((self.health.timeout_of(n) for n in names), default=3.0)
        usable = [
            n
            for n in names
            if not self.health.is_lost(n, t)
            and not (self.health.is_frozen(n) and self.cfg.observer.reject_frozen)
        ]
        stale = self.position_reference_age(t) > timeout and self.cfg.signal.timeout_detection
        return not usable or stale

    def update_mode(self, t: float) -> None:
        ready = self.known >= {"position", "depth", "heading"}
        req = self.requested_mode
        if not ready or req in ("idle", "manual"):
            self.mode = "idle" if not ready else req
            return
        lost_for = self.position_reference_age(t)
        degraded = self.hipap_lost(t) or bool(self.allocator.failed)
        if self.hipap_lost(t) and lost_for > self.cfg.alarms.dead_reckoning_limit:
            self.mode = "heading_depth_hold"
        elif req == "path":
            self.mode = "path_degraded" if degraded else "path"
        else:
            self.mode = "dp_degraded" if degraded else "dp"

    def update_alarms(self, t: float, commands: dict[str, float]) -> None:
        a, cfg = self.alarms, self.cfg.alarms
        hipaps, sensor_alarms = self._sensor_names()
        for name, lost, frozen in sensor_alarms:
            a.set(lost, self.health.is_lost(name, t), t)
            a.set(frozen, self.health.is_frozen(name), t)
        ready = self.known >= {"position", "depth", "heading"}
        a.set("hipap_lost", bool(hipaps) and self.hipap_lost(t), t)
        a.hold("hipap_wild_point", self.wild_point_event, t, cfg.wild_point_hold)
        a.set("position_reference_lost", self.mode == "heading_depth_hold", t)
        for tid in self.allocator.failed | self.monitor.detected:
            a.set(f"thruster_failure_{tid}", True, t)
        for tid in self.allocator.ids:
            if tid not in self.allocator.failed and tid not in self.monitor.detected:
                a.set(f"thruster_failure_{tid}", False, t)
        active = ready and self.mode not in ("idle", "manual")
        e = self.controller.last_error
        a.set("position_error", active and math.hypot(e[0], e[1]) > cfg.position_error, t)
        a.set("heading_error", active and abs(e[3]) > cfg.heading_error, t)
        a.set("power_limit", self.power_estimate(commands) > cfg.power_limit, t)

    def power_estimate(self, commands: dict[str, float]) -> float:
        """Shaft power ~ |n|^3 ~ |c|^3 at bollard, rated power at full command."""
        return sum(self.cfg.alarms.thruster_rated_power * abs(c) ** 3 for c in commands.values())

    # --- guidance, control, allocation -----------------------------------------------------

    def guidance(self, dt: float) -> Desired:
        sp = np.array(
            [
                self.setpoint.get(k, float(v))
                for k, v in zip(DOF_NED, self.observer.eta4, strict=True)
            ]
        )
        if self.mode.startswith("path") and self.path is not None:
            pos, vel, psi_los = self.path.step(self.observer.eta4, dt)
            heading = psi_los if self.cfg.guidance.heading_along_path else sp[3]
            ref = self.reference.step(np.array([*pos, heading]), dt)
            self.reference.x[:3], self.reference.v[:3], self.reference.a[:3] = pos, vel, 0.0
            if self.path.finished:
                self.setpoint.update(
                    dict(zip(DOF_NED, [*map(float, pos), float(ref.eta[3])], strict=True))
                )
                self.requested_mode, self.path = "dp", None
            return Desired(
                np.array([*pos, ref.eta[3]]),
                np.array([*vel, ref.eta_dot[3]]),
                np.array([0.0, 0.0, 0.0, ref.eta_ddot[3]]),
            )
        return self.reference.step(sp, dt)

    def control(self, dt: float) -> np.ndarray:
        if self.mode in ("idle", "manual"):
            # the disturbance the integral held may be gone when closed loop resumes
            if self.cfg.controller.reset_integrator_on_mode_change:
                self.controller.reset_integrator()
            self.reference.reset(self.observer.eta4)
            self.tau_cmd = np.zeros(4)
            self.observer.set_tau(self.observer.t, self.tau_cmd)
            return np.zeros(len(self.allocator.ids))
        self.desired = self.guidance(dt)
        moving_setpoint = self.mode.startswith("dp") and self.manoeuvring()
        tau = self.controller.step(
            self.observer.eta4, self.observer.nu4, self.desired, dt, not moving_setpoint
        )
        if self.mode == "heading_depth_hold":
            tau[:2] = 0.0
        self.tau_cmd = tau
        alloc = self.allocator.allocate(tau)
        self.controller.saturated = alloc.saturated
        self.tau_achieved = alloc.tau_achieved
        self.observer.set_tau(self.observer.t, alloc.tau_achieved)
        return alloc.thrust

    # --- status ----------------------------------------------------------------------------

    def status(self) -> ControlStatus:
        N, E, D, psi, u, v, w, r = self.observer.x[0:8].tolist()
        roll, pitch = self.attitude
        p, q = float(self.omega[0]), float(self.omega[1])
        eta = np.array([N, E, D, roll, pitch, psi], dtype=float)
        nu = np.array([u, v, w, p, q, r], dtype=float)
        return ControlStatus(self.mode, eta, nu, self.alarms.snapshot(), self.signals())

    def signals(self) -> dict[str, float]:
        s: dict[str, float] = {}
        per_dof = zip(  # per DOF: the names, then desired, rate, error, tau, bias, integral
            _SIGNAL_NAMES,
            _four(self.desired.eta),
            _four(self.desired.eta_dot),
            _four(self.controller.last_error),
            _four(self.tau_cmd),
            _four(self.observer.bias),
            _four(self.controller.z),
            strict=True,
        )
        for names, *values in per_dof:
            s.update(zip(names, values, strict=True))
        s["position_std"] = self.observer.position_std()
        inn = self.observer.last_innovation.get("position")
        if inn is not None:
            s["innovation.hipap.north"] = float(inn.value[0])
            s["innovation.hipap.east"] = float(inn.value[1])
            s["innovation.hipap.d2"] = inn.d2
        s["position_reference_age"] = min(self.position_reference_age(self.t_prev or 0.0), 1e9)
        s.update(self.monitor.signals())
        return s
