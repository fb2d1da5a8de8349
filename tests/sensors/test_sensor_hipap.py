"""HiPAP SSBL: noise geometry, acoustic delay, the rear lever arm, wild points."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from pydantic import ValidationError
from sensorkit import run, suite_of, truth

from hilbench.sensors.faults import SensorFaultSpec
from hilbench.sensors.truth import ShipState

CLEAN = {
    "kind": "hipap",
    "name": "hipap",
    "rate": 1.0,
    "latency": 0.0,
    "noise": 0.0,
    "angle_noise": 0.0,
    "heading_noise": 0.0,
    "transducer_position": [0.0, 0.0, 4.0],
    "position": [0.0, 0.0, 0.0],
}


def test_clean_fix_is_the_transponder_relative_to_the_transducer() -> None:
    ship = ShipState(10.0, -5.0, math.radians(30.0))
    suite = suite_of(CLEAN)
    (m,) = run(suite, 0.5, eta=(40.0, 25.0, 104.0, 0, 0, 0), ship=ship)
    # transducer straight under the ship's reference point, 4 m down
    assert (m.north, m.east, m.depth) == pytest.approx((40.0, 25.0, 104.0), abs=1e-12)
    assert (m.north_rel, m.east_rel) == pytest.approx((30.0, 30.0), abs=1e-12)
    # ship frame: rotate the north-up offset by -30 deg
    c, s = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))
    assert m.x_ship == pytest.approx(c * 30.0 + s * 30.0, abs=1e-12)
    assert m.y_ship == pytest.approx(-s * 30.0 + c * 30.0, abs=1e-12)


def test_delay_is_acoustic_travel_plus_processing() -> None:
    # slant range from (0, 0, 4) to (300, 400, 4): 500 m, one-way travel 500 / 1500 s
    suite = suite_of({**CLEAN, "latency": 0.4})
    msgs = run(suite, 3.0, h=0.01, eta=(300.0, 400.0, 4.0, 0, 0, 0))
    assert msgs
    for m in msgs:
        assert m.t_arrival - m.t == pytest.approx(0.4 + 500.0 / 1500.0, abs=1e-12)


def test_noise_along_and_across_the_line_of_sight() -> None:
    # sigma_R along l; R sigma_theta across it (two components), R = |(60, 80, 96)| = 138.6 m
    sigma_R, sigma_theta = 0.2, math.radians(0.3)
    suite = suite_of({**CLEAN, "rate": 5.0, "noise": sigma_R, "angle_noise": 0.3})
    p = np.array([60.0, 80.0, 100.0])
    msgs = run(suite, 1200.0, h=0.2, eta=(*p, 0, 0, 0))
    d = p - np.array([0.0, 0.0, 4.0])
    R = float(np.linalg.norm(d))
    l = d / R
    a = np.array([-l[1], l[0], 0.0]) / math.hypot(l[0], l[1])
    b = np.cross(l, a)
    err = np.array([[m.north, m.east, m.depth] for m in msgs]) - p
    assert len(err) > 5000
    assert np.std(err @ l) == pytest.approx(sigma_R, rel=0.05)
    assert np.std(err @ a) == pytest.approx(R * sigma_theta, rel=0.05)
    assert np.std(err @ b) == pytest.approx(R * sigma_theta, rel=0.05)
    assert abs(np.mean(err @ l)) < 4 * sigma_R / math.sqrt(len(err))
    expected = math.sqrt(sigma_R**2 + 2 * (R * sigma_theta) ** 2)
    assert msgs[-1].expected_accuracy == pytest.approx(expected, rel=1e-9)


def test_turning_moves_the_rear_transponder() -> None:
    # transponder 0.65 m aft: at heading psi it sits at eta_1 + R_z(psi) [-0.65, 0, 0]
    suite = suite_of({**CLEAN, "position": [-0.65, 0.0, 0.0]})
    for k, psi_deg in enumerate((0.0, 90.0, 180.0, 270.0)):
        psi = math.radians(psi_deg)
        suite.sample(truth(float(k), eta=(20.0, 10.0, 50.0, 0, 0, psi)))
        (m,) = suite.deliver(k + 1.0)
        assert m.north == pytest.approx(20.0 - 0.65 * math.cos(psi), abs=1e-9)
        assert m.east == pytest.approx(10.0 - 0.65 * math.sin(psi), abs=1e-9)


def test_pure_yaw_rate_sweeps_the_measured_point_around_the_centre() -> None:
    # rotating at r about the centre, the transponder moves on a circle of radius 0.65 m:
    # between fixes 1 s apart its measured position moves by the chord 2 * 0.65 * sin(r / 2)
    r = math.radians(10.0)
    suite = suite_of({**CLEAN, "position": [-0.65, 0.0, 0.0]})
    fixes = []
    for k in range(6):
        suite.sample(truth(float(k), eta=(0.0, 0.0, 50.0, 0, 0, r * k), nu=(0, 0, 0, 0, 0, r)))
        fixes.extend(suite.deliver(k + 1.0))
    for a, b in itertools.pairwise(fixes):
        chord = math.hypot(b.north - a.north, b.east - a.east)
        assert chord == pytest.approx(2 * 0.65 * math.sin(r / 2), abs=1e-9)
        assert math.hypot(a.north, a.east) == pytest.approx(0.65, abs=1e-9)


def test_wild_points_arrive_at_the_configured_rate() -> None:
    # per 1-s fix an outlier with probability p = 1 - exp(-1 / 20); over n fixes the count is
    # binomial(n, p): within 4 standard deviations of n p
    wild = {"kind": "wild_points", "mean_interval": 20.0, "magnitude": 10.0}
    suite = suite_of({**CLEAN, "behaviour": [wild]}, seed=11)
    msgs = run(suite, 20_000.0, h=1.0, eta=(30.0, 40.0, 50.0, 0, 0, 0))
    n = len(msgs)
    jumps = [math.hypot(m.north - 30.0, m.east - 40.0) for m in msgs]
    count = sum(1 for j in jumps if j > 1.0)
    p = -math.expm1(-1.0 / 20.0)
    assert abs(count - n * p) < 4 * math.sqrt(n * p * (1 - p))
    assert all(j == pytest.approx(10.0, abs=1e-9) for j in jumps if j > 1.0)  # magnitude


def test_out_of_range_gives_no_fix() -> None:
    suite = suite_of({**CLEAN, "max_range": 100.0})
    assert run(suite, 3.0, eta=(0.0, 0.0, 90.0, 0, 0, 0))  # 86 m slant
    assert run(suite_of({**CLEAN, "max_range": 100.0}), 3.0, eta=(0.0, 0.0, 120.0, 0, 0, 0)) == []


def test_ned_goes_through_the_reference_gps_and_carries_its_error() -> None:
    # a 3 m GPS north bias moves the HiPAP's NED fix by 3 m; its ship-relative values stay
    gps = {"kind": "gps", "name": "gps", "rate": 1.0, "noise": 0.0, "heading_noise": 0.0}
    gps["position"] = [2.0, 1.0, -10.0]
    ship = ShipState(5.0, 5.0, math.radians(40.0))
    eta = (35.0, 45.0, 80.0, 0, 0, 0)
    suite = suite_of({**CLEAN, "reference": "gps"}, gps)
    suite.inject("gps", SensorFaultSpec(kind="bias", field="north", value=3.0), 0.0)
    msgs = [m for m in run(suite, 4.0, eta=eta, ship=ship) if m.sensor == "hipap"]
    first, later = msgs[0], msgs[1:]
    assert (first.north, first.east) == pytest.approx((35.0, 45.0), abs=1e-9)  # no fix yet
    for m in later:
        assert (m.north, m.east) == pytest.approx((38.0, 45.0), abs=1e-9)
        assert (m.north_rel, m.east_rel) == pytest.approx((30.0, 40.0), abs=1e-9)


def test_reference_must_name_a_gps_sensor() -> None:
    with pytest.raises(ValidationError, match="reference 'imu' is not a gps sensor"):
        suite_of({**CLEAN, "reference": "imu"}, {"kind": "imu", "name": "imu", "rate": 1.0})


def test_minerva_hipap_shows_a_wild_point_about_every_four_minutes() -> None:
    # thesis 5.4: "on average approximately every 4th minute"; over 4 h at 1 Hz the count of
    # flagged fixes is binomial(n, 1 - exp(-1/240)), less the few hidden by freeze episodes
    from hilbench.sensors.config import load_sensor_suite
    from hilbench.sensors.suite import SensorSuite

    only = {"sensors": {"pressure": None, "imu": None, "dvl": None}}
    suite = SensorSuite(load_sensor_suite("minerva", only), np.random.default_rng(9))
    wild = fixes = 0
    for k in range(4 * 3600):
        suite.sample(truth(float(k), eta=(40.0, 30.0, 100.0, 0, 0, 0)))
        for m in suite.deliver(float(k)):
            if m.sensor == "hipap":
                fixes += 1
                wild += suite.log_row()["sensor.hipap.wild"] == 1.0
    p = -math.expm1(-1.0 / 240.0)
    assert abs(wild - fixes * p) < 4 * math.sqrt(fixes * p)


def test_update_rate_drops_when_the_round_trip_outlasts_the_ping_interval() -> None:
    # 1 Hz up to 750 m; at 1500 m slant range the round trip 2 R / c = 2 s sets the period
    far = run(suite_of(CLEAN), 60.0, eta=(900.0, 1200.0, 4.0, 0, 0, 0))
    assert np.diff([m.t for m in far]) == pytest.approx(2.0, abs=0.021)
    near = run(suite_of(CLEAN), 60.0, eta=(300.0, 400.0, 4.0, 0, 0, 0))
    assert np.diff([m.t for m in near]) == pytest.approx(1.0, abs=1e-9)
