"""The 6-DOF ROV plant, term by term as in the book (thesis eq. 3.17-3.18; Fossen 2011).

This is the readable oracle: one function per term, small numpy arrays. The fast path
(kernel.py) computes the same numbers in compiled scalar code and is tested against this.

    eta_dot = J(eta) nu                                                         (3.17)
    M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r
        + D_L nu_r + D_NL(nu_r) nu_r + g(eta) = tau + tau_umbilical + tau_wave  (3.18, 3.2)

with nu_r = nu - nu_c (3.10). Assumptions about the water:
- The current is constant in NED over a step (the caller holds it). Its BODY expression
  nu_c = [R^T v_c; 0] then changes when the vehicle turns: nu_c_dot = [-S(omega) R^T v_c; 0]
  (from R_dot = R S(omega)), so M_A nu_r_dot = M_A nu_dot - M_A nu_c_dot and the term
  M_A nu_c_dot appears on the right-hand side ("current_inertia" in the breakdown).
- The current is irrotational: no angular part in nu_c.
- Waves: linear (Airy) deep-water particle kinematics at the vehicle's origin. The particle
  velocity v_w adds to the current: nu_c = [R^T (v_c + v_w); 0] in nu_r (drag, C_A). Its
  BODY derivative is -S(omega) nu_c1 + R^T a_w with a_w the local particle acceleration
  made the fluid's material acceleration Du/Dt = a_w + (v_w . grad) v_w (Morison's
  inertia term). The R^T Du/Dt part acts through added mass and, with the Froude-Krylov
  force rho V Du/Dt at the CoB, makes tau_wave = (rho V + M_A) [R^T Du/Dt; 0] (+ the
  Froude-Krylov moment); the -S(omega) part is the "current_inertia" term. The convective
  part is second order in the wave slope but not negligible near the surface: without it
  the mean of Du/Dt (-k U^2, upwards, the second-order pressure) is missing and a neutral
  vehicle at 3 m under 1 m, 5 s waves sinks by about 20 m in 40 s (found in testing).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from hilbench.frames import RHO_SEAWATER, ZERO3, J, Mat3, Mat6, Rzyx, Vec3, Vec6, skew

Vec = npt.NDArray[np.float64]


class WaveComponents(Protocol):
    """Wave components, each an array of equal length (one entry per component)."""

    amplitude: Vec  # m, a_i
    omega: Vec  # rad/s, omega_i
    k: Vec  # rad/m, wave number k_i
    direction: Vec  # rad from north, direction the component propagates towards, beta_i
    phase: Vec  # rad, phi_i


# --- inertia and Coriolis -----------------------------------------------------------------


def M_RB_from_mass(m: float, r_g: Vec3, I_b: Mat3) -> Mat6:
    """Rigid-body inertia matrix from mass, CoG and inertia about the origin (thesis eq. 3.9;
    Fossen 2011 ch. 3, M_RB about the body origin CO)."""
    S = skew(np.asarray(r_g, dtype=float))
    return np.block([[m * np.eye(3), -m * S], [m * S, np.asarray(I_b, dtype=float)]])


def coriolis_from_inertia(M: Mat6, nu: Vec6) -> Mat6:
    """C(nu) from a system inertia matrix (thesis eq. 3.6; Fossen 2011 eq. 3.46).

    C_RB(nu) = coriolis_from_inertia(M_RB, nu); C_A(nu_r) = coriolis_from_inertia(M_A, nu_r).
    """
    M11, M12, M21, M22 = M[:3, :3], M[:3, 3:], M[3:, :3], M[3:, 3:]
    nu1, nu2 = nu[:3], nu[3:]
    a = M11 @ nu1 + M12 @ nu2
    b = M21 @ nu1 + M22 @ nu2
    return np.block([[ZERO3, -skew(a)], [-skew(a), -skew(b)]])


def coriolis_rigid_body_newton_euler(m: float, r_g: Vec3, I_b: Mat3, nu: Vec6) -> Vec6:
    """C_RB(nu) nu written out from the Newton-Euler equations about the origin
    (Fossen 2011 ch. 3, about CO): the check that eq. 3.6 has its signs right.

    force:  m [omega x v + omega x (omega x r_g)]
    moment: omega x (I_b omega) + m r_g x (omega x v)
    """
    v, w = nu[:3], nu[3:]
    force = m * (np.cross(w, v) + np.cross(w, np.cross(w, r_g)))
    moment = np.cross(w, I_b @ w) + m * np.cross(r_g, np.cross(w, v))
    return np.concatenate([force, moment])


# --- damping ------------------------------------------------------------------------------


def damping_linear(D_L: Mat6, nu_r: Vec6) -> Vec6:
    """D_L nu_r (thesis eq. 3.11)."""
    return D_L @ nu_r


def D_NL_matrix(d: Vec6, nu_r: Vec6) -> Mat6:
    """D_NL(nu_r) = diag(d_i |nu_r,i|) (thesis eq. A.3)."""
    return np.diag(d * np.abs(nu_r))


def damping_nonlinear(d: Vec6, nu_r: Vec6) -> Vec6:
    """D_NL(nu_r) nu_r (thesis eq. 3.11, A.3)."""
    return D_NL_matrix(d, nu_r) @ nu_r


def kirkeby_linear_damping(
    D_L: Mat6,
    d: Vec6,
    nu_r: Vec6,
    gain_surge: float = 0.8,
    decay_surge_forward: float = 2.0,
    decay_surge_reverse: float = 1.0,
    gain_sway: float = 0.5,
    decay_sway: float = 8.0,
) -> Vec6:
    """Kirkeby's linear damping force (thesis eq. A.5): exponentially fading in surge and sway
    so that only the quadratic part remains at speed; D_L nu_r in the other DOFs."""
    out = D_L @ nu_r
    u, v = nu_r[0], nu_r[1]
    decay = decay_surge_forward if u > 0 else decay_surge_reverse
    out[0] = gain_surge * d[0] * math.exp(-decay * u * u) * u
    out[1] = gain_sway * d[1] * math.exp(-decay_sway * v * v) * v
    return out


# --- restoring ----------------------------------------------------------------------------


def restoring(eta: Vec6, W: float, B: float, r_g: Vec3, r_b: Vec3) -> Vec6:
    """g(eta) for CoG and CoB anywhere (Fossen 2011 eq. 4.6; thesis eq. 3.12 is the case
    x_g = y_g = x_b = y_b = 0)."""
    phi, theta = eta[3], eta[4]
    sphi, cphi, sth, cth = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    xg, yg, zg = r_g
    xb, yb, zb = r_b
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


def submerged_fraction(depth: float, height: float) -> float:
    """Fraction of the hull below the surface, the hull a box of the given height centred on
    the origin at the given depth (1 when fully submerged; height 0: always 1).

    The thesis's plant is always submerged; this lets a positively buoyant vehicle float
    at the surface (after a power loss, say) instead of rising out of the water. The CoB
    stays where it is and the surface is flat (waves do not change the fraction).
    """
    if height <= 0.0:
        return 1.0
    return min(1.0, max(0.0, (depth + 0.5 * height) / height))


def restoring_from_forces(eta: Vec6, W: float, B: float, r_g: Vec3, r_b: Vec3) -> Vec6:
    """g(eta) = -[f_g + f_b; r_g x f_g + r_b x f_b] with the weight and buoyancy rotated into
    BODY (Fossen 2011 ch. 4): the derivation behind eq. 4.6, kept as its check."""
    R = Rzyx(eta[3], eta[4], eta[5])
    f_g = R.T @ np.array([0.0, 0.0, W])
    f_b = -R.T @ np.array([0.0, 0.0, B])
    return -np.concatenate([f_g + f_b, np.cross(r_g, f_g) + np.cross(r_b, f_b)])


# --- current and waves --------------------------------------------------------------------


def current_body(eta: Vec6, current_ned: Vec3) -> Vec6:
    """nu_c: the current's velocity in BODY, irrotational (thesis eq. 3.10)."""
    R = Rzyx(eta[3], eta[4], eta[5])
    return np.concatenate([R.T @ np.asarray(current_ned, dtype=float), np.zeros(3)])


