"""Link faults act as documented, drawn from the generator; the watchdog stops the thrusters."""

from __future__ import annotations

import socket

import numpy as np
import pytest
from protocol_test_controller import control_config, measurements_at
from pydantic import ValidationError

from hilbench.control.contract import ControlConfig, ControlInput, ControlOutput, OperatorCommand
from hilbench.protocol.config import LinkConfig, LinkFaultSpec
from hilbench.protocol.link import Link, make_link
from hilbench.protocol.nmea import decode_gga, decode_hdt, decode_rmc, decode_zda
from hilbench.protocol.psimssb import decode_psimssb

DT = 0.1


class ClockController:
    """Commands thruster "1" = t / 100, so the plant's command says which tick produced it."""

    def reset(self, config: ControlConfig) -> None:
        self.ids = [t.id for t in config.thrusters]
        self.calls: list[float] = []
        self.commands_at: list[float] = []
        self.seen: list[tuple[float, float, float]] = []  # (t of the call, m.t, m.t_arrival)

    def step(self, inp: ControlInput) -> ControlOutput:
        self.calls.append(inp.t)
        self.commands_at += [inp.t for _ in inp.commands]
        self.seen += [(inp.t, m.t, m.t_arrival) for m in inp.measurements]
        return ControlOutput({"1": inp.t / 100, "2": 0.5})


def _run(faults: list[dict], n: int = 50, seed: int = 0, watchdog: float = 1.0):
    cs = ClockController()
    cfg = LinkConfig(faults=[LinkFaultSpec(**f) for f in faults], watchdog_timeout=watchdog)
    link = make_link(cfg, cs, np.random.default_rng(seed))
    link.reset(control_config())
    outs, tripped = [], []
    for k in range(n):
        outs.append(link.step(ControlInput(k * DT, measurements_at(k))).thruster_commands)
        tripped.append(link.watchdog_tripped)
    return cs, link, outs, tripped


def _produced_at(command: dict[str, float]) -> float:
    return command["1"] * 100


def test_no_fault_applies_each_output_at_once():
    _cs, _link, outs, tripped = _run([])
    assert [_produced_at(o) for o in outs] == pytest.approx([k * DT for k in range(50)])
    assert not any(tripped)
    assert outs[0] == {"1": 0.0, "2": 0.5, "3": 0.0, "4": 0.0}  # unknown ids held at zero


def test_latency_delays_both_directions():
    cs, _link, outs, _ = _run([{"kind": "latency", "start": 1.0, "end": 2.0, "extra": 0.3}])
    # the output of t = 1.0 reaches the plant at 1.3; until then the plant holds t = 0.9's
    assert _produced_at(outs[12]) == pytest.approx(0.9)
    assert _produced_at(outs[13]) == pytest.approx(1.0)
    # the pressure reading measured at t = 1.0 (arrival 1.01) reaches the controller at 1.3
    late = [s for s in cs.seen if s[1] == pytest.approx(1.0)]
    assert late[0][0] == pytest.approx(1.3)
    assert late[0][2] == pytest.approx(1.31)


def test_jitter_is_seeded_ordered_and_never_early():
    fault = [{"kind": "jitter", "start": 0.0, "std": 0.2}]
    cs, _, a, _ = _run(fault, seed=3)
    _, _, b, _ = _run(fault, seed=3)
    _, _, c, _ = _run(fault, seed=4)
    assert a == b and a != c
    produced = [_produced_at(o) for o in a]
    assert produced == sorted(produced)  # a stream link delays but never reorders
    ages = [k * DT - p for k, p in enumerate(produced)]
    assert min(ages) >= -1e-9 and max(ages) > DT  # late, some by more than a step
    shifts = [ta - m_ta for (_, _, ta), m_ta in zip(cs.seen, _arrivals(), strict=False)]
    assert min(shifts) >= 0.0


def _arrivals() -> list[float]:
    return [m.t_arrival for k in range(50) for m in measurements_at(k)]


def test_total_loss_trips_the_watchdog_after_its_timeout():
    _, link, outs, tripped = _run([{"kind": "packet_loss", "start": 1.0, "probability": 1.0}])
    # last telegram at t = 0.9; tripped once more than 1.0 s has passed: from t = 2.0 (k = 20)
    assert tripped.index(True) == 20 and all(tripped[20:])
    assert _produced_at(outs[19]) == pytest.approx(0.9)
    assert outs[25] == {"1": 0.0, "2": 0.0, "3": 0.0, "4": 0.0}
    assert link.signals()["watchdog"] == 1.0


def test_partial_loss_is_a_fraction_and_seeded():
    fault = [{"kind": "packet_loss", "start": 0.0, "probability": 0.3}]
    _, a, _, _ = _run(fault, n=200, seed=1)
    _, b, _, _ = _run(fault, n=200, seed=1)
    assert a.counts == b.counts
    sent = sum(len(measurements_at(k)) for k in range(200))  # 860 measurements
    assert 0.25 < a.counts["measurements_lost"] / sent < 0.35  # 3 sigma = 0.047
    assert 0.2 < a.counts["telegrams_lost"] / 200 < 0.4  # one telegram per step, 3 sigma 0.1


def test_corrupted_telegrams_are_rejected_by_the_crc():
    _, link, outs, tripped = _run([{"kind": "corrupt", "start": 1.0, "end": 3.0, "probability": 1}])
    assert link.counts["corrupted"] == 20
    assert tripped.index(True) == 20 and not tripped[30]
    assert _produced_at(outs[30]) == pytest.approx(3.0)


