import struct
import threading
import time
from collections.abc import Iterator

import pytest
from fake_autopilot import FakeJsonAutopilot

from hilbench.ardupilot.json_codec import FdmReply
from hilbench.ardupilot.json_physics import (
    ArduPilotJsonPhysics,
    AutopilotSilentError,
    MalformedStreamError,
)


def _state(t: float) -> FdmReply:
    return FdmReply(t, (0.0, 0.0, 0.1), (0.0, 0.0, -9.81), (1.0, 2.0, t), (1, 0, 0, 0), (0, 0, 1))


@pytest.fixture
def physics() -> Iterator[ArduPilotJsonPhysics]:
    with ArduPilotJsonPhysics(bind=("127.0.0.1", 0), timeout=1.0, max_malformed=3) as p:
        yield p


@pytest.fixture
def autopilot(physics: ArduPilotJsonPhysics) -> Iterator[FakeJsonAutopilot]:
    fake = FakeJsonAutopilot(physics.address, frame_rate=400, follow_timestamps=False)
    yield fake
    fake.close()


def test_lockstep_frames_carry_pwm_in_and_the_state_back(
    physics: ArduPilotJsonPhysics, autopilot: FakeJsonAutopilot
) -> None:
    for n in range(3):
        autopilot.pwm[0] = 1500 + 100 * n
        autopilot.send(frame_count=n)
        frame = physics.receive()
        assert frame.packet.frame_count == n and frame.packet.pwm[0] == 1500 + 100 * n
        assert frame.packet.dt == pytest.approx(0.0025)
        assert not frame.restarted and frame.lost == 0
        physics.reply(_state(t=(n + 1) * frame.packet.dt))
        reply = autopilot.read_reply()
        assert reply["timestamp"] == pytest.approx((n + 1) * 0.0025)
        assert reply["accel_body"] == [0.0, 0.0, -9.81]
        assert reply["position"] == pytest.approx([1.0, 2.0, (n + 1) * 0.0025])
        assert reply["velocity"] == [0.0, 0.0, 1.0]
    assert physics.stats.frames == 3


def test_a_resent_frame_gets_the_last_reply_again_and_is_not_handed_on(
    physics: ArduPilotJsonPhysics, autopilot: FakeJsonAutopilot
) -> None:
    autopilot.send(frame_count=5)
    physics.receive()
    physics.reply(_state(0.5))
    assert autopilot.read_reply()["timestamp"] == 0.5
    autopilot.send(frame_count=5)  # ArduPilot resends when it saw no reply
    autopilot.send(frame_count=6)
    frame = physics.receive()
    assert frame.packet.frame_count == 6
    assert physics.stats.duplicates == 1
    assert autopilot.read_reply()["timestamp"] == 0.5  # the repeat of reply 5


def test_frame_count_going_back_is_reported_as_a_restart(
    physics: ArduPilotJsonPhysics, autopilot: FakeJsonAutopilot
) -> None:
    for n in (10, 11):
        autopilot.send(frame_count=n)
        assert not physics.receive().restarted
        physics.reply(_state(n * 0.01))
    autopilot.send(frame_count=0)
    frame = physics.receive()
    assert frame.restarted and frame.lost == 0
    assert physics.stats.restarts == 1


def test_gaps_in_the_frame_count_are_counted_as_lost_frames(
    physics: ArduPilotJsonPhysics, autopilot: FakeJsonAutopilot
) -> None:
    autopilot.send(frame_count=1)
    physics.receive()
    physics.reply(_state(0.0))
    autopilot.send(frame_count=4)
    assert physics.receive().lost == 2
    assert physics.stats.lost == 2


def test_a_silent_autopilot_raises_a_clear_error_after_the_timeout() -> None:
    with ArduPilotJsonPhysics(bind=("127.0.0.1", 0), timeout=0.2) as physics:
        start = time.monotonic()
        with pytest.raises(
            AutopilotSilentError, match=rf"127\.0\.0\.1:{physics.address[1]} for 0\.2 s"
        ):
            physics.receive()
        assert 0.2 <= time.monotonic() - start < 1.0


def test_malformed_datagrams_are_counted_and_skipped(
    physics: ArduPilotJsonPhysics, autopilot: FakeJsonAutopilot
) -> None:
    autopilot.send_raw(b"hello")
    autopilot.send_raw(struct.pack("<HHI16H", 4242, 400, 1, *([1500] * 16)))
    autopilot.send(frame_count=1)
    frame = physics.receive()
    assert frame.packet.frame_count == 1
    assert physics.stats.malformed == 2 and "magic 4242" in physics.stats.last_error


def test_too_many_malformed_datagrams_in_a_row_raise(
    physics: ArduPilotJsonPhysics, autopilot: FakeJsonAutopilot
) -> None:
    for _ in range(3):
        autopilot.send_raw(b"\x00" * 40)
    with pytest.raises(MalformedStreamError, match="3 invalid datagrams in a row"):
        physics.receive()


def test_thirty_two_channel_packets_are_accepted(physics: ArduPilotJsonPhysics) -> None:
    fake = FakeJsonAutopilot(physics.address, frame_rate=50, channels=32, follow_timestamps=False)
    try:
        fake.pwm[31] = 1900
        fake.send()
        frame = physics.receive()
        assert len(frame.packet.pwm) == 32 and frame.packet.pwm[31] == 1900
        assert frame.packet.dt == pytest.approx(0.02)
    finally:
        fake.close()


def test_reply_before_any_packet_is_a_usage_error(physics: ArduPilotJsonPhysics) -> None:
    with pytest.raises(RuntimeError, match="before any servo packet"):
        physics.reply(_state(0.0))


def test_a_slow_physics_step_gets_resent_frames_answered_without_double_steps(
    physics: ArduPilotJsonPhysics, autopilot: FakeJsonAutopilot
) -> None:
    # the autopilot resends every 50 ms; frame 1 takes the physics 200 ms to compute
    result: list[list[dict]] = []
    runner = threading.Thread(target=lambda: result.append(autopilot.run_lockstep(3, 0.05)))
    runner.start()
    steps = []
    try:
        for n in range(3):
            frame = physics.receive()
            steps.append(frame.packet.frame_count)
            if n == 1:
                time.sleep(0.2)
            physics.reply(_state(t=(n + 1) * 0.01))
    finally:
        runner.join(timeout=5.0)
    assert steps == [0, 1, 2]  # each frame stepped once
    # the resends of frame 1 queued while it was computing are dropped, not answered
    assert physics.stats.stale >= 2 and physics.stats.stale == physics.stats.duplicates
    timestamps = [r["timestamp"] for r in result[0]]
    assert timestamps == pytest.approx([0.01, 0.02, 0.03])


def test_a_resend_queued_before_the_reply_is_dropped_not_answered(
    physics: ArduPilotJsonPhysics, autopilot: FakeJsonAutopilot
) -> None:
    autopilot.send(frame_count=5)
    physics.receive()
    autopilot.send(frame_count=5)  # resent while the plant steps
    physics.reply(_state(0.5))
    assert len(autopilot.read_lines(timeout=0.2)) == 1  # one reply, no spare line
    assert physics.stats.stale == 1 and physics.stats.duplicates == 1


def test_a_new_frame_queued_before_the_reply_is_kept(
    physics: ArduPilotJsonPhysics, autopilot: FakeJsonAutopilot
) -> None:
    autopilot.send(frame_count=10)
    physics.receive()
    autopilot.send(frame_count=0)  # the SITL restarted meanwhile
    physics.reply(_state(0.1))
    frame = physics.receive()
    assert frame.packet.frame_count == 0 and frame.restarted
