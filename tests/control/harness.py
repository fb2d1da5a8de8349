"""A compact closed loop for testing the reference DP system before hilbench.sim exists.

Plant: Minerva, Kirkeby master model (thesis A.1.1: M_RB A.1, M_A A.2, D_NL A.3, D_L A.4,
net buoyancy 5 N, r_G = [0, 0, 0.12], r_B = [0, 0, -0.15]), 6 DOF, thesis eq. 3.17-3.18 with
an irrotational current, RK4 at 0.05 s. Thrusters: the Minerva layout of issue #3 (its thrust
configuration matrix reproduced from positions and directions), bollard thrust = T_max c|c|
(docs/thrusters.md: the command is a shaft-speed command, n = c n_max) behind a first-order
lag. Sensors: HiPAP
1 Hz (0.2 m, 1 s delay), DVL 5 Hz (mounted rotated -45 deg at [-0.79, 0, -0.10]), pressure
5 Hz, IMU 10 Hz; noise from a seeded generator.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlSystem,
    NominalModel,
    OperatorCommand,
    SensorMounting,
    ThrusterInfo,
)
from hilbench.frames import P_ATM, RHO_SEAWATER, G, J, Rzyx, skew, wrap_2pi
from hilbench.sensors.messages import (
    AnyMeasurement,
    DepthReading,
    DvlReading,
    HipapFix,
    ImuReading,
)

M_RB = np.array(
    [
        [460, 0, 0, 0, 55.2, 0],
        [0, 460, 0, -55.2, 0, 0],
        [0, 0, 460, 0, 0, 0],
        [0, -55.2, 0, 111.9, 0, 0],
        [55.2, 0, 0, 0, 110.6, 0],
        [0, 0, 0, 0, 0, 50.3],
    ],
    dtype=float,
)  # A.1
M_A = np.diag([293.0, 302.0, 326.0, 52.0, 52.0, 57.0])  # A.2
D_NL = np.array([292.0, 584.0, 635.0, 84.0, 148.0, 1.0])  # A.3
D_L = np.diag([29.0, 41.0, 254.0, 34.0, 59.0, 0.2])  # A.4
MASS = 460.0
W = MASS * G
B = W + 5.0  # "Buoyancy: 5 N": net positive buoyancy
R_G = np.array([0.0, 0.0, 0.12])
R_B = np.array([0.0, 0.0, -0.15])


def minerva_nominal() -> NominalModel:
    return NominalModel("minerva-kirkeby-master", M_RB, M_A, D_L, D_NL, W, B, R_G, R_B)


def minerva_thrusters() -> tuple[ThrusterInfo, ...]:
    """fixtures/propulsion/minerva.yaml (issue #3): 1 lateral, 2-3 vertical, 4-5 aft ~10 deg."""
    a = math.radians(10.0)
    ca, sa = math.cos(a), math.sin(a)
    return (
        ThrusterInfo("1", np.array([0.166, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), 317.5, 198.4),
        ThrusterInfo("2", np.array([0.0, 0.2, 0.0]), np.array([0.0, 0.0, 1.0]), 350.2, 218.8),
        ThrusterInfo("3", np.array([0.0, -0.2, 0.0]), np.array([0.0, 0.0, 1.0]), 350.2, 218.8),
        ThrusterInfo("4", np.array([-0.51, -0.25, 0.0]), np.array([ca, -sa, 0.0]), 350.2, 218.8),
        ThrusterInfo("5", np.array([-0.51, 0.25, 0.0]), np.array([ca, sa, 0.0]), 350.2, 218.8),
    )


R_HIPAP = np.array([0.0, 0.0, -0.4])
R_DVL = np.array([-0.79, 0.0, -0.10])
DVL_ANGLES = np.array([0.0, 0.0, math.radians(-45.0)])
R_PRESSURE = np.array([0.3, 0.0, 0.0])


def minerva_sensors() -> tuple[SensorMounting, ...]:
    z3 = np.zeros(3)
    return (
        SensorMounting("hipap", "hipap", R_HIPAP, z3, 1.0),
        SensorMounting("dvl", "dvl", R_DVL, DVL_ANGLES, 5.0),
        SensorMounting("pressure", "pressure", R_PRESSURE, z3, 5.0),
        SensorMounting("imu", "imu", z3, z3, 10.0),
    )


def minerva_config(parameters: dict | None = None, period: float = 0.1) -> ControlConfig:
    return ControlConfig(
        minerva_nominal(),
        minerva_thrusters(),
        minerva_sensors(),
        period,
        parameters=parameters or {},
    )


# SF 30k, Berg (thesis A.3): A.21, A.22, A.23, A.24; net buoyancy 209.4 N. The CoB is put on
# the z axis above the CoG (A.3 prints z up; the x/y offsets would trim it 12 deg nose up,
# see fixtures/vessels/sf30k-berg.yaml), so the harness vehicle floats level.
SF30K_M_RB = np.array(
    [
        [1862.9, 0, 0, 0, 0, 0],
        [0, 1862.9, 0, 0, 0, 0],
        [0, 0, 1862.9, 0, 0, 0],
        [0, 0, 0, 525.4, 1.4, 33.4],
        [0, 0, 0, 1.4, 794.2, 2.6],
        [0, 0, 0, 33.4, 2.6, 691.2],
    ]
)
SF30K_M_A = np.array(
    [
        [779.8, -68.8, -103.3, 8.5, -165.5, -7.8],
        [-68.8, 1222.0, 51.3, 409.4, -5.8, 62.7],
        [-103.3, 51.3, 3659.9, 6.1, -386.4, 10.8],
        [8.5, 409.4, 6.1, 534.9, -10.0, 21.0],
        [-165.5, -5.8, -386.4, -10.0, 842.7, -1.1],
        [-7.8, 62.7, 10.8, 21.0, -1.1, 224.3],
    ]
)


def sf30k_nominal() -> NominalModel:
    W30 = 1862.9 * G
    return NominalModel(
        "sf30k-berg",
        SF30K_M_RB,
        SF30K_M_A,
        np.diag([74.8, 69.5, 728.4, 268.8, 309.8, 105.0]),
        np.array([748.2, 992.5, 1821.0, 672.0, 774.4, 523.3]),
        W30,
        W30 + 209.4,
        np.zeros(3),
        np.array([0.0, 0.0, -0.3872]),
    )


def sf30k_thrusters() -> tuple[ThrusterInfo, ...]:
    """fixtures/propulsion/sf30k.yaml: four vectored horizontal at 45 deg, two vertical."""
    c = math.sqrt(0.5)
    horizontal = [
        ((0.85, 0.55), (c, -c)),
        ((0.85, -0.55), (c, c)),
        ((-0.85, 0.55), (c, c)),
        ((-0.85, -0.55), (c, -c)),
    ]
    out = [
        ThrusterInfo(str(i + 1), np.array([x, y, 0.2]), np.array([dx, dy, 0.0]), 683.4, 427.2)
        for i, ((x, y), (dx, dy)) in enumerate(horizontal)
    ]
    out += [
        ThrusterInfo(str(5 + i), np.array([x, 0.0, -0.4]), np.array([0.0, 0.0, 1.0]), 683.4, 427.2)
        for i, x in enumerate((0.55, -0.55))
    ]
    return tuple(out)


def sf30k_config(parameters: dict | None = None, period: float = 0.1) -> ControlConfig:
    return ControlConfig(
        sf30k_nominal(),
        sf30k_thrusters(),
        minerva_sensors(),
        period,
        parameters=parameters or {},
    )


# --- plant ---------------------------------------------------------------------------------


def coriolis(M: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """C(nu) from an inertia matrix (thesis eq. 3.6)."""
    a = M[:3, :3] @ nu[:3] + M[:3, 3:] @ nu[3:]
    b = M[3:, :3] @ nu[:3] + M[3:, 3:] @ nu[3:]
    C = np.zeros((6, 6))
    C[:3, 3:] = -skew(a)
    C[3:, :3] = -skew(a)
    C[3:, 3:] = -skew(b)
    return C


def restoring(eta: np.ndarray, v: NominalModel) -> np.ndarray:
    """g(eta), Fossen 2011 eq. 4.6 (thesis eq. 3.12 when CoG and CoB are on the z axis)."""
    phi, th = eta[3], eta[4]
    W, B = v.W, v.B
    xg, yg, zg = v.r_g
    xb, yb, zb = v.r_b
    sth, cth, sphi, cphi = math.sin(th), math.cos(th), math.sin(phi), math.cos(phi)
    return np.array(
        [
            (W - B) * sth,
            -(W - B) * cth * sphi,
            -(W - B) * cth * cphi,
            -(yg * W - yb * B) * cth * cphi + (zg * W - zb * B) * cth * sphi,
            (zg * W - zb * B) * sth + (xg * W - xb * B) * cth * cphi,
            -(xg * W - xb * B) * cth * sphi - (yg * W - yb * B) * sth,
        ]
    )


_M_INV: dict[int, tuple[NominalModel, np.ndarray]] = {}


def inverse_inertia(v: NominalModel) -> np.ndarray:
    """(M_RB + M_A)^-1, computed once per vessel (thesis eq. 3.4)."""
    hit = _M_INV.get(id(v))
    if hit is None or hit[0] is not v:
        hit = (v, np.linalg.inv(v.M_RB + v.M_A))
        _M_INV[id(v)] = hit
    return hit[1]


def plant_derivative(
    x: np.ndarray, tau: np.ndarray, current_ned: np.ndarray, v: NominalModel
) -> np.ndarray:
    """Thesis eq. 3.17-3.18 with nu_r = nu - nu_c (irrotational, constant current)."""
    eta, nu = x[:6], x[6:]
    R = Rzyx(eta[3], eta[4], eta[5])
    nu_c = np.concatenate([R.T @ current_ned, np.zeros(3)])
    nu_r = nu - nu_c
    damping = v.D_L @ nu_r + v.D_NL * np.abs(nu_r) * nu_r
    rhs = (
        tau - coriolis(v.M_RB, nu) @ nu - coriolis(v.M_A, nu_r) @ nu_r - damping - restoring(eta, v)
    )
    nu_dot = inverse_inertia(v) @ rhs
    return np.concatenate([J(eta) @ nu, nu_dot])


def rk4(
    x: np.ndarray, tau: np.ndarray, current: np.ndarray, h: float, v: NominalModel
) -> np.ndarray:
    k1 = plant_derivative(x, tau, current, v)
    k2 = plant_derivative(x + 0.5 * h * k1, tau, current, v)
    k3 = plant_derivative(x + 0.5 * h * k2, tau, current, v)
    k4 = plant_derivative(x + h * k3, tau, current, v)
    return x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


# --- sensors -------------------------------------------------------------------------------


@dataclass
class SensorSim:
    rng: np.random.Generator
    hipap_sigma: float = 0.2
    hipap_delay: float = 1.0
    hipap_outage: tuple[float, float] | None = None
    hipap_wild_points: dict[float, tuple[float, float]] = field(default_factory=dict)
    frozen: dict[str, float] = field(default_factory=dict)  # sensor -> time it freezes
    _last: dict[str, AnyMeasurement] = field(default_factory=dict)

    def hipap(self, t: float, eta: np.ndarray) -> HipapFix | None:
        if self.hipap_outage and self.hipap_outage[0] <= t < self.hipap_outage[1]:
            return None
        p = eta[:3] + Rzyx(*eta[3:]) @ R_HIPAP
        n, e = (
            p[0] + self.rng.normal(0, self.hipap_sigma),
            p[1] + self.rng.normal(0, self.hipap_sigma),
        )
        for tw, (dn, de) in self.hipap_wild_points.items():
            if abs(t - tw) < 1e-6:
                n, e = n + dn, e + de
        return HipapFix(
            "hipap",
            t,
            t + self.hipap_delay,
            True,
            "B01",
            n,
            e,
            n,
            e,
            float(p[2]),
            n,
            e,
            self.hipap_sigma,
            t,
        )

    def imu(self, t: float, eta: np.ndarray, nu: np.ndarray) -> ImuReading:
        psi = eta[5] + self.rng.normal(0, 0.007)
        turns = math.floor(psi / (2 * math.pi))
        return ImuReading(
            "imu",
            t,
            t + 0.01,
            True,
            wrap_2pi(psi),
            turns,
            psi - 2 * math.pi * turns,
            float(eta[3]),
            float(eta[4]),
            float(nu[3]),
            float(nu[4]),
            float(nu[5] + self.rng.normal(0, 0.005)),
        )

    def dvl(self, t: float, nu: np.ndarray) -> DvlReading:
        v_point = nu[:3] + np.cross(nu[3:], R_DVL)
        v = Rzyx(*DVL_ANGLES).T @ v_point + self.rng.normal(0, 0.004, 3)
        return DvlReading(
            "dvl", t, t + 0.05, True, True, *map(float, v), *map(float, v), altitude=20.0
        )

    def pressure(self, t: float, eta: np.ndarray) -> DepthReading:
        d = float((eta[:3] + Rzyx(*eta[3:]) @ R_PRESSURE)[2]) + self.rng.normal(0, 0.03)
        return DepthReading("pressure", t, t + 0.02, True, P_ATM + RHO_SEAWATER * G * d, d)

    def sample(self, t: float, k: int, eta: np.ndarray, nu: np.ndarray) -> list[AnyMeasurement]:
        """Messages measured at plant step k (0.05 s steps): IMU 10 Hz, DVL/pressure 5 Hz."""
        out: list[AnyMeasurement] = []
        if k % 2 == 0:
            out.append(self.imu(t, eta, nu))
        if k % 4 == 0:
            out += [self.dvl(t, nu), self.pressure(t, eta)]
        if k % 20 == 0:
            fix = self.hipap(t, eta)
            if fix is not None:
                out.append(fix)
        return [self.freeze(m) for m in out]

    def freeze(self, m: AnyMeasurement) -> AnyMeasurement:
        t_freeze = self.frozen.get(m.sensor)
        if t_freeze is None or m.t < t_freeze:
            self._last[m.sensor] = m
            return m
        old = self._last[m.sensor]
        return type(old)(**{**old.__dict__, "t": m.t, "t_arrival": m.t_arrival})


# --- loop ----------------------------------------------------------------------------------


@dataclass
class Run:
    t: np.ndarray
    eta: np.ndarray  # truth, N x 6 (control times)
    nu: np.ndarray
    eta_hat: np.ndarray
    modes: list[str]
    alarms: list[dict[str, bool]]
    signals: list[dict[str, float]]
    commands: list[dict[str, float]]

    def first_alarm(self, name: str, after: float = 0.0) -> float | None:
        for t, a in zip(self.t, self.alarms, strict=True):
            if t >= after and a.get(name, False):
                return float(t)
        return None

    def cmd_of(self, thruster_id: str) -> np.ndarray:
        return np.array([abs(c.get(thruster_id, 0.0)) for c in self.commands])

    def signal(self, name: str) -> np.ndarray:
        return np.array([s.get(name, math.nan) for s in self.signals])


def run(
    cs: ControlSystem,
    duration: float,
    *,
    config: ControlConfig | None = None,
    seed: int = 1,
    eta0: np.ndarray | None = None,
    current_ned: tuple[float, float, float] = (0.0, 0.0, 0.0),
    commands: list[tuple[float, OperatorCommand]] | None = None,
    thruster_loss: dict[str, float] | None = None,
    control_period: float = 0.1,
    sensors: Callable[[np.random.Generator], SensorSim] | None = None,
) -> Run:
    """Run the closed loop for `duration` s of simulated time."""
    rng = np.random.default_rng(seed)
    config = config or minerva_config(period=control_period)
    cs.reset(config)
    sim = sensors(rng) if sensors else SensorSim(rng)
    h = 0.05
    steps_per_control = round(control_period / h)
    x = np.zeros(12)
    x[:6] = eta0 if eta0 is not None else np.array([0.0, 0.0, 50.0, 0.0, 0.0, 0.0])
    current = np.asarray(current_ned, dtype=float)
    info = {th.id: th for th in config.thrusters}
    T6 = np.array(
        [
            np.concatenate([th.direction, np.cross(th.position, th.direction)])
            for th in config.thrusters
        ]
    ).T
    thrust = np.zeros(len(config.thrusters))
    cmd = {th.id: 0.0 for th in config.thrusters}
    pending: list[AnyMeasurement] = []
    pending_cmds = sorted(commands or [], key=lambda c: c[0])
    rec: dict[str, list] = {
        k: [] for k in ("t", "eta", "nu", "eta_hat", "mode", "alarms", "signals", "cmd")
    }
    n_steps = round(duration / h)
    lag = 1.0 - math.exp(-h / 0.15)
    for k in range(n_steps + 1):
        t = k * h
        pending += sim.sample(t, k, x[:6], x[6:])
        if k % steps_per_control == 0:
            arrived = sorted(
                (m for m in pending if m.t_arrival <= t + 1e-9), key=lambda m: m.t_arrival
            )
            pending = [m for m in pending if m.t_arrival > t + 1e-9]
            ops = tuple(c for tc, c in pending_cmds if tc <= t + 1e-9)
            pending_cmds = [(tc, c) for tc, c in pending_cmds if tc > t + 1e-9]
            out = cs.step(ControlInput(t, tuple(arrived), ops))
            cmd = out.thruster_commands
            for key, val in (
                ("t", t),
                ("eta", x[:6].copy()),
                ("nu", x[6:].copy()),
                ("eta_hat", out.status.eta_hat.copy()),
                ("mode", out.status.mode),
                ("alarms", dict(out.status.alarms)),
                ("signals", dict(out.status.signals)),
                ("cmd", dict(cmd)),
            ):
                rec[key].append(val)
        target = np.array(
            [
                0.0
                if thruster_loss and tid in thruster_loss and t >= thruster_loss[tid]
                else (info[tid].max_thrust_forward if c >= 0 else info[tid].max_thrust_reverse)
                * c
                * abs(c)
                for tid, c in ((th.id, cmd.get(th.id, 0.0)) for th in config.thrusters)
            ]
        )
        thrust += lag * (target - thrust)
        x = rk4(x, T6 @ thrust, current, h, config.vessel)
    return Run(
        np.array(rec["t"]),
        np.array(rec["eta"]),
        np.array(rec["nu"]),
        np.array(rec["eta_hat"]),
        rec["mode"],
        rec["alarms"],
        rec["signals"],
        rec["cmd"],
    )
