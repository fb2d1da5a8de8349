"""The documented minimal control system meets the contract and holds station."""

from __future__ import annotations

import numpy as np
from harness import run

from hilbench.control.contract import ControlSystem
from hilbench.control.example import MinimalDP


def test_minimal_example_is_a_control_system_and_holds_station() -> None:
    cs = MinimalDP()
    assert isinstance(cs, ControlSystem)
    r = run(cs, 120.0)
    sel = r.t > 60.0
    start = r.eta_hat[np.argmax(r.t > 5.0), :2]  # it holds where it first found itself
    err = np.hypot(r.eta[sel, 0] - start[0], r.eta[sel, 1] - start[1])
    assert err.max() < 1.0
    assert all(-1.0 <= c <= 1.0 for cmd in r.commands for c in cmd.values())
