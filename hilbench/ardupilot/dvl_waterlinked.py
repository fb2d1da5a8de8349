"""hilbench's DVL as a Water Linked DVL A50/A125 on its TCP JSON protocol (json_v3.1).

Water Linked's documentation (DVL protocol, "Ethernet protocol (TCP)"): the DVL is a TCP
server on port 16171 and sends one JSON object per line, newline-delimited. Two reports:

- velocity (one per velocity calculation, 2-15 Hz): `time` ms since the previous velocity
  report; `vx`, `vy`, `vz` m/s in the DVL's frame; `fom` m/s, a figure of merit computed from
  `covariance` ((m/s)^2, 3 x 3); `altitude` m along the DVL's z axis; `transducers`, four
  {id 0..3, velocity m/s, distance m (along the beam), rssi dBm, nsd dBm, beam_valid};
  `velocity_valid` true when the DVL has bottom lock and the velocities and altitude are
  valid; `status` a bit mask (bit 0: high temperature); `format` "json_v3.1"; `type`
  "velocity"; `time_of_validity` (centre of the ping) and `time_of_transmission` (just
  before sending), Unix time in microseconds (integers).
- dead reckoning, type "position_local": `ts` Unix time in SECONDS; `x`, `y`, `z` m in the
  frame of the DVL's axes at the start of the run (z down); `std` m; `roll`, `pitch`, `yaw`
  DEGREES; `status` 0 (1: a problem); `format`.

The reports are encoded compactly (no spaces, so no line breaks inside an object) with the
keys in the documentation's order; JSON itself does not need the order, and the BlueOS DVL
extension reads the lines with a JSON parser.

Mapping from hilbench's DVL model (hilbench.sensors.dvl, faults included): a dropout sends
nothing, as a DVL that has stopped; a reading without bottom lock is a velocity report with
velocity_valid false, velocities 0 and altitude -1 (as the unit's serial protocol shows an
invalid report); the `invalid_flag` fault keeps the measured values with velocity_valid
false; bias, drift, noise, freeze and the rest flow through the measured values. The model's
beams stay where it puts them (azimuths 0, 90, 180, 270 deg in the DVL frame; the A50's are
at 45 deg), with `distance` = the beam's projected altitude / cos(beam angle). What the
model does not simulate is documented as such: rssi -30 dBm and nsd -90 dBm on a good beam,
rssi = nsd on a bad one; covariance sigma^2 I with sigma the model's bottom-track noise, and
fom = sigma (Water Linked does not publish its formula).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from hilbench.frames import Rzyx
from hilbench.sensors.dvl import beam_directions
from hilbench.sensors.messages import DvlReading

WATERLINKED_PORT = 16171
FORMAT = "json_v3.1"
RSSI_GOOD, NOISE_FLOOR = -30.0, -90.0  # dBm, not modelled (see the module docstring)
INVALID_ALTITUDE = -1.0  # m, as the unit reports it without bottom lock


@dataclass(frozen=True)
class Transducer:
    id: int  # 0..3
    velocity: float  # m/s, along the beam
    distance: float  # m, along the beam to the bottom
    rssi: float  # dBm
    nsd: float  # dBm
    beam_valid: bool


@dataclass(frozen=True)
class VelocityReport:
    """Water Linked's velocity-and-transducer report, fields in the documentation's order."""

    time: float  # ms since the previous velocity report
    vx: float  # m/s, DVL frame
    vy: float
    vz: float
    fom: float  # m/s
    covariance: tuple[tuple[float, float, float], ...]  # (m/s)^2, 3 x 3
    altitude: float  # m along the DVL's z axis (-1 when invalid)
    transducers: tuple[Transducer, ...]
    velocity_valid: bool
    status: int
    format: str
    type: str
    time_of_validity: int  # us, Unix
    time_of_transmission: int  # us, Unix


@dataclass(frozen=True)
class DeadReckoningReport:
    """Water Linked's dead-reckoning report (type position_local), documentation's order."""

    ts: float  # s, Unix
    x: float  # m, frame of the DVL's axes at the start of the run
    y: float
    z: float
    std: float  # m
    roll: float  # deg
    pitch: float  # deg
    yaw: float  # deg
    type: str
    status: int
    format: str


Report = VelocityReport | DeadReckoningReport


def encode_report(report: Report) -> bytes:
    """One report as the unit sends it: compact JSON and a newline."""
    text = json.dumps(asdict(report), separators=(",", ":"), allow_nan=False)
    return text.encode("ascii") + b"\n"


# -- strict decoding (for tests and for checking a recorded stream) -------------------------
_FLOAT, _INT, _BOOL, _STR = "float", "int", "bool", "str"
_VELOCITY_TYPES = {
    "time": _FLOAT, "vx": _FLOAT, "vy": _FLOAT, "vz": _FLOAT, "fom": _FLOAT,
    "covariance": "matrix", "altitude": _FLOAT, "transducers": "transducers",
    "velocity_valid": _BOOL, "status": _INT, "format": _STR, "type": _STR,
    "time_of_validity": _INT, "time_of_transmission": _INT,
}  # fmt: skip
_POSITION_TYPES = {
    "ts": _FLOAT, "x": _FLOAT, "y": _FLOAT, "z": _FLOAT, "std": _FLOAT, "roll": _FLOAT,
    "pitch": _FLOAT, "yaw": _FLOAT, "type": _STR, "status": _INT, "format": _STR,
}  # fmt: skip
_TRANSDUCER_TYPES = {
    "id": _INT, "velocity": _FLOAT, "distance": _FLOAT, "rssi": _FLOAT, "nsd": _FLOAT,
    "beam_valid": _BOOL,
}  # fmt: skip
MAX_LINE = 4096  # bytes; a report is about 600


def decode_report(line: bytes) -> Report:
    """Parse one line strictly: exactly the documented keys, in order, of the right types.

    Raises ValueError naming what is wrong.
    """
    if len(line) > MAX_LINE:
        raise ValueError(f"line of {len(line)} bytes, longer than {MAX_LINE}")
    if not line.endswith(b"\n") or b"\n" in line[:-1]:
        raise ValueError("a report is one line ending in a newline")
    text = line[:-1].decode("ascii")
    if text != text.strip() or ": " in text or ", " in text:
        raise ValueError("not compact JSON (whitespace)")
    obj = json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_no_constant)
    if not isinstance(obj, dict):
        raise ValueError("a report is a JSON object")
    kind = obj.get("type")
    if kind == "velocity":
        _check_fields(obj, _VELOCITY_TYPES, "velocity report")
        cov = tuple(tuple(float(x) for x in row) for row in obj["covariance"])
        ts = tuple(_transducer(t, i) for i, t in enumerate(obj["transducers"]))
        report: Report = VelocityReport(**{**obj, "covariance": cov, "transducers": ts})
    elif kind == "position_local":
        _check_fields(obj, _POSITION_TYPES, "position report")
        report = DeadReckoningReport(**obj)
    else:
        raise ValueError(f"unknown report type {kind!r}")
    if report.format != FORMAT:
        raise ValueError(f"format {report.format!r}, expected {FORMAT!r}")
    return report


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    keys = [k for k, _ in pairs]
    if len(set(keys)) != len(keys):
        raise ValueError(f"duplicate keys in {keys}")
    return dict(pairs)


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not JSON")


def _check_fields(obj: Mapping[str, Any], types: Mapping[str, str], what: str) -> None:
    if list(obj) != list(types):
        raise ValueError(f"{what}: keys {list(obj)}, expected {list(types)}")
    for key, kind in types.items():
        if not _is(obj[key], kind):
            raise ValueError(f"{what}: {key} = {obj[key]!r} is not a {kind}")


def _is(value: Any, kind: str) -> bool:
    if kind == _BOOL:
        return isinstance(value, bool)
    if kind == _INT:
        return isinstance(value, int) and not isinstance(value, bool)
    if kind == _FLOAT:
        return isinstance(value, int | float) and not isinstance(value, bool)
    if kind == _STR:
        return isinstance(value, str)
    if kind == "matrix":
        return (
            isinstance(value, list)
            and len(value) == 3
            and all(isinstance(r, list) and len(r) == 3 for r in value)
            and all(_is(x, _FLOAT) for r in value for x in r)
        )
    return isinstance(value, list) and len(value) == 4  # transducers, checked one by one


def _transducer(obj: Any, index: int) -> Transducer:
    if not isinstance(obj, dict):
        raise ValueError(f"transducer {index} is not an object")
    _check_fields(obj, _TRANSDUCER_TYPES, f"transducer {index}")
    if obj["id"] != index:
        raise ValueError(f"transducer {index} has id {obj['id']}")
    return Transducer(**obj)


# -- encoding hilbench's DVL readings -------------------------------------------------------
@dataclass
class _DeadReckoning:
    """The unit's own integration of its velocity, in the frame of its axes at the start."""

    position: np.ndarray = field(default_factory=lambda: np.zeros(3))  # m
    variance: float = 0.0  # m^2
    yaw0: float | None = None  # rad, the DVL's heading when the run started


