"""Synthetic run directories for the report tests and benchmark.

`write_run` writes a record.json and one Parquet log per item with the columns the real
recorder writes: a DP hold at a setpoint with a step in north, HiPAP noise with a wild point,
a HiPAP freeze between a fault and a clear event, four thrusters with a first-order lag,
and a force breakdown. The numbers are plausible, not simulated: the report only draws them.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from hilbench.runner.record import (
    AlarmRecord,
    CriterionResult,
    EventRecord,
    ItemRecord,
    RunRecord,
)

THRUSTERS = ("1", "2", "3", "4")


def synthetic_log(seed: int, duration: float = 120.0, rate_hz: float = 10.0) -> pd.DataFrame:
    """A log of a DP hold with a 5 m north step at t = 30 s and a HiPAP freeze 60-80 s.

    Odd seeds log thruster commands normalised to -1..1, even seeds in newtons.
    """
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration, 1.0 / rate_hz)
    step = np.where(t >= 30.0, 5.0, 0.0)
    response = np.where(t >= 30.0, 5.0 * (1 - np.exp(-(t - 30.0) / 8.0)), 0.0)
    north = response + 0.05 * np.sin(0.3 * t)
    east = 0.2 * np.sin(0.05 * t)
    down = 60.0 + 0.1 * np.exp(-t / 10.0)
    yaw = math.radians(45.0) + 0.02 * np.sin(0.1 * t)
    u = np.gradient(north, t) * math.cos(math.radians(45.0))
    v = -np.gradient(north, t) * math.sin(math.radians(45.0))
    w = np.gradient(down, t)
    r = np.gradient(yaw, t)
    frozen = (t >= 60.0) & (t < 80.0)
    hipap_n = north + rng.normal(0.0, 0.15, t.size)
    hipap_e = east + rng.normal(0.0, 0.15, t.size)
    hipap_n[frozen] = hipap_n[np.argmax(frozen)]
    hipap_e[frozen] = hipap_e[np.argmax(frozen)]
    hipap_n[int(45.0 * rate_hz)] += 6.0  # a wild point
    cols: dict[str, np.ndarray] = {
        "t": t,
        "truth.north": north,
        "truth.east": east,
        "truth.down": down,
        "truth.yaw": yaw,
        "truth.u": u,
        "truth.v": v,
        "truth.w": w,
        "truth.r": r,
        "sensor.hipap.north": hipap_n,
        "sensor.hipap.east": hipap_e,
        "sensor.hipap.north_true": north,
        "sensor.hipap.east_true": east,
        "sensor.hipap.valid": np.ones(t.size, dtype=bool),
        "sensor.hipap.fault": frozen.astype(float),
        "sensor.pressure.depth": down + rng.normal(0.0, 0.02, t.size),
        "sensor.imu.heading": np.mod(yaw + rng.normal(0.0, 0.003, t.size), 2 * math.pi),
        "cs.estimate.north": north + 0.03,
        "cs.estimate.east": east - 0.02,
        "cs.estimate.down": down,
        "cs.estimate.yaw": yaw,
        "cs.estimate.u": u,
        "cs.estimate.v": v,
        "cs.setpoint.north": step,
        "cs.setpoint.east": np.zeros_like(t),
        "cs.setpoint.down": np.full_like(t, 60.0),
        "cs.setpoint.yaw": np.full_like(t, math.radians(45.0)),
        "cs.alarm.hipap_frozen": ((t >= 63.0) & (t < 81.0)).astype(float),
    }
    alpha = 1.0 - math.exp(-(1.0 / rate_hz) / 0.2)  # first-order lag, T = 0.2 s
    for i, tid in enumerate(THRUSTERS):
        cmd = 120.0 * (step - response) / 5.0 * (1 if i % 2 else -1) + rng.normal(0, 2, t.size)
        thrust = np.empty_like(cmd)
        acc = 0.0
        for k, c in enumerate(cmd):
            acc += alpha * (c - acc)
            thrust[k] = acc
        # odd seeds log a normalised command (-1..1), as some control systems do
        cols[f"cmd.thruster.{tid}"] = cmd / 150.0 if seed % 2 else cmd
        cols[f"thruster.{tid}.thrust"] = thrust
    for axis, vel, d_l, d_nl in (("x", u, 25.0, 60.0), ("y", v, 30.0, 80.0), ("n", r, 8.0, 5.0)):
        cols[f"force.damping_linear.{axis}"] = -d_l * vel
        cols[f"force.damping_nonlinear.{axis}"] = -d_nl * np.abs(vel) * vel
        cols[f"force.umbilical.{axis}"] = -0.1 * d_nl * np.abs(vel) * vel
    return pd.DataFrame(cols)


def criterion(
    name: str,
    measured: float | None,
    limit: float,
    verdict: str,
    *,
    marginal: float | None = None,
    first_violation: float | None = None,
    unit: str = "m",
) -> CriterionResult:
    return CriterionResult(
        name=name,
        expression=f"max(norm(truth.north - cs.setpoint.north, truth.east)) <= {limit}",
        measured=measured,
        limit=limit,
        marginal=marginal,
        unit=unit,
        verdict=verdict,  # type: ignore[arg-type]
        first_violation=first_violation,
    )


def events() -> list[EventRecord]:
    return [
        EventRecord(name="setpoint north 5 m", kind="command", t=30.0, detail="north=5"),
        EventRecord(name="freeze", kind="sensor_fault", t=60.0, detail="freeze on hipap (h1)"),
        EventRecord(
            name="unfreeze", kind="clear_sensor_fault", t=80.0, detail="cleared freeze on hipap"
        ),
        EventRecord(name="end", kind="end", t=119.9),
    ]


def item(item_id: str, status: str, criteria: list[CriterionResult], **kw: object) -> ItemRecord:
    fields: dict[str, object] = {
        "id": item_id,
        "title": f"Station keeping, {item_id}",
        "category": "failure",
        "fmea": ["FMEA-HIPAP-FREEZE"],
        "requirements": ["REQ-DP-01"],
        "purpose": "Hold position through a HiPAP freeze.",
        "preconditions": ["ROV in DP at 60 m depth", "HiPAP and pressure gauge valid"],
        "source": f"testcases/fmea/{item_id}.yaml",
        "status": status,
        "seed": 7,
        "setup": {
            "vessel": {"name": "minerva", "uncertainty": {"M_A": 1.07, "D_L": 0.93}},
            "sensors": {"hipap": {"rate_hz": 1.0, "sigma_m": 0.15}},
            "environment": {"current": {"speed": 0.2, "direction_deg": 90}},
            "link": "in-process",
            "control_system": "reference",
        },
        "events": events(),
        "criteria": criteria,
        "alarms": [AlarmRecord(name="hipap_frozen", raised=63.0, cleared=81.0, expected=True)],
        "sim_time": 120.0,
        "wall_time": 1.5,
        "log_file": f"logs/{item_id}.parquet",
    }
    fields.update(kw)
    return ItemRecord.model_validate(fields)


def mixed_items() -> list[ItemRecord]:
    """One item of each outcome: passed, failed, marginal (a verdict), error, skipped."""
    return [
        item("hold-pass", "passed", [criterion("position error", 0.81, 2.0, "pass")]),
        item(
            "hold-fail",
            "failed",
            [
                criterion("position error", 3.42, 2.0, "fail", first_violation=64.2),
                criterion("heading error", 1.5, 5.0, "pass", unit="deg"),
            ],
            fmea=["FMEA-HIPAP-FREEZE", "FMEA-THR-1-LOST"],
        ),
        item(
            "hold-marginal",
            "passed",
            [criterion("position error", 1.83, 2.0, "marginal", marginal=1.6)],
            category="performance",
            fmea=[],
            requirements=["REQ-DP-02"],
        ),
        item(
            "cs-crash",
            "error",
            [],
            reason="control system raised ZeroDivisionError at t=12.3 s",
            fmea=["FMEA-LINK-SILENT"],
            log_file=None,
            events=[],
            alarms=[],
        ),
        item(
            "serial-hil",
            "skipped",
            [],
            reason="no serial port on this machine",
            fmea=[],
            category="integration",
            log_file=None,
            events=[],
            alarms=[],
        ),
    ]


def write_run(
    run_dir: Path,
    items: list[ItemRecord] | None = None,
    *,
    duration: float = 120.0,
    **record_fields: object,
) -> Path:
    """A run directory with record.json and a log for every item that names a log file."""
    items = mixed_items() if items is None else items
    (run_dir / "logs").mkdir(parents=True, exist_ok=True)
    for k, it in enumerate(items):
        if it.log_file:
            synthetic_log(seed=k, duration=duration).to_parquet(run_dir / it.log_file)
    fields: dict[str, object] = {
        "run_id": "20261213-171500-abc123",
        "started": "2026-12-13T17:15:00Z",
        "finished": "2026-12-13T17:16:40Z",
        "program_title": "Minerva DP FAT",
        "program_revision": "B",
        "phase": "FAT",
        "hilbench_version": "0.1.0",
        "environment": {"python": "3.11.9", "platform": "linux", "machine": "x86_64"},
        "system_under_test": {
            "name": "reference DP",
            "version": "0.1.0",
            "commit": "3e0f685",
            "configuration": {"observer": "kalman", "controller": "pid"},
        },
        "items": items,
    }
    fields.update(record_fields)
    record = RunRecord.model_validate(fields)
    (run_dir / "record.json").write_text(record.model_dump_json(indent=1), encoding="utf-8")
    return run_dir


FMEA_SHEET = """\
items:
  - id: FMEA-HIPAP-FREEZE
    component: HiPAP
    failure_mode: frozen position
    severity: major
  - id: FMEA-THR-1-LOST
    component: thruster 1
    failure_mode: lost
    severity: critical
  - id: FMEA-DVL-LOST
    component: DVL
    failure_mode: signal lost
    severity: minor
  - id: FMEA-LINK-SILENT
    component: link
    failure_mode: control system silent
requirements:
  - id: REQ-DP-01
    text: hold position within 2 m through a single sensor failure
  - id: REQ-DP-02
    text: hold position within 2 m in 0.2 m/s current
  - id: REQ-DP-03
    text: raise an alarm within 5 s of a position reference freezing
"""
