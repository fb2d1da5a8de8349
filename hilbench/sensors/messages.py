"""Typed measurement messages: what a sensor delivers to the control system.

These are the only view of the vehicle a control system gets. Every message carries the
time the measurement was taken (`t`), the time it reached the control system (`t_arrival`,
t plus latency), and the sensor's own validity flag. Angles in radians, SI units.
The protocol room encodes these into wire formats (NMEA, Navipac, ROV string).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Measurement:
    sensor: str  # sensor instance name, e.g. "hipap", "dvl"
    t: float  # s, simulated time the quantity was measured
    t_arrival: float  # s, simulated time the message reaches the control system
    valid: bool  # the sensor's own validity flag (a frozen sensor keeps it True)


@dataclass(frozen=True)
class GpsFix(Measurement):
    """Ship GPS and gyro (thesis 4.5.2): position of the ship's GPS antenna."""

    latitude: float  # rad
    longitude: float  # rad
    north: float  # m, NED about the geodetic origin
    east: float  # m
    heading: float  # rad, ship heading (for $HEHDT)
    fix_quality: int  # NMEA GGA quality: 0 invalid, 1 GPS, 2 DGPS, ...
    satellites: int
    hdop: float
    utc_seconds: float  # s since the scenario's UTC epoch at t


@dataclass(frozen=True)
class HipapFix(Measurement):
    """HiPAP SSBL fix of the transponder (thesis 4.5.2)."""

    transponder: str  # e.g. "B01"
    x_ship: float  # m, transponder relative to ship transducer, ship frame (forward)
    y_ship: float  # m, ship frame (starboard)
    north_rel: float  # m, relative to transducer, north-up
    east_rel: float  # m
    depth: float  # m, transponder depth, positive down
    north: float  # m, NED, through ship GPS and heading
    east: float  # m
    expected_accuracy: float  # m
    utc_seconds: float


@dataclass(frozen=True)
class DepthReading(Measurement):
    """Pressure gauge (thesis 4.5.3)."""

    pressure: float  # Pa, absolute
    depth: float  # m, positive down, from (p - p_atm) / (rho g)


@dataclass(frozen=True)
class ImuReading(Measurement):
    """IMU / compass (thesis 4.5.4)."""

    heading: float  # rad in [0, 2 pi)
    n_turns: int  # complete turns, as the ROV string's n_turns
    phi_c: float  # rad, angle within the turn, as the ROV string's phi_C
    roll: float  # rad
    pitch: float  # rad
    p: float  # rad/s
    q: float  # rad/s
    r: float  # rad/s, yaw rate


@dataclass(frozen=True)
class DvlReading(Measurement):
    """Doppler velocity log (thesis 4.5.5), in the DVL's own (mounted) frame."""

    bottom_lock: bool
    u_b: float  # m/s, bottom-fixed velocity (valid only with bottom lock)
    v_b: float
    w_b: float
    u_w: float  # m/s, water-fixed velocity
    v_w: float
    w_w: float
    altitudes: tuple[float, float, float, float] = field(default=(0.0, 0.0, 0.0, 0.0))  # m
    altitude: float = 0.0  # m, vertical altitude over the seabed


AnyMeasurement = GpsFix | HipapFix | DepthReading | ImuReading | DvlReading
