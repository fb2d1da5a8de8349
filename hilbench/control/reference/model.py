"""The reference system's 4-DOF control plant model (surge, sway, heave, yaw).

The DP design model the thesis describes (3.1: "usually a simplified version"): the nominal
6-DOF model reduced to the controlled DOFs, decoupled, at small roll and pitch,
Coriolis neglected at DP speeds:

    eta_dot = R(psi) nu                                     (thesis eq. 3.1 at phi = theta = 0)
    M nu_dot + D_L nu + D_NL(nu) nu = tau + R^T(psi) b + g_w  (thesis eq. 3.18, diagonal)

with g_w = [0, 0, W - B, 0] the net weight acting down (thesis eq. 3.12 at phi = theta = 0)
and b a slowly varying bias in NED (current, umbilical, model error).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from hilbench.control.contract import NominalModel

DOF4 = (0, 1, 2, 5)  # surge, sway, heave, yaw in the 6-DOF vectors


@dataclass(frozen=True)
class ControlPlant4:
    m: np.ndarray  # kg, kg m^2: diagonal of M_RB + M_A (thesis eq. 3.4)
    d_l: np.ndarray  # linear damping, diagonal of D_L
    d_nl: np.ndarray  # quadratic damping coefficients d_i of D_NL = diag(d_i |nu_i|)
    net_weight: float  # N, W - B (positive sinks)

    def damping(self, nu: np.ndarray) -> np.ndarray:
        """D(nu) nu = D_L nu + D_NL(nu) nu (thesis eq. 3.7)."""
        return np.asarray(self.d_l * nu + self.d_nl * np.abs(nu) * nu)

    def restoring(self) -> np.ndarray:
        """The net weight as a generalised force: +(W - B) in heave, NED z down (read-only,
        built once per net weight: the observer, controller and detector ask every step)."""
        return _restoring(self.net_weight)


@functools.lru_cache(maxsize=8)
def _restoring(net_weight: float) -> np.ndarray:
    g = np.array([0.0, 0.0, net_weight, 0.0])
    g.flags.writeable = False
    return g


def control_plant(nominal: NominalModel) -> ControlPlant4:
    M = np.asarray(nominal.M_RB) + np.asarray(nominal.M_A)
    idx = list(DOF4)
    return ControlPlant4(
        m=np.diag(M)[idx].astype(float),
        d_l=np.diag(np.asarray(nominal.D_L))[idx].astype(float),
        d_nl=np.asarray(nominal.D_NL, dtype=float)[idx],
        net_weight=float(nominal.W - nominal.B),
    )


def R4(psi: float) -> np.ndarray:
    """Rotation of the [north, east, down, yaw] vector from BODY: blockdiag(R_z(psi), 1, 1).

    Read-only: a control period asks for the same heading's rotation several times (the
    controller's terms, the detector), so the last one is kept."""
    psi = float(psi)
    last = _R4_LAST[0]
    if (
        last is not None
        and last[0] == psi
        and math.copysign(1.0, last[0]) == math.copysign(1.0, psi)
    ):
        return last[1]
    c, s = math.cos(psi), math.sin(psi)
    R = np.array([[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    R.flags.writeable = False
    _R4_LAST[0] = (psi, R)
    return R


_R4_LAST: list[tuple[float, np.ndarray] | None] = [None]
