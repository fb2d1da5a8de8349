"""The alarm board: every judged name from the first step, each with its meaning over time.

Names and meanings are docs/control.md's table. Sensor alarms are *conditions* (on while
the cause lasts, off when it is gone); `hipap_wild_point` holds for `wild_point_hold` s after
each rejection so that an operator sees it; a thruster failure is latched until the operator
clears it (`thruster_failed` with `failed: false`), because a detector that stops seeing the
fault once the thruster is out of the allocation has not seen it repaired.
"""

from __future__ import annotations

from hilbench.control.contract import SensorMounting, ThrusterInfo


def alarm_names(
    sensors: tuple[SensorMounting, ...], thrusters: tuple[ThrusterInfo, ...]
) -> list[str]:
    names = [
        "hipap_lost",
        "hipap_wild_point",
        "hipap_drift",
        "position_reference_lost",
        "position_error",
        "heading_error",
    ]
    for s in sensors:
        names += [f"sensor_lost_{s.name}", f"sensor_frozen_{s.name}"]
    names += [f"thruster_failure_{th.id}" for th in thrusters]
    return names


class AlarmBoard:
    def __init__(self, names: list[str]) -> None:
        self.active = dict.fromkeys(names, False)

    def set(self, name: str, on: bool) -> None:
        self.active[name] = bool(on)

    def snapshot(self) -> dict[str, bool]:
        return dict(self.active)
