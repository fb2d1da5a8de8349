"""The control-system contract and the bundled reference DP control system."""

from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlStatus,
    ControlSystem,
    NominalModel,
    OperatorCommand,
    SensorMounting,
    ThrusterInfo,
)

__all__ = [
    "ControlConfig",
    "ControlInput",
    "ControlOutput",
    "ControlStatus",
    "ControlSystem",
    "NominalModel",
    "OperatorCommand",
    "SensorMounting",
    "ThrusterInfo",
]