def current_body_derivative(nu: Vec6, nu_c: Vec6) -> Vec6:
    """d/dt nu_c for a current constant in NED: [-S(omega) nu_c1; 0] (from R_dot = R S(omega))."""
    return np.concatenate([-np.cross(nu[3:], nu_c[:3]), np.zeros(3)])


def wave_kinematics(
    waves: WaveComponents, t: float, north: float, east: float, depth: float
) -> tuple[Vec3, Vec3]:
    """Linear deep-water wave particle velocity and acceleration in NED at a point.

    theta_i = omega_i t - k_i (N cos beta_i + E sin beta_i) + phi_i; with decay
    e_i = exp(-k_i d) at depth d (positive down), along beta_i horizontally:
    velocity omega a e cos theta, acceleration -omega^2 a e sin theta; vertical (down):
    velocity omega a e sin theta, acceleration omega^2 a e cos theta.
    """
    a, w, k, beta = waves.amplitude, waves.omega, waves.k, waves.direction
    theta = w * t - k * (north * np.cos(beta) + east * np.sin(beta)) + waves.phase
    e = a * np.exp(-k * max(depth, 0.0))
    horizontal_v = w * e * np.cos(theta)
    horizontal_a = -(w**2) * e * np.sin(theta)
    velocity = np.array(
        [
            np.sum(horizontal_v * np.cos(beta)),
            np.sum(horizontal_v * np.sin(beta)),
            np.sum(w * e * np.sin(theta)),
        ]
    )
    acceleration = np.array(
        [
            np.sum(horizontal_a * np.cos(beta)),
            np.sum(horizontal_a * np.sin(beta)),
            np.sum(w**2 * e * np.cos(theta)),
        ]
    )
    return velocity, acceleration


