"""The suite's contract with the sim loop: schedule, delivery, log columns, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sensorkit import run, suite_of, truth

from hilbench.sensors.config import load_sensor_suite
from hilbench.sensors.suite import SensorSuite

PRESSURE = {"kind": "pressure", "name": "pressure", "rate": 4.0, "latency": 0.05}


@pytest.mark.parametrize(("rate", "h"), [(1.0, 0.02), (4.0, 0.03), (3.0, 0.05), (7.0, 0.02)])
def test_rate_is_exact_on_average_without_drift(rate: float, h: float) -> None:
    # next_t += 1/rate: over T seconds from t = 0 exactly floor(T rate) + 1 samples, and the
    # k-th is taken at the first loop time >= k / rate, so it is never more than h late
    suite = suite_of({**PRESSURE, "rate": rate, "noise": 0.0, "accuracy": 0.0})
    T = 300.0
    msgs = run(suite, T + 1.0, h=h)
    taken = [m.t for m in msgs if m.t <= T + 1e-9]
    assert len(taken) == math.floor(T * rate + 1e-9) + 1
    for k, t in enumerate(taken):
        assert k / rate - 1e-9 <= t < k / rate + h + 1e-9


@pytest.mark.parametrize("latency", [0.0, 0.05, 0.37])
def test_latency_is_exact(latency: float) -> None:
    suite = suite_of({**PRESSURE, "latency": latency})
    msgs = run(suite, 20.0, h=0.01)
    assert msgs
    assert all(m.t_arrival - m.t == pytest.approx(latency, abs=1e-12) for m in msgs)


def test_deliver_only_what_has_arrived_in_arrival_order() -> None:
    suite = suite_of(
        {**PRESSURE, "name": "slow", "latency": 0.5},
        {"kind": "imu", "name": "imu", "rate": 10.0, "latency": 0.02},
    )
    suite.sample(truth(0.0))
    assert [m.sensor for m in suite.deliver(0.019)] == []
    assert [m.sensor for m in suite.deliver(0.02)] == ["imu"]
    assert suite.deliver(0.49) == []
    assert [m.sensor for m in suite.deliver(0.5)] == ["slow"]
    assert suite.deliver(10.0) == []  # removed once delivered
    msgs = run(suite, 10.0)
    arrivals = [m.t_arrival for m in msgs]
    assert arrivals == sorted(arrivals)


def test_log_keys_fixed_from_construction_and_nan_before_first_message() -> None:
    suite = SensorSuite(load_sensor_suite("minerva"), np.random.default_rng(1))
    keys = list(suite.log_row())
    assert "sensor.hipap.north" in keys and "sensor.hipap.north_true" in keys
    assert "sensor.dvl.u_b" in keys and "sensor.imu.n_turns" in keys
    assert math.isnan(suite.log_row()["sensor.hipap.north"])
    assert suite.log_row()["sensor.hipap.fault"] == 0.0
    for k in range(200):
        suite.sample(truth(k * 0.05))
        suite.deliver(k * 0.05)
        assert list(suite.log_row()) == keys
    row = suite.log_row()
    assert row["sensor.hipap.valid"] == 1.0
    assert row["sensor.pressure.depth_true"] == pytest.approx(50.2)  # mounted 0.2 m down


def test_log_holds_last_delivered_value_and_its_truth() -> None:
    suite = suite_of({**PRESSURE, "noise": 0.0, "accuracy": 0.0})
    suite.sample(truth(0.0, eta=(0, 0, 42.0, 0, 0, 0)))
    assert math.isnan(suite.log_row()["sensor.pressure.depth"])  # not yet arrived
    suite.deliver(0.05)
    assert suite.log_row()["sensor.pressure.depth"] == pytest.approx(42.0)
    assert suite.log_row()["sensor.pressure.depth_true"] == 42.0


def test_same_seed_same_stream_bit_for_bit() -> None:
    def stream(seed: int) -> list[object]:
        suite = SensorSuite(load_sensor_suite("minerva"), np.random.default_rng(seed))
        return run(suite, 60.0, nu=(0.2, 0.0, 0.0, 0.0, 0.0, 0.05))

    a, b, c = stream(3), stream(3), stream(4)
    assert a == b
    assert a != c


def test_names_kinds_and_mountings() -> None:
    suite = SensorSuite(load_sensor_suite("minerva"), np.random.default_rng(1))
    assert suite.names == ("hipap", "gps", "pressure", "imu", "dvl")
    assert suite.kind_of("dvl") == "dvl"
    dvl = {m.name: m for m in suite.mountings()}["dvl"]
    assert dvl.position.tolist() == [-0.79, 0.0, -0.10]
    assert dvl.orientation[2] == pytest.approx(math.radians(45.0))
    assert dvl.rate == 5.0
    with pytest.raises(ValueError, match="known sensors are hipap, gps"):
        suite.kind_of("hipap2")


def test_a_300_s_run_is_cheap() -> None:
    import time

    suite = SensorSuite(load_sensor_suite("minerva"), np.random.default_rng(1))
    tr = truth(0.0)
    start = time.process_time()  # CPU time: robust to a busy machine
    for k in range(15_000):  # 300 s at h = 0.02
        object.__setattr__(tr, "t", k * 0.02)
        suite.sample(tr)
        suite.deliver(k * 0.02)
    assert time.process_time() - start < 3.0  # ~0.3 s on an idle core


def test_every_log_key_is_documented() -> None:
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "sensors.md").read_text()
    section = doc[doc.index("## Log columns") :]
    suite = SensorSuite(load_sensor_suite("minerva"), np.random.default_rng(1))
    for key in suite.log_row():
        name = key.split(".", 2)[2].removesuffix("_true")
        assert name in section, f"{key} is not described in docs/sensors.md"
