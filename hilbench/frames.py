"""Shared conventions: NED and BODY frames, J(eta), rotations, angle helpers.

eta = [north, east, down, roll, pitch, yaw] in NED; nu = [u, v, w, p, q, r] in BODY
(thesis section 3.1.2; Fossen 2011 ch. 2). SI units and radians inside; degrees only at the
user boundary (YAML, reports).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

Vec3 = npt.NDArray[np.float64]
Vec6 = npt.NDArray[np.float64]
Mat3 = npt.NDArray[np.float64]
Mat6 = npt.NDArray[np.float64]

ZERO3: Mat3 = np.zeros((3, 3))
G = 9.81  # m/s^2, as used throughout the thesis
RHO_SEAWATER = 1025.0  # kg/m^3
P_ATM = 101_325.0  # Pa


def skew(k: Vec3) -> Mat3:
    """Cross-product operator S(k), S(k) a = k x a (thesis eq. 3.6; Fossen eq. 2.9)."""
    return np.array(
        [
            [0.0, -k[2], k[1]],
            [k[2], 0.0, -k[0]],
            [-k[1], k[0], 0.0],
        ]
    )


def Rzyx(phi: float, theta: float, psi: float) -> Mat3:
    """Rotation BODY -> NED, zyx convention (upper-left block of thesis eq. 3.3)."""
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    cpsi, spsi = math.cos(psi), math.sin(psi)
    return np.array(
        [
            [cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth],
            [spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi],
            [-sth, cth * sphi, cth * cphi],
        ]
    )


def Tzyx(phi: float, theta: float) -> Mat3:
    """Euler-angle rate transform (lower-right block of thesis eq. 3.3).

    Singular at theta = +-90 deg; callers guard against that (see sim error handling).
    """
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, tth = math.cos(theta), math.tan(theta)
    return np.array(
        [
            [1.0, sphi * tth, cphi * tth],
            [0.0, cphi, -sphi],
            [0.0, sphi / cth, cphi / cth],
        ]
    )


def J(eta: Vec6) -> Mat6:
    """Kinematic transformation J(eta), eta_dot = J(eta) nu (thesis eq. 3.3, 3.17)."""
    out = np.zeros((6, 6))
    out[:3, :3] = Rzyx(eta[3], eta[4], eta[5])
    out[3:, 3:] = Tzyx(eta[3], eta[4])
    return out


def wrap_pi(angle: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def wrap_2pi(angle: float) -> float:
    """Wrap an angle to [0, 2 pi) (compass heading)."""
    return angle % (2.0 * math.pi)


def deg(rad: float) -> float:
    return math.degrees(rad)


def rad(degrees: float) -> float:
    return math.radians(degrees)


def ned_from_body(eta: Vec6, r_body: Vec3) -> Vec3:
    """NED position of a point fixed at r_body (lever arm) on the vehicle."""
    return np.asarray(eta[:3]) + Rzyx(eta[3], eta[4], eta[5]) @ np.asarray(r_body)
