"""ArduSub as the system under test: one lockstep exchange per ArduPilot frame.

ArduSub simulates its own IMU, compass, barometer and GPS from the state hilbench sends,
so unlike an in-process control system it is given the plant's kinematics (that is what
ArduPilot's JSON SITL interface is); what stays behind the wall is everything else: the
DVL reaches it only as VISION_POSITION_DELTA (sent by the bench, or by a driver reading the
bench's Water Linked TCP JSON DVL), the operator only over MAVLink.

    sut = ArduSubInTheLoop(config)               # binds the JSON port
    frame = sut.start()                          # SITL up, MAVLink connected, first frame
    while running:
        truth = plant.step(frame.thruster_commands, frame.dt)
        frame = sut.exchange(truth, measurements, commands)
    sut.close()                                  # and ends the SITL if the bench started it

Start-up follows what ArduSub reports, never a fixed wait: the ground-station link is
connected before the first frame (the SITL waits for SERIAL0); the DVL's port (SERIAL1),
which the SITL opens only after its boot has run on physics frames, is connected without
blocking while the frames are answered; streams, parameters, the EKF origin and every
operator command that ArduSub would refuse while it boots (mode, arm, setpoint, parameter)
wait until ArduSub reports its initialisation done (MavlinkLink.booted: a HEARTBEAT whose
system status is no longer MAV_STATE_BOOT, or "ArduPilot Ready"). Sent during its boot,
ALT_HOLD is refused ("Depth Hold need alt estimate") and the ground-station link was seen
to fall silent for the rest of the run.

Operator commands (hilbench.control.contract.OperatorCommand) understood here:
    mode       {"mode": ArduSub mode name, or "dp" (POSHOLD) / "manual" (MANUAL)}
    arm        {"armed": bool}
    setpoint   {"depth"} -> depth target; {"north", "east", "depth"} -> GUIDED position
    parameter  {"name", "value"}: PARAM_SET, e.g. SIM_BARO_DISABLE 1 (fault injection)
    sticks     {"x", "y", "z", "r"}: MANUAL_CONTROL axes (z 500 neutral)
    link       {"connected": bool}: ground-station link up or cut
    dvl        {"connected": bool}: DVL messages sent or not (either protocol)
    thruster_failed is the plant's business and is passed over here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hilbench.ardupilot.dvl_mavlink import DvlDeltaEncoder, DvlMavlinkSender
from hilbench.ardupilot.dvl_waterlinked import WATERLINKED_PORT, WaterLinkedEncoder
from hilbench.ardupilot.dvl_waterlinked_server import WaterLinkedDvl, WaterLinkedDvlServer
from hilbench.ardupilot.fdm import fdm_from_truth
from hilbench.ardupilot.json_physics import ArduPilotJsonPhysics, Frame
from hilbench.ardupilot.mavlink_link import MavlinkLink, MavlinkTimeoutError
from hilbench.ardupilot.pwm import SUB_FRAMES, FrameMap
from hilbench.ardupilot.sitl import SitlProcess
from hilbench.control.contract import ControlStatus, OperatorCommand
from hilbench.frames import Rzyx, Vec6
from hilbench.sensors.messages import AnyMeasurement, DvlReading, ImuReading
from hilbench.sensors.truth import VehicleTruth

MODE_ALIASES = {"dp": "POSHOLD", "manual": "MANUAL"}
HELD_UNTIL_BOOTED = ("mode", "arm", "setpoint", "parameter")  # refused while ArduSub boots
# Parameters that make the SITL's sensors read the bench's truth, set over MAVLink once
# ArduSub has booted unless the run sets them itself:
# BARO_SPEC_GRAV: the SITL makes the pressure of sea water of 1.024 g/cm3 (AP_Baro_HIL.cpp,
# SimpleUnderWaterAtmosphere) and ArduSub divides by BARO_SPEC_GRAV (AP_Baro.cpp, default
# 1.0): without it ArduSub's depth reads 2.4 % deep.
SITL_PARAMETERS: dict[str, float] = {"BARO_SPEC_GRAV": 1.024}
EKF_ATTITUDE, EKF_VELOCITY_HORIZ, EKF_POS_HORIZ_REL, EKF_POS_HORIZ_ABS = 1, 2, 8, 16


@dataclass(frozen=True)
class WaterLinkedConfig:
    """The DVL as a Water Linked A50/A125 TCP JSON server (hilbench.ardupilot.dvl_waterlinked)."""

    bind: tuple[str, int] = ("127.0.0.1", WATERLINKED_PORT)
    utc_epoch: float = 0.0  # s, Unix time at simulated t = 0 (the timestamps' base)
    beam_angle: float = math.radians(22.5)  # rad, from the DVL's z axis (A50)
    velocity_std: float = 0.002  # m/s, the model's bottom-track noise (covariance, fom)


@dataclass(frozen=True)
class ArduSubConfig:
    """Where ArduSub is and how its outputs map onto the vessel's thrusters."""

    frame: str = "vectored_6dof"  # ArduSub FRAME_CONFIG: vectored (1) or vectored_6dof (2)
    thrusters: tuple[str, ...] = ()  # thruster ids in motor order; () = "1", "2", ...
    json_bind: tuple[str, int] = ("127.0.0.1", 9002)  # 9002 + 10 * SITL instance
    json_timeout: float = 5.0  # s of wall time without a servo packet before failing
    mavlink_url: str | None = "tcp:127.0.0.1:5760"  # ArduSub SERIAL0; None: no GCS link
    startup_timeout: float = 60.0  # s of wall time for the SITL's first servo packet (boot)
    heartbeat_timeout: float = 10.0  # s of SIMULATED time for ArduSub's first HEARTBEAT
    boot_timeout: float = 60.0  # s of SIMULATED time for ArduSub to report its boot done
    sitl_parameters: Mapping[str, float] = field(default_factory=lambda: dict(SITL_PARAMETERS))
    dvl_url: str | None = None  # e.g. "tcp:127.0.0.1:5762" (SERIAL1); None: no DVL
    dvl_mounting_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)  # rad, DVL frame in BODY
    dvl_rate: float = 5.0  # Hz, nominal (first message's interval)
    waterlinked: WaterLinkedConfig | None = None  # serve the DVL as Water Linked's TCP JSON
    rangefinder: bool = False  # send rng_1 (downward range) for ArduSub's SITL rangefinder
    parameters: Mapping[str, float] = field(default_factory=dict)  # PARAM_SET at start
    ekf_origin: tuple[float, float] | None = None  # rad (lat, lon): SET_GPS_GLOBAL_ORIGIN
    # at start, for runs without GPS (the DVL alone gives the EKF no origin)
    sitl_command: tuple[str, ...] = ()  # start ArduSub as a child process; () = running one
    sitl_log: Path | None = None  # where the child's output goes

    def frame_map(self) -> FrameMap:
        n = len(SUB_FRAMES[self.frame]) if self.frame in SUB_FRAMES else 0
        ids = self.thrusters or tuple(str(i) for i in range(1, n + 1))
        return FrameMap(self.frame, ids)


