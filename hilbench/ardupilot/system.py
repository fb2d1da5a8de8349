"""ArduSub as the system under test: one lockstep exchange per ArduPilot frame.

ArduSub simulates its own IMU, compass, barometer and GPS from the state hilbench sends,
so unlike an in-process control system it is given the plant's kinematics (that is what
ArduPilot's JSON SITL interface is); what stays behind the wall is everything else: the
DVL reaches it only as VISION_POSITION_DELTA, the operator only over MAVLink.

    sut = ArduSubInTheLoop(config)               # binds the JSON port, opens MAVLink
    frame = sut.start()                          # first servo packet: commands, dt
    while running:
        truth = plant.step(frame.thruster_commands, frame.dt)
        frame = sut.exchange(truth, measurements, commands)
    sut.close()                                  # and ends the SITL if the bench started it

Operator commands (hilbench.control.contract.OperatorCommand) understood here:
    mode       {"mode": ArduSub mode name, or "dp" (POSHOLD) / "manual" (MANUAL)}
    arm        {"armed": bool}
    setpoint   {"depth"} -> depth target; {"north", "east", "depth"} -> GUIDED position
    parameter  {"name", "value"}: PARAM_SET, e.g. SIM_BARO_DISABLE 1 (fault injection)
    sticks     {"x", "y", "z", "r"}: MANUAL_CONTROL axes (z 500 neutral)
    link       {"connected": bool}: ground-station link up or cut
    dvl        {"connected": bool}: DVL messages sent or not
    thruster_failed is the plant's business and is passed over here.
"""

from __future__ import annotations

import subprocess
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

from hilbench.ardupilot.dvl_mavlink import DvlDeltaEncoder, DvlMavlinkSender
from hilbench.ardupilot.fdm import fdm_from_truth
from hilbench.ardupilot.json_physics import ArduPilotJsonPhysics, Frame
from hilbench.ardupilot.mavlink_link import MavlinkLink
from hilbench.ardupilot.pwm import SUB_FRAMES, FrameMap
from hilbench.control.contract import ControlStatus, OperatorCommand
from hilbench.sensors.messages import AnyMeasurement, DvlReading, ImuReading
from hilbench.sensors.truth import VehicleTruth

MODE_ALIASES = {"dp": "POSHOLD", "manual": "MANUAL"}
EKF_ATTITUDE, EKF_VELOCITY_HORIZ, EKF_POS_HORIZ_REL, EKF_POS_HORIZ_ABS = 1, 2, 8, 16


@dataclass(frozen=True)
class ArduSubConfig:
    """Where ArduSub is and how its outputs map onto the vessel's thrusters."""

    frame: str = "vectored_6dof"  # ArduSub FRAME_CONFIG: vectored (1) or vectored_6dof (2)
    thrusters: tuple[str, ...] = ()  # thruster ids in motor order; () = "1", "2", ...
    json_bind: tuple[str, int] = ("127.0.0.1", 9002)  # 9002 + 10 * SITL instance
    json_timeout: float = 5.0  # s of wall time without a servo packet before failing
    mavlink_url: str | None = "tcp:127.0.0.1:5760"  # ArduSub SERIAL0; None: no GCS link
    dvl_url: str | None = None  # e.g. "tcp:127.0.0.1:5762" (SERIAL1); None: no DVL
    dvl_mounting_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)  # rad, DVL frame in BODY
    dvl_rate: float = 5.0  # Hz, nominal (first message's interval)
    parameters: Mapping[str, float] = field(default_factory=dict)  # PARAM_SET at start
    ekf_origin: tuple[float, float] | None = None  # rad (lat, lon): SET_GPS_GLOBAL_ORIGIN
    # at start, for runs without GPS (the DVL alone gives the EKF no origin)
    sitl_command: tuple[str, ...] = ()  # start ArduSub as a child process; () = running one
    sitl_log: Path | None = None  # where the child's output goes

    def frame_map(self) -> FrameMap:
        n = len(SUB_FRAMES[self.frame]) if self.frame in SUB_FRAMES else 0
        ids = self.thrusters or tuple(str(i) for i in range(1, n + 1))
        return FrameMap(self.frame, ids)


