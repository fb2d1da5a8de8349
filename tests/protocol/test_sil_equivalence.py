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


FAULTS = """\
  - {name: slow, at: 2 s, link_fault: {kind: latency, params: {extra: 0.25 s}}}
  - {name: lossy, at: 3 s, link_fault: {kind: packet_loss, params: {probability: 0.2}}}
  - {name: noisy, at: 3 s, link_fault: {kind: corrupt, params: {probability: 0.2}}}
  - {name: cut, at: 6 s, link_fault: {kind: disconnect}}
  - {name: mended, at: 7 s, clear_link_fault: {kind: disconnect}}
  - {name: quiet, at: 9 s, link_fault: {kind: silent}}
  - {name: clear, at: 10 s, clear_link_fault: {}}
"""


def _run_tcp(tmp_path: Path, monkeypatch, overlap: bool):  # type: ignore[no-untyped-def]
    from hilbench.protocol.link import Link

    monkeypatch.setattr(
        Link, "overlaps", property(lambda self: overlap and self.cfg.pacing == "lockstep")
    )
    path = tmp_path / f"faults-{overlap}.yaml"
    text = CASE.format(kind="tcp", options="{connect_timeout: 30}")
    path.write_text(text.replace("criteria:", FAULTS + "criteria:"))
    (case,) = load_testcases(path)
    return build_simulation(case, seed=1).simulation.run()


def test_the_overlapped_loop_logs_what_the_plain_one_does_through_link_faults(
    tmp_path: Path, monkeypatch
):
    plain = _run_tcp(tmp_path, monkeypatch, overlap=False)
    overlapped = _run_tcp(tmp_path, monkeypatch, overlap=True)
    assert plain.error is None and overlapped.error is None
    pd.testing.assert_frame_equal(overlapped.log, plain.log, check_exact=True)  # link.* too
    assert overlapped.alarms == plain.alarms and overlapped.events == plain.events
    log = plain.log
    assert log["link.disconnected"].sum() == 10 and log["link.reconnects"].iloc[-1] == 1
    assert log["link.measurements_lost"].iloc[-1] > 0 and log["link.corrupted"].iloc[-1] > 0