def wave_convective_acceleration(
    waves: WaveComponents, t: float, north: float, east: float, depth: float
) -> Vec3:
    """(v_w . grad) v_w in NED: the convective part of the particle's material acceleration.

    Per component, with U = omega a e^{-k d}: dv/dN = k U cos(beta) [s cos(beta),
    s sin(beta), -c], dv/dE = k U sin(beta) [same], dv/dd = -k v (s, c: sin, cos theta).
    """
    a, w, k, beta = waves.amplitude, waves.omega, waves.k, waves.direction
    theta = w * t - k * (north * np.cos(beta) + east * np.sin(beta)) + waves.phase
    U = w * a * np.exp(-k * max(depth, 0.0))
    s, c = np.sin(theta), np.cos(theta)
    shape = np.stack([s * np.cos(beta), s * np.sin(beta), -c])  # (3, n)
    v_i = U * np.stack([c * np.cos(beta), c * np.sin(beta), s])  # (3, n)
    gradient = np.stack(
        [
            (shape * (k * U * np.cos(beta))).sum(axis=1),  # d v / d north
            (shape * (k * U * np.sin(beta))).sum(axis=1),  # d v / d east
            (-k * v_i).sum(axis=1),  # d v / d down
        ],
        axis=1,
    )
    velocity, _ = wave_kinematics(waves, t, north, east, depth)
    return gradient @ velocity


def wave_force(
    M_A: Mat6, displaced_volume: float, r_b: Vec3, a_w_body: Vec3, rho: float = RHO_SEAWATER
) -> Vec6:
    """tau_wave: Froude-Krylov rho V a_w (at the CoB) plus added mass M_A [a_w; 0], a_w the
    particle's material acceleration in BODY."""
    a6 = np.concatenate([a_w_body, np.zeros(3)])
    f_fk = rho * displaced_volume * np.asarray(a_w_body)
    return M_A @ a6 + np.concatenate([f_fk, np.cross(r_b, f_fk)])


# --- the whole right-hand side ------------------------------------------------------------

CurrentProfile = tuple[Vec, Vec]  # depths (n,), NED currents (n, 3)
# tau_umbilical(eta, nu, current_ned, ship_ne, current_profile) (environment/umbilical.py)
UmbilicalForce = Callable[[Vec6, Vec6, Vec3, tuple[float, float], CurrentProfile | None], Vec6]


@dataclass(frozen=True)
class PlantModel:
    """Everything the derivative needs, in SI, after any model uncertainty is applied."""

    M_RB: Mat6
    M_A: Mat6
    D_L: Mat6
    D_NL: Vec6  # coefficients d_i
    W: float
    B: float
    r_g: Vec3
    r_b: Vec3
    displaced_volume: float
    kirkeby: tuple[float, float, float, float, float] | None = None  # A.5 constants, or None
    height: float = 0.0  # m, hull height for submerged_fraction; 0: always fully submerged
    umbilical: UmbilicalForce | None = None

    @property
    def M(self) -> Mat6:
        return self.M_RB + self.M_A


