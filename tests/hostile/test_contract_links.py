"""One contract on every link: the same wrong control system gets the same verdict, the same
reason word for word, and the same log up to its failing step, in-process, over TCP and over
serial (a bench-made pty), run through the runner as a test case."""

from __future__ import annotations

import math
import os
import textwrap
from pathlib import Path

import pandas as pd
import pytest
from hostile_contract_systems import FAIL_AT

from hilbench.runner.execute import Outcome, judge, simulate
from hilbench.scenario import load_testcases

HERE = Path(__file__).parent
LINKS = {
    "inprocess": "{kind: inprocess}",
    "wire formats": "{kind: inprocess, options: {wire_formats: true}}",
    "tcp": "{kind: tcp}",
    "serial": "{kind: serial, options: {serial_device: pty}}",
}
CASE = """
id: {name}-{tag}
vessel: minerva-kirkeby-master
environment: {{seabed: {{depth: 150}}}}
initial: {{north: 0, east: 0, depth: 100, heading: 0}}
duration: 1 s
control: {{module: "hostile_contract_systems:{name}"}}
link: {spec}
criteria:
  - name: still submerged
    expect: final(truth.down) > 50 m
"""
MINERVA = "(the vessel's thrusters are '1', '2', '3', '4', '5')"
AT = f"control error at t={FAIL_AT:.3f} s: control system"
EXPECTED = {
    "UnknownIds": f"{AT} sent commands for unknown thrusters 'x1', 'x2', 'x3', 'x4', 'x5' "
    + MINERVA,
    "StringThrust": f"{AT} sent thruster '1' command '0.5' (str), not a number",
    "NoneThrust": f"{AT} sent thruster '1' command None, not a number",
    "ListOfThrusts": f"{AT} sent thruster_commands [0.1, 0.1, 0.1, 0.1, 0.1] (list), "
    "not a dict of thruster id -> number",
    "NoneStatus": f"{AT} sent status None, not a ControlStatus",
    "InfiniteEstimate": f"{AT} sent status.eta_hat[2] inf (float), not a finite number "
    "(NaN or None says 'not available')",
    "ExitInStep": f"{AT} raised SystemExit: the controller gave up",
    "TwoPhaseBadAlarm": f"{AT} sent status.alarms['lost'] 1 (int), not True or False",
    "RaiseInReset": "control error at t=0.000 s: control system reset() raised RuntimeError: "
    "no tuning for vessel minerva-kirkeby-master",
}


@pytest.fixture(autouse=True)
def _importable(monkeypatch: pytest.MonkeyPatch) -> None:
    """The systems' module for the control process a wire link starts, as for this one."""
    path = os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")])
    monkeypatch.setenv("PYTHONPATH", path)


def _run(tmp_path: Path, name: str, link: str) -> tuple[Outcome, str, str, str]:
    tag = link.replace(" ", "-")
    path = tmp_path / f"{name}-{tag}.yaml"
    path.write_text(textwrap.dedent(CASE.format(name=name, tag=tag, spec=LINKS[link])))
    (case,) = load_testcases(path)
    outcome = simulate(case, tmp_path / tag, seed=None, timeout=120.0)
    record = judge(case, outcome)
    return outcome, record.status, record.reason, record.traceback


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_a_wrong_system_is_the_same_error_on_every_link(tmp_path: Path, name: str) -> None:
    logged = {}
    for link in LINKS:
        outcome, status, reason, trace = _run(tmp_path, name, link)
        assert (link, status, reason) == (link, "error", EXPECTED[name])
        assert outcome.log is not None and outcome.log_file is not None
        # a raise carries the system's own traceback (also from its own process); a broken
        # contract is no raise of the system's: no traceback of the bench's frames instead
        raised = name in ("ExitInStep", "RaiseInReset")
        assert ("hostile_contract_systems.py" in trace) == raised and bool(trace) == raised
        logged[link] = outcome.log["t"].tolist() if len(outcome.log) else []
    # the simulated part is kept: every row before the failing step (none if reset failed)
    before = [] if name == "RaiseInReset" else pytest.approx([0.0, 0.1, 0.2])
    assert logged["inprocess"] == before
    assert logged["tcp"] == logged["serial"] == logged["wire formats"] == logged["inprocess"]


def test_an_estimate_not_available_yet_passes_on_every_link_logged_as_undefined(
    tmp_path: Path,
) -> None:
    for link in LINKS:
        outcome, status, reason, _ = _run(tmp_path, "NotAvailableUntilFirstFix", link)
        assert (link, status, reason) == (link, "passed", "")
        assert outcome.log_file is not None  # the outcome holds the criteria's columns only
        log = pd.read_parquet(tmp_path / link.replace(" ", "-") / outcome.log_file)
        first, fixed = log.iloc[0], log.iloc[3]  # t = 0 and t = FAIL_AT
        assert math.isnan(first["cs.estimate.north"]) and math.isnan(first["cs.estimate.yaw"])
        assert fixed["cs.estimate.north"] == pytest.approx(1.0, abs=1e-3)  # wire: 1 mm
        assert math.isnan(fixed["cs.signal.quality"]) and math.isnan(fixed["cs.signal.gone"])
