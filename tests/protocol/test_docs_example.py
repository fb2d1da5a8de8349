"""The plain-Python control system of docs/protocol.md section 8 works against the bench."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import pytest
from protocol_test_controller import control_config, measurements_at

from hilbench.control.contract import ControlInput, OperatorCommand
from hilbench.protocol import LinkConfig, make_link

DOC = Path(__file__).parents[2] / "docs" / "protocol.md"


def _example() -> str:
    text = DOC.read_text()
    section = text[text.index("## 8. A control system in plain Python") :]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    assert match is not None
    return match.group(1)


def test_the_documented_example_holds_depth(tmp_path: Path):
    script = tmp_path / "doc_controller.py"
    script.write_text(_example())
    assert "hilbench" not in script.read_text()  # written from the document alone
    cfg = LinkConfig(
        kind="tcp",
        control_command=[sys.executable, str(script), "{host}:{port}"],
        connect_timeout=20,
    )
    link = make_link(cfg, None, np.random.default_rng(0))
    link.reset(control_config())
    setpoint = (OperatorCommand("setpoint", {"depth": 5.0}),)
    outs = [
        link.step(ControlInput(0.1 * k, measurements_at(k), setpoint if k == 0 else ()))
        for k in range(20)
    ]
    link.close()
    for k, out in enumerate(outs):
        depth = 1 + 0.01 * k  # the pressure reading of measurements_at(k)
        expected = round(0.05 * (5.0 - depth) * 32767) / 32767
        assert out.thruster_commands["3"] == pytest.approx(expected, abs=1e-12), k
        assert out.thruster_commands["1"] == 0.0
        assert out.status.signals["depth"] == pytest.approx(depth, abs=5e-4)
    assert link.signals()["bad_telegrams"] == 0