def force_terms(
    model: PlantModel,
    x: Vec,
    t: float,
    tau: Vec6,
    current_ned: Vec3,
    waves: WaveComponents | None = None,
    ship_ne: tuple[float, float] = (0.0, 0.0),
    current_profile: CurrentProfile | None = None,
) -> dict[str, Vec6]:
    """Every force on the vehicle at state x = [eta, nu] (BODY, on the right-hand side of
    eq. 3.18), such that (M_RB + M_A) nu_dot = sum of all of them."""
    eta, nu = x[:6], x[6:]
    nu_c = current_body(eta, current_ned)
    R = Rzyx(eta[3], eta[4], eta[5])
    tau_wave = np.zeros(6)
    nu_w = np.zeros(6)
    if waves is not None and len(waves.amplitude) > 0:
        v_w, a_w = wave_kinematics(waves, t, eta[0], eta[1], eta[2])
        a_w = a_w + wave_convective_acceleration(waves, t, eta[0], eta[1], eta[2])  # Du/Dt
        nu_w[:3] = R.T @ v_w
        tau_wave = wave_force(model.M_A, model.displaced_volume, model.r_b, R.T @ a_w)
    nu_r = nu - nu_c - nu_w
    if model.kirkeby is None:
        linear = damping_linear(model.D_L, nu_r)
    else:
        linear = kirkeby_linear_damping(model.D_L, model.D_NL, nu_r, *model.kirkeby)
    tau_umbilical = (
        np.zeros(6)
        if model.umbilical is None
        else model.umbilical(eta, nu, current_ned, ship_ne, current_profile)
    )
    terms = {
        "thrust": np.asarray(tau, dtype=float).copy(),
        "damping_linear": -linear,
        "damping_nonlinear": -damping_nonlinear(model.D_NL, nu_r),
        "coriolis_rigid_body": -coriolis_from_inertia(model.M_RB, nu) @ nu,
        "coriolis_added_mass": -coriolis_from_inertia(model.M_A, nu_r) @ nu_r,
        "restoring": -restoring(
            eta, model.W, model.B * submerged_fraction(eta[2], model.height), model.r_g, model.r_b
        ),
        "umbilical": tau_umbilical,
        "waves": tau_wave,
        "current_inertia": model.M_A @ current_body_derivative(nu, nu_c + nu_w),
    }
    terms["environment_total"] = sum(
        (v for name, v in terms.items() if name != "thrust"), start=np.zeros(6)
    )
    return terms


def derivatives(
    model: PlantModel,
    x: Vec,
    t: float,
    tau: Vec6,
    current_ned: Vec3,
    waves: WaveComponents | None = None,
    ship_ne: tuple[float, float] = (0.0, 0.0),
    current_profile: CurrentProfile | None = None,
) -> tuple[Vec, dict[str, Vec6]]:
    """x_dot = [J(eta) nu; M^-1 (sum of forces)] (thesis eq. 3.17-3.18) and the forces."""
    terms = force_terms(model, x, t, tau, current_ned, waves, ship_ne, current_profile)
    nu_dot = np.linalg.solve(model.M, terms["thrust"] + terms["environment_total"])
    eta_dot = J(x[:6]) @ x[6:]
    return np.concatenate([eta_dot, nu_dot]), terms


def rk4_step(
    model: PlantModel,
    x: Vec,
    t: float,
    h: float,
    tau: Vec6,
    current_ned: Vec3,
    waves: WaveComponents | None = None,
    ship_ne: tuple[float, float] = (0.0, 0.0),
    current_profile: CurrentProfile | None = None,
) -> tuple[Vec, dict[str, Vec6]]:
    """One classical Runge-Kutta step, inputs held over the step; forces at the step start."""
    args = (tau, current_ned, waves, ship_ne, current_profile)
    k1, terms = derivatives(model, x, t, *args)
    k2, _ = derivatives(model, x + 0.5 * h * k1, t + 0.5 * h, *args)
    k3, _ = derivatives(model, x + 0.5 * h * k2, t + 0.5 * h, *args)
    k4, _ = derivatives(model, x + h * k3, t + h, *args)
    return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4), terms
