"""Lockstep SIL over TCP: simulated seconds per wall-clock second of the full closed loop.

A station-keeping test case on Minerva (0.3 m/s current, DP on at t = 0) is built as the
runner builds it, then its control system is replaced by the reference DP system running as
its own process (`python -m hilbench.protocol --system hilbench.control.reference:ReferenceDP`,
the same as `hilbench control`), reached through make_link(kind=tcp, lockstep). The wall
clock runs from the first step (the process start and connection are not loop time, nor is
loading the plant's compiled kernels: a short in-process run warms them first, so both
figures time the same loop). The same case in-process is timed too, for comparison.

    PYTHONPATH=$PWD python benchmarks/lockstep_tcp.py [--seconds 120]

prints `lockstep_tcp_rtf <value>`, `inprocess_rtf <value>` and the largest difference of
truth.north between the two runs (the wire formats' round-off, propagated by the loop).

The two processes overlap where the physics lets them (docs/protocol.md, section 4): while
the control system computes step k the bench builds that row's own columns and reads step
k-1's status; the system's monitoring, alarms and status (TwoPhaseStep) run while the plant
steps on. Where it went on the 2-core machine (load ~1), in ms of wall time per simulated
second (10 control steps, 20 plant steps, 10 log rows), cycle ~8.5 (rtf ~118): control-system
side, frames decoded 0.35, first phase (fusion, guidance, control, allocation) 2.4, second
phase 1.3, status JSON 0.7, waiting for the bench 1.5; bench side, plant 0.8, sensors 1.0,
frames encoded 0.3, row columns 0.6 and the last status settled 1.3 (both while the control
system steps), waiting for the telegram 2.8.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from hilbench.protocol import LinkConfig, make_link
from hilbench.scenario.loader import load_testcases
from hilbench.sim.build import build_simulation

CASE = """\
id: bench-lockstep
title: Station keeping for the lockstep benchmark
category: performance
vessel: minerva-kirkeby-master
environment:
  current: {{model: constant, speed: 0.3, direction: 45}}
  seabed: {{depth: 130}}  # DVL in bottom lock (30 m altitude)
initial: {{north: 0, east: 0, depth: 100, heading: 0}}
duration: {seconds} s
seed: 1
events:
  - name: dp_on
    at: 0
    command:
      mode: dp
      setpoint: {{north: 0, east: 0, depth: 100, heading: 0}}
criteria:
  - name: horizontal position
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
"""
SERVE = [sys.executable, "-m", "hilbench.protocol", "--connect", "{host}:{port}",
         "--system", "hilbench.control.reference:ReferenceDP"]  # fmt: skip


def _run(seconds: float, remote: bool) -> tuple[float, np.ndarray]:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bench-lockstep.yaml"
        path.write_text(CASE.format(seconds=seconds))
        (case,) = load_testcases(path)
    sim = build_simulation(case, seed=1).simulation
    link = None
    if remote:
        config = LinkConfig(kind="tcp", control_command=SERVE, connect_timeout=30)
        link = make_link(config, None, np.random.default_rng(1))
        sim.parts.control = link
        sim.parts.link = link
        link.peer.connect()  # type: ignore[attr-defined]  # process start is not loop time
    wall0 = time.perf_counter()
    result = sim.run()
    wall = time.perf_counter() - wall0
    if link is not None:
        link.close()
    if result.error is not None:
        raise SystemExit(f"run failed: {result.error}")
    return seconds / wall, result.log["truth.north"].to_numpy()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=120.0, help="simulated seconds")
    args = parser.parse_args()
    _run(2.0, remote=False)  # numba's cached kernels load on first use: not loop time
    rtf_tcp, north_tcp = _run(args.seconds, remote=True)
    rtf_local, north_local = _run(args.seconds, remote=False)
    print(f"lockstep_tcp_rtf {rtf_tcp:.0f}")
    print(f"inprocess_rtf {rtf_local:.0f}")
    print(f"lockstep_tcp_max_north_difference_m {np.max(np.abs(north_tcp - north_local)):.2e}")


if __name__ == "__main__":
    main()
