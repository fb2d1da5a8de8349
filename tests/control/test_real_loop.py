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


def simulate(tmp_path: Path, title: str, duration: str, more: str = "") -> pd.DataFrame:
    path = tmp_path / f"{title}.yaml"
    path.write_text(CASE.format(title=title, duration=duration, more=more))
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
