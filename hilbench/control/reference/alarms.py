"""Named alarms with their raise times (ControlStatus.alarms; logged as cs.alarm.<name>).

Alarm names:
  sensor_lost_<name>, sensor_frozen_<name>   every mounted sensor (timeout / repeated value)
  hipap_lost                                 no usable HiPAP fix within its timeout
  hipap_wild_point                           a fix was rejected by the innovation gate
  position_reference_lost                    no position reference for dead_reckoning_limit
  thruster_failure_<id>                      flagged failed (operator or detection)
  position_error, heading_error              |eta_hat - eta_d| above its threshold
  power_limit                                estimated thruster power above the limit
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class AlarmBoard:
    active: dict[str, bool] = field(default_factory=dict)
    raised_at: dict[str, float] = field(default_factory=dict)  # time of the last raise

    def declare(self, name: str) -> None:
        """Make an alarm known (inactive), so the log has its column from the start."""
        self.active.setdefault(name, False)

    def set(self, name: str, on: bool, t: float) -> None:
        if on and not self.active.get(name, False):
            self.raised_at[name] = t
        self.active[name] = on

    def hold(self, name: str, event: bool, t: float, hold: float) -> None:
        """An event alarm: raised at an event, cleared `hold` seconds after the last one."""
        if event:
            self.raised_at[name] = t
            self.active[name] = True
        elif self.active.get(name, False) and t - self.raised_at.get(name, t) > hold:
            self.active[name] = False

    def snapshot(self) -> dict[str, bool]:
        return dict(self.active)
