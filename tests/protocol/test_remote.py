"""A lockstep session over TCP (and serial) against a small in-test control system."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
from protocol_test_controller import (
    CrashingController,
    OverridesStep,
    ProportionalController,
    TwoPhaseController,
    control_config,
    measurements_at,
)

from hilbench.control.contract import (
    ControlInput,
    ControlOutput,
    ControlSystemError,
    OperatorCommand,
    two_phase,
)
from hilbench.protocol.config import LinkConfig
from hilbench.protocol.link import Link, make_link
from hilbench.protocol.serve import control_main, serve_control_system
from hilbench.protocol.streams import FdStream

HERE = Path(__file__).parent
SETPOINT = OperatorCommand("setpoint", {"north": 12.0, "east": -3.0, "depth": 5.0, "heading": 1.0})
COMMANDS = {0: (OperatorCommand("mode", {"mode": "dp"}), SETPOINT)}


def _inputs(n: int) -> list[ControlInput]:
    return [ControlInput(0.1 * k, measurements_at(k), COMMANDS.get(k, ())) for k in range(n)]


def _run(link: Link, n: int) -> list:
    link.reset(control_config())
    return [link.step(inp) for inp in _inputs(n)]


def _serve_in_thread(link: Link, cs, **kw) -> threading.Thread:
    host, port = link.peer.address  # type: ignore[attr-defined]
    thread = threading.Thread(
        target=serve_control_system, args=(cs, host, port), kwargs=kw, daemon=True
    )
    thread.start()
    return thread


def _assert_same_outputs(local: list, remote: list) -> None:
    # Round-off: 1/32767 per command from the telegram, plus gain x 1 mm of position and
    # 0.2 x 1e-3 deg of heading; 5e-5 covers both.
    for k, (a, b) in enumerate(zip(local, remote, strict=True)):
        assert a.thruster_commands.keys() == b.thruster_commands.keys(), k
        for i in a.thruster_commands:
            assert b.thruster_commands[i] == pytest.approx(a.thruster_commands[i], abs=5e-5), k
        assert b.status.mode == a.status.mode
        np.testing.assert_allclose(b.status.eta_hat, a.status.eta_hat, atol=1e-3)


def test_lockstep_tcp_equals_inprocess():
    n = 40
    local = _run(make_link(LinkConfig(), ProportionalController(), np.random.default_rng(1)), n)
    link = make_link(LinkConfig(kind="tcp", connect_timeout=5), None, np.random.default_rng(1))
    cs = ProportionalController()
    thread = _serve_in_thread(link, cs)
    remote = _run(link, n)
    link.close()
    thread.join(timeout=5)
    assert not thread.is_alive()
    _assert_same_outputs(local, remote)
    assert remote[-1].status.signals["steps"] == n
    assert remote[5].thruster_commands["1"] != 0.0  # the setpoint command crossed the wire
    assert link.signals()["telegrams"] == n


def test_serial_over_a_pty_pair_equals_inprocess():
    master, slave = os.openpty()
    n = 20
    local = _run(make_link(LinkConfig(), ProportionalController(), np.random.default_rng(1)), n)
    cfg = LinkConfig(kind="serial", serial_device=os.ttyname(slave), connect_timeout=5)
    link = make_link(cfg, None, np.random.default_rng(1))
    thread = _serve_in_thread(
        link, ProportionalController(), data_stream=FdStream(master, "pty master")
    )
    remote = _run(link, n)
    link.close()
    thread.join(timeout=5)
    os.close(slave)
    _assert_same_outputs(local, remote)


def test_dropped_connection_reconnects_and_the_watchdog_trips_meanwhile():
    drop = {"kind": "disconnect", "start": 1.0, "end": 2.5}
    cfg = LinkConfig(kind="tcp", connect_timeout=5, watchdog_timeout=0.5, faults=[drop])
    link = make_link(cfg, None, np.random.default_rng(1))
    cs = ProportionalController()
    thread = _serve_in_thread(link, cs, reconnect_timeout=5)
    link.reset(control_config())
    tripped = []
    for inp in _inputs(40):
        out = link.step(inp)
        tripped.append(link.watchdog_tripped)
        if link.watchdog_tripped:
            assert all(c == 0.0 for c in out.thruster_commands.values())
    link.close()
    thread.join(timeout=5)
    # last valid telegram at t = 0.9; watchdog 0.5 s -> tripped from t = 1.5 (k = 15) until
    # the first telegram after the reconnect at t = 2.5 (k = 25)
    assert [k for k, x in enumerate(tripped) if x] == list(range(15, 25))
    assert link.signals()["reconnects"] == 1
    assert cs.steps == 40 - 15  # no ticks while dropped (k = 10..24)


def test_a_crashing_control_system_is_its_own_failure_with_its_traceback():
    link = make_link(LinkConfig(kind="tcp", connect_timeout=5), None, np.random.default_rng(1))
    _serve_in_thread(link, CrashingController())
    with pytest.raises(ControlSystemError) as info:
        _run(link, 10)
    # worded as in-process (sim/loop.py), so the item's reason is the same on every link
    assert str(info.value) == "control system raised RuntimeError: controller fell over"
    assert 'raise RuntimeError("controller fell over")' in str(info.value.__cause__)
    link.close()


def test_a_two_phase_system_answers_with_its_telegram_and_its_status_follows():
    n = 30
    local = _run(make_link(LinkConfig(), ProportionalController(), np.random.default_rng(1)), n)
    link = make_link(LinkConfig(kind="tcp", connect_timeout=5), None, np.random.default_rng(1))
    cs = TwoPhaseController()
    thread = _serve_in_thread(link, cs)
    assert link.overlaps
    link.reset(control_config())
    remote, built = [], []
    for k, inp in enumerate(_inputs(n)):
        out = link.step(inp, meanwhile=lambda k=k: built.append(k), status_later=True)
        assert out.status.signals.get("steps", 0.0) in (k, k + 1)  # the last, or come along
        remote.append(ControlOutput(out.thruster_commands, link.settle()))
        assert link.settle().signals["steps"] == k + 1  # settled once: nothing more owed
    link.close()
    thread.join(timeout=5)
    _assert_same_outputs(local, remote)
    assert built == list(range(n))  # the bench's own work, once per step
    assert cs.events[:4] == ["commands 1", "status 1", "commands 2", "status 2"]


def test_a_failing_second_phase_is_the_systems_failure_when_the_status_is_settled():
    link = make_link(LinkConfig(kind="tcp", connect_timeout=5), None, np.random.default_rng(1))
    _serve_in_thread(link, TwoPhaseController(fail_status_at=0.3))
    link.reset(control_config())
    inputs = _inputs(10)
    for inp in inputs[:3]:
        link.step(inp, status_later=True)
        link.settle()
    with pytest.raises(ControlSystemError, match="raised RuntimeError: monitoring fell over"):
        link.step(inputs[3], status_later=True)  # the error may come with the telegram,
        link.settle()  # or after it: at the latest here
    assert link.signals()["telegrams"] == 4  # step 3's came: its first phase ran
    link.close()


def test_a_subclass_that_overrides_step_is_served_in_one_piece():
    assert two_phase(TwoPhaseController()) is not None
    assert two_phase(OverridesStep()) is None
    assert two_phase(ProportionalController()) is None
    link = make_link(LinkConfig(kind="tcp", connect_timeout=5), None, np.random.default_rng(1))
    cs = OverridesStep()
    _serve_in_thread(link, cs)
    outputs = _run(link, 5)
    link.close()
    assert all(v == 0.0 for out in outputs[1:] for v in out.thruster_commands.values())
    assert cs.events[:2] == ["commands 1", "status 1"]  # via its step(), in one piece


def test_control_main_runs_a_separate_process(monkeypatch):
    cmd = [
        sys.executable,
        "-m",
        "hilbench.protocol",
        "--connect",
        "{host}:{port}",
        "--system",
        "protocol_test_controller:ProportionalController",
    ]
    env_path = os.pathsep.join([str(HERE), str(HERE.parents[1])])
    monkeypatch.setenv("PYTHONPATH", env_path + os.pathsep + os.environ.get("PYTHONPATH", ""))
    cfg = LinkConfig(kind="tcp", control_command=cmd, connect_timeout=20)
    link = make_link(cfg, None, np.random.default_rng(1))
    remote = _run(link, 10)
    link.close()
    local = _run(make_link(LinkConfig(), ProportionalController(), np.random.default_rng(1)), 10)
    _assert_same_outputs(local, remote)


def test_control_main_rejects_a_bad_system_name(capsys):
    assert control_main(["--connect", "127.0.0.1:9", "--system", "os:system()"]) == 2
    assert "module:Class" in capsys.readouterr().err
    assert control_main(["--connect", "nohost", "--system", "a:B"]) == 2


def test_control_main_reports_an_absent_bench():
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "hilbench.protocol",
            "--connect",
            "127.0.0.1:1",
            "--system",
            "protocol_test_controller:ProportionalController",
            "--connect-timeout",
            "0.2",
        ],
        env={**os.environ, "PYTHONPATH": os.pathsep.join([str(HERE), str(HERE.parents[1])])},
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert result.returncode == 1
    assert "cannot connect" in result.stderr


def test_realtime_pacing_does_not_wait_and_takes_the_newest_telegram():
    from hilbench.protocol.pacing import RealTimePacer

    # simulated time runs 5x faster than the wall clock here: no watchdog in this test
    cfg = LinkConfig(kind="tcp", pacing="realtime", connect_timeout=5, watchdog_timeout=100)
    link = make_link(cfg, None, np.random.default_rng(1))
    thread = _serve_in_thread(link, ProportionalController())
    link.reset(control_config())
    pacer = RealTimePacer(0.02)
    outs = []
    for inp in _inputs(30):
        pacer.wait()
        outs.append(link.step(inp))
    link.close()
    thread.join(timeout=5)
    assert link.signals()["telegrams"] >= 10  # answers arrive while the bench paces on
    assert link.signals()["timeouts"] == 0  # real time never waits for a step
    assert outs[-1].thruster_commands["1"] != 0.0
    assert len(pacer.lateness) == 30


def test_serial_hil_without_hardware_a_separate_process_on_a_bench_made_pty(monkeypatch):
    cmd = [
        sys.executable,
        "-m",
        "hilbench.protocol",
        "--connect",
        "{host}:{port}",
        "--system",
        "protocol_test_controller:ProportionalController",
        "--serial",
        "{serial}",
    ]
    env_path = os.pathsep.join([str(HERE), str(HERE.parents[1])])
    monkeypatch.setenv("PYTHONPATH", env_path + os.pathsep + os.environ.get("PYTHONPATH", ""))
    cfg = LinkConfig(kind="serial", serial_device="pty", control_command=cmd, connect_timeout=20)
    link = make_link(cfg, None, np.random.default_rng(1))
    remote = _run(link, 10)
    link.close()
    local = _run(make_link(LinkConfig(), ProportionalController(), np.random.default_rng(1)), 10)
    _assert_same_outputs(local, remote)


def test_realtime_two_loops_the_communication_loop_picks_up_telegrams_between_steps():
    from hilbench.protocol.pacing import TwoLoopPacer

    cfg = LinkConfig(kind="tcp", pacing="realtime", connect_timeout=5, watchdog_timeout=100)
    link = make_link(cfg, None, np.random.default_rng(1))
    thread = _serve_in_thread(link, ProportionalController())
    link.reset(control_config())
    pacer = TwoLoopPacer(simulation_period=0.05, communication_period=0.01)
    inputs, k, picked_up = _inputs(10), 0, 0
    while k < len(inputs):
        due = pacer.wait()
        if due:
            link.step(inputs[k])
            k += 1
        else:
            before = link.counts["received"]
            link.poll(inputs[k - 1].t if k else 0.0)
            picked_up += link.counts["received"] - before
    link.close()
    thread.join(timeout=5)
    # each answer comes back within a 10 ms communication tick, not at the next 50 ms step
    assert picked_up >= 3  # (most of them on an idle machine; 2 cores shared here)
    assert len(pacer.communication.lateness) == 50 and len(pacer.simulation_lateness) == 10


def test_load_system_finds_a_module_in_the_current_folder(tmp_path, monkeypatch):
    from hilbench.protocol.serve import load_system

    (tmp_path / "my_cs_module.py").write_text(
        "class Mine:\n    def reset(self, config): pass\n    def step(self, inp): return None\n"
    )
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", [p for p in sys.path if p not in ("", str(tmp_path))])
    assert type(load_system("my_cs_module:Mine")).__name__ == "Mine"
    with pytest.raises(ValueError, match="has no class"):
        load_system("my_cs_module:Other")


def test_the_control_process_starts_on_connect_not_when_the_link_is_built(tmp_path: Path):
    """`hilbench validate` builds every item without running it: nobody's process starts."""
    marker = tmp_path / "started"
    argv = [sys.executable, "-c", f"open({str(marker)!r}, 'w')"]
    cfg = LinkConfig(kind="tcp", control_command=argv, connect_timeout=2)
    link = make_link(cfg, None, np.random.default_rng(0))
    link.close()
    assert not marker.exists()
    link = make_link(cfg, None, np.random.default_rng(0))
    with pytest.raises(ControlSystemError, match="exited with status 0 before it connected"):
        link.reset(control_config())  # starts it; it writes the marker and never connects
    link.close()
    assert marker.exists()
