"""A test case's `control: ardupilot:` made into the system under test (docs/ardusub.md).

ArduSub's SITL runs unchanged against the bench: the bench is its physics (ArduPilot's JSON
interface, lockstep), its ground station and its DVL (MAVLink). The builder calls
`make_ardupilot_system`, which refuses what ArduSub cannot be asked in the test-case
language (InputError with file and line) and skips the case when ArduSub cannot run here
(no binary configured, the binary missing, or pymavlink not installed).

The test case's operator commands map onto ArduSubInTheLoop.command: `mode: dp` is
POSHOLD, `mode: manual` MANUAL; a setpoint with only `depth` is a depth target (ALT_HOLD,
GUIDED), one with north, east and depth a GUIDED position target. A `link_fault` of kind
`disconnect` or `silent` cuts the ground-station link (heartbeats and MANUAL_CONTROL stop)
until its `clear_link_fault`; the DVL, on its own connection, is not cut.

`frame` left out is the ArduSub frame with as many motors as the vessel's propulsion has
thrusters (6: vectored, 8: vectored_6dof); a frame that does not fit the propulsion, or
thruster ids other than ArduSub's motor numbers "1".."n", is refused at its line. `dvl:
{protocol: waterlinked}` serves the DVL as a Water Linked A50 on TCP (host, port + 10 x
instance) instead of sending VISION_POSITION_DELTA to SERIAL1; its timestamps, beam angle and
noise come from the case's sensor suite.
"""

from __future__ import annotations

import importlib.util
import math
import os
import tempfile
from collections.abc import Callable, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

from hilbench.ardupilot.control_system import ArduSubControlSystem
from hilbench.ardupilot.pwm import FRAME_CONFIG, SUB_FRAMES
from hilbench.ardupilot.sitl import sitl_command
from hilbench.ardupilot.system import ArduSubConfig, ArduSubInTheLoop, WaterLinkedConfig
from hilbench.control.contract import ControlConfig, ControlInput, ControlOutput, OperatorCommand
from hilbench.scenario import TestCase
from hilbench.scenario.setup import ArdupilotSetup
from hilbench.sensors.config import load_sensor_suite
from hilbench.sensors.dvl import DvlConfig
from hilbench.sensors.truth import VehicleTruth
from hilbench.vessel.params import load_vessel
from hilbench.vessel.thrusters import load_propulsion
from hilbench.yamlload import InputError, Problem

ARDUSUB_ENV = "HILBENCH_ARDUSUB"  # names the SITL binary when the test case gives none
JSON_PORT, GCS_PORT, DVL_PORT = 9002, 5760, 5762  # instance 0; + 10 per instance
PORT_STEP = 10
START_RETRY = 1.0  # s of simulated time between start attempts (mode, arm), as an operator
GCS_CUT_FAULTS = ("disconnect", "silent")


