"""Sensors that behave like the real ones (thesis 3.2.4, 4.5) and the shared fault pipeline.

The sim loop uses `load_sensor_suite` and `SensorSuite`; test cases embed `SensorFaultSpec`.
See docs/sensors.md for every model, parameter, fault kind and log column.

The names below are imported lazily: hilbench.control.contract imports
hilbench.sensors.messages, and the suite imports the contract back (SensorMounting).
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "SensorSuite": "hilbench.sensors.suite",
    "SensorSuiteConfig": "hilbench.sensors.config",
    "SensorConfig": "hilbench.sensors.config",
    "load_sensor_suite": "hilbench.sensors.config",
    "SensorFaultSpec": "hilbench.sensors.faults",
    "FaultEvent": "hilbench.sensors.faults",
    "FAULT_KINDS": "hilbench.sensors.faults",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'hilbench.sensors' has no attribute {name!r}")
