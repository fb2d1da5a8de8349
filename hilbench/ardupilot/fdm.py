"""The vehicle's state as ArduPilot's JSON interface wants it (see json_codec).

ArduPilot simulates its own IMU, compass, barometer and GPS from this truth, so what is
sent is exact kinematics: the sensors (and their SIM_* faults) live on the autopilot side.
"""

from __future__ import annotations

import math

import numpy as np

from hilbench.ardupilot.json_codec import FdmReply
from hilbench.frames import G, Rzyx, Vec3, Vec6
from hilbench.sensors.truth import VehicleTruth

G_NED: Vec3 = np.array([0.0, 0.0, G])  # gravity in NED (down is positive)


Quaternion = tuple[float, float, float, float]


def quaternion_from_euler(phi: float, theta: float, psi: float) -> Quaternion:
    """Unit quaternion [w, x, y, z] of Rzyx(phi, theta, psi): q = q_z(psi) q_y(theta) q_x(phi).

    Fossen 2011 eq. 2.83 composed from the three elementary rotations; w >= 0.
    """
    cr, sr = math.cos(phi / 2), math.sin(phi / 2)
    cp, sp = math.cos(theta / 2), math.sin(theta / 2)
    cy, sy = math.cos(psi / 2), math.sin(psi / 2)
    w = cr * cp * cy + sr * sp * sy
    x = sr * cp * cy - cr * sp * sy
    y = cr * sp * cy + sr * cp * sy
    z = cr * cp * sy - sr * sp * cy
    s = 1.0 if w >= 0.0 else -1.0  # q and -q are the same rotation; keep one
    return (s * w, s * x, s * y, s * z)


def acceleration_ned(eta: Vec6, nu: Vec6, nu_dot: Vec6) -> Vec3:
    """a^n = d/dt (R v) = R (v_dot + omega x v), NED treated as inertial (Fossen eq. 2.19)."""
    R = Rzyx(eta[3], eta[4], eta[5])
    v, omega = np.asarray(nu[:3]), np.asarray(nu[3:])
    return R @ (np.asarray(nu_dot[:3]) + np.cross(omega, v))


def specific_force_body(eta: Vec6, a_ned: Vec3) -> Vec3:
    """What an accelerometer at the body origin reads: f^b = R^T (a^n - g^n).

    At rest and level this is [0, 0, -g]: the sensor feels the support force, pointing up.
    """
    R = Rzyx(eta[3], eta[4], eta[5])
    return R.T @ (np.asarray(a_ned) - G_NED)


def downward_range(truth: VehicleTruth) -> float:
    """m, slant range along BODY z to a flat seabed: altitude / (cos phi cos theta).

    The seabed plane's slope is ignored (the seabed depth under the vehicle is used);
    0 when the vehicle is at or below the seabed, inf when tilted past 90 deg.
    """
    altitude = max(0.0, float(truth.seabed_depth) - float(truth.eta[2]))
    c = math.cos(float(truth.eta[3])) * math.cos(float(truth.eta[4]))
    return altitude / c if c > 0 else math.inf


def fdm_from_truth(truth: VehicleTruth, rangefinder: bool = False) -> FdmReply:
    """The JSON reply for one frame: time, body rates, specific force, NED pose and velocity.

    Position is NED from the home point; with home altitude 0 (the sea surface), its down
    component is the depth. rangefinder: also send `rng_1`, the downward range to the
    seabed, for ArduSub's SITL rangefinder (SURFTRAK mode).
    """
    eta, nu = np.asarray(truth.eta, dtype=float), np.asarray(truth.nu, dtype=float)
    R = Rzyx(eta[3], eta[4], eta[5])
    f_b = specific_force_body(eta, acceleration_ned(eta, nu, np.asarray(truth.nu_dot)))
    v_ned = R @ nu[:3]
    return FdmReply(
        timestamp=float(truth.t),
        gyro=(float(nu[3]), float(nu[4]), float(nu[5])),
        accel_body=(float(f_b[0]), float(f_b[1]), float(f_b[2])),
        position=(float(eta[0]), float(eta[1]), float(eta[2])),
        quaternion=quaternion_from_euler(eta[3], eta[4], eta[5]),
        velocity=(float(v_ned[0]), float(v_ned[1]), float(v_ned[2])),
        rng_1=downward_range(truth) if rangefinder else None,
    )
