"""What a test case sets up: vessel, sensors, model uncertainty, link, control system and
initial state. Fixtures are named here and resolved by the simulator."""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, Field, field_validator, model_validator

from hilbench.scenario.base import Degrees, Depth, Position, Rate, Speed, Strict

FIXTURE_NAME = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"
# A fixture name, or a relative path with / (hilbench.project.fixtures: a path is relative to
# the test case and stays inside the project); no absolute paths, no backslashes.
FIXTURE_REF = r"^[A-Za-z0-9_.][A-Za-z0-9_./-]*$"
MODULE_CLASS = r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*:[A-Za-z_][A-Za-z0-9_]*$"
CONTROL_KINDS = ("reference", "module", "command", "external", "ardupilot", "fmu")
UNCERTAIN_TERMS = ("added_mass", "damping_linear", "damping_nonlinear", "mass", "buoyancy")


def _fixture_shorthand(value: Any) -> Any:
    """`vessel: minerva` means `vessel: {fixture: minerva}`."""
    if isinstance(value, str):
        return {"fixture": value}
    if not isinstance(value, dict | BaseModel):
        raise ValueError("expected a fixture name, or {fixture: name, overrides: {...}}")
    return value


class VesselSetup(Strict):
    fixture: str = Field(
        pattern=FIXTURE_REF,
        description="vessel fixture: a name (searched in the case's vessels/, the project's "
        "fixture folders, then hilbench's), or a path relative to this file",
    )
    overrides: dict[str, Any] = Field(
        default_factory=dict, description="fields of the vessel fixture replaced for this test"
    )


class SensorSetup(Strict):
    fixture: str | None = Field(
        None,
        pattern=FIXTURE_REF,
        description="sensor pack fixture (a name, or a path relative to this file); none: the "
        "vessel's own",
    )
    overrides: dict[str, dict[str, Any]] = Field(
        default_factory=dict, description="per sensor name, fields replaced for this test"
    )


class Uncertainty(Strict):
    """Seeded multiplicative errors on the plant's model (the control system keeps nominal)."""

    enabled: bool = Field(False, description="draw factors for the plant's model")
    spread: tuple[float, float] = Field(
        (0.7, 1.3), description="[low, high], each factor uniform in it (thesis: 0.7-1.3)"
    )
    terms: list[Literal[UNCERTAIN_TERMS]] = Field(  # type: ignore[valid-type]
        default_factory=lambda: ["added_mass", "damping_linear", "damping_nonlinear"],
        description="which model terms get factors: " + ", ".join(UNCERTAIN_TERMS),
    )
    seed_offset: int = Field(
        0, ge=0, description="added to the test's seed for the factors' generator"
    )

    @field_validator("spread")
    @classmethod
    def _around_one(cls, v: tuple[float, float]) -> tuple[float, float]:
        if not 0 < v[0] <= 1 <= v[1] <= 10:
            raise ValueError("needs 0 < low <= 1 <= high <= 10 (a factor of the model)")
        return v


class LinkSetup(Strict):
    kind: Literal["inprocess", "tcp", "serial"] = Field(
        "inprocess", description="how the control system is reached"
    )
    pacing: Literal["lockstep", "realtime"] = Field(
        "lockstep", description="lockstep: as fast as possible; realtime: wall-clock paced"
    )
    options: dict[str, Any] = Field(
        default_factory=dict, description="transport options (host, port, device, baud, ...)"
    )


ARDUSUB_START_MODES = ("MANUAL", "STABILIZE", "ACRO", "ALT_HOLD", "POSHOLD", "GUIDED", "SURFACE")
ARDUPILOT_PARAMETER = r"^[A-Z][A-Z0-9_]{0,15}$"  # MAVLink: at most 16 characters
HOST_PORT = r"^(?:(?:tcp|udpout|udpin|udp):)?[A-Za-z0-9.-]+:[0-9]{1,5}$"


class ArdupilotAddress(Strict):
    """A running ArduSub SITL: where its MAVLink ports are and where the bench listens for
    its servo packets (ArduPilot's JSON interface: ArduSub sends to this UDP port)."""

    mavlink: str = Field(
        description="host:port of its ground-station MAVLink port (TCP; SERIAL0 is 5760), "
        "or a pymavlink address such as udpin:127.0.0.1:14550",
    )
    json_port: int = Field(
        9002, ge=0, le=65535, description="UDP port the bench binds for the JSON physics "
        "(9002 + 10 x instance; 0: any free port, for tests)"
    )  # fmt: skip
    dvl: str | None = Field(
        None, description="host:port of the MAVLink port the DVL is sent on (SERIAL1 is "
        "5762); none: no DVL",
    )  # fmt: skip

    @field_validator("mavlink", "dvl")
    @classmethod
    def _host_port(cls, v: str | None) -> str | None:
        if v is not None and not re.match(HOST_PORT, v):
            raise ValueError(f"{v!r}: expected host:port, or tcp:, udpout:, udpin: host:port")
        return v