@dataclass(frozen=True)
class ArduSubFrame:
    """One lockstep frame as the bench sees it."""

    thruster_commands: dict[str, float]  # id -> [-1, 1], for the next dt
    dt: float  # s, 1 / ArduPilot's frame rate
    frame_count: int
    restarted: bool  # ArduSub restarted: the run can no longer be trusted
    lost: int


class ArduSubInTheLoop:
    """The bench's side of ArduSub's SITL: JSON physics, ground station, DVL."""

    def __init__(
        self,
        config: ArduSubConfig,
        *,
        physics: ArduPilotJsonPhysics | None = None,
        link: MavlinkLink | None = None,
        dvl: DvlMavlinkSender | None = None,
        waterlinked: WaterLinkedDvl | None = None,
    ) -> None:
        self.config = config
        self.frame_map = config.frame_map()
        self.sitl: SitlProcess | None = None  # the child the bench started, if any
        self.physics = physics or ArduPilotJsonPhysics(config.json_bind, config.json_timeout)
        self.link = link
        self.dvl = dvl
        self.waterlinked = waterlinked
        self._rates = (0.0, 0.0, 0.0)  # rad/s, last IMU body rates (for the DVL's angle delta)
        self._attitude = (0.0, 0.0, 0.0)  # rad, last IMU roll, pitch, heading (dead reckoning)
        self.configured = False  # ArduSub booted; streams, parameters, EKF origin set
        self.held: list[OperatorCommand] = []  # commands waiting for ArduSub's boot
        self.record: dict[str, object] = {}  # what ArduSub said and did, kept at close()
        self._physics_closed = False

    def start(self) -> ArduSubFrame:
        """Start the SITL if configured, connect MAVLink, wait for the first frame.

        The order matters: ArduPilot's SITL waits for a connection on SERIAL0 before it runs,
        and in lockstep it only runs while its frames are answered, so nothing here waits
        for a HEARTBEAT, and the DVL's connection (SERIAL1, opened by the SITL after its
        boot) is only begun here, and made during exchange() without blocking. The streams
        the cs.* signals come from are requested, and `config.parameters`,
        `config.sitl_parameters` and `config.ekf_origin` set, once ArduSub reports its boot
        done during exchange() (see `configured`).
        """
        if self.config.sitl_command and self.sitl is None:
            self.sitl = SitlProcess(self.config.sitl_command, self.config.sitl_log)
        retries = max(1, round(self.config.startup_timeout))  # TCP connects, 1 s apart
        if self.link is None and self.config.mavlink_url:
            self.link = MavlinkLink(self.config.mavlink_url, connect_retries=retries)
        if self.dvl is None and self.config.dvl_url:
            encoder = DvlDeltaEncoder(self.config.dvl_mounting_rpy, self.config.dvl_rate)
            self.dvl = DvlMavlinkSender(self.config.dvl_url, encoder, connect_retries=retries)
        wl = self.config.waterlinked
        if self.waterlinked is None and wl is not None:
            wl_encoder = WaterLinkedEncoder(
                utc_epoch=wl.utc_epoch,
                mounting_rpy=self.config.dvl_mounting_rpy,
                beam_angle=wl.beam_angle,
                velocity_std=wl.velocity_std,
                rate=self.config.dvl_rate,
            )
            try:
                server = WaterLinkedDvlServer(wl.bind)
            except OSError as e:
                host, port = wl.bind
                raise OSError(f"cannot serve the Water Linked DVL on {host}:{port}: {e}") from e
            self.waterlinked = WaterLinkedDvl(wl_encoder, server)
        return self._frame(self.physics.receive(timeout=self.config.startup_timeout))

    def exchange(
        self,
        truth: VehicleTruth,
        measurements: Sequence[AnyMeasurement] = (),
        commands: Sequence[OperatorCommand] = (),
    ) -> ArduSubFrame:
        """Report the state at the end of the frame; return the next frame's commands."""
        for command in commands:
            self.command(command)
        for m in measurements:
            if isinstance(m, ImuReading):
                self._rates = (m.p, m.q, m.r)
                self._attitude = (m.roll, m.pitch, m.heading)
            elif isinstance(m, DvlReading):
                if self.dvl is not None:
                    self.dvl.send(m, self._rates)
                if self.waterlinked is not None:
                    self.waterlinked.send(m, self._attitude)
        if self.waterlinked is not None:
            self.waterlinked.server.service()  # new clients, their commands, pending output
        if self.dvl is not None:
            self.dvl.service()  # a pending connection, and what ArduSub sent on the port
        if self.link is not None:
            self.link.tick(truth.t)
            self._configure_when_ready(truth.t)
        self.physics.reply(fdm_from_truth(truth, self.config.rangefinder))
        return self._frame(self.physics.receive())

    def _configure_when_ready(self, t: float) -> None:
        link = self.link
        if link is None or self.configured:
            return
        if "mode_number" not in link.signals:
            if t > self.config.heartbeat_timeout:
                raise MavlinkTimeoutError(
                    f"no HEARTBEAT from ArduSub in {self.config.heartbeat_timeout:g} s of "
                    f"simulated time on {self.config.mavlink_url}"
                )
            return
        if not link.booted:
            if t > self.config.boot_timeout:
                said = "; ".join(text for _, _, text in link.statustexts[-5:]) or "nothing"
                raise MavlinkTimeoutError(
                    f"ArduSub did not report its boot done in {self.config.boot_timeout:g} s "
                    f"of simulated time (HEARTBEAT system status still MAV_STATE_BOOT, no "
                    f"'ArduPilot Ready'); its last messages: {said}"
                )
            return
        link.request_streams()
        parameters = {**self.config.sitl_parameters, **self.config.parameters}
        for name, value in parameters.items():
            link.set_parameter(name, value)
        if self.config.ekf_origin is not None:
            link.set_ekf_origin(*self.config.ekf_origin, 0.0)
        self.configured = True
        held, self.held = self.held, []
        for command in held:
            self.command(command)

    def command(self, cmd: OperatorCommand) -> None:
        """Carry out one operator command (see the module docstring for the kinds)."""
        p = cmd.payload
        if cmd.kind == "thruster_failed":
            return
        if cmd.kind == "dvl":
            if self.dvl is None and self.waterlinked is None:
                raise ValueError(
                    "dvl command, but no DVL link is configured (dvl_url, waterlinked)"
                )
            for sender in (self.dvl, self.waterlinked):
                if sender is not None:
                    sender.enabled = bool(p["connected"])
            return
        link = self.link
        if link is None:
            raise ValueError(f"{cmd.kind} command, but no MAVLink link is configured")
        if cmd.kind in HELD_UNTIL_BOOTED and not self.configured:
            self.held.append(cmd)  # sent once ArduSub has booted (_configure_when_ready)
            return
        if cmd.kind == "mode":
            link.set_mode(MODE_ALIASES.get(str(p["mode"]), str(p["mode"])))
        elif cmd.kind == "arm":
            if p.get("armed", True):
                link.arm()
            else:
                link.disarm()
        elif cmd.kind == "setpoint":
            if "north" in p or "east" in p:
                link.set_position_target(float(p["north"]), float(p["east"]), float(p["depth"]))
            else:
                link.set_depth_target(float(p["depth"]))
        elif cmd.kind == "parameter":
            link.set_parameter(str(p["name"]), float(p["value"]))
        elif cmd.kind == "sticks":
            link.set_sticks(int(p.get("x", 0)), int(p.get("y", 0)), int(p.get("z", 500)),
                            int(p.get("r", 0)))  # fmt: skip
        elif cmd.kind == "link":
            if p["connected"]:
                link.restore()
            else:
                link.cut()
        else:
            raise ValueError(
                f"operator command {cmd.kind!r} is not understood by ArduSub; known: mode, "
                "arm, setpoint, parameter, sticks, link, dvl, thruster_failed"
            )

    def status(self) -> ControlStatus:
        """What ArduSub reported (the sim loop logs it as cs.mode, cs.estimate.*,
        cs.alarm.* and cs.signal.<name>)."""
        signals: dict[str, float] = {}
        mode = "unknown"
        reported = self.link.signals if self.link is not None else {}
        for k, v in reported.items():
            if isinstance(v, str):
                mode = v if k == "mode" else mode
            else:
                signals[k] = v
        s = self.physics.stats
        signals["ardupilot.frames"] = float(s.frames)
        signals["ardupilot.duplicates"] = float(s.duplicates)
        signals["ardupilot.restarts"] = float(s.restarts)
        signals["ardupilot.lost"] = float(s.lost)
        signals["ardupilot.malformed"] = float(s.malformed)
        signals["ardupilot.configured"] = float(self.configured)
        if self.dvl is not None:
            signals["dvl.sent"] = float(self.dvl.encoder.sent)
            signals["dvl.skipped"] = float(self.dvl.encoder.skipped)
            signals["dvl.unsent"] = float(self.dvl.unsent)  # before its port was open
            signals["dvl.connected"] = float(self.dvl.connected)
        if self.waterlinked is not None:
            wl, server = self.waterlinked.encoder, self.waterlinked.server
            signals["dvl.sent"] = float(wl.sent)  # velocity reports, valid or not
            signals["dvl.invalid"] = float(wl.invalid)
            signals["dvl.clients"] = float(len(server.clients))
            signals["dvl.dropped_clients"] = float(server.dropped)
        alarms: dict[str, bool] = {}
        if "ekf_flags" in signals:
            flags = int(signals["ekf_flags"])
            alarms["ekf_attitude_lost"] = not flags & EKF_ATTITUDE
            alarms["ekf_velocity_lost"] = not flags & EKF_VELOCITY_HORIZ
            alarms["ekf_position_lost"] = not flags & (EKF_POS_HORIZ_REL | EKF_POS_HORIZ_ABS)
        eta_hat, nu_hat = estimate_from_signals(signals)
        return ControlStatus(
            mode=mode, eta_hat=eta_hat, nu_hat=nu_hat, alarms=alarms, signals=signals
        )

    def close(self, timeout: float = 5.0) -> None:
        """Close the links and end the SITL child (terminate, then kill after timeout).

        Safe to call more than once, and after a failed start(). What ArduSub said and did
        on the ground-station link is kept in `record` (see history()).
        """
        if self.link is not None:
            self.record = self.history()
        if self.dvl is not None:
            self.dvl.close()
            self.dvl = None
        if self.waterlinked is not None:
            self.waterlinked.close()
            self.waterlinked = None
        if self.link is not None:
            self.link.close()
            self.link = None
        if not self._physics_closed:
            self.physics.close()
            self._physics_closed = True
        if self.sitl is not None:
            self.sitl.stop(timeout)
            self.sitl = None

    def history(self) -> dict[str, object]:
        """For the run record: ArduSub's STATUSTEXTs, its mode/arm/system-status changes,
        its EKF status flags' changes and the last report, the parameters as sent (and
        echoed), the commands sent, and the frame-rate and DVL counters."""
        out: dict[str, object] = {}
        if self.link is not None:
            out.update(self.link.history())
            ekf = {k: v for k, v in self.link.signals.items() if k.startswith("ekf")}
            out["ekf_last"] = ekf
            out["received"] = dict(self.link.received)
        s = self.physics.stats
        out["frames"] = {"frames": s.frames, "lost": s.lost, "restarts": s.restarts}
        out["booted"] = self.configured
        if self.dvl is not None:
            out["dvl"] = {
                "sent": self.dvl.encoder.sent,
                "unsent": self.dvl.unsent,
                "connected": self.dvl.connected,
            }
        return out

    def __enter__(self) -> ArduSubInTheLoop:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _frame(self, frame: Frame) -> ArduSubFrame:
        return ArduSubFrame(
            thruster_commands=self.frame_map.commands(frame.packet.pwm),
            dt=frame.packet.dt,
            frame_count=frame.packet.frame_count,
            restarted=frame.restarted,
            lost=frame.lost,
        )


def estimate_from_signals(signals: Mapping[str, float]) -> tuple[Vec6, Vec6]:
    """ArduSub's own estimate as eta_hat, nu_hat (NaN until reported).

    eta_hat from LOCAL_POSITION_NED and ATTITUDE; nu_hat = [R^T v_ned; p, q, r].
    """
    nan = math.nan

    def get(key: str) -> float:
        return float(signals.get(key, nan))

    roll, pitch, yaw = get("attitude.roll"), get("attitude.pitch"), get("attitude.yaw")
    eta_hat = np.array(
        [get("estimate.north"), get("estimate.east"), get("estimate.depth"), roll, pitch, yaw]
    )
    v_ned = np.array([get("estimate.vn"), get("estimate.ve"), get("estimate.vd")])
    angles_known = all(math.isfinite(a) for a in (roll, pitch, yaw))
    v_body = Rzyx(roll, pitch, yaw).T @ v_ned if angles_known else np.full(3, nan)
    rates = [get("attitude.p"), get("attitude.q"), get("attitude.r")]
    return eta_hat, np.concatenate([v_body, rates])
