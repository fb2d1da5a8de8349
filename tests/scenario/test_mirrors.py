"""The language repeats the kinds and parameters of the rooms' fault models (so a YAML
mistake is reported at its line without importing them); these tests keep the copies true."""

from typing import get_args

from hilbench.scenario.actions import (
    LINK_FAULT_PARAMETERS,
    THRUSTER_FAILURE_PARAMETERS,
    LinkFaultKind,
    SensorFaultKind,
    ThrusterFailureMode,
)


def test_thruster_failure_modes_and_parameters_match_the_vessel_room() -> None:
    from hilbench.vessel.thruster_failures import FAILURE_MODES, PARAMS

    assert get_args(ThrusterFailureMode) == FAILURE_MODES
    for mode, model in PARAMS.items():
        fields = model.model_fields
        required = tuple(k for k, f in fields.items() if f.is_required())
        optional = tuple(k for k, f in fields.items() if not f.is_required())
        assert THRUSTER_FAILURE_PARAMETERS[mode] == (required, optional), mode


def test_link_fault_kinds_and_parameters_match_the_protocol_room() -> None:
    from hilbench.protocol.config import FAULT_PARAMETERS, FaultKind

    assert get_args(LinkFaultKind) == get_args(FaultKind)
    assert {k: v[0] for k, v in LINK_FAULT_PARAMETERS.items()} == FAULT_PARAMETERS


def test_sensor_fault_kinds_match_the_sensor_room() -> None:
    from hilbench.sensors.faults import FAULT_KINDS

    assert get_args(SensorFaultKind) == FAULT_KINDS