class WaterLinkedEncoder:
    """DvlReading -> Water Linked reports (no I/O).

    utc_epoch: s, Unix time at simulated t = 0 (the sensor suite's utc_epoch).
    mounting_rpy: rad, the DVL frame in BODY; beam_angle: rad from the DVL's z axis;
    velocity_std: m/s, the model's bottom-track noise (for covariance and fom);
    rate: Hz, nominal (the first report's `time`).
    """

    def __init__(
        self,
        *,
        utc_epoch: float = 0.0,
        mounting_rpy: Sequence[float] = (0.0, 0.0, 0.0),
        beam_angle: float = math.radians(22.5),
        velocity_std: float = 0.002,
        rate: float = 5.0,
    ) -> None:
        if rate <= 0 or velocity_std < 0 or not 0 < beam_angle < 0.5 * math.pi:
            raise ValueError("rate must be positive, velocity_std >= 0, beam_angle in (0, 90) deg")
        self.utc_epoch = utc_epoch
        self.R_b_dvl = Rzyx(*mounting_rpy)  # DVL frame -> BODY
        self.beam_angle = beam_angle
        self.beams = np.array(beam_directions(beam_angle))  # rows: unit beams, DVL frame
        self.sigma = velocity_std
        self.nominal_period = 1.0 / rate  # s
        self.sent = 0  # velocity reports
        self.invalid = 0  # of those, with velocity_valid false
        self._last_t: float | None = None
        self._dr = _DeadReckoning()

    def velocity_report(self, reading: DvlReading) -> VelocityReport:
        dt = self.nominal_period if self._last_t is None else reading.t - self._last_t
        self._last_t = reading.t
        locked = reading.bottom_lock and all(
            math.isfinite(x) for x in (reading.u_b, reading.v_b, reading.w_b)
        )
        v = np.array([reading.u_b, reading.v_b, reading.w_b]) if locked else np.zeros(3)
        good = [a > 0.0 for a in reading.altitudes] if locked else [False] * 4
        heights = [a for a, ok in zip(reading.altitudes, good, strict=True) if ok]
        altitude = sum(heights) / len(heights) if heights else INVALID_ALTITUDE
        valid = locked and reading.valid
        self.sent += 1
        self.invalid += not valid
        s2 = self.sigma**2
        return VelocityReport(
            time=1e3 * dt,
            vx=float(v[0]),
            vy=float(v[1]),
            vz=float(v[2]),
            fom=self.sigma,
            covariance=((s2, 0.0, 0.0), (0.0, s2, 0.0), (0.0, 0.0, s2)),
            altitude=altitude,
            transducers=tuple(
                self._transducer(i, v, reading.altitudes[i], good[i]) for i in range(4)
            ),
            velocity_valid=valid,
            status=0,
            format=FORMAT,
            type="velocity",
            time_of_validity=round((self.utc_epoch + reading.t) * 1e6),
            time_of_transmission=round((self.utc_epoch + reading.t_arrival) * 1e6),
        )

    def _transducer(self, i: int, v: np.ndarray, altitude: float, good: bool) -> Transducer:
        if not good:
            return Transducer(i, 0.0, 0.0, NOISE_FLOOR, NOISE_FLOOR, False)
        return Transducer(
            id=i,
            velocity=float(self.beams[i] @ v),
            distance=altitude / math.cos(self.beam_angle),
            rssi=RSSI_GOOD,
            nsd=NOISE_FLOOR,
            beam_valid=True,
        )

    def position_report(
        self, velocity: VelocityReport, attitude: Sequence[float], t: float
    ) -> DeadReckoningReport:
        """Advance the dead reckoning by one velocity report and report it.

        attitude: rad, BODY roll, pitch, heading (the vehicle's IMU, standing in for the
        DVL's own); t: s, simulated time of the report. The position grows by R v dt, R the
        DVL's attitude relative to its heading at the start; std grows as a random walk of
        fom * dt per report (hilbench's choice: Water Linked does not publish its own).
        """
        R_n_dvl = Rzyx(*attitude) @ self.R_b_dvl
        yaw_now = math.atan2(R_n_dvl[1, 0], R_n_dvl[0, 0])
        dr = self._dr
        if dr.yaw0 is None:
            dr.yaw0 = yaw_now
        R = Rzyx(0.0, 0.0, -dr.yaw0) @ R_n_dvl  # DVL -> dead-reckoning frame
        dt = 1e-3 * velocity.time
        if velocity.velocity_valid:
            dr.position = dr.position + R @ np.array([velocity.vx, velocity.vy, velocity.vz]) * dt
            dr.variance += (velocity.fom * dt) ** 2
        return DeadReckoningReport(
            ts=self.utc_epoch + t,
            x=float(dr.position[0]),
            y=float(dr.position[1]),
            z=float(dr.position[2]),
            std=math.sqrt(dr.variance),
            roll=math.degrees(math.atan2(R[2, 1], R[2, 2])),
            pitch=math.degrees(-math.asin(max(-1.0, min(1.0, R[2, 0])))),
            yaw=math.degrees(math.atan2(R[1, 0], R[0, 0])),
            type="position_local",
            status=0 if velocity.velocity_valid else 1,
            format=FORMAT,
        )

    def reset_dead_reckoning(self) -> None:
        """Water Linked's reset_dead_reckoning: position, std and the start heading."""
        self._dr = _DeadReckoning()
