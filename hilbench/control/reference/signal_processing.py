"""Signal processing between the sensor messages and the observer.

What the thesis saw at sea (section 4.5): HiPAP wild points, freezes and high-variance
episodes; a compass that reports turns and an angle within the turn; a DVL mounted rotated and
off the body origin. Each correction is one function; `SensorHealth` watches every sensor for
timeouts and freezes.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from hilbench.control.contract import SensorMounting
from hilbench.frames import Rzyx, Vec3
from hilbench.sensors.messages import (
    AnyMeasurement,
    DepthReading,
    DvlReading,
    GpsFix,
    HipapFix,
    ImuReading,
)


def continuous_heading(n_turns: int, phi_c: float) -> float:
    """Unwrapped heading from the compass's complete turns and angle within the turn."""
    return 2.0 * math.pi * n_turns + phi_c


def body_attitude_rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R(Theta) BODY -> NED (thesis eq. 3.3, upper-left block)."""
    return Rzyx(roll, pitch, yaw)


def hipap_origin_north_east(
    transponder_ned: Vec3, r_transponder: Vec3, roll: float, pitch: float, yaw: float
) -> tuple[float, float]:
    """Body-origin north/east from the transponder fix: p = p_t - R(Theta) r_t."""
    offset = body_attitude_rotation(roll, pitch, yaw) @ r_transponder
    return float(transponder_ned[0] - offset[0]), float(transponder_ned[1] - offset[1])


def pressure_origin_depth(
    sensor_depth: float, r_gauge: Vec3, roll: float, pitch: float, yaw: float
) -> float:
    """Body-origin depth from the gauge's depth: z = z_pg - (R(Theta) r_pg)_z."""
    return float(sensor_depth - (body_attitude_rotation(roll, pitch, yaw) @ r_gauge)[2])


def dvl_body_velocity(v_dvl: Vec3, mounting_angles: Vec3, r_dvl: Vec3, omega: Vec3) -> np.ndarray:
    """Body-origin linear velocity from a DVL's bottom-track velocity in its own frame.

    The DVL measures the velocity of its own point, nu_1 + omega x r_dvl (rigid body), in a
    frame rotated by R_m from BODY; so nu_1 = R_m v_dvl - omega x r_dvl.
    """
    R_m = _mounting_rotation(*np.asarray(mounting_angles, dtype=float).tolist())
    return np.asarray(R_m @ v_dvl - cross(omega, r_dvl))


@functools.lru_cache(maxsize=16)
def _mounting_rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rzyx of a mounting's fixed angles, built once per mounting (read-only)."""
    R = Rzyx(roll, pitch, yaw)
    R.flags.writeable = False
    return R


def cross(a: Vec3, b: Vec3) -> np.ndarray:
    """a x b of two 3-vectors: np.cross's products and differences, on floats (np.cross
    spends its time in setup for three components)."""
    a0, a1, a2 = np.asarray(a, dtype=float).tolist()
    b0, b1, b2 = np.asarray(b, dtype=float).tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def mahalanobis_squared(innovation: np.ndarray, S: np.ndarray) -> float:
    """d^2 = nu^T S^-1 nu, the innovation's squared Mahalanobis distance."""
    return float(innovation @ np.linalg.solve(S, innovation))


def sensor_value(m: AnyMeasurement) -> tuple[float, ...]:
    """The values a freeze would repeat, per message type."""
    if isinstance(m, HipapFix):
        return (m.north, m.east)
    if isinstance(m, GpsFix):
        return (m.north, m.east)
    if isinstance(m, DepthReading):
        return (m.depth,)
    if isinstance(m, ImuReading):
        return (m.heading, m.r)
    if isinstance(m, DvlReading):  # bottom track, or water track without bottom lock
        return (m.u_b, m.v_b, m.w_b) if m.bottom_lock else (m.u_w, m.v_w, m.w_w)
    raise TypeError(f"unknown measurement type {type(m).__name__}")


@dataclass
class _Track:
    timeout: float
    freeze_samples: int
    last_valid_arrival: float | None = None
    last_value: tuple[float, ...] | None = None
    repeats: int = 0
    frozen: bool = False


class SensorHealth:
    """Timeout and freeze detection for every sensor named in the configuration.

    A sensor is *lost* when no valid message arrived for `timeout` seconds (counted from the
    first call, so a sensor that never speaks is lost too), and *frozen* when `freeze_samples`
    valid messages in a row carried exactly the same value (a real sensor's noise never
    repeats to the last bit; a stuck one does, and keeps its validity flag).
    """

    def __init__(
        self,
        sensors: tuple[SensorMounting, ...],
        timeout_periods: float,
        timeout_min: float,
        freeze_samples: dict[str, int],
        detect_timeout: bool = True,
        detect_freeze: bool = True,
    ) -> None:
        self.detect_timeout = detect_timeout
        self.detect_freeze = detect_freeze
        self._t0: float | None = None
        self._tracks = {
            s.name: _Track(
                timeout=max(timeout_min, timeout_periods / s.rate),
                freeze_samples=freeze_samples.get(s.kind, 10),
            )
            for s in sensors
        }

    @property
    def names(self) -> list[str]:
        return list(self._tracks)

    def observe(self, m: AnyMeasurement) -> None:
        """Record one message (call for every message, valid or not, in arrival order)."""
        track = self._tracks.get(m.sensor)
        if track is None or not m.valid:
            return
        track.last_valid_arrival = m.t_arrival
        value = sensor_value(m)
        track.repeats = track.repeats + 1 if value == track.last_value else 0
        track.last_value = value
        track.frozen = self.detect_freeze and track.repeats + 1 >= track.freeze_samples

    def is_frozen(self, name: str) -> bool:
        track = self._tracks.get(name)
        return track is not None and track.frozen

    def start(self, t: float) -> None:
        """The time from which a sensor that never spoke counts as lost."""
        self._t0 = t

    def started_at(self, t: float) -> float:
        return self._t0 if self._t0 is not None else t

    def timeout_of(self, name: str) -> float:
        """s without a valid message before the sensor counts as lost."""
        return self._tracks[name].timeout

    def is_lost(self, name: str, t: float) -> bool:
        track = self._tracks.get(name)
        if track is None or not self.detect_timeout:
            return False
        since = track.last_valid_arrival
        if since is None:
            since = self._t0 if self._t0 is not None else t
        return t - since > track.timeout

    def seconds_since_valid(self, name: str, t: float) -> float:
        track = self._tracks.get(name)
        if track is None or track.last_valid_arrival is None:
            return math.inf
        return t - track.last_valid_arrival
