"""Sensor mounting corrections: from the sensor's point and frame to the body origin.

Lever arms and rotations as in Fossen 2011 section 2.2 (a point fixed at r on the body moves
with v + omega x r, and sits at eta_1 + R(Theta) r in NED); the mounting data come only from
`SensorMounting` (the installation data a real system is given).
"""

from __future__ import annotations

import numpy as np

from hilbench.control.contract import SensorMounting
from hilbench.frames import Mat3, Rzyx, Vec3
from hilbench.sensors.messages import DvlReading


class Mount:
    """One sensor's lever arm r (BODY) and rotation R_bs (sensor frame to BODY)."""

    def __init__(self, mounting: SensorMounting | None) -> None:
        if mounting is None:
            self.r: Vec3 = np.zeros(3)
            self.R_bs: Mat3 = np.eye(3)
        else:
            self.r = np.asarray(mounting.position, dtype=float)
            self.R_bs = Rzyx(*(float(a) for a in mounting.orientation))

    def origin_position(self, point_ned: Vec3, R_nb: Mat3) -> Vec3:
        """Body origin from the NED position of the mounted point: p = p_s - R r."""
        return np.asarray(point_ned, dtype=float) - R_nb @ self.r

    def body_velocity(self, v_sensor: Vec3, omega: Vec3) -> Vec3:
        """Body-origin velocity from the sensor's own: nu_1 = R_bs v_s - omega x r."""
        return self.R_bs @ np.asarray(v_sensor, dtype=float) - np.cross(omega, self.r)


def dvl_bottom(m: DvlReading) -> Vec3 | None:
    """Bottom-track velocity in the DVL frame, or None without bottom lock."""
    if not m.bottom_lock:
        return None
    v = np.array([m.u_b, m.v_b, m.w_b], dtype=float)
    return None if np.isnan(v).any() else v


def dvl_water(m: DvlReading) -> Vec3 | None:
    """Water-track velocity in the DVL frame (through the water), or None."""
    v = np.array([m.u_w, m.v_w, m.w_w], dtype=float)
    return None if np.isnan(v).any() else v