class ArduSubUnderTest(ArduSubControlSystem):
    """ArduSubControlSystem as a test case runs it: it writes the SITL's defaults file and
    command line at reset (home at the suite's origin), brings ArduSub into the test case's
    start mode and arm state once it is up, holds the test's commands until then, and takes
    the link faults on the ground-station link (it is also the Simulation's `parts.link`)."""

    def __init__(
        self,
        sut: ArduSubInTheLoop,
        truth: Callable[[], VehicleTruth],
        setup: ArdupilotSetup,
        binary: Path | None,
        heading: float,
        identity: dict[str, Any],
    ) -> None:
        super().__init__(sut, truth)
        self.setup = setup
        self.binary = binary
        self.workdir: Path | None = None  # the SITL's defaults file and log, made at reset
        self.identity = identity  # the run record's; reset adds where the SITL's files are
        self.heading = heading  # rad, the vehicle's at t = 0: the SITL's home heading
        self.frame_period = 1.0 / setup.sim_rate_hz  # s, the loop's control period
        self.held: list[OperatorCommand] = []  # the test's commands before ArduSub is up
        self.start_mode = setup.mode  # None once reached or overridden by the test
        self.start_arm = setup.arm
        self._next_try = 0.0
        self._cut_by: set[str] = set()

    # -- the ControlSystem contract --------------------------------------------------------
    def reset(self, config: ControlConfig) -> None:
        ekf_origin = (config.origin_latitude, config.origin_longitude)
        self.sut.config = replace(self.sut.config, ekf_origin=ekf_origin)
        if self.binary is not None:
            self.workdir = Path(tempfile.mkdtemp(prefix="hilbench-ardusub-"))
            self.identity["sitl_files"] = str(self.workdir)
            home = (math.degrees(ekf_origin[0]), math.degrees(ekf_origin[1]),
                    math.degrees(self.heading) % 360.0)  # fmt: skip
            self.sut.config = replace(
                self.sut.config,
                sitl_command=self.command_line(home),
                sitl_log=self.workdir / "ardusub.log",
            )
        super().reset(config)

    def step(self, inp: ControlInput) -> ControlOutput:
        self.held += inp.commands
        commands: list[OperatorCommand] = []
        if self.sut.configured:
            commands = self._start_commands(inp.t) + self.held
            self.held = []
        return super().step(replace(inp, commands=tuple(commands)))

    def close(self) -> None:
        self.sut.close()
        self.identity["ardusub"] = self.sut.record  # for the run record (ArduSubInTheLoop.history)

    # -- start ------------------------------------------------------------------------------
    def command_line(self, home: tuple[float, float, float]) -> tuple[str, ...]:
        """The SITL's argv: JSON model, home at the surface, the defaults files (the test
        case's, then the bench's with SIM_RATE_HZ, FRAME_CONFIG and the parameters)."""
        assert self.binary is not None and self.workdir is not None
        parm = self.workdir / "hilbench.parm"
        parm.write_text(defaults_file(self.setup), encoding="ascii")
        s = self.setup
        cmd = sitl_command(
            self.binary, home, instance=s.instance, speedup=s.speedup, defaults=[*s.defaults, parm]
        )
        return (*cmd, *s.args)

    def _start_commands(self, t: float) -> list[OperatorCommand]:
        """Mode and arming, retried every START_RETRY s until ArduSub reports them (it
        refuses to arm until its EKF has settled); a mode or arm command of the test ends
        the retries of that one."""
        for cmd in self.held:
            if cmd.kind == "mode":
                self.start_mode = None
            elif cmd.kind == "arm":
                self.start_arm = False
        signals = self.sut.link.signals if self.sut.link is not None else {}
        if self.start_mode is not None and signals.get("mode") == self.start_mode:
            self.start_mode = None
        if self.start_arm and signals.get("armed") == 1.0:
            self.start_arm = False
        if t < self._next_try - 1e-9:
            return []
        self._next_try = t + START_RETRY
        out = []
        if self.start_mode is not None:
            out.append(OperatorCommand("mode", {"mode": self.start_mode}))
        if self.start_arm:
            out.append(OperatorCommand("arm", {"armed": True}))
        return out

    # -- link faults: the ground-station link -----------------------------------------------
    def inject(self, kind: str, params: Mapping[str, float] | None = None) -> None:
        if kind not in GCS_CUT_FAULTS:
            raise ValueError(f"link fault {kind!r} does not apply to ArduSub")
        self._cut_by.add(kind)
        self.sut.command(OperatorCommand("link", {"connected": False}))

    def clear(self, kind: str | None = None) -> None:
        self._cut_by = set() if kind is None else self._cut_by - {kind}
        if not self._cut_by:
            self.sut.command(OperatorCommand("link", {"connected": True}))

    def log_row(self) -> dict[str, float]:
        """link.disconnected: 1 while the ground-station link is cut."""
        return {"link.disconnected": float(bool(self._cut_by)), "link.faults": len(self._cut_by)}


def defaults_file(setup: ArdupilotSetup) -> str:
    """The bench's ArduPilot parameter file: frame rate and frame, then the test case's
    parameters (a file is read at boot, so parameters that need a reboot work here)."""
    assert setup.frame is not None  # resolved by make_ardupilot_system
    values: dict[str, float] = {
        "SIM_RATE_HZ": float(setup.sim_rate_hz),
        "FRAME_CONFIG": float(FRAME_CONFIG[setup.frame]),
        **setup.parameters,
    }
    return "".join(f"{name} {value:.9g}\n" for name, value in values.items())


