"""A control process the bench starts (`control: {command: [...]}`): one that dies is
reported at once with its exit status and its last stderr, a slow start is no failure, a
hung one still times out."""

from __future__ import annotations

import os
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from hostile_contract_systems import two_thruster_config

from hilbench.control.contract import ControlSystemError
from hilbench.protocol.config import LinkConfig
from hilbench.protocol.link import make_link
from hilbench.runner.execute import judge, simulate
from hilbench.scenario import load_testcases

HERE = Path(__file__).parent
SERVE = [  # `hilbench control` for a system of hostile_contract_systems
    "-m",
    "hilbench.cli",
    "control",
    "--connect",
    "{host}:{port}",
    "--system",
]


@pytest.fixture(autouse=True)
def _importable(monkeypatch: pytest.MonkeyPatch) -> None:
    path = os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")])
    monkeypatch.setenv("PYTHONPATH", path)


def _reset(argv: list[str], **options: float) -> tuple[float, Exception | None]:
    """Start `argv` as the control process and reset it: (wall s, the error or None)."""
    cfg = LinkConfig(kind="tcp", control_command=argv, **options)  # type: ignore[arg-type]
    link = make_link(cfg, None, np.random.default_rng(0))
    t0 = time.monotonic()
    error: Exception | None = None
    try:
        link.reset(two_thruster_config())
    except Exception as exc:
        error = exc
    elapsed = time.monotonic() - t0
    t1 = time.monotonic()
    link.close()
    assert time.monotonic() - t1 < 3.0  # a process that never came is not waited for
    return elapsed, error


def test_a_process_that_exits_at_once_is_reported_at_once_with_its_status_and_stderr(
    capfd: pytest.CaptureFixture[str],
) -> None:
    script = "import sys; sys.stderr.write('step 1\\nstep 2\\nno licence for mydp\\n'); sys.exit(3)"
    elapsed, error = _reset([sys.executable, "-c", script], connect_timeout=30)
    assert "no licence for mydp" in capfd.readouterr().err  # passed on, as if inherited
    assert isinstance(error, ControlSystemError)
    assert str(error) == (
        f"control system process ({Path(sys.executable).name}) exited with status 3 before it "
        "connected; the last lines of its stderr:\nstep 1\nstep 2\nno licence for mydp"
    )
    assert elapsed < 3.0  # not the 30 s connect timeout (Python starts in ~0.1 s; 2 busy cores)


def test_a_process_killed_by_a_signal_says_which_and_its_stderr_is_quoted_escaped() -> None:
    script = "import os, signal, sys; sys.stderr.write('\\x1b[31mpanic\\x1b[0m\\n'); "
    script += "sys.stderr.flush(); os.kill(os.getpid(), signal.SIGKILL)"
    elapsed, error = _reset([sys.executable, "-c", script], connect_timeout=30)
    assert isinstance(error, ControlSystemError)
    assert str(error).endswith(
        "was killed by SIGKILL before it connected; the last lines of its stderr:\n"
        "\\x1b[31mpanic\\x1b[0m"  # a colour escape shown, not passed on to a report raw
    )
    assert elapsed < 3.0


def test_a_program_that_does_not_exist_is_named() -> None:
    _, error = _reset(["/nonexistent/mydp", "{host}:{port}"])
    assert isinstance(error, ControlSystemError)
    assert str(error).startswith("control system process could not start: [Errno 2]")
    assert "/nonexistent/mydp" in str(error)


def test_a_slow_start_is_not_a_failure_the_connect_timeout_counts_from_the_connection() -> None:
    # 1.5 s of "imports" before it connects, three times the connect timeout: fine
    slow = "import runpy, sys, time; time.sleep(1.5); sys.argv[0] = 'hilbench'; "
    slow += "runpy.run_module('hilbench.cli', run_name='__main__')"
    argv = [sys.executable, "-c", slow, *SERVE[2:], "hostile_contract_systems:Quiet"]
    elapsed, error = _reset(argv, connect_timeout=0.5, start_timeout=60)
    assert error is None
    assert elapsed > 1.5


def test_a_hung_process_times_out_after_start_timeout_and_is_killed() -> None:
    argv = [sys.executable, "-c", "import time; time.sleep(600)"]
    elapsed, error = _reset(argv, connect_timeout=30, start_timeout=1.0)
    assert isinstance(error, ControlSystemError)
    assert str(error) == (
        "control system process did not connect within 1.0 s of its start "
        "(link option start_timeout) and is still running"
    )
    assert 1.0 <= elapsed < 3.0


def test_a_process_that_dies_during_the_run_is_reported_with_its_last_words(
    tmp_path: Path,
) -> None:
    case_file = tmp_path / "dies.yaml"
    command = [sys.executable, *SERVE, "hostile_contract_systems:ProcessDiesInStep"]
    case_file.write_text(
        textwrap.dedent(f"""
        id: dies
        vessel: minerva-kirkeby-master
        initial: {{north: 0, east: 0, depth: 100, heading: 0}}
        duration: 1 s
        control: {{command: {command!r}}}
        link: {{kind: tcp}}
        criteria:
          - name: still submerged
            expect: final(truth.down) > 50 m
        """)
    )
    (case,) = load_testcases(case_file)
    outcome = simulate(case, tmp_path, seed=None, timeout=120.0)
    record = judge(case, outcome)
    assert record.status == "error"
    assert record.reason == (
        f"control error at t=0.300 s: control system process ({Path(sys.executable).name}) "
        "exited with status 7 during the run; the last lines of its stderr:\n"
        "fatal: thruster driver lost"
    )
    assert outcome.log is not None and outcome.log["t"].tolist() == pytest.approx([0, 0.1, 0.2])
