"""Every fault kind does what it says, and clears; several may act at once."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from pydantic import ValidationError
from sensorkit import suite_of, truth

from hilbench.sensors.faults import FAULT_BITS, FAULT_KINDS, SensorFaultSpec
from hilbench.sensors.suite import SensorSuite

PRESSURE = {"kind": "pressure", "name": "pg", "rate": 4.0, "noise": 0.0, "accuracy": 0.0}
HIPAP = {
    "kind": "hipap",
    "name": "hipap",
    "rate": 1.0,
    "noise": 0.0,
    "angle_noise": 0.0,
    "transducer_position": [0.0, 0.0, 0.0],
}


def depth_at(t: float) -> float:
    return 50.0 + 0.1 * t  # a slow descent, so a frozen value is visibly stale


def drive(
    suite: SensorSuite,
    t0: float,
    t1: float,
    h: float = 0.05,
    at: dict[float, Any] | None = None,
) -> list[Any]:
    """Step from t0 to t1 with the descending truth; at: {t: callable(suite, t)} actions."""
    out: list[Any] = []
    at = dict(at or {})
    for k in range(round((t1 - t0) / h) + 1):
        t = t0 + k * h
        for when in [w for w in at if w <= t + 1e-9]:
            at.pop(when)(suite, t)
        suite.sample(truth(t, eta=(30.0, 40.0, depth_at(t), 0, 0, 0)))
        out.extend(suite.deliver(t))
    return out


def spec(**kw: Any) -> SensorFaultSpec:
    return SensorFaultSpec(**kw)


def inject(kind: str, **kw: Any) -> Any:
    return lambda s, t: s.inject(s.names[0], spec(kind=kind, **kw), t)


def clear(what: str | None = None) -> Any:
    return lambda s, t: s.clear(s.names[0], what, t)


def window(msgs: list[Any], a: float, b: float) -> list[Any]:
    return [m for m in msgs if a <= m.t < b]


def test_dropout_stops_messages_and_clears() -> None:
    msgs = drive(suite_of(PRESSURE), 0, 30, at={10.0: inject("dropout"), 20.0: clear()})
    assert window(msgs, 10, 20) == []
    assert len(window(msgs, 0, 10)) == len(window(msgs, 20, 30)) == 40


def test_random_dropouts_lose_the_expected_share_of_pings() -> None:
    # episodes of 0 s: each sample lost with p = 1 - exp(-dt / mean_interval)
    suite = suite_of(PRESSURE, seed=3)
    suite.inject("pg", spec(kind="dropout", mean_interval=2.0), 0.0)
    msgs = drive(suite, 0, 1000, h=0.25)
    n, p = 4001, -math.expm1(-0.25 / 2.0)
    lost = n - len(msgs)
    assert abs(lost - n * p) < 4 * math.sqrt(n * p * (1 - p))


def test_freeze_repeats_the_last_value_with_valid_set_then_jumps() -> None:
    msgs = drive(suite_of(PRESSURE), 0, 30, at={10.0: inject("freeze"), 20.0: clear("freeze")})
    before = window(msgs, 0, 10)[-1]
    frozen = window(msgs, 10, 20)
    assert len(frozen) == 40
    assert all(m.depth == before.depth and m.pressure == before.pressure for m in frozen)
    assert all(m.valid for m in frozen)
    assert [m.t for m in frozen] == sorted({m.t for m in frozen})  # times still advance
    after = window(msgs, 20, 30)[0]
    assert after.depth == pytest.approx(depth_at(after.t), abs=1e-9)  # the jump back


def test_freeze_of_one_field_leaves_the_others_live() -> None:
    suite = suite_of(HIPAP)
    h = suite.inject("hipap", spec(kind="freeze", field="depth"), 0.0)
    msgs = drive(suite, 0, 10)
    assert len({m.depth for m in msgs}) == 1
    assert all(m.north == pytest.approx(30.0) for m in msgs)
    suite.clear("hipap", h, 10.0)
    assert suite.active_faults() == {"hipap": []}


def test_bias_drift_and_stuck() -> None:
    msgs = drive(suite_of(PRESSURE), 0, 10, at={2.0: inject("bias", value=1.5)})
    assert all(m.depth == pytest.approx(depth_at(m.t) + 1.5) for m in window(msgs, 2, 10))
    assert all(m.depth == pytest.approx(depth_at(m.t)) for m in window(msgs, 0, 2))

    msgs = drive(suite_of(PRESSURE), 0, 10, at={2.0: inject("drift", rate=0.2)})
    for m in window(msgs, 2, 10):
        assert m.depth == pytest.approx(depth_at(m.t) + 0.2 * (m.t - 2.0), abs=1e-9)

    msgs = drive(suite_of(PRESSURE), 0, 10, at={2.0: inject("stuck", value=-3.0)})
    assert all(m.depth == -3.0 and m.valid for m in window(msgs, 2, 10))


def test_angle_fields_take_degrees() -> None:
    imu = {"kind": "imu", "name": "imu", "rate": 10.0, "noise": 0.0, "tilt_noise": 0.0}
    imu |= {"rate_noise": 0.0, "tilt_rate_noise": 0.0}
    suite = suite_of(imu)
    suite.inject("imu", spec(kind="bias", value=10.0), 0.0)  # main field: heading
    suite.inject("imu", spec(kind="bias", field="r", value=1.0), 0.0)
    suite.sample(truth(0.0, eta=(0, 0, 50, 0, 0, 1.0)))
    (m,) = suite.deliver(1.0)
    assert m.heading == pytest.approx(1.0 + math.radians(10.0))
    assert m.r == pytest.approx(math.radians(1.0))


def test_noise_scale_multiplies_the_std() -> None:
    cfg = {**PRESSURE, "rate": 20.0, "noise": 0.02}
    suite = suite_of(cfg)
    suite.inject("pg", spec(kind="noise_scale", factor=5.0), 0.0)
    msgs = drive(suite, 0, 300)
    err = np.array([m.depth - depth_at(m.t) for m in msgs])
    assert np.std(err) == pytest.approx(5.0 * 0.02, rel=0.05)


def test_random_signal_is_uniform_between_low_and_high() -> None:
    suite = suite_of({**PRESSURE, "rate": 20.0})
    suite.inject("pg", spec(kind="random", low=10.0, high=20.0), 0.0)
    x = np.array([m.depth for m in drive(suite, 0, 300)])
    assert x.min() >= 10.0 and x.max() <= 20.0
    assert np.mean(x) == pytest.approx(15.0, abs=4 * (10 / math.sqrt(12)) / math.sqrt(len(x)))
    assert np.std(x) == pytest.approx(10.0 / math.sqrt(12.0), rel=0.05)


def test_latency_adds_delay_and_never_reorders() -> None:
    suite = suite_of({**PRESSURE, "latency": 0.1})
    msgs = drive(suite, 0, 20, at={5.0: inject("latency", extra=2.0), 10.0: clear("latency")})
    for m in window(msgs, 5, 10):
        assert m.t_arrival - m.t == pytest.approx(2.1)
    arrivals = [m.t_arrival for m in msgs]
    assert arrivals == sorted(arrivals)  # a serial line is FIFO: no overtaking after clear
    late = window(msgs, 12.5, 20)
    assert all(m.t_arrival - m.t == pytest.approx(0.1) for m in late)


def test_reduced_rate() -> None:
    msgs = drive(suite_of(PRESSURE), 0, 40, at={10.0: inject("reduced_rate", factor=4.0)})
    times = [m.t for m in window(msgs, 11, 40)]
    assert np.diff(times) == pytest.approx(1.0)  # 4 Hz / 4


def test_invalid_flag_with_data_still_flowing() -> None:
    msgs = drive(suite_of(PRESSURE), 0, 20, at={5.0: inject("invalid_flag"), 10.0: clear()})
    bad = window(msgs, 5, 10)
    assert len(bad) == 20 and not any(m.valid for m in bad)
    assert all(m.depth == pytest.approx(depth_at(m.t)) for m in bad)
    assert all(m.valid for m in window(msgs, 10, 20))


def test_invalid_flag_on_gps_zeroes_the_fix_quality() -> None:
    suite = suite_of({"kind": "gps", "name": "gps", "rate": 1.0})
    suite.inject("gps", spec(kind="invalid_flag"), 0.0)
    m = drive(suite, 0, 1)[0]
    assert not m.valid and m.fix_quality == 0


def test_high_variance_episodes_cover_the_expected_share_of_time() -> None:
    # starts at rate 1/M per s when off, each episode D s: on-fraction about D / (D + M)
    cfg = {**PRESSURE, "rate": 10.0, "noise": 0.01}
    suite = suite_of(cfg, seed=5)
    suite.inject(
        "pg", spec(kind="high_variance", factor=100.0, mean_interval=20.0, episode=10.0), 0.0
    )
    msgs = drive(suite, 0, 3000, h=0.1)
    noisy = np.mean([abs(m.depth - depth_at(m.t)) > 0.05 for m in msgs])
    assert 0.27 < noisy < 0.40  # 1/3, less the ~4 % of scaled draws that fall under 5 cm


def test_injected_wild_points_on_one_field() -> None:
    suite = suite_of(HIPAP, seed=2)
    suite.inject("hipap", spec(kind="wild_points", field="east", mean_interval=5, magnitude=8), 0)
    msgs = drive(suite, 0, 2000, h=0.5)
    wild = [m for m in msgs if abs(m.east - 40.0) > 1.0]
    assert all(abs(abs(m.east - 40.0) - 8.0) < 1e-9 for m in wild)
    assert all(m.north == pytest.approx(30.0) for m in msgs)
    n, p = len(msgs), -math.expm1(-1.0 / 5.0)
    assert abs(len(wild) - n * p) < 4 * math.sqrt(n * p * (1 - p))


def test_several_faults_at_once_logged_and_cleared() -> None:
    suite = suite_of(PRESSURE)
    a = suite.inject("pg", spec(kind="bias", value=1.0), 0.0)
    b = suite.inject("pg", spec(kind="drift", rate=0.5), 0.0)
    c = suite.inject("pg", spec(kind="latency", extra=0.3), 0.0)
    assert suite.active_faults() == {"pg": [a, b, c]}
    row = suite.log_row()
    assert row["sensor.pg.fault"] == 3.0
    bits = FAULT_BITS["bias"] | FAULT_BITS["drift"] | FAULT_BITS["latency"]
    assert row["sensor.pg.fault_code"] == float(bits)
    msgs = drive(suite, 0, 4)
    m = msgs[-1]
    assert m.depth == pytest.approx(depth_at(m.t) + 1.0 + 0.5 * m.t)
    suite.clear("pg", "drift", 4.0)
    suite.clear("pg", a, 4.0)
    assert suite.active_faults() == {"pg": [c]}
    suite.clear("pg", None, 5.0)
    assert suite.log_row()["sensor.pg.fault"] == 0.0
    events = [(e.t, e.handle, e.action) for e in suite.fault_events]
    assert events == [
        (0.0, a, "start"),
        (0.0, b, "start"),
        (0.0, c, "start"),
        (4.0, b, "end"),
        (4.0, a, "end"),
        (5.0, c, "end"),
    ]
    suite.clear("pg", "bias", 6.0)  # none active: nothing to do
    suite.clear("pg", a, 6.0)  # already ended
    assert len(suite.fault_events) == 6
    with pytest.raises(ValueError, match=r"no fault 'pg\.bias\.99'"):
        suite.clear("pg", "pg.bias.99", 6.0)


def test_duration_clears_the_fault_at_its_end_time() -> None:
    suite = suite_of(PRESSURE)
    msgs = drive(suite, 0, 10, at={1.0: inject("bias", value=2.0, duration=3.0)})
    h = suite.fault_events[0].handle
    for m in msgs:
        on = 1.0 <= m.t < 4.0 - 1e-9
        assert m.depth == pytest.approx(depth_at(m.t) + (2.0 if on else 0.0))
    assert suite.fault_events[-1].t == 4.0 and suite.fault_events[-1].handle == h
    assert suite.active_faults() == {"pg": []}


def test_a_fault_on_one_sensor_does_not_change_another_sensors_noise() -> None:
    def imu_stream(with_fault: bool) -> list[float]:
        suite = suite_of(PRESSURE | {"noise": 0.05}, {"kind": "imu", "name": "imu", "rate": 10})
        if with_fault:
            suite.inject("pg", spec(kind="wild_points", mean_interval=1.0, magnitude=5.0), 0.0)
        return [m.heading for m in drive(suite, 0, 20) if m.sensor == "imu"]

    assert imu_stream(False) == imu_stream(True)


def test_spec_validation() -> None:
    assert set(FAULT_KINDS) == set(FAULT_BITS)
    with pytest.raises(ValidationError, match="bias needs value"):
        SensorFaultSpec(kind="bias")
    with pytest.raises(ValidationError, match="factor does not apply to bias"):
        SensorFaultSpec(kind="bias", value=1.0, factor=2.0)
    with pytest.raises(ValidationError, match="Extra inputs"):
        SensorFaultSpec.model_validate({"kind": "bias", "value": 1.0, "valu": 2.0})
    with pytest.raises(ValidationError):
        SensorFaultSpec.model_validate({"kind": "bias", "value": "1.0"})  # strict
    with pytest.raises(ValidationError, match="factor >= 1"):
        SensorFaultSpec(kind="reduced_rate", factor=0.5)
    with pytest.raises(ValidationError, match="low <= high"):
        SensorFaultSpec(kind="random", low=2.0, high=1.0)
    suite = suite_of(PRESSURE)
    with pytest.raises(ValueError, match="has no field 'north'; known fields are depth"):
        suite.inject("pg", spec(kind="bias", field="north", value=1.0), 0.0)
    with pytest.raises(ValueError, match="unknown sensor 'dvl'"):
        suite.inject("dvl", spec(kind="dropout"), 0.0)


def test_faults_act_in_the_documented_order_not_the_injection_order() -> None:
    # stuck comes after bias and drift: whatever was injected first, the output is the constant
    suite = suite_of(PRESSURE)
    suite.inject("pg", spec(kind="stuck", value=7.0), 0.0)
    suite.inject("pg", spec(kind="bias", value=1.0), 0.0)
    assert all(m.depth == 7.0 for m in drive(suite, 0, 2))
    suite.clear("pg", "stuck", 2.0)
    assert all(m.depth == pytest.approx(depth_at(m.t) + 1.0) for m in drive(suite, 2.5, 4))


def _err(msgs: list[Any]) -> np.ndarray:
    return np.array([m.depth - depth_at(m.t) for m in msgs])


EFFECT: dict[str, tuple[dict[str, Any], Any]] = {
    "dropout": ({}, lambda w: w == []),
    "freeze": ({}, lambda w: len({m.depth for m in w}) == 1 and all(m.valid for m in w)),
    "bias": ({"value": 1.0}, lambda w: abs(np.mean(_err(w)) - 1.0) < 0.01),
    "drift": ({"rate": 0.5}, lambda w: abs(_err(w)[-1] - 0.5 * (w[-1].t - 2.0)) < 0.05),
    "noise_scale": ({"factor": 20.0}, lambda w: np.std(_err(w)) > 0.1),
    "wild_points": (
        {"mean_interval": 1.0, "magnitude": 5.0},
        lambda w: any(abs(abs(e) - 5.0) < 0.05 for e in _err(w)),
    ),
    "stuck": ({"value": 3.0}, lambda w: all(m.depth == 3.0 for m in w)),
    "random": ({"low": 0.0, "high": 1.0}, lambda w: all(0.0 <= m.depth <= 1.0 for m in w)),
    "latency": ({"extra": 1.0}, lambda w: all(abs(m.t_arrival - m.t - 1.05) < 1e-9 for m in w)),
    "reduced_rate": ({"factor": 2.0}, lambda w: np.allclose(np.diff([m.t for m in w]), 0.5)),
    "invalid_flag": ({}, lambda w: w and not any(m.valid for m in w)),
    "high_variance": (
        {"factor": 20.0, "mean_interval": 1.0, "episode": 2.0},
        lambda w: np.max(np.abs(_err(w))) > 0.1,
    ),
}


@pytest.mark.parametrize("kind", FAULT_KINDS)
def test_every_fault_kind_acts_and_clears(kind: str) -> None:
    # a 0.01 m noisy gauge at 4 Hz, 0.05 s latency; the fault is on from 2 s to 10 s
    params, acted = EFFECT[kind]
    suite = suite_of({**PRESSURE, "noise": 0.01, "latency": 0.05}, seed=1)
    msgs = drive(suite, 0, 40, at={2.0: inject(kind, **params), 10.0: clear(kind)})
    assert acted(window(msgs, 2.0, 10.0)), f"{kind} had no visible effect"
    assert suite.log_row()["sensor.pg.fault"] == 0.0
    after = window(msgs, 12.0, 40.0)
    assert len(after) == 112  # 4 Hz again
    assert np.max(np.abs(_err(after))) < 5 * 0.01
    assert all(m.valid for m in after)
    assert all(m.t_arrival - m.t == pytest.approx(0.05) for m in after)


def test_the_test_case_language_mirrors_these_fault_kinds_and_parameters() -> None:
    # hilbench.scenario repeats the table so YAML mistakes get their line; it must not drift
    from hilbench.scenario.events import SENSOR_FAULT_PARAMETERS
    from hilbench.sensors.faults import _PARAMETERS

    assert SENSOR_FAULT_PARAMETERS == _PARAMETERS