# -- the builder's entry --------------------------------------------------------------------
def make_ardupilot_system(
    case: TestCase, simulation_truth: Callable[[], VehicleTruth]
) -> tuple[ArduSubUnderTest, dict[str, Any]]:
    """ArduSub as the case's system under test, and its identity for the run record.

    Raises InputError for what ArduSub cannot do as written, and
    hilbench.sim.build.BuildSkipped when ArduSub cannot run here.
    """
    assert case.control.ardupilot is not None
    setup = _with_frame(case, case.control.ardupilot)
    _check_case(case, setup)
    binary = _binary(setup)
    if importlib.util.find_spec("pymavlink") is None:
        _skip("ArduSub test cases need pymavlink: pip install 'hilbench[ardusub]'")
    config = ardusub_config(setup, binary is not None)
    if config.waterlinked is not None:
        config = replace(config, waterlinked=_waterlinked_from_suite(case, config.waterlinked))
    where = str(binary) if binary else f"running instance at {config.mavlink_url}"
    identity: dict[str, Any] = {
        "name": f"ArduSub SITL ({where})",
        "kind": "ardupilot",
        "binary": str(binary) if binary else None,
        "address": setup.address.model_dump() if setup.address else None,
        "frame": setup.frame,
        "dvl_protocol": setup.dvl.protocol,
        "sim_rate_hz": setup.sim_rate_hz,
        "mode": setup.mode,
        "arm": setup.arm,
        "parameters": dict(setup.parameters),
        "sitl_files": None,  # the SITL's defaults file and log, once started
    }
    heading = math.radians(case.initial.heading)
    sut = ArduSubInTheLoop(config)
    return ArduSubUnderTest(sut, simulation_truth, setup, binary, heading, identity), identity


def ardusub_config(setup: ArdupilotSetup, started_here: bool) -> ArduSubConfig:
    """Ports, frame and parameters; a SITL the bench starts reads its parameters from the
    defaults file, a running one gets them over MAVLink once it has sent a HEARTBEAT."""
    shift = PORT_STEP * setup.instance
    if setup.address is None:
        json_port, gcs = JSON_PORT + shift, f"tcp:127.0.0.1:{GCS_PORT + shift}"
        dvl: str | None = f"tcp:127.0.0.1:{DVL_PORT + shift}"
    else:
        a = setup.address
        json_port, gcs, dvl = a.json_port, _url(a.mavlink), _url(a.dvl) if a.dvl else None
    waterlinked = None
    if setup.dvl.protocol == "waterlinked":
        dvl = None  # the DVL's driver, not the bench, sends VISION_POSITION_DELTA
        port = setup.dvl.port + shift if setup.dvl.port else 0
        waterlinked = WaterLinkedConfig(bind=(setup.dvl.host, port))
    return ArduSubConfig(
        frame=setup.frame or "vectored_6dof",  # resolved by _with_frame when built
        json_bind=("127.0.0.1", json_port),
        mavlink_url=gcs,
        dvl_url=dvl,
        waterlinked=waterlinked,
        parameters={} if started_here else dict(setup.parameters),
    )


def _waterlinked_from_suite(case: TestCase, wl: WaterLinkedConfig) -> WaterLinkedConfig:
    """The Water Linked reports' time base, beam angle and noise from the case's DVL."""
    vessel = load_vessel(case.vessel.fixture, case.vessel.overrides or None)
    overrides = {"sensors": dict(case.sensors.overrides)} if case.sensors.overrides else None
    suite = load_sensor_suite(case.sensors.fixture or vessel.sensors, overrides)
    dvl = next((s for s in suite.sensors if isinstance(s, DvlConfig)), None)
    epoch = suite.utc_epoch.timestamp()
    if dvl is None:
        return replace(wl, utc_epoch=epoch)
    return replace(wl, utc_epoch=epoch, beam_angle=dvl.beam_angle, velocity_std=dvl.noise)


