"""The simulator's truth as a sensor samples it. Never passed to a control system."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hilbench.frames import Vec3, Vec6


@dataclass(frozen=True)
class ShipState:
    """Surface vessel carrying the HiPAP transducer and the GPS antenna."""

    north: float  # m, NED, of the ship's reference point
    east: float
    heading: float  # rad
    u: float = 0.0  # m/s, ship velocity in NED north
    v: float = 0.0  # m/s, east


@dataclass(frozen=True)
class VehicleTruth:
    """Everything a sensor model may measure at time t."""

    t: float
    eta: Vec6  # NED position and Euler angles
    nu: Vec6  # BODY velocities
    nu_dot: Vec6  # BODY accelerations
    current_ned: Vec3  # m/s, water velocity at the vehicle in NED
    ship: ShipState
    seabed_depth: float  # m, depth of the seabed below the vehicle's north/east (flat default)
    seabed_slope: tuple[float, float] = (0.0, 0.0)  # d(depth)/d(north), d(depth)/d(east)

    @property
    def depth(self) -> float:
        return float(self.eta[2])

    @staticmethod
    def at_rest(t: float = 0.0, depth: float = 50.0) -> VehicleTruth:
        eta = np.array([0.0, 0.0, depth, 0.0, 0.0, 0.0])
        return VehicleTruth(
            t=t,
            eta=eta,
            nu=np.zeros(6),
            nu_dot=np.zeros(6),
            current_ned=np.zeros(3),
            ship=ShipState(0.0, 0.0, 0.0),
            seabed_depth=depth + 20.0,
        )
