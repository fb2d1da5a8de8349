"""The surface supply as the ROV's power system sees it (thesis 3.2.3).

The supply delivers the thrusters' electrical power plus the hotel load (lights, cameras,
sensors). Above its limit for longer than `trip_after` seconds it trips (the blown surface
fuse the thesis mentions): every thruster loses power until the supply is restored. A trip
can also be injected. The over-limit timer restarts whenever the load falls back to the
limit, so short peaks (a thruster reversing) do not trip it.

Call order in a sim step: thrusters step with `powered`, then the supply steps with the
thrusters' electrical power and returns whether the next step is powered.
"""

from __future__ import annotations

from hilbench.vessel.thruster_params import PowerParams

_EPS_T = 1e-9  # s, tolerance on accumulated step times (k h compared with trip_after)


class PowerSupply:
    def __init__(self, params: PowerParams) -> None:
        self.params = params
        self.t = 0.0  # s, the supply's own clock, advanced by step()
        self.tripped = False
        self.total_power = 0.0  # W, drawn in the last step
        self.over_limit_for = 0.0  # s, continuous time above the limit
        self.events: list[tuple[float, str]] = []  # (t, what) for the log

    @property
    def powered(self) -> bool:
        return not self.tripped

    def step(self, h: float, electrical_power_total: float) -> bool:
        """Advance h with the thrusters' total electrical power [W]; returns powered.

        The supply adds its hotel load. A tripped supply draws nothing.
        """
        if h <= 0.0:
            raise ValueError(f"step h must be positive, got {h}")
        self.t += h
        if self.tripped:
            self.total_power = 0.0
            return False
        self.total_power = electrical_power_total + self.params.hotel_load
        if self.total_power > self.params.limit:
            self.over_limit_for += h
            if self.over_limit_for >= self.params.trip_after - _EPS_T:
                self._trip(
                    self.t,
                    f"trip: {self.total_power:.0f} W above the {self.params.limit:.0f} W limit "
                    f"for {self.over_limit_for:.2f} s",
                )
        else:
            self.over_limit_for = 0.0
        return not self.tripped

    def log_row(self) -> dict[str, float]:
        """The supply's signals for the log (W, s)."""
        return {
            "power.hotel": 0.0 if self.tripped else self.params.hotel_load,
            "power.limit": self.params.limit,
            "power.over_limit_for": self.over_limit_for,
        }

    def trip(self, t: float) -> None:
        """Inject a supply trip at time t (e.g. a test case's power-failure event)."""
        if not self.tripped:
            self._trip(t, "trip: injected")

    def restore(self, t: float) -> None:
        """Power restored at time t (the fuse replaced, the breaker closed)."""
        if self.tripped:
            self.tripped = False
            self.over_limit_for = 0.0
            self.events.append((t, "restored"))

    def _trip(self, t: float, what: str) -> None:
        self.tripped = True
        self.over_limit_for = 0.0
        self.events.append((t, what))
