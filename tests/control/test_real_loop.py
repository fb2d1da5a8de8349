"""ReferenceDP on the bench's own closed loop (hilbench.sim): Minerva fixtures, default sensors
(with their natural wild points, high-variance episodes and freezes), real thrusters."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hilbench.scenario import load_testcases
from hilbench.sim.build import build_simulation

CASE = """\
title: {title}
category: functional
vessel: minerva-kirkeby-master
environment:
  seabed: {{depth: 130}}
{current}
initial: {{north: 0, east: 0, depth: 100, heading: 0}}
duration: {duration}
seed: 1
events:
  - name: dp_on
    at: 0
    command:
      mode: dp
      setpoint: {{north: 0, east: 0, depth: 100, heading: 0}}
{more}
criteria:
  - name: ran
    expect: rms(truth.north) < 1000 m
"""


def simulate(
    tmp_path: Path, title: str, duration: str, more: str = "", current: str = ""
) -> pd.DataFrame:
    path = tmp_path / f"{title}.yaml"
    text = CASE.format(title=title, duration=duration, more=more, current=current)
    path.write_text(text)
    case = load_testcases(path)[0]
    result = build_simulation(case, case.seed).simulation.run()
    assert result.error is None
    return result.log


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def test_station_keeping_on_the_real_loop(tmp_path: Path) -> None:
    log = simulate(tmp_path, "sk", "3 min")
    s = log.t >= 60.0
    err = np.hypot(log["truth.north"], log["truth.east"])[s]
    assert rms(err) < 0.3 and err.max() < 1.0
    heading = np.angle(np.exp(1j * log["truth.yaw"][s]))
    assert math.degrees(rms(heading)) < 2.0
    assert rms(log["truth.down"][s] - 100.0) < 0.2


def test_ten_metre_step_on_the_real_loop(tmp_path: Path) -> None:
    step = "  - {name: step, at: 30, command: {setpoint: {north: 10}}}"
    log = simulate(tmp_path, "step", "110 s", step)
    after = log.t >= 30.0
    north = log["truth.north"][after]
    err = np.hypot(north - 10.0, log["truth.east"][after])
    assert (north.max() - 10.0) / 10.0 < 0.2
    assert log.t[after][err > 0.5].max() - 30.0 < 60.0


@pytest.mark.parametrize("outage", [60.0])
def test_hipap_dropout_on_the_real_loop(tmp_path: Path, outage: float) -> None:
    fault = (
        "  - {name: lost, at: 100, sensor_fault: {sensor: hipap, kind: dropout, "
        f"duration: {outage}}}}}"
    )
    log = simulate(tmp_path, "hipap", "170 s", fault)
    raised = log.t[log["cs.alarm.hipap_lost"].astype(bool) & (log.t >= 100.0)].iloc[0]
    assert raised - 100.0 < 5.0
    i0, i1 = np.searchsorted(log.t, [100.0, 100.0 + outage])
    drift = math.hypot(
        log["truth.north"].iloc[i1] - log["truth.north"].iloc[i0],
        log["truth.east"].iloc[i1] - log["truth.east"].iloc[i0],
    )
    assert drift < 2.0


def thruster_alarms(log: pd.DataFrame) -> dict[str, float]:
    """The thruster failure alarms raised: id -> first time."""
    prefix = "cs.alarm.thruster_failure_"
    return {
        c.removeprefix(prefix): float(log.t[log[c].astype(bool)].iloc[0])
        for c in log.columns
        if c.startswith(prefix) and log[c].astype(bool).any()
    }


def test_dvl_back_after_a_dropout_during_a_move_is_no_thruster_loss(tmp_path: Path) -> None:
    # Without the DVL the observer's velocity is its model's and its bias absorbs the model's
    # error at 0.35 m/s; when bottom track returns at 100 s, nu_hat and the bias jump back. The
    # residual read that jump as thruster 5's missing thrust (declared at 103.6 s, then 15 m
    # off in dp_degraded). No thruster fails here, so no alarm may come, and with all five
    # thrusters the vehicle is back on the target: within 1 m from 30 s after the DVL returns.
    events = (
        "  - {name: move, at: 30, command: {setpoint: {north: 20}}}\n"
        "  - {name: out, at: 40, sensor_fault: {sensor: dvl, kind: dropout, duration: 60}}"
    )
    current = "  current: {model: constant, speed: 0.3, direction: 90}"
    log = simulate(tmp_path, "dvl-move", "150 s", events, current)
    assert not any(log[f"thruster.{i}.failed"].any() for i in "12345")  # the truth: none
    assert thruster_alarms(log) == {}
    late = log.t >= 130.0
    err = np.hypot(log["truth.north"][late] - 20.0, log["truth.east"][late])
    assert err.max() < 1.0


def test_dp_engaged_after_a_current_reversal_in_idle_is_no_thruster_loss(tmp_path: Path) -> None:
    # In idle the thrusters are silent while the current turns 180 deg; the 60 s slow part of
    # the residual had not followed the observer's bias, and once DP engaged the lateral
    # thruster's column explained the difference (thruster 1 declared at 62.2 s).
    events = (
        "  - {name: idle, at: 30, command: {mode: idle}}\n"
        "  - {name: turning, at: 35, environment: "
        "{current: {model: constant, speed: 0.15, direction: 180}}}\n"
        "  - {name: reversed, at: 37, environment: "
        "{current: {model: constant, speed: 0.3, direction: 270}}}\n"
        "  - {name: dp_again, at: 45, command: {mode: dp}}"
    )
    current = "  current: {model: constant, speed: 0.3, direction: 90}"
    log = simulate(tmp_path, "reversal", "110 s", events, current)
    assert not any(log[f"thruster.{i}.failed"].any() for i in "12345")
    assert thruster_alarms(log) == {}
