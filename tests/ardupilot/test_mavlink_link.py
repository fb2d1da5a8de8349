import threading
import time
from collections.abc import Iterator

import pytest

pytest.importorskip("pymavlink")

from fake_autopilot import FS_GCS_TIMEOUT, FakeMavlinkAutopilot

from hilbench.ardupilot.mavlink_link import ARDUSUB_MODES, MavlinkLink, MavlinkTimeoutError


@pytest.fixture
def fake() -> Iterator[FakeMavlinkAutopilot]:
    f = FakeMavlinkAutopilot()
    yield f
    f.close()


@pytest.fixture
def link(fake: FakeMavlinkAutopilot) -> Iterator[MavlinkLink]:
    lk = MavlinkLink(fake.url("gcs"))
    yield lk
    lk.close()


def _run(link: MavlinkLink, fake: FakeMavlinkAutopilot, t0: float, t1: float) -> float:
    """Alternate the two ends at 20 ms steps of simulated time from t0 to t1."""
    steps = round((t1 - t0) / 0.02)
    t = t0
    for k in range(steps + 1):
        t = t0 + 0.02 * k
        link.tick(t)
        fake.service(t)
    link.poll()
    return t


def test_ardusub_custom_mode_numbers() -> None:
    # ArduSub/mode.h
    assert {k: ARDUSUB_MODES[k] for k in ("MANUAL", "STABILIZE", "ALT_HOLD", "POSHOLD")} == {
        "MANUAL": 19,
        "STABILIZE": 0,
        "ALT_HOLD": 2,
        "POSHOLD": 16,
    }
    assert ARDUSUB_MODES["SURFACE"] == 9


def test_heartbeat_at_1_hz_and_manual_control_at_10_hz_in_simulated_time(
    link: MavlinkLink, fake: FakeMavlinkAutopilot
) -> None:
    _run(link, fake, 0.0, 3.0)
    times = [t for t, _ in fake.manual]
    assert len(times) == 31  # t = 0.0, 0.1, ..., 3.0
    assert times[1] - times[0] == pytest.approx(0.1, abs=0.021)
    assert all(m.z == 500 and m.x == 0 for _, m in fake.manual)  # neutral sticks
    assert link.signals["mode"] == "MANUAL" and link.signals["armed"] == 0.0
    assert fake.failsafes == []


def test_arm_and_mode_change_show_in_the_captured_heartbeat(
    link: MavlinkLink, fake: FakeMavlinkAutopilot
) -> None:
    t = _run(link, fake, 0.0, 1.0)
    link.arm()
    link.set_mode("alt_hold")
    t = _run(link, fake, t + 0.02, t + 1.5)
    assert fake.armed and fake.mode == 2
    assert link.signals["armed"] == 1.0
    assert link.signals["mode"] == "ALT_HOLD" and link.signals["mode_number"] == 2.0
    assert link.signals["command_ack.400"] == 0.0  # accepted
    assert any(text == "Mode 2" for _, _, text in link.statustexts)
    link.disarm()
    _run(link, fake, t + 0.02, t + 1.5)
    assert link.signals["armed"] == 0.0


def test_unknown_mode_is_refused_with_the_known_ones(link: MavlinkLink) -> None:
    with pytest.raises(ValueError, match=r"unknown ArduSub mode 'DP'.*POSHOLD"):
        link.set_mode("DP")


def test_streams_are_requested_and_captured_as_cs_signals(
    link: MavlinkLink, fake: FakeMavlinkAutopilot
) -> None:
    fake.depth = 3.0  # m, true; the fake's baro reads sea water as BARO_SPEC_GRAV 1.0
    t = _run(link, fake, 0.0, 0.5)
    link.request_streams()
    _run(link, fake, t + 0.02, t + 1.0)
    assert fake.intervals[30] == pytest.approx(1e5)  # ATTITUDE at 10 Hz
    assert fake.intervals[193] == pytest.approx(5e5)  # EKF_STATUS_REPORT at 2 Hz
    s = link.signals
    assert s["attitude.yaw"] == pytest.approx(1.5) and s["attitude.r"] == pytest.approx(0.1)
    assert s["ekf_flags"] == 0x01FF
    assert s["ekf.pos_vert_variance"] == pytest.approx(0.3)
    assert s["battery_voltage"] == pytest.approx(16.0) and s["sys_status.load"] == 12.5
    assert s["estimate.depth"] == pytest.approx(3.0 * 1.024, abs=1e-6)
    assert s["depth"] == pytest.approx(3.0 * 1.024, abs=1e-3)  # GLOBAL_POSITION_INT, mm


