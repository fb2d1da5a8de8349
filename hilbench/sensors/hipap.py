"""Kongsberg HiPAP 500 SSBL: the transponder on the ROV seen from the ship (thesis 4.5.2).

The transducer under the ship measures the slant range R (travel time) and two angles to
the transponder. Range noise is along the line of sight; angle noise acts across it with an
arm of R, so the position error grows with slant range:

    e = sigma_R n_0 l + R sigma_theta (n_1 e_1 + n_2 e_2)     (l: line of sight; e_1, e_2 across)

The fix arrives R / c (one-way acoustic travel of the reply) plus `latency` (APOS and
Navipac processing) after the instant it describes, and the next ping waits for the round
trip 2 R / c, so the update rate drops at long range. The position is given relative to the
transducer in the ship frame (x forward, y starboard), north-up via the ship's heading, and
in NED through the ship's position and heading. With `reference: gps` those come from the
GPS sensor's latest fix, as Navipac combines them, so GPS error and GPS faults show in the
HiPAP's NED output; without it, from the true ship pose plus `heading_noise`. Wild points,
high-variance stretches and short freezes (figures 4.7-4.10) come from the `behaviour` list.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field, NonNegativeFloat, PositiveFloat

from hilbench.frames import ned_from_body
from hilbench.sensors.base import Degrees, FieldSpec, Reading, Sensor, SensorConfigBase
from hilbench.sensors.gps import Gps
from hilbench.sensors.messages import GpsFix, HipapFix
from hilbench.sensors.truth import VehicleTruth


class HipapConfig(SensorConfigBase):
    """HiPAP SSBL; `position` is the transponder on the ROV (BODY)."""

    kind: Literal["hipap"] = "hipap"
    noise: NonNegativeFloat = Field(0.2, description="m, slant-range std sigma_R ([29]: < 20 cm)")
    angle_noise: Degrees = Field(0.12, ge=0, description="deg, std of each of the two angles")
    heading_noise: Degrees = Field(0.0, ge=0, description="deg, std of the ship gyro it uses")
    transducer_position: tuple[float, float, float] = Field(
        (0.0, 0.0, 4.0), description="m, [x fwd, y stbd, z down] of the transducer on the ship"
    )
    sound_speed: PositiveFloat = Field(1500.0, description="m/s, mean sound speed c")
    max_range: PositiveFloat = Field(4000.0, description="m, no fix beyond this slant range")
    transponder: str = Field("B01", max_length=8, description="transponder code in $PSIMSSB")
    reference: str | None = Field(
        None, description="name of the GPS sensor giving ship position and heading (None: truth)"
    )


@dataclass(frozen=True)
class _Geometry:
    transducer_north: float  # m, where the system believes the transducer is
    transducer_east: float
    heading: float  # rad, ship heading as the HiPAP system used it
    sigma: float  # m, expected 1-sigma 3-D accuracy at this range


class Hipap(Sensor[HipapConfig]):
    kind = "hipap"
    FIELDS = (FieldSpec("north", "m"), FieldSpec("east", "m"), FieldSpec("depth", "m"))
    MAIN = ("north", "east")
    LOG_VALUES = (
        "north",
        "east",
        "depth",
        "north_rel",
        "east_rel",
        "x_ship",
        "y_ship",
        "expected_accuracy",
    )
    LOG_TRUE = ("north", "east", "depth")

    def __init__(self, config: HipapConfig, rng: np.random.Generator) -> None:
        super().__init__(config, rng)
        self._r = np.asarray(config.position, dtype=float)
        self.reference: Gps | None = None  # linked by the suite from config.reference
        self._slant_range = 0.0

    def sample_period(self) -> float:
        """The next ping waits at least for the reply: 2 R / c (1 Hz holds to R = 750 m)."""
        return max(self.period, 2.0 * self._slant_range / self.config.sound_speed)

    def ship_pose(self, truth: VehicleTruth) -> tuple[float, float, float]:
        """(north, east, heading) of the ship's reference point as the HiPAP system knows it.

        From the reference GPS's latest fix: antenna minus its lever arm, rotated by the
        fix's gyro heading. Before the first fix (or without a reference): the true pose,
        with the HiPAP's own gyro noise.
        """
        fix = self.reference.last_output if self.reference is not None else None
        if isinstance(fix, GpsFix) and self.reference is not None:
            ax, ay, _ = self.reference.config.position
            c, s = math.cos(fix.heading), math.sin(fix.heading)
            return fix.north - (c * ax - s * ay), fix.east - (s * ax + c * ay), fix.heading
        ship = truth.ship
        psi = ship.heading + self.config.heading_noise * float(self.rng.standard_normal())
        return ship.north, ship.east, psi

    def measure(self, truth: VehicleTruth) -> Reading:
        c = self.config
        ship = truth.ship
        cs, ss = math.cos(ship.heading), math.sin(ship.heading)
        tx, ty, tz = c.transducer_position
        td_n = ship.north + cs * tx - ss * ty
        td_e = ship.east + ss * tx + cs * ty
        # transponder at the rear: p = eta_1 + R(Theta) r, so turning moves it
        tp_n, tp_e, tp_d = (float(x) for x in ned_from_body(truth.eta, self._r))
        dn, de, dd = tp_n - td_n, tp_e - td_e, tp_d - tz
        # line of sight in the ship frame
        lx, ly, lz = cs * dn + ss * de, -ss * dn + cs * de, dd
        R = math.sqrt(lx * lx + ly * ly + lz * lz)
        self._slant_range = R
        if c.max_range < R:
            return Reading([], [], (tp_n, tp_e, tp_d), available=False)
        n0, n1, n2 = (float(x) for x in self.rng.standard_normal(3))
        sigma_R, sigma_perp = c.noise, R * c.angle_noise
        ex, ey, ez = _ssbl_error(lx, ly, lz, R, sigma_R * n0, sigma_perp * n1, sigma_perp * n2)
        # the ship-frame measurement placed in NED with the ship pose the system knows
        ship_n, ship_e, psi = self.ship_pose(truth)
        cp, sp = math.cos(psi), math.sin(psi)
        known_n = ship_n + cp * tx - sp * ty
        known_e = ship_e + sp * tx + cp * ty
        ideal_n = known_n + cp * lx - sp * ly
        ideal_e = known_e + sp * lx + cp * ly
        noise = [cp * ex - sp * ey, sp * ex + cp * ey, ez]
        sigma = math.sqrt(sigma_R**2 + 2.0 * sigma_perp**2)
        return Reading(
            ideal=[ideal_n, ideal_e, tz + lz],
            noise=noise,
            true=(tp_n, tp_e, tp_d),
            context=_Geometry(known_n, known_e, psi, sigma),
            travel_time=R / c.sound_speed,
        )

    def build(
        self, t: float, t_arrival: float, valid: bool, values: list[float], reading: Reading
    ) -> HipapFix:
        g: _Geometry = reading.context
        north, east, depth = values
        n_rel, e_rel = north - g.transducer_north, east - g.transducer_east
        cp, sp = math.cos(g.heading), math.sin(g.heading)
        gain = max(self._noise_gain(), 1.0)
        return HipapFix(
            sensor=self.name,
            t=t,
            t_arrival=t_arrival,
            valid=valid,
            transponder=self.config.transponder,
            x_ship=cp * n_rel + sp * e_rel,
            y_ship=-sp * n_rel + cp * e_rel,
            north_rel=n_rel,
            east_rel=e_rel,
            depth=depth,
            north=north,
            east=east,
            expected_accuracy=g.sigma * gain,
            utc_seconds=t,
        )

    def _noise_gain(self) -> float:
        """Noise factor of the engaged faults: APOS reports its worse accuracy honestly."""
        gain = 1.0
        for f in self.faults:
            if f.engaged and f.kind in ("noise_scale", "high_variance"):
                gain *= f.spec.factor or 1.0
        return gain


def _ssbl_error(
    lx: float, ly: float, lz: float, R: float, e_range: float, e_1: float, e_2: float
) -> tuple[float, float, float]:
    """Position error from a range error along l and two angle errors across it."""
    ux, uy, uz = lx / R, ly / R, lz / R
    h = math.hypot(ux, uy)
    if h < 1e-9:  # straight below: any horizontal pair is across the line of sight
        ax, ay, az = 1.0, 0.0, 0.0
        bx, by, bz = 0.0, 1.0, 0.0
    else:
        ax, ay, az = -uy / h, ux / h, 0.0  # horizontal, across
        bx, by, bz = uy * az - uz * ay, uz * ax - ux * az, ux * ay - uy * ax  # l x a
    return (
        e_range * ux + e_1 * ax + e_2 * bx,
        e_range * uy + e_1 * ay + e_2 * by,
        e_range * uz + e_1 * az + e_2 * bz,
    )