def sitl_command(
    binary: str | Path,
    home: tuple[float, float, float],
    *,
    instance: int = 0,
    speedup: float = 10.0,
    defaults: Sequence[str | Path] = (),
) -> tuple[str, ...]:
    """The ArduSub SITL command line for the JSON physics, home at the surface.

    home: (latitude deg, longitude deg, heading deg); the altitude is always 0, because
    ArduSub recalibrates its depth sensor whenever it reads a positive altitude.
    """
    lat, lon, heading = home
    cmd = [
        str(binary),
        "--model", "JSON:127.0.0.1",
        "--home", f"{lat:.7f},{lon:.7f},0,{heading:g}",
        "--speedup", f"{speedup:g}",
        "-I", str(instance),
        "-w",  # wipe stored parameters: every run starts from the same defaults
    ]  # fmt: skip
    if defaults:
        cmd += ["--defaults", ",".join(str(d) for d in defaults)]
    return tuple(cmd)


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
    ) -> None:
        self.config = config
        self.frame_map = config.frame_map()
        self._process: subprocess.Popen[bytes] | None = None
        self._log: IO[bytes] | None = None
        self.physics = physics or ArduPilotJsonPhysics(config.json_bind, config.json_timeout)
        self.link = link
        self.dvl = dvl
        self._rates = (0.0, 0.0, 0.0)  # rad/s, last IMU body rates (for the DVL's angle delta)

    def start(self, mavlink_timeout: float = 60.0) -> ArduSubFrame:
        """Start the SITL if configured, wait for the first frame, open MAVLink and the DVL.

        mavlink_timeout: s of wall time to wait for ArduSub's first HEARTBEAT (0: do not
        wait); then the cs.* streams are requested and `config.parameters` are set.
        """
        if self.config.sitl_command and self._process is None:
            self._log = open(self.config.sitl_log, "wb") if self.config.sitl_log else None  # noqa: SIM115
            self._process = subprocess.Popen(
                list(self.config.sitl_command),
                stdin=subprocess.DEVNULL,
                stdout=self._log or subprocess.DEVNULL,
                stderr=subprocess.STDOUT,
            )
        frame = self.physics.receive()
        if self.link is None and self.config.mavlink_url:
            self.link = MavlinkLink(self.config.mavlink_url)
        if self.dvl is None and self.config.dvl_url:
            encoder = DvlDeltaEncoder(self.config.dvl_mounting_rpy, self.config.dvl_rate)
            self.dvl = DvlMavlinkSender(self.config.dvl_url, encoder)
        if self.link is not None:
            if mavlink_timeout > 0:
                self.link.wait_heartbeat(mavlink_timeout)
            self.link.request_streams()
            for name, value in self.config.parameters.items():
                self.link.set_parameter(name, value)
            if self.config.ekf_origin is not None:
                self.link.set_ekf_origin(*self.config.ekf_origin, 0.0)
        return self._frame(frame)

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
            elif isinstance(m, DvlReading) and self.dvl is not None:
                self.dvl.send(m, self._rates)
        if self.link is not None:
            self.link.tick(truth.t)
        self.physics.reply(fdm_from_truth(truth))
        return self._frame(self.physics.receive())

    def command(self, cmd: OperatorCommand) -> None:
        """Carry out one operator command (see the module docstring for the kinds)."""
        p = cmd.payload
        if cmd.kind == "thruster_failed":
            return
        if cmd.kind == "dvl":
            if self.dvl is None:
                raise ValueError("dvl command, but no DVL link is configured (dvl_url)")
            self.dvl.enabled = bool(p["connected"])
            return
        link = self.link
        if link is None:
            raise ValueError(f"{cmd.kind} command, but no MAVLink link is configured")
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
        """What ArduSub reported, as the bench logs it under cs.*."""
        signals: dict[str, float] = {}
        mode = "unknown"
        if self.link is not None:
            for k, v in self.link.signals.items():
                if isinstance(v, str):
                    mode = v if k == "cs.mode" else mode
                else:
                    signals[k] = v
        s = self.physics.stats
        signals.update(
            {
                "cs.ardupilot.frames": float(s.frames),
                "cs.ardupilot.duplicates": float(s.duplicates),
                "cs.ardupilot.restarts": float(s.restarts),
                "cs.ardupilot.lost": float(s.lost),
                "cs.ardupilot.malformed": float(s.malformed),
            }
        )
        if self.dvl is not None:
            signals["cs.dvl.sent"] = float(self.dvl.encoder.sent)
            signals["cs.dvl.skipped"] = float(self.dvl.encoder.skipped)
        alarms: dict[str, bool] = {}
        if "cs.ekf_flags" in signals:
            flags = int(signals["cs.ekf_flags"])
            alarms["ekf_attitude_lost"] = not flags & EKF_ATTITUDE
            alarms["ekf_velocity_lost"] = not flags & EKF_VELOCITY_HORIZ
            alarms["ekf_position_lost"] = not flags & (EKF_POS_HORIZ_REL | EKF_POS_HORIZ_ABS)
        return ControlStatus(mode=mode, alarms=alarms, signals=signals)

    def close(self, timeout: float = 5.0) -> None:
        """Close the links and end the SITL child (terminate, then kill after timeout)."""
        for closer in (self.dvl, self.link, self.physics):
            if closer is not None:
                closer.close()
        if self._process is not None:
            self._process.terminate()
            try:
                self._process.wait(timeout)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait(timeout)
            self._process = None
        if self._log is not None:
            self._log.close()
            self._log = None

    def _frame(self, frame: Frame) -> ArduSubFrame:
        return ArduSubFrame(
            thruster_commands=self.frame_map.commands(frame.packet.pwm),
            dt=frame.packet.dt,
            frame_count=frame.packet.frame_count,
            restarted=frame.restarted,
            lost=frame.lost,
        )
