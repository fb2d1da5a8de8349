"""Forces from the umbilical on the vehicle (thesis 3.1.8, eq. 3.13-3.15, A.6, A.11-A.12).

Two forms, both functions of the state (so they sit inside the derivative):

- Morison drag (eq. 3.13-3.15, A.6): the cable is a slender vertical pipe from the surface to
  the vehicle, its length approximated by the depth h (thesis 3.1.8). Each strip dz feels
  f_d = 1/2 rho d C_d |V_r| V_r (3.13), evaluated per BODY axis as eq. 3.15 writes it
  (|u_r| u_r, |v_r| v_r). The cable moves with the vehicle (thesis assumption), so
  V_r(z) = nu_1 - R^T v_c(z); with a uniform current the integral (3.14) is h |u_r| u_r.
  The vehicle carries the share a (0.5) of the drag. Heave is A.6's cable weight term
  1.2 w_cable h. Moments are r x F from the attachment point r (BODY, from the origin):
  eq. 3.15 and A.25 pair roll with the surge force, which r x F does not (a surge force on
  an arm above the origin pitches the vehicle); we follow r x F.
- Mooring form (eq. A.11-A.12): tau_cd = -K_cd (eta - eta_cd) with eta_cd the surface end
  (the ship's north/east, depth 0, level). Written as a generalised force
  tau = -J(eta)^T K_cd (eta - eta_cd), the BODY force of the potential
  1/2 (eta - eta_cd)^T K_cd (eta - eta_cd); at zero roll/pitch/yaw this is A.11 exactly.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from hilbench.frames import RHO_SEAWATER, J, Mat6, Rzyx, Vec3, Vec6, wrap_pi

Vec = npt.NDArray[np.float64]

# A current profile: depths z_j (m, increasing, >= 0) and the NED current at each, shape (n, 3)
CurrentProfile = tuple[Vec, Vec]


def sample_current_profile(
    velocity_ned: Callable[[float], Vec3], depth: float, samples: int = 16
) -> CurrentProfile:
    """The current at `samples` depths from the surface to the vehicle, for the drag
    integral (e.g. `sample_current_profile(current.velocity_ned, eta[2])`)."""
    if samples < 2:
        raise ValueError("a profile needs at least 2 samples")
    z = np.linspace(0.0, max(float(depth), 0.0), samples)
    return z, np.array([np.asarray(velocity_ned(float(zj)), dtype=float) for zj in z])


def morison_drag_per_metre(
    diameter: float, drag_coefficient: float, V_r: Vec, rho: float = RHO_SEAWATER
) -> Vec:
    """f_d = 1/2 rho d C_d |V_r| V_r, force per metre of cable (thesis eq. 3.13)."""
    return 0.5 * rho * diameter * drag_coefficient * np.abs(V_r) * V_r


def integrated_square_velocity(
    eta: Vec6, nu: Vec6, current_ned: Vec3, profile: CurrentProfile | None = None
) -> Vec:
    """[int_0^h |u_r| u_r dz, int_0^h |v_r| v_r dz] with h the depth (thesis eq. 3.14-3.15).

    Uniform current: h |u_r| u_r. With a profile: trapezoidal rule over its depths, the
    current held at its last value below the deepest sample, the integral cut at h.
    """
    h = max(float(eta[2]), 0.0)
    R = Rzyx(eta[3], eta[4], eta[5])
    if profile is None:
        V_r = nu[:3] - R.T @ np.asarray(current_ned, dtype=float)
        return h * np.abs(V_r[:2]) * V_r[:2]
    z, v = profile
    inside = z < h
    zs = np.concatenate([z[inside], [h]])
    vs = np.vstack([v[inside], np.array([np.interp(h, z, v[:, i]) for i in range(3)])])
    if zs[0] > 0.0:  # the surface above the first sample takes the first sample's current
        zs = np.concatenate([[0.0], zs])
        vs = np.vstack([vs[:1], vs])
    V_r = nu[:3][None, :] - vs @ R  # row j: nu_1 - R^T v_c(z_j)
    q = np.abs(V_r[:, :2]) * V_r[:, :2]
    return np.trapezoid(q, zs, axis=0) if len(zs) > 1 else np.zeros(2)


def umbilical_morison(
    eta: Vec6,
    nu: Vec6,
    current_ned: Vec3,
    diameter: float,
    drag_coefficient: float,
    share_to_vehicle: float,
    attachment: Vec3,
    cable_weight_per_metre: float = 0.0,
    cable_weight_factor: float = 1.2,
    profile: CurrentProfile | None = None,
    rho: float = RHO_SEAWATER,
) -> Vec6:
    """tau_umbilical by Morison drag (thesis eq. 3.15, A.6), moments r x F (see module)."""
    integral = integrated_square_velocity(eta, nu, current_ned, profile)
    h = max(float(eta[2]), 0.0)
    c = share_to_vehicle * 0.5 * rho * diameter * drag_coefficient  # 1/4 rho d C_d at a = 0.5
    force = np.array(
        [-c * integral[0], -c * integral[1], cable_weight_factor * cable_weight_per_metre * h]
    )
    return np.concatenate([force, np.cross(np.asarray(attachment, dtype=float), force)])


def umbilical_mooring(eta: Vec6, K_cd: Mat6, ship_ne: tuple[float, float]) -> Vec6:
    """tau_cd = -J(eta)^T K_cd (eta - eta_cd), eta_cd = [ship N, ship E, 0, 0, 0, 0]
    (thesis eq. A.11-A.12)."""
    eta_cd = np.array([ship_ne[0], ship_ne[1], 0.0, 0.0, 0.0, 0.0])
    error = np.asarray(eta, dtype=float) - eta_cd
    error[3:] = [wrap_pi(float(a)) for a in error[3:]]
    return -J(eta).T @ (np.asarray(K_cd, dtype=float) @ error)
