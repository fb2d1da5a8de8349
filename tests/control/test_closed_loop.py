"""Issue #6's closed-loop performance list, on the compact harness (Minerva, calm sea).

Errors are truth against the operator's setpoint; figures are measured after the first
60 s (initial fix and settling) unless said otherwise.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from harness import Run, SensorSim, minerva_config, run, sf30k_config

from hilbench.control.contract import OperatorCommand
from hilbench.control.reference import ReferenceDP
from hilbench.control.reference.guidance import lawnmower

DEPTH = 50.0
HOLD = OperatorCommand("setpoint", {"north": 0.0, "east": 0.0, "depth": DEPTH, "heading": 0.0})


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def horizontal(r: Run, after: float, north: float = 0.0, east: float = 0.0) -> np.ndarray:
    sel = r.t >= after
    return np.hypot(r.eta[sel, 0] - north, r.eta[sel, 1] - east)


@pytest.fixture(scope="module")
def calm() -> Run:
    return run(ReferenceDP(), 360.0, commands=[(0.0, HOLD)])


def test_station_keeping_in_calm_water(calm: Run) -> None:
    err = horizontal(calm, 60.0)
    sel = calm.t >= 60.0
    assert rms(err) < 0.3 and err.max() < 1.0
    assert math.degrees(rms(calm.eta[sel, 5])) < 2.0
    assert rms(calm.eta[sel, 2] - DEPTH) < 0.2
    assert calm.modes[-1] == "dp" and not any(calm.alarms[-1].values())


def test_station_keeping_in_current() -> None:
    # thesis 5.4: 0.3 m/s north and 0.2 m/s west
    r = run(ReferenceDP(), 200.0, commands=[(0.0, HOLD)], current_ned=(0.3, -0.2, 0.0))
    assert rms(horizontal(r, 60.0)) < 1.0
    assert not any(r.alarms[-1].values())  # the current is not mistaken for a failure


def test_ten_metre_step() -> None:
    step = OperatorCommand("setpoint", {"north": 10.0})
    r = run(ReferenceDP(), 110.0, commands=[(0.0, HOLD), (30.0, step)])
    after = r.t >= 30.0
    overshoot = (r.eta[after, 0].max() - 10.0) / 10.0
    outside = r.t[after][horizontal(r, 30.0, north=10.0) > 0.5]
    assert overshoot < 0.2
    assert outside.max() - 30.0 < 60.0


def test_lawnmower_cross_track() -> None:
    pts = lawnmower((0.0, 0.0, DEPTH), 0.0, 20.0, 4.0, 2)
    path = OperatorCommand("waypoints", {"points": [list(p) for p in pts[1:]], "speed": 0.3})
    r = run(ReferenceDP(), 190.0, commands=[(0.0, HOLD), (10.0, path)])
    errors = []
    for a, b in ((pts[0], pts[1]), (pts[2], pts[3])):  # the long legs, 3 m clear of corners
        d = np.array(b[:2]) - np.array(a[:2])
        t_hat = d / np.linalg.norm(d)
        rel = r.eta[:, :2] - np.array(a[:2])
        s = rel @ t_hat
        e = -t_hat[1] * rel[:, 0] + t_hat[0] * rel[:, 1]
        on_leg = (s > 3.0) & (s < np.linalg.norm(d) - 3.0) & (np.abs(e) < 2.0)
        errors.append(e[on_leg])
    cross = np.concatenate(errors)
    assert len(cross) > 300  # both legs were sailed
    assert rms(cross) < 0.5
    assert r.modes[-1] == "dp"  # at the end of the path it holds the last waypoint
    assert horizontal(r, r.t[-1], *pts[-1][:2]).max() < 0.5


def test_hipap_lost_for_a_minute() -> None:
    r = run(
        ReferenceDP(),
        170.0,
        commands=[(0.0, HOLD)],
        sensors=lambda rng: SensorSim(rng, hipap_outage=(100.0, 160.0)),
    )
    raised = r.first_alarm("hipap_lost", after=100.0)
    assert raised is not None and raised - 100.0 < 5.0
    i0, i1 = np.searchsorted(r.t, [100.0, 160.0])
    drift = np.hypot(*(r.eta[i1, :2] - r.eta[i0, :2]))
    assert drift < 2.0
    assert "dp_degraded" in r.modes[i0:i1] and r.modes[-1] == "dp"
    assert not r.alarms[i1 - 1]["position_reference_lost"]  # within the dead-reckoning limit


def test_position_reference_lost_beyond_the_limit_holds_heading_and_depth() -> None:
    cfg = minerva_config({"reference_dp": {"alarms": {"dead_reckoning_limit": 20.0}}})
    r = run(
        ReferenceDP(),
        100.0,
        config=cfg,
        commands=[(0.0, HOLD)],
        sensors=lambda rng: SensorSim(rng, hipap_outage=(40.0, 200.0)),
    )
    raised = r.first_alarm("position_reference_lost")
    assert raised is not None and 60.0 <= raised < 62.0
    assert r.modes[-1] == "heading_depth_hold"
    late = r.t > 65.0
    assert math.degrees(np.abs(r.eta[late, 5]).max()) < 2.0
    assert np.abs(r.eta[late, 2] - DEPTH).max() < 0.2
    assert r.signal("tau_cmd.surge")[late].max() == 0.0  # no horizontal thrust


def test_wild_point_rejected() -> None:
    r = run(
        ReferenceDP(),
        90.0,
        commands=[(0.0, HOLD)],
        sensors=lambda rng: SensorSim(rng, hipap_wild_points={60.0: (12.0, -7.0)}),
    )
    raised = r.first_alarm("hipap_wild_point")
    assert raised is not None and 61.0 <= raised < 62.0  # measured at 60 s, arrives 1 s later
    assert np.abs(r.eta_hat[r.t > 60.0, :2]).max() < 0.15
    assert horizontal(r, 60.0).max() < 0.3


def test_wild_point_passes_when_the_filter_is_disabled() -> None:
    cfg = minerva_config({"reference_dp": {"signal": {"wild_point_gate": None}}})
    r = run(
        ReferenceDP(),
        70.0,
        config=cfg,
        commands=[(0.0, HOLD)],
        sensors=lambda rng: SensorSim(rng, hipap_wild_points={60.0: (12.0, -7.0)}),
    )
    assert r.first_alarm("hipap_wild_point") is None
    # the model-trusting filter moves only ~2 % of the 12 m, but it moves
    assert np.abs(r.eta_hat[r.t > 61.0, 0]).max() > 0.15


def test_frozen_hipap_is_flagged_and_not_trusted() -> None:
    r = run(
        ReferenceDP(),
        90.0,
        commands=[(0.0, HOLD)],
        sensors=lambda rng: SensorSim(rng, frozen={"hipap": 60.0}),
    )
    raised = r.first_alarm("sensor_frozen_hipap")
    # the last fresh fix is measured at 59 s; its 4th copy (measured 62 s) arrives at 63 s
    assert raised is not None and 62.9 <= raised < 63.2
    assert r.first_alarm("hipap_lost", after=60.0) is not None
    assert horizontal(r, 60.0).max() < 0.5


def test_horizontal_thruster_lost_in_current() -> None:
    """Minerva has two horizontal thrusters left: it keeps heading and depth (the documented
    priority) and cannot hold its position against the current."""
    r = run(
        ReferenceDP(),
        140.0,
        commands=[(0.0, HOLD)],
        current_ned=(0.3, -0.2, 0.0),
        thruster_loss={"4": 100.0},
    )
    raised = r.first_alarm("thruster_failure_4")
    assert raised is not None and raised - 100.0 < 10.0
    assert r.modes[-1] == "dp_degraded"
    assert r.cmd_of("4")[r.t > raised + 0.1].max() == 0.0  # removed from the allocation
    late = r.t > raised + 20.0
    assert math.degrees(np.abs(r.eta[late, 5]).max()) < 5.0
    assert np.abs(r.eta[late, 2] - DEPTH).max() < 0.3
    others = [k for k, v in r.alarms[-1].items() if v and k.startswith("thruster_failure")]
    assert others == ["thruster_failure_4"]


def test_operator_flags_a_thruster_failed() -> None:
    failed = OperatorCommand("thruster_failed", {"id": "1", "failed": True})
    r = run(ReferenceDP(), 40.0, commands=[(0.0, HOLD), (20.0, failed)])
    assert r.first_alarm("thruster_failure_1") == pytest.approx(20.0)
    assert r.cmd_of("1")[r.t >= 20.0].max() == 0.0


@pytest.mark.parametrize("thruster", ["1", "4"])
def test_sf30k_holds_after_losing_a_horizontal_thruster(thruster: str) -> None:
    """SF 30k has four vectored horizontal thrusters: three still span surge, sway and yaw."""
    r = run(
        ReferenceDP(),
        140.0,
        config=sf30k_config(),
        commands=[(0.0, HOLD)],
        current_ned=(0.3, -0.2, 0.0),
        thruster_loss={thruster: 100.0},
    )
    raised = r.first_alarm(f"thruster_failure_{thruster}")
    assert raised is not None and raised - 100.0 < 10.0
    assert horizontal(r, 100.0).max() < 2.0
    settled = r.t > raised + 5.0
    assert math.degrees(np.abs(r.eta[settled, 5]).max()) < 5.0
    flagged = [k for k, v in r.alarms[-1].items() if v and k.startswith("thruster_failure")]
    assert flagged == [f"thruster_failure_{thruster}"]


def test_heading_and_depth_change_while_holding_position() -> None:
    turn = OperatorCommand("setpoint", {"heading": math.radians(90.0), "depth": DEPTH + 5.0})
    r = run(ReferenceDP(), 90.0, commands=[(0.0, HOLD), (20.0, turn)])
    late = r.t >= 70.0
    assert math.degrees(np.abs(r.eta[late, 5] - math.pi / 2).max()) < 2.0
    assert np.abs(r.eta[late, 2] - (DEPTH + 5.0)).max() < 0.2
    assert horizontal(r, 20.0).max() < 0.5  # the turn does not walk it off station
    assert math.degrees(np.abs(np.diff(r.eta[:, 5])).max()) < 1.0  # smooth: no jump


def test_a_gain_with_the_wrong_sign_fails_station_keeping() -> None:
    """The criteria above can fail: a sign error in the surge gain (a qualification mutant)."""
    m_surge, w = 460.0 + 293.0, 0.3
    kp = [-m_surge * w**2, m_surge * w**2, 786.0 * w**2, 107.3 * 0.8**2]
    cfg = minerva_config({"controller": {"Kp": kp}})
    r = run(ReferenceDP(), 80.0, config=cfg, commands=[(0.0, HOLD)])
    assert horizontal(r, 60.0).max() > 1.0
    assert r.first_alarm("position_error") is not None
