"""SIL over TCP (the reference DP as its own process) gives the in-process log bit for bit,
once the in-process run passes its messages through the same wire formats."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from hilbench.scenario.loader import load_testcases
from hilbench.sim.build import build_simulation

CASE = """\
id: sil-equivalence
title: Station keeping, link {kind}
category: integration
vessel: minerva-kirkeby-master
environment:
  current: {{model: constant, speed: 0.2, direction: 30}}
  seabed: {{depth: 150}}
initial: {{north: 0, east: 0, depth: 100, heading: 0}}
duration: 15 s
link: {{kind: {kind}, pacing: lockstep, options: {options}}}
seed: 1
events:
  - name: dp_on
    at: 0 s
    command:
      mode: dp
      setpoint: {{north: 1, east: 0, depth: 100, heading: 10}}
criteria:
  - name: depth
    expect: rms(truth.down - cmd.setpoint.depth) < 1 m
"""


def _log(tmp_path: Path, kind: str, options: str) -> pd.DataFrame:
    path = tmp_path / f"{kind}.yaml"
    path.write_text(CASE.format(kind=kind, options=options))
    (case,) = load_testcases(path)
    result = build_simulation(case, seed=1).simulation.run()
    assert result.error is None, result.error
    return result.log


def test_tcp_log_equals_inprocess_through_the_wire_formats(tmp_path: Path):
    tcp = _log(tmp_path, "tcp", "{connect_timeout: 30}")
    wired = _log(tmp_path, "inprocess", "{wire_formats: true}")
    plain = _log(tmp_path, "inprocess", "{}")
    columns = [c for c in wired.columns if not c.startswith("link.")]
    assert len(tcp) == len(wired) == 151  # t = 0, 0.1, ..., 15: one row and one step each
    pd.testing.assert_frame_equal(tcp[columns], wired[columns], check_exact=True)
    assert tcp["link.telegrams"].iloc[-1] == 151 and tcp["link.watchdog"].max() == 0.0
    # the plain in-process run differs only by the formats' round-off (mm, 1e-5 command)
    assert np.max(np.abs(plain["truth.north"] - tcp["truth.north"])) < 0.01
    assert np.max(np.abs(plain["cmd.thruster.1"] - tcp["cmd.thruster.1"])) < 0.01