def _with_frame(case: TestCase, setup: ArdupilotSetup) -> ArdupilotSetup:
    """The setup with its ArduSub frame: as given, or the one that fits the propulsion;
    refuses a frame or thruster ids that ArduSub's motors cannot drive."""
    vessel = load_vessel(case.vessel.fixture, case.vessel.overrides or None)
    ids = [t.id for t in load_propulsion(vessel.propulsion).thrusters]
    fitting = [name for name, motors in SUB_FRAMES.items() if len(motors) == len(ids)]
    where = ("control", "ardupilot", "frame")
    if setup.frame is None and not fitting:
        message = (
            f"no ArduSub frame drives the {len(ids)} thrusters of propulsion "
            f"{vessel.propulsion!r} (vectored: 6, vectored_6dof: 8)"
        )
        raise InputError([case.problem(("vessel",), message)])
    frame = setup.frame or fitting[0]
    if len(SUB_FRAMES[frame]) != len(ids):
        message = (
            f"frame {frame} has {len(SUB_FRAMES[frame])} motors, propulsion "
            f"{vessel.propulsion!r} has {len(ids)} thrusters"
        )
        raise InputError([case.problem(where, message)])
    motors = [str(n) for n in range(1, len(ids) + 1)]
    if ids != motors:
        message = (
            f"propulsion {vessel.propulsion!r} names its thrusters {ids}; ArduSub drives "
            f"motors {motors}: name thruster n after the servo output that drives it"
        )
        raise InputError([case.problem(("vessel",), message)])
    return setup.model_copy(update={"frame": frame})


def _url(address: str) -> str:
    """host:port is TCP; a pymavlink address (tcp:, udpout:, udpin:, udp:) is kept."""
    return (
        address if address.split(":")[0] in ("tcp", "udpout", "udpin", "udp") else f"tcp:{address}"
    )


def _skip(reason: str) -> None:
    from hilbench.sim.build import BuildSkipped

    raise BuildSkipped(reason)


def _binary(setup: ArdupilotSetup) -> Path | None:
    """The SITL binary to start (None: a running instance at `address`), or a skip."""
    if setup.address is not None:
        return None
    name = setup.binary or os.environ.get(ARDUSUB_ENV, "").strip()
    if not name:
        _skip(
            "no ArduSub SITL binary configured: set control.ardupilot.binary or the "
            f"environment variable {ARDUSUB_ENV} (e.g. ardupilot/build/sitl/bin/ardusub), "
            "or give the address of a running SITL (docs/ardusub.md)"
        )
    path = Path(name).expanduser()
    if not path.is_file() or not os.access(path, os.X_OK):
        origin = "control.ardupilot.binary" if setup.binary else ARDUSUB_ENV
        _skip(f"the ArduSub SITL binary {str(path)!r} ({origin}) is not an executable file")
    return path


# -- what ArduSub cannot be asked -----------------------------------------------------------
def _check_case(case: TestCase, setup: ArdupilotSetup) -> None:
    problems: list[Problem] = []
    if case.link.kind != "inprocess":
        message = (
            "ArduSub is reached over its own channels (JSON, MAVLink): use link kind inprocess"
        )
        problems.append(case.problem(("link", "kind"), message))
    period = 1.0 / setup.sim_rate_hz
    if case.control_period is not None and abs(case.control_period - period) > 1e-9:
        message = (
            f"ArduSub's control period is 1 / sim_rate_hz = {period:g} s; leave control_period "
            "out or make it equal"
        )
        problems.append(case.problem(("control_period",), message))
    for i, ev in enumerate(case.events):
        refusal = _refused(ev)
        if refusal:
            problems.append(case.problem(("events", i, ev.action), refusal))
    if problems:
        raise InputError(problems)


def _refused(ev: Any) -> str | None:
    """Why ArduSub cannot carry out this event as written (None: it can)."""
    if ev.link_fault is not None and ev.link_fault.kind not in GCS_CUT_FAULTS:
        return (
            f"link fault {ev.link_fault.kind!r} does not apply to ArduSub; disconnect or "
            "silent cut the ground-station link"
        )
    c = ev.command
    if c is None:
        return None
    if c.mode in ("idle", "path"):
        return f"mode {c.mode!r} is not an ArduSub mode; dp (POSHOLD) or manual (MANUAL)"
    if c.waypoints is not None or c.path is not None:
        return "ArduSub takes no waypoints or paths from the bench; give a setpoint"
    s = c.setpoint
    if s is not None:
        if s.heading is not None:
            return "ArduSub takes no heading setpoint from the bench; leave heading out"
        horizontal = s.north is not None or s.east is not None
        if horizontal and (s.north is None or s.east is None or s.depth is None):
            return "a position target (GUIDED) needs north, east and depth"
        if s.depth is None:
            return "give depth (a depth target) or north, east and depth (a position target)"
    return None
