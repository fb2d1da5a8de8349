"""A vehicle's sensor pack as data: `fixtures/sensors/<name>.yaml` -> SensorSuiteConfig.

    origin: {latitude: 63.46, longitude: 10.38}     # deg, the NED frame's geodetic origin
    utc_epoch: 2014-04-11T10:00:00Z                 # UTC at simulated t = 0
    sensors:
      - {kind: hipap, name: hipap, rate: 1.0, latency: 0.5, position: [-0.6, 0, -0.3], ...}
      - ...

Each entry is validated against its kind's schema (HipapConfig, GpsConfig, ...) so an error
points at the entry's own line: `fixtures/sensors/minerva.yaml:12:11: sensors[0].rate: ...`.
"""

from __future__ import annotations

import copy
from datetime import datetime
from pathlib import Path
from typing import Annotated, Any

from pydantic import AwareDatetime, BaseModel, ConfigDict, Field, ValidationError, field_validator

from hilbench.project import FixtureError, resolve_fixture, shipped_fixtures
from hilbench.sensors.dvl import DvlConfig
from hilbench.sensors.geodesy import GeodeticOrigin
from hilbench.sensors.gps import GpsConfig
from hilbench.sensors.hipap import HipapConfig
from hilbench.sensors.imu import ImuConfig
from hilbench.sensors.pressure import PressureConfig
from hilbench.yamlload import InputError, LoadedYaml, Problem, format_loc, read_yaml, validate

FIXTURE_DIR = shipped_fixtures() / "sensors"  # the shipped ones; see hilbench.project

SensorConfig = Annotated[
    HipapConfig | GpsConfig | PressureConfig | ImuConfig | DvlConfig,
    Field(discriminator="kind"),
]
KIND_CONFIGS: dict[str, type[BaseModel]] = {
    "hipap": HipapConfig,
    "gps": GpsConfig,
    "pressure": PressureConfig,
    "imu": ImuConfig,
    "dvl": DvlConfig,
}


class SensorSuiteConfig(BaseModel):
    """The sensors of one vehicle and its ship, plus where and when the scenario happens."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    origin: GeodeticOrigin = Field(default_factory=lambda: GeodeticOrigin.model_validate({}))
    utc_epoch: AwareDatetime = Field(
        datetime.fromisoformat("2014-04-11T10:00:00+00:00"),
        description="UTC at t = 0 (default: the Minerva sea trial day, thesis 5.1)",
    )
    sensors: list[SensorConfig] = Field(min_length=1)
    source: str = ""

    @field_validator("sensors")
    @classmethod
    def _unique_names(cls, sensors: list[Any]) -> list[Any]:
        seen: set[str] = set()
        for s in sensors:
            if s.name in seen:
                raise ValueError(f"sensor name '{s.name}' used twice")
            seen.add(s.name)
        gps = [s.name for s in sensors if s.kind == "gps"]
        for s in sensors:
            ref = getattr(s, "reference", None)
            if ref is not None and ref not in gps:
                known = ", ".join(gps) or "none"
                raise ValueError(
                    f"sensor '{s.name}': reference '{ref}' is not a gps sensor; "
                    f"gps sensors: {known}"
                )
        return sensors


def _fixture_path(name_or_path: str | Path) -> Path:
    """A name along hilbench.project's search path, or a path (a test case's is resolved
    with its context first and given here as a Path)."""
    try:
        return resolve_fixture("sensors", name_or_path)
    except FixtureError as exc:
        raise InputError([Problem(str(name_or_path), None, "", str(exc))]) from None


def _check_entries(loaded: LoadedYaml, data: Any) -> None:
    """Validate each sensor entry against its kind's schema, for well-placed errors."""
    if not isinstance(data, dict) or not isinstance(data.get("sensors"), list):
        return  # the suite-level validation reports the shape
    problems: list[Problem] = []
    for i, entry in enumerate(data["sensors"]):
        loc = ("sensors", i)
        kind = entry.get("kind") if isinstance(entry, dict) else None
        model = KIND_CONFIGS.get(kind) if isinstance(kind, str) else None
        if model is None:
            known = ", ".join(KIND_CONFIGS)
            problems.append(
                loaded.problem((*loc, "kind"), f"unknown sensor kind {kind!r}; known: {known}")
            )
            continue
        try:
            validate(model, loaded, data=entry, prefix=loc)
        except InputError as exc:
            problems.extend(exc.problems)
    if problems:
        raise InputError(problems)


def _apply_overrides(data: dict[str, Any], overrides: dict[str, Any], file: str) -> None:
    """Merge overrides: top-level keys replace; `sensors: {name: {...} | None}` merges/removes."""
    for key, value in overrides.items():
        if key != "sensors":
            data[key] = value
            continue
        if not isinstance(value, dict):
            raise InputError([Problem(file, None, "overrides.sensors", "must map names to dicts")])
        entries = data.get("sensors", [])
        by_name = {e.get("name"): e for e in entries if isinstance(e, dict)}
        for name, patch in value.items():
            if name not in by_name:
                known = ", ".join(str(n) for n in by_name)
                raise InputError(
                    [
                        Problem(
                            file,
                            None,
                            f"overrides.sensors.{name}",
                            f"unknown sensor '{name}'; known sensors are {known}",
                        )
                    ]
                )
            if patch is None:
                entries.remove(by_name[name])
            elif isinstance(patch, dict):
                by_name[name].update(patch)
            else:
                raise InputError(
                    [Problem(file, None, f"overrides.sensors.{name}", "must be a mapping or null")]
                )


def load_sensor_suite(
    name_or_path: str | Path, overrides: dict[str, Any] | None = None
) -> SensorSuiteConfig:
    """Load a sensor pack by name or path, optionally with overrides merged in.

    overrides: {"origin": {...}, "sensors": {"hipap": {"rate": 0.5}, "dvl": None}} - a sensor's
    dict is merged into its entry, None removes the sensor. Raises InputError (file:line:col).
    """
    loaded = read_yaml(_fixture_path(name_or_path))
    _check_entries(loaded, loaded.data)
    config = validate(SensorSuiteConfig, loaded)
    if not overrides:
        return config
    data = copy.deepcopy(loaded.data)
    where = f"{loaded.file} (with overrides)"
    _apply_overrides(data, overrides, where)
    try:
        return SensorSuiteConfig.model_validate(data)
    except ValidationError as exc:
        problems = [
            Problem(where, None, _override_path(data, e["loc"]), e["msg"])
            for e in exc.errors(include_url=False)
        ]
        raise InputError(problems) from None


def _override_path(data: dict[str, Any], loc: tuple[int | str, ...]) -> str:
    """('sensors', 0, 'hipap', 'rate') -> 'overrides.sensors.hipap.rate' (as the user wrote it)."""
    if len(loc) >= 2 and loc[0] == "sensors" and isinstance(loc[1], int):
        entry = data["sensors"][loc[1]]
        name = entry.get("name", loc[1]) if isinstance(entry, dict) else loc[1]
        rest = loc[3:] if len(loc) > 2 and loc[2] in KIND_CONFIGS else loc[2:]
        return format_loc(("overrides", "sensors", str(name), *rest))
    return format_loc(("overrides", *loc))
