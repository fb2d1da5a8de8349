"""A test case on another vessel: `hilbench run PATH --vessel bluerov2`.

The vessel fixture the case names is replaced, and with it its propulsion and its sensor
pack (the new vessel's own `propulsion:` and `sensors:`), before the matrix is expanded, so
that a matrix drawn from the fixture expands over the new vessel's thrusters and sensors.
What the case sets on the vessel it was written for is kept where it still means something
and dropped, with a note in the record, where it does not:

- `vessel.overrides` are kept (a change of buoyancy, no umbilical, ...), except
  `propulsion:` and `sensors:`, which name the old vessel's fixtures;
- `sensors.fixture` is dropped (the new vessel's own pack is used);
- `sensors.overrides` of a sensor the new pack does not have are dropped (the case's
  `requires:` says whether it needs that sensor; if it does, the item is SKIPPED).

`--sensors NAME` (with or without `--vessel`) puts the sensor pack NAME in place of the
vessel's own in every case, by the same rules: the case's `sensors.fixture` is replaced, its
overrides of sensors the pack does not have are dropped. It is how a vehicle is tested
with equipment its fixture does not name (a BlueROV2 with a USBL: bluerov2-ugps).
"""

from __future__ import annotations

import copy
from typing import Any

from hilbench.scenario.sources import Doc
from hilbench.scenario.vehicle import VehicleFacts, VehicleRef, vehicle_facts, vehicle_ref

VESSEL_FIXTURE_KEYS = ("propulsion", "sensors")


def facts_of(data: Any, doc: Doc) -> VehicleFacts:
    """The vehicle of a case's data (merged, maybe one matrix item's). Raises VehicleError."""
    return vehicle_facts(vehicle_ref(data, lambda loc: doc.place(loc)[0], doc.file))


def on_vessel(
    doc: Doc, vessel: str | None, sensors: str | None = None
) -> tuple[dict[str, Any], dict[str, Any]]:
    """(the case's data on `vessel` and/or with the sensor pack `sensors`, the note of what
    was replaced and dropped). Raises VehicleError (an unknown vessel or sensor pack)."""
    data = copy.deepcopy(doc.data)
    old = data.get("vessel")
    old_setup = {"fixture": old} if isinstance(old, str) else _mapping(old)
    dropped: list[str] = []
    overrides = _mapping(old_setup.get("overrides"))
    note: dict[str, Any] = {}
    if vessel is not None:
        for key in VESSEL_FIXTURE_KEYS:
            if key in overrides:
                overrides.pop(key)
                dropped.append(f"vessel.overrides.{key}")
        data["vessel"] = {"fixture": vessel, **({"overrides": overrides} if overrides else {})}
    fixture = vessel if vessel is not None else old_setup.get("fixture")
    if vessel is not None:
        target = vehicle_facts(
            VehicleRef(vessel, None, "{}", sensors, None, "{}", doc.file or None)
        )
    else:  # the case's own vessel (found where the case wrote it); a case's sensors.fixture
        # wins over its vessel's pack, so the pack given there replaces both
        named = {**data, "sensors": {"fixture": sensors}}
        target = vehicle_facts(vehicle_ref(named, lambda loc: doc.place(loc)[0], doc.file))
    note["vessel"] = fixture
    note["vessel_name"] = target.vessel
    note["propulsion"] = target.propulsion
    note["sensors"] = target.sensor_pack
    if vessel is not None:
        note["replaced_vessel"] = old_setup.get("fixture")
    if sensors is not None:
        note["sensors_given"] = sensors
    sensor_setup = data.get("sensors")
    s: dict[str, Any] = (
        {"fixture": sensor_setup} if isinstance(sensor_setup, str) else _mapping(sensor_setup)
    )
    if s.get("fixture") and (vessel is not None or sensors is not None):
        note["replaced_sensors"] = s.pop("fixture")
    if sensors is not None:
        s["fixture"] = sensors
    names = {x.name for x in target.sensors}
    kept: dict[str, Any] = {}
    for name, value in _mapping(s.get("overrides")).items():
        if name in names:
            kept[name] = value
        else:
            dropped.append(f"sensors.overrides.{name}")
    if kept:
        s["overrides"] = kept
    else:
        s.pop("overrides", None)
    if s:
        data["sensors"] = s
    else:
        data.pop("sensors", None)
    if dropped:
        note["dropped"] = dropped
    return data, note


def _mapping(node: Any) -> dict[str, Any]:
    """A copy of a mapping; anything else (the schema reports it at its line) as empty."""
    return dict(node) if isinstance(node, dict) else {}