class ArdupilotDvl(Strict):
    """How the bench's DVL reaches ArduSub: as MAVLink VISION_POSITION_DELTA on SERIAL1 (what
    ArduSub reads), or as a Water Linked DVL A50/A125 would, its TCP JSON protocol served for
    a driver (BlueOS's DVL extension) that forwards it to ArduSub (docs/ardusub.md)."""

    protocol: Literal["mavlink", "waterlinked"] = Field(
        "mavlink", description="mavlink: VISION_POSITION_DELTA to ArduSub; waterlinked: Water "
        "Linked's TCP JSON (json_v3.1) served on host:port"
    )  # fmt: skip
    host: str = Field(
        "127.0.0.1", pattern=r"^[A-Za-z0-9.-]{1,253}$",
        description="waterlinked: address the bench's DVL server binds (127.0.0.1: this "
        "machine only; 0.0.0.0 exposes it to the network)",
    )  # fmt: skip
    port: int = Field(
        16171, ge=0, le=65535, description="waterlinked: TCP port (Water Linked's 16171; + 10 x "
        "instance; 0: any free port, for tests)"
    )  # fmt: skip


class ArdupilotSetup(Strict):
    """ArduSub's SITL as the system under test (docs/ardusub.md): the bench is its physics
    (JSON), its ground station and its DVL (MAVLink). Either `binary` (the bench starts it
    as a child process; the environment variable HILBENCH_ARDUSUB names it when this is
    null) or `address` (an instance started by the user)."""

    binary: str | None = Field(
        None, min_length=1, description="path of the ArduSub SITL binary (build/sitl/bin/"
        "ardusub); none: $HILBENCH_ARDUSUB, or `address`"
    )  # fmt: skip
    args: list[str] = Field(
        default_factory=list, description="further command-line arguments of the binary"
    )
    defaults: list[str] = Field(
        default_factory=list,
        description="parameter files loaded before the bench's own (e.g. ArduPilot's "
        "Tools/autotest/default_params/sub.parm)",
    )
    address: ArdupilotAddress | None = Field(
        None, description="a running instance instead of `binary`"
    )
    instance: int = Field(
        0, ge=0, le=50, description="SITL instance (-I): every port moves by 10 per instance"
    )
    frame: Literal["vectored", "vectored_6dof"] | None = Field(
        None, description="ArduSub's FRAME_CONFIG: vectored (1, BlueROV2, 6 thrusters) or "
        "vectored_6dof (2, BlueROV2 Heavy, 8 thrusters); none: the one with as many motors as "
        "the vessel's propulsion has thrusters"
    )  # fmt: skip
    dvl: ArdupilotDvl = Field(
        default_factory=lambda: ArdupilotDvl.model_validate({}),
        description="how the DVL reaches ArduSub (default: MAVLink VISION_POSITION_DELTA)",
    )
    speedup: float = Field(
        10.0, gt=0, le=1000, description="how many times faster than wall time ArduSub may run"
    )
    sim_rate_hz: int = Field(
        400, ge=50, le=4000, description="Hz, ArduSub's frame rate SIM_RATE_HZ; the control "
        "period is 1 / sim_rate_hz"
    )  # fmt: skip
    parameters: dict[str, float] = Field(
        default_factory=dict, description="ArduSub parameters set at start (name: value)"
    )
    mode: Literal[ARDUSUB_START_MODES] | None = Field(  # type: ignore[valid-type]
        None, description="flight mode to start in: " + ", ".join(ARDUSUB_START_MODES)
    )
    arm: bool = Field(False, description="arm the thrusters at start")

    @field_validator("parameters")
    @classmethod
    def _parameter_names(cls, v: dict[str, float]) -> dict[str, float]:
        bad = [name for name in v if not re.match(ARDUPILOT_PARAMETER, name)]
        if bad:
            raise ValueError(
                f"{', '.join(map(repr, bad))}: ArduPilot parameter names are upper-case "
                "letters, digits and _, at most 16 characters (e.g. FS_GCS_ENABLE)"
            )
        return v

    @model_validator(mode="after")
    def _binary_or_address(self) -> ArdupilotSetup:
        if self.binary is not None and self.address is not None:
            raise ValueError("give binary or address, not both")
        if self.address is not None and (self.args or self.defaults):
            raise ValueError("args and defaults are for a binary the bench starts")
        return self


