"""Heading: a complementary filter of compass and gyro, with a yaw model for when both go.

    psi_dot = r_gyro + (psi_compass - psi) / T_c

(the compass is trusted at low frequency, the gyro at high: Fossen 2011 section 11.3.1's
complementary filter idea, here as a fixed-gain first-order blend). The filter runs at the
IMU's measurement time t and is carried to now with the yaw rate, so the 20 ms IMU latency
is not seen as a heading error. Heading is kept continuous (no 2 pi jump), so the controller
never turns the long way round.

For a frozen or lost IMU there is no second heading reference on board (Minerva): the
heading then runs open loop on the yaw model I_z r_dot + (d_l + d_nl |r|) r = N + b_N
(thesis eq. 3.18, yaw row, Coriolis neglected), whose disturbance moment b_N was learnt from
the gyro while it worked.
"""

from __future__ import annotations

import math

import numpy as np

from hilbench.frames import Mat3, Rzyx, Vec3, wrap_pi
from hilbench.sensors.messages import ImuReading


def body_attitude(m: ImuReading, R_bs: Mat3) -> tuple[float, float, float]:
    """(roll, pitch, heading) of BODY from the IMU's sensor-frame attitude: R_nb = R_ns R_bs^T."""
    R_nb = Rzyx(m.roll, m.pitch, m.heading) @ R_bs.T
    pitch = -math.asin(max(-1.0, min(1.0, float(R_nb[2, 0]))))
    roll = math.atan2(float(R_nb[2, 1]), float(R_nb[2, 2]))
    heading = math.atan2(float(R_nb[1, 0]), float(R_nb[0, 0]))
    return roll, pitch, heading


class HeadingFilter:
    def __init__(self, I_z: float, d_l: float, d_nl: float, T_c: float, T_r: float) -> None:
        self.I_z, self.d_l, self.d_nl = I_z, d_l, d_nl
        self.T_c, self.T_r = T_c, T_r
        self.psi = math.nan  # rad, continuous, at time t_psi
        self.t_psi = 0.0
        self.r_gyro = 0.0  # rad/s, body, last sample
        self.r_f = 0.0  # rad/s, low-passed gyro
        self.r_model = 0.0  # rad/s, yaw model
        self.b_N = 0.0  # N m, learnt disturbance moment
        self.roll = 0.0
        self.pitch = 0.0
        self.omega: Vec3 = np.zeros(3)  # rad/s, body rates
        self.t_imu = -math.inf

    @property
    def known(self) -> bool:
        return not math.isnan(self.psi)

    def update(self, m: ImuReading, R_bs: Mat3) -> None:
        """Fuse one usable IMU message at its measurement time."""
        roll, pitch, heading = body_attitude(m, R_bs)
        omega = R_bs @ np.array([m.p, m.q, m.r], dtype=float)
        self.roll, self.pitch, self.omega = roll, pitch, omega
        dt = m.t - self.t_imu
        if not self.known:
            self.psi, self.t_psi = heading, m.t
        else:
            self.psi += self.r_gyro * (m.t - self.t_psi)  # gyro from the last sample to t
            self.t_psi = m.t
            k = 1.0 - math.exp(-max(dt, 0.0) / self.T_c)
            self.psi += k * wrap_pi(heading - self.psi)
        self.r_gyro = float(omega[2])
        k_r = 1.0 if self.T_r <= 0 else 1.0 - math.exp(-max(min(dt, 1.0), 0.0) / self.T_r)
        self.r_f += k_r * (self.r_gyro - self.r_f)
        self.t_imu = m.t

    def predict(self, t: float, dt: float, N: float, imu_usable: bool) -> None:
        """Carry the yaw model over dt (moment N from the allocation) and, without a usable
        IMU, the heading itself."""
        r = self.r_model
        r_dot = (N + self.b_N - (self.d_l + self.d_nl * abs(r)) * r) / self.I_z
        self.r_model = r + r_dot * dt
        if imu_usable:
            # second-order complementary correction of the model by the gyro, 0.2 rad/s poles
            omega_b = 0.2
            e = self.r_f - self.r_model
            self.r_model += min(1.0, 2.0 * omega_b * dt) * e
            self.b_N += self.I_z * omega_b**2 * dt * e
        elif self.known:
            self.psi += self.r_model * (t - self.t_psi)
            self.t_psi = t
            self.r_f = self.r_model

    def heading_at(self, t: float) -> float:
        """The continuous heading carried from the filter's time to t."""
        return self.psi + self.r_f * (t - self.t_psi)

    @property
    def yaw_rate(self) -> float:
        return self.r_f