def test_drop_stops_calls_and_reconnects():
    cs, link, _, tripped = _run([{"kind": "disconnect", "start": 1.0, "end": 1.5}])
    assert [t for t in cs.calls if 1.0 <= t < 1.5 - 1e-9] == []
    assert link.counts["reconnects"] == 1
    assert not any(tripped)  # 0.6 s without telegrams is inside the 1.0 s watchdog


def test_silent_control_system_and_recovery():
    _, _link, outs, tripped = _run([{"kind": "silent", "start": 1.0, "end": 3.0}], watchdog=0.5)
    assert [k for k, x in enumerate(tripped) if x] == list(range(15, 30))
    assert all(v == 0.0 for o in outs[15:30] for v in o.values())
    assert _produced_at(outs[30]) == pytest.approx(3.0)


def test_overrun_stretches_the_control_period_and_keeps_what_waits():
    cs = ClockController()
    fault = LinkFaultSpec(kind="overrun", start=1.0, end=3.0, extra=0.2)
    link = make_link(LinkConfig(faults=[fault]), cs, np.random.default_rng(0))
    link.reset(control_config())  # nominal period 0.1 s: overrun, one step per 0.3 s
    outs = []
    for k in range(40):
        cmd = (OperatorCommand("mode", {"mode": "dp"}),) if k == 11 else ()
        inp = ControlInput(k * DT, measurements_at(k), cmd)
        outs.append(link.step(inp).thruster_commands)
    calls = [round(t, 9) for t in cs.calls]
    assert [t for t in calls if 0.95 < t < 3.05] == [1.2, 1.5, 1.8, 2.1, 2.4, 2.7, 3.0]
    assert _produced_at(outs[10]) == pytest.approx(0.9)  # held between the system's steps
    assert _produced_at(outs[14]) == pytest.approx(1.2)
    assert [round(t, 9) for t in cs.commands_at] == [1.2]  # the command waited for its step
    sent = [m.t for k in range(40) for m in measurements_at(k)]
    assert sorted(m_t for _, m_t, _ in cs.seen) == sorted(sent)  # no measurement lost
    assert not link.watchdog_tripped


def test_inject_and_clear_at_run_time():
    cs = ClockController()
    link = make_link(LinkConfig(watchdog_timeout=0.25), cs, np.random.default_rng(0))
    link.reset(control_config())
    tripped = []
    for k in range(40):
        t = k * DT
        link.step(ControlInput(t, ()))
        if k == 9:  # an event between the steps at 0.9 and 1.0, as the loop fires them
            link.inject("silent", {})
        if k == 19:
            link.clear("silent")
        tripped.append(link.watchdog_tripped)
    # injected at t = 0.9 after that step's telegram arrived; 1.2 - 0.9 = 0.3 > 0.25 ->
    # tripped from k = 12 until the first step after the clear
    assert [k for k, x in enumerate(tripped) if x] == list(range(12, 20))
    assert link.log_row()["link.watchdog"] == 0.0


def test_watchdog_counts_from_the_first_step_when_nothing_ever_arrives():
    _, _, outs, tripped = _run([{"kind": "silent", "start": 0.0}], n=20, watchdog=1.0)
    assert tripped.index(True) == 11
    assert all(v == 0.0 for o in outs for v in o.values())


def test_nmea_streams_over_udp():
    receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    receiver.bind(("127.0.0.1", 0))
    receiver.settimeout(2)
    target = f"127.0.0.1:{receiver.getsockname()[1]}"
    link = make_link(LinkConfig(udp_targets=[target]), ClockController(), np.random.default_rng(0))
    link.reset(control_config())
    link.step(ControlInput(0.0, measurements_at(0)))  # k = 0 carries a GpsFix and a HipapFix
    got = [receiver.recv(4096) for _ in range(5)]
    link.close()
    receiver.close()
    ssb, gga, rmc, zda, hdt = got  # measurements_at(0) lists the HipapFix before the GpsFix
    assert decode_gga(gga).hdop == pytest.approx(0.7)
    assert decode_rmc(rmc).valid
    assert decode_zda(zda) == pytest.approx(1398297600.0 + 3600, abs=1e-3)
    assert decode_hdt(hdt) == pytest.approx(0.5, abs=1e-5)
    fix = decode_psimssb(ssb)
    assert (fix.x, fix.y, fix.orientation) == (1.0, 3.0, "H")  # X starboard, Y forward


@pytest.mark.parametrize(
    "spec, fragment",
    [
        ({"kind": "latency", "start": 0}, "positive 'extra'"),
        ({"kind": "silent", "start": 0, "extra": 1.0}, "takes no extra"),
        ({"kind": "packet_loss", "start": 0}, "positive 'probability'"),
        ({"kind": "silent", "start": 2, "end": 1}, "after 'start'"),
        ({"kind": "packet_loss", "start": 0, "probability": 2}, "less than or equal"),
        ({"kind": "meteor", "start": 0}, "latency"),
    ],
)
def test_fault_spec_validation(spec: dict, fragment: str):
    with pytest.raises(ValidationError, match=fragment):
        LinkFaultSpec(**spec)


@pytest.mark.parametrize(
    "cfg, fragment",
    [
        ({"kind": "serial"}, "serial_device"),
        ({"udp_targets": ["nohost"]}, "HOST:PORT"),
        ({"simulation_period": 0.15, "communication_period": 0.04}, "whole multiple"),
        ({"kind": "tcp", "colour": "red"}, "Extra inputs"),
    ],
)
def test_link_config_validation(cfg: dict, fragment: str):
    with pytest.raises(ValidationError, match=fragment):
        LinkConfig(**cfg)


def test_inprocess_link_needs_a_control_system():
    with pytest.raises(ValueError, match="needs a control system"):
        make_link(LinkConfig(), None, np.random.default_rng(0))
    assert isinstance(make_link(LinkConfig(), ClockController(), np.random.default_rng(0)), Link)