def test_sim_parameter_fault_is_set_and_echoed(
    link: MavlinkLink, fake: FakeMavlinkAutopilot
) -> None:
    t = _run(link, fake, 0.0, 0.5)
    link.set_parameter("SIM_BARO_DISABLE", 1)
    _run(link, fake, t + 0.02, t + 1.0)
    assert fake.params["SIM_BARO_DISABLE"] == 1.0
    assert link.signals["param.SIM_BARO_DISABLE"] == 1.0
    assert link.signals["ekf_flags"] == 0  # the fake's EKF loses its flags without a baro


def test_parameter_names_longer_than_mavlink_allows_are_refused(link: MavlinkLink) -> None:
    with pytest.raises(ValueError, match="1-16 ASCII"):
        link.set_parameter("SIM_THIS_NAME_IS_TOO_LONG", 1)


def test_cut_link_brings_surface_mode_after_the_gcs_failsafe_timeout(
    link: MavlinkLink, fake: FakeMavlinkAutopilot
) -> None:
    t = _run(link, fake, 0.0, 2.0)
    link.cut()
    cut_at = t
    surfaced_at = None
    for k in range(1, 400):  # 8 s of simulated time
        t = cut_at + 0.02 * k
        link.tick(t)
        fake.service(t)
        if surfaced_at is None and link.signals.get("mode") == "SURFACE":
            surfaced_at = t
    assert surfaced_at is not None
    # the fake's last heartbeat is seen at <= 1 s before the cut; the failsafe fires after 5 s
    assert FS_GCS_TIMEOUT - 1.0 <= surfaced_at - cut_at <= FS_GCS_TIMEOUT + 1.1
    assert any(text == "GCS Failsafe" for _, _, text in link.statustexts)
    assert "pilot" in fake.failsafes  # MANUAL_CONTROL stopped too


def test_depth_and_position_targets_are_sent_in_ardusub_frames(
    link: MavlinkLink, fake: FakeMavlinkAutopilot
) -> None:
    t = _run(link, fake, 0.0, 0.2)
    link.set_depth_target(12.5)
    link.set_position_target(3.0, -4.0, 10.0)
    _run(link, fake, t + 0.02, t + 0.1)
    depth, position = fake.targets
    assert depth.alt == pytest.approx(-12.5) and depth.coordinate_frame == 6
    assert depth.type_mask & 0b111 == 0b011  # x, y ignored, z used
    assert (position.x, position.y, position.z) == pytest.approx((3.0, -4.0, 10.0))
    assert position.coordinate_frame == 1 and position.type_mask & 0b111 == 0


def test_sticks_are_range_checked_and_sent(link: MavlinkLink, fake: FakeMavlinkAutopilot) -> None:
    link.set_sticks(x=300, z=700)
    _run(link, fake, 0.0, 0.2)
    assert (fake.manual[-1][1].x, fake.manual[-1][1].z) == (300, 700)
    with pytest.raises(ValueError, match="z=1200"):
        link.set_sticks(z=1200)


def test_wait_heartbeat_returns_once_ardusub_answers(
    link: MavlinkLink, fake: FakeMavlinkAutopilot
) -> None:
    stop = threading.Event()

    def serve() -> None:
        t = 0.0
        while not stop.is_set() and t < 5.0:  # bounded: 5 s of fake time
            fake.service(t)
            t += 0.02
            time.sleep(0.005)

    server = threading.Thread(target=serve)
    server.start()
    try:
        link.wait_heartbeat(timeout=3.0)
    finally:
        stop.set()
        server.join(timeout=5.0)
    assert link.signals["mode"] == "MANUAL"


def test_wait_heartbeat_times_out_with_a_clear_error(link: MavlinkLink) -> None:
    with pytest.raises(MavlinkTimeoutError, match=r"no HEARTBEAT from ArduSub \(system 1\)"):
        link.wait_heartbeat(timeout=0.3)


def test_heartbeats_of_other_vehicle_components_do_not_set_the_mode(
    link: MavlinkLink, fake: FakeMavlinkAutopilot
) -> None:
    _run(link, fake, 0.0, 1.0)
    camera = fake.gcs.mav.srcComponent
    fake.gcs.mav.srcComponent = 100  # MAV_COMP_ID_CAMERA on the same system
    fake.gcs.mav.heartbeat_send(30, 8, 0, 9, 4)  # a camera claiming custom mode 9
    fake.gcs.mav.srcComponent = camera
    link.poll()
    assert link.signals["mode"] == "MANUAL"
