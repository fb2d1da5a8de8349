"""The operator channel's JSON messages: configuration, ticks, commands and status.

Newline-delimited JSON (framing.py) on a TCP connection, one object per line, each with a
string "type". Arrays are JSON lists of numbers; angles in radians, SI units, as in
hilbench.control.contract. The conversions here are strict both ways: a missing key or a
value of the wrong type is a ProtocolError naming the key.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hilbench.control.contract import (
    ContractError,
    ControlConfig,
    ControlStatus,
    NominalModel,
    OperatorCommand,
    SensorMounting,
    ThrusterInfo,
    checked_status,
)
from hilbench.protocol.errors import ProtocolError

PROTOCOL_VERSION = 1


def _get(d: dict[str, Any], key: str, kind: type | tuple[type, ...], where: str) -> Any:
    if not isinstance(d, dict) or key not in d:
        raise ProtocolError(f"{where}: missing key '{key}'")
    value = d[key]
    kinds = kind if isinstance(kind, tuple) else (kind,)
    if isinstance(value, bool) and bool not in kinds:  # JSON true is not the number 1 here
        raise ProtocolError(f"{where}.{key}: expected {kind}, got a boolean")
    if not isinstance(value, kind):
        raise ProtocolError(f"{where}.{key}: expected {kind}, got {type(value).__name__}")
    return value


def number(d: dict[str, Any], key: str, where: str) -> float:
    raw = _get(d, key, (int, float), where)
    try:
        value = float(raw)
    except OverflowError:
        raise ProtocolError(f"{where}.{key}: number too large") from None
    if not math.isfinite(value):
        raise ProtocolError(f"{where}.{key}: not a finite number")
    return value


def integer(d: dict[str, Any], key: str, where: str) -> int:
    return int(_get(d, key, int, where))


def text(d: dict[str, Any], key: str, where: str) -> str:
    return str(_get(d, key, str, where))


def array(d: dict[str, Any], key: str, shape: tuple[int, ...], where: str) -> np.ndarray:
    raw = _get(d, key, list, where)
    try:
        value = np.array(raw, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ProtocolError(f"{where}.{key}: not an array of numbers") from None
    if value.shape != shape or not np.all(np.isfinite(value)):
        raise ProtocolError(f"{where}.{key}: expected finite numbers of shape {shape}")
    return value


def _list(a: np.ndarray) -> list[Any]:
    return np.asarray(a, dtype=float).tolist()  # type: ignore[no-any-return]


def config_to_json(c: ControlConfig) -> dict[str, Any]:
    v = c.vessel
    return {
        "vessel": {
            "name": v.name,
            "M_RB": _list(v.M_RB),
            "M_A": _list(v.M_A),
            "D_L": _list(v.D_L),
            "D_NL": _list(v.D_NL),
            "W": v.W,
            "B": v.B,
            "r_g": _list(v.r_g),
            "r_b": _list(v.r_b),
        },
        "thrusters": [
            {
                "id": t.id,
                "position": _list(t.position),
                "direction": _list(t.direction),
                "max_thrust_forward": t.max_thrust_forward,
                "max_thrust_reverse": t.max_thrust_reverse,
            }
            for t in c.thrusters
        ],
        "sensors": [
            {
                "name": s.name,
                "kind": s.kind,
                "position": _list(s.position),
                "orientation": _list(s.orientation),
                "rate": s.rate,
            }
            for s in c.sensors
        ],
        "control_period": c.control_period,
        "origin_latitude": c.origin_latitude,
        "origin_longitude": c.origin_longitude,
        "parameters": c.parameters,
    }


def config_from_json(d: dict[str, Any]) -> ControlConfig:
    w = "reset.config"
    v = _get(d, "vessel", dict, w)
    vessel = NominalModel(
        name=text(v, "name", f"{w}.vessel"),
        M_RB=array(v, "M_RB", (6, 6), f"{w}.vessel"),
        M_A=array(v, "M_A", (6, 6), f"{w}.vessel"),
        D_L=array(v, "D_L", (6, 6), f"{w}.vessel"),
        D_NL=array(v, "D_NL", (6,), f"{w}.vessel"),
        W=number(v, "W", f"{w}.vessel"),
        B=number(v, "B", f"{w}.vessel"),
        r_g=array(v, "r_g", (3,), f"{w}.vessel"),
        r_b=array(v, "r_b", (3,), f"{w}.vessel"),
    )
    thrusters = tuple(
        ThrusterInfo(
            id=text(t, "id", f"{w}.thrusters[{i}]"),
            position=array(t, "position", (3,), f"{w}.thrusters[{i}]"),
            direction=array(t, "direction", (3,), f"{w}.thrusters[{i}]"),
            max_thrust_forward=number(t, "max_thrust_forward", f"{w}.thrusters[{i}]"),
            max_thrust_reverse=number(t, "max_thrust_reverse", f"{w}.thrusters[{i}]"),
        )
        for i, t in enumerate(_get(d, "thrusters", list, w))
    )
    sensors = tuple(
        SensorMounting(
            name=text(s, "name", f"{w}.sensors[{i}]"),
            kind=text(s, "kind", f"{w}.sensors[{i}]"),
            position=array(s, "position", (3,), f"{w}.sensors[{i}]"),
            orientation=array(s, "orientation", (3,), f"{w}.sensors[{i}]"),
            rate=number(s, "rate", f"{w}.sensors[{i}]"),
        )
        for i, s in enumerate(_get(d, "sensors", list, w))
    )
    return ControlConfig(
        vessel=vessel,
        thrusters=thrusters,
        sensors=sensors,
        control_period=number(d, "control_period", w),
        origin_latitude=number(d, "origin_latitude", w),
        origin_longitude=number(d, "origin_longitude", w),
        parameters=dict(_get(d, "parameters", dict, w)),
    )


def command_to_json(c: OperatorCommand) -> dict[str, Any]:
    return {"kind": c.kind, "payload": c.payload}


def command_from_json(d: dict[str, Any], where: str) -> OperatorCommand:
    return OperatorCommand(
        kind=text(d, "kind", where), payload=dict(_get(d, "payload", dict, where))
    )


def _nullable(a: np.ndarray) -> list[Any]:
    """A checked vector as JSON: NaN ('not available') as null, which JSON can carry."""
    values = _list(a)
    return values if all(map(math.isfinite, values)) else [v if v == v else None for v in values]


def status_to_json(step: int, s: ControlStatus) -> dict[str, Any]:
    """A status the contract's checks passed (checked_status): NaN goes as null."""
    return {
        "type": "status",
        "step": step,
        "mode": s.mode,
        "eta_hat": _nullable(s.eta_hat),
        "nu_hat": _nullable(s.nu_hat),
        "alarms": {str(k): bool(v) for k, v in s.alarms.items()},
        "signals": {str(k): float(v) if v == v else None for k, v in s.signals.items()},
    }


class StatusContractError(ProtocolError, ContractError):
    """A status line whose values break the contract: a decoding error of this package, and
    the control system's fault, worded as checked_status words it in-process."""


def status_from_json(d: dict[str, Any]) -> ControlStatus:
    """A status line, checked by the contract's own rules (null: 'not available')."""
    w = "status"
    if not isinstance(d, dict):
        raise ProtocolError(f"{w}: not a JSON object")
    for key in ("mode", "eta_hat", "nu_hat", "alarms", "signals"):
        if key not in d:
            raise ProtocolError(f"{w}: missing key '{key}'")
    raw = ControlStatus(d["mode"], d["eta_hat"], d["nu_hat"], d["alarms"], d["signals"])
    try:
        return checked_status(raw)
    except ContractError as exc:
        raise StatusContractError(str(exc)) from None