class ExternalControl(Strict):
    """A control system the user starts, which connects to the bench (link tcp or serial)."""

    name: str = Field("external control system", description="for the record")
    version: str = Field("", description="for the record")


class ControlSetup(Strict):
    """The control system under test: exactly one of reference, module, command, external,
    ardupilot or fmu."""

    reference: dict[str, Any] | None = Field(
        None, description="the reference DP control system, with these parameters"
    )
    module: str | None = Field(
        None, pattern=MODULE_CLASS, description="'package.module:Class' meeting the contract"
    )
    command: list[str] | None = Field(
        None, min_length=1, description="argv of an external process reached over the link"
    )
    external: ExternalControl | None = Field(
        None,
        description="started by you: the bench listens (link tcp: options.port, or serial) "
        "and waits options.connect_timeout s for it to connect",
    )
    ardupilot: ArdupilotSetup | None = Field(
        None, description="ArduSub's SITL, with the bench as its physics, ground station and DVL"
    )
    parameters: dict[str, Any] = Field(
        default_factory=dict,
        description="given to the control system (module or command); an FMU's parameters",
    )
    # -- an FMI 2.0 co-simulation FMU (hilbench.fmi, docs/fmi.md)
    fmu: str | None = Field(
        None, min_length=1, description="path of an FMI 2.0 co-simulation FMU, relative to "
        "this file, stepped through fmpy at the control period (extra hilbench[fmi])"
    )  # fmt: skip
    variables: dict[str, str] = Field(
        default_factory=dict, description="fmu: FMU variable -> bench name (sensor.<name>."
        "<field>, cmd.*, cs.*; docs/fmi.md), for variables not named by the convention"
    )  # fmt: skip
    process: Literal["own", "bench"] = Field(
        "own", description="fmu: own: stepped in a worker process (a crash is the item's "
        "ERROR); bench: in the bench's process (faster)"
    )  # fmt: skip
    timing: Literal["immediate", "cosim"] = Field(
        "immediate", description="fmu: immediate: the outputs of doStep(t) act at t (zero "
        "computing time, as every system); cosim: at t + control period, as in an OSP "
        "co-simulation (docs/fmi.md)"
    )  # fmt: skip
    # -- end fmu

    @model_validator(mode="after")
    def _exactly_one(self) -> ControlSetup:
        given = [k for k in CONTROL_KINDS if getattr(self, k) is not None]
        if len(given) != 1:
            found = ", ".join(given) if given else "none"
            raise ValueError(f"give exactly one of {', '.join(CONTROL_KINDS)} (found {found})")
        if self.reference is not None and self.parameters:
            raise ValueError("the reference system takes its parameters under reference:")
        if self.external is not None and self.parameters:
            raise ValueError("an external system takes no parameters from the bench")
        if self.ardupilot is not None and self.parameters:
            raise ValueError("ArduSub takes its parameters under ardupilot: parameters:")
        defaults = {"variables": {}, "process": "own", "timing": "immediate"}
        fmu_only = [k for k, v in defaults.items() if getattr(self, k) != v]
        if self.fmu is None and fmu_only:
            raise ValueError(f"{', '.join(fmu_only)}: for an FMU; give fmu: as well")
        return self

    @property
    def kind(self) -> str:
        return next(k for k in CONTROL_KINDS if getattr(self, k) is not None)


class InitialState(Strict):
    north: Position = Field(0.0, description="m, NED")
    east: Position = Field(0.0, description="m, NED")
    depth: Depth = Field(0.0, description="m, positive down")
    heading: Degrees = Field(0.0, description="deg from north")
    roll: Degrees = Field(0.0, description="deg")
    pitch: Degrees = Field(0.0, description="deg")
    u: Speed = Field(0.0, description="m/s, surge, BODY")
    v: Speed = Field(0.0, description="m/s, sway, BODY")
    w: Speed = Field(0.0, description="m/s, heave, BODY")
    p: Rate = Field(0.0, description="deg/s, roll rate, BODY")
    q: Rate = Field(0.0, description="deg/s, pitch rate, BODY")
    r: Rate = Field(0.0, description="deg/s, yaw rate, BODY")

    def eta(self) -> list[float]:
        """[north, east, down, roll, pitch, yaw] in m and rad."""
        angles = (math.radians(a) for a in (self.roll, self.pitch, self.heading))
        return [self.north, self.east, self.depth, *angles]

    def nu(self) -> list[float]:
        """[u, v, w, p, q, r] in m/s and rad/s."""
        rates = (math.radians(a) for a in (self.p, self.q, self.r))
        return [self.u, self.v, self.w, *rates]


Vessel = Annotated[VesselSetup, BeforeValidator(_fixture_shorthand)]
Sensors = Annotated[SensorSetup, BeforeValidator(_fixture_shorthand)]
