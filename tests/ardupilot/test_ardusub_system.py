import math
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pytest

pytest.importorskip("pymavlink")

from fake_autopilot import (
    DEPTH_ERROR_MAX,
    SEA_WATER_SG,
    FakeDvlPort,
    FakeJsonAutopilot,
    FakeMavlinkAutopilot,
)

from hilbench.ardupilot.control_system import RATE_SETTLE_FRAMES, ArduSubControlSystem
from hilbench.ardupilot.dvl_mavlink import DvlDeltaEncoder, DvlMavlinkSender
from hilbench.ardupilot.json_physics import ArduPilotJsonPhysics, AutopilotSilentError
from hilbench.ardupilot.mavlink_link import MavlinkLink, MavlinkTimeoutError
from hilbench.ardupilot.sitl import sitl_command
from hilbench.ardupilot.system import ArduSubConfig, ArduSubInTheLoop, estimate_from_signals
from hilbench.control.contract import (
    ControlConfig,
    ControlInput,
    ControlOutput,
    ControlSystem,
    NominalModel,
    OperatorCommand,
)
from hilbench.sensors.messages import DvlReading
from hilbench.sensors.truth import ShipState, VehicleTruth

RATE = 50  # Hz: ArduPilot's SIM_RATE_HZ as the fake sends it; dt = 0.02 s
BOOT = 1.0  # s of simulated time the fake takes to boot


@dataclass
class Bench:
    sut: ArduSubInTheLoop
    json: FakeJsonAutopilot
    mav: FakeMavlinkAutopilot
    frame: int = 0
    follow: bool = False  # the vehicle follows the fake's depth target (else 2 + t m)
    depth: float = 0.2  # m, while following
    dvl_port: FakeDvlPort | None = None

    def truth(self) -> VehicleTruth:
        t = self.frame / RATE
        depth, w = (self.depth, 0.0) if self.follow else (2.0 + t, 1.0)
        return VehicleTruth(
            t=t,
            eta=np.array([0.0, 0.0, depth, 0.0, 0.0, 0.0]),
            nu=np.array([0.0, 0.0, w, 0.0, 0.0, 0.0]),
            nu_dot=np.zeros(6),
            current_ned=np.zeros(3),
            ship=ShipState(0.0, 0.0, 0.0),
            seabed_depth=30.0,
        )

    def step(self, measurements=(), commands=()):  # type: ignore[no-untyped-def]
        """One ArduPilot frame: the fake sends the next servo packet, the bench answers."""
        self.frame += 1
        self.json.absorb()  # the SITL reads the last reply before its next frame
        self.json.send(frame_count=self.frame)
        truth = self.truth()
        out = self.sut.exchange(truth, measurements, commands)
        self.mav.depth = float(truth.eta[2])
        self.mav.service(self.frame / RATE)
        if self.dvl_port is not None:
            self.dvl_port.service()
        if self.follow and self.mav.depth_target is not None:
            # a depth controller of a 0.5 m/s vehicle on ArduSub's (clamped) target
            sg = self.mav.params["BARO_SPEC_GRAV"]  # target in ArduSub's depth -> true
            error = self.mav.depth_target * sg / SEA_WATER_SG - self.depth
            self.depth += max(-0.5, min(0.5, 2.0 * error)) / RATE
        return out

    def run_until(self, t: float, **kwargs) -> None:  # type: ignore[no-untyped-def]
        while self.frame / RATE < t - 1e-9:
            self.step(**kwargs)


@pytest.fixture
def bench() -> Iterator[Bench]:
    mav = FakeMavlinkAutopilot(boot_time=BOOT)
    physics = ArduPilotJsonPhysics(("127.0.0.1", 0), timeout=1.0)
    fake_json = FakeJsonAutopilot(physics.address, frame_rate=RATE)
    link = MavlinkLink(mav.url("gcs"))
    dvl = DvlMavlinkSender(mav.url("dvl"), DvlDeltaEncoder(rate=5.0))
    config = ArduSubConfig(
        parameters={"SIM_GPS1_ENABLE": 0.0},
        ekf_origin=(math.radians(63.4), math.radians(10.4)),
        heartbeat_timeout=2.0,  # s of simulated time
        rangefinder=True,
    )
    sut = ArduSubInTheLoop(config, physics=physics, link=link, dvl=dvl)
    yield Bench(sut, fake_json, mav)
    sut.close()
    fake_json.close()
    mav.close()


def test_sitl_command_puts_home_at_the_surface_and_uses_the_json_model() -> None:
    cmd = sitl_command("/opt/ardusub", (63.4305, 10.3951, 90.0), instance=1, defaults=["a.parm"])
    assert cmd[cmd.index("--home") + 1] == "63.4305000,10.3951000,0,90"
    assert cmd[cmd.index("--model") + 1] == "JSON:127.0.0.1"
    assert cmd[cmd.index("-I") + 1] == "1" and "-w" in cmd
    assert cmd[cmd.index("--defaults") + 1] == "a.parm"


def test_default_frame_map_numbers_the_thrusters_as_ardusub_motors() -> None:
    assert ArduSubConfig().frame_map().thrusters == tuple("12345678")
    assert ArduSubConfig(frame="vectored").frame_map().thrusters == tuple("123456")


def test_lockstep_loop_maps_pwm_reports_truth_and_sets_parameters(bench: Bench) -> None:
    bench.json.send(frame_count=0)
    first = bench.sut.start()
    assert first.dt == pytest.approx(1 / 1200)  # SIM_JSON's rate before any reply
    assert set(first.thruster_commands.values()) == {0.0}
    bench.json.pwm[0], bench.json.pwm[4] = 1900, 1300
    out = bench.step()
    assert out.thruster_commands["1"] == 1.0 and out.thruster_commands["5"] == -0.5
    reply = bench.json.read_reply()
    assert reply["timestamp"] == pytest.approx(0.02)
    assert reply["position"] == pytest.approx([0.0, 0.0, 2.02])
    assert reply["velocity"] == pytest.approx([0.0, 0.0, 1.0])
    assert reply["rng_1"] == pytest.approx(30.0 - 2.02)  # seabed 30 m, level
    assert bench.step().dt == pytest.approx(0.02)  # the reply's timestamp gave the rate
    bench.run_until(BOOT - 0.1)  # heartbeats come, but ArduSub still boots
    assert "mode_number" in bench.sut.link.signals and not bench.sut.configured
    bench.run_until(BOOT + 0.2)
    assert bench.sut.configured
    assert bench.mav.params["SIM_GPS1_ENABLE"] == 0.0
    assert bench.mav.params["BARO_SPEC_GRAV"] == pytest.approx(SEA_WATER_SG)  # the bench's
    assert bench.mav.intervals  # streams requested
    assert bench.mav.origin == (634_000_000, 104_000_000, 0)  # degE7, degE7, mm at the surface


def test_no_heartbeat_within_the_simulated_timeout_is_a_clear_error(bench: Bench) -> None:
    bench.json.send(frame_count=0)
    bench.sut.start()
    bench.mav.gcs.close()  # ArduSub's MAVLink side is gone
    with pytest.raises(MavlinkTimeoutError, match=r"no HEARTBEAT from ArduSub in 2 s"):
        for _ in range(200):  # 4 s of simulated time
            bench.frame += 1
            bench.json.send(frame_count=bench.frame)
            bench.sut.exchange(bench.truth())


def test_operator_commands_and_dvl_reach_ardusub_and_come_back_as_cs_signals(
    bench: Bench,
) -> None:
    bench.json.send(frame_count=0)
    bench.sut.start()
    for _ in range(25):
        bench.step()
    bench.step(commands=[OperatorCommand("arm"), OperatorCommand("mode", {"mode": "dp"})])
    bench.run_until(BOOT + 0.1)
    reading = DvlReading("dvl", 0.5, 0.51, True, True, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0)
    bench.step(measurements=[reading])
    bench.step(commands=[OperatorCommand("parameter", {"name": "SIM_BARO_DISABLE", "value": 1})])
    for _ in range(60):
        bench.step()
    status = bench.sut.status()
    assert status.mode == "POSHOLD" and status.signals["armed"] == 1.0
    assert status.signals["param.SIM_BARO_DISABLE"] == 1.0
    assert status.alarms["ekf_velocity_lost"]  # the fake's EKF without its baro
    assert status.signals["ardupilot.frames"] == 1 + bench.frame
    assert status.signals["dvl.sent"] == 1.0
    (delta,) = bench.mav.deltas
    assert delta.position_delta[0] == pytest.approx(0.2 * 0.2)  # 0.2 m/s over 1/5 s


def test_link_cut_command_brings_surface_mode_from_the_gcs_failsafe(bench: Bench) -> None:
    bench.json.send(frame_count=0)
    bench.sut.start()
    for _ in range(50):
        bench.step()
    bench.step(commands=[OperatorCommand("link", {"connected": False})])
    modes = []
    for _ in range(350):  # 7 s
        bench.step()
        modes.append(bench.sut.status().mode)
    assert modes[0] == "MANUAL" and modes[-1] == "SURFACE"
    assert 4.0 <= modes.index("SURFACE") / RATE <= 6.1


def test_unknown_or_unconfigured_commands_are_clear_errors(bench: Bench) -> None:
    with pytest.raises(ValueError, match="'warp' is not understood by ArduSub"):
        bench.sut.command(OperatorCommand("warp"))
    bench.sut.dvl = None
    with pytest.raises(ValueError, match="no DVL link is configured"):
        bench.sut.command(OperatorCommand("dvl", {"connected": False}))


def test_a_sitl_child_process_is_ended_with_the_test(tmp_path) -> None:  # type: ignore[no-untyped-def]
    physics = ArduPilotJsonPhysics(("127.0.0.1", 0), timeout=2.0)
    fake_json = FakeJsonAutopilot(physics.address, frame_rate=RATE)
    stand_in = (sys.executable, "-c", "import time; open('eeprom.bin', 'wb').close(); "
                "print('sitl up', flush=True); time.sleep(60)")  # fmt: skip
    config = ArduSubConfig(mavlink_url=None, sitl_command=stand_in, sitl_log=tmp_path / "sitl.log")
    sut = ArduSubInTheLoop(config, physics=physics)
    try:
        fake_json.send(frame_count=0)
        sut.start()
        sitl = sut.sitl
        assert sitl is not None and sitl.running
        process = sitl.process
        deadline = time.monotonic() + 10.0  # the child's own start-up, bounded
        while b"sitl up" not in (tmp_path / "sitl.log").read_bytes():
            assert time.monotonic() < deadline, "the stand-in never started"
            time.sleep(0.02)
    finally:
        sut.close(timeout=5.0)
        fake_json.close()
    assert process is not None and process.returncode is not None  # ended, not left running
    assert not sitl.running
    assert (tmp_path / "sitl.log").exists()
    assert (tmp_path / "eeprom.bin").exists()  # the SITL's files beside its log, not in "."


def _control_config(period: float) -> ControlConfig:
    nominal = NominalModel("n", np.eye(6), np.zeros((6, 6)), np.zeros((6, 6)), np.zeros(6),
                           1.0, 1.0, np.zeros(3), np.zeros(3))  # fmt: skip
    return ControlConfig(vessel=nominal, thrusters=(), sensors=(), control_period=period)


def test_estimate_from_signals_rotates_the_ned_velocity_into_body() -> None:
    # heading east (yaw 90 deg) and moving north: that is 1 m/s to port, v = -1
    eta, nu = estimate_from_signals(
        {"estimate.north": 3.0, "estimate.east": 4.0, "estimate.depth": 5.0,
         "attitude.roll": 0.0, "attitude.pitch": 0.0, "attitude.yaw": math.pi / 2,
         "estimate.vn": 1.0, "estimate.ve": 0.0, "estimate.vd": 0.2,
         "attitude.p": 0.0, "attitude.q": 0.0, "attitude.r": 0.1}
    )  # fmt: skip
    np.testing.assert_allclose(eta, [3, 4, 5, 0, 0, math.pi / 2])
    np.testing.assert_allclose(nu, [0.0, -1.0, 0.2, 0.0, 0.0, 0.1], atol=1e-12)
    eta, nu = estimate_from_signals({})
    assert np.isnan(eta).all() and np.isnan(nu).all()


def test_control_system_adapter_answers_each_frame_with_the_loops_truth(bench: Bench) -> None:
    cs = ArduSubControlSystem(bench.sut, truth=bench.truth)
    assert isinstance(cs, ControlSystem)
    bench.json.send(frame_count=0)
    cs.reset(_control_config(1.0 / RATE))
    bench.json.pwm[2] = 1800
    bench.frame = 1
    bench.json.send(frame_count=1)
    out = cs.step(ControlInput(t=bench.frame / RATE, measurements=()))
    assert isinstance(out, ControlOutput)
    assert out.thruster_commands["3"] == pytest.approx(0.75)
    assert bench.json.read_reply()["timestamp"] == pytest.approx(0.02)
    assert out.status.signals["ardupilot.frames"] == 2.0


def test_control_system_adapter_refuses_a_frame_period_unlike_the_control_period(
    bench: Bench,
) -> None:
    cs = ArduSubControlSystem(bench.sut, truth=bench.truth)
    bench.json.send(frame_count=0)
    cs.reset(_control_config(0.01))  # 1200 Hz at first, as the real one: let through
    with pytest.raises(RuntimeError, match=r"frames of 0\.02 s \(SIM_RATE_HZ 50\).*0\.01 s"):
        for _ in range(RATE_SETTLE_FRAMES + 1):
            bench.frame += 1
            bench.json.absorb()
            bench.json.send(frame_count=bench.frame)
            cs.step(ControlInput(t=bench.frame / RATE, measurements=()))


def test_a_failed_start_still_ends_the_sitl_child(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # the stand-in never sends a servo packet: start() fails, the context ends the child
    stand_in = (sys.executable, "-c", "import time; time.sleep(60)")
    config = ArduSubConfig(
        json_bind=("127.0.0.1", 0), mavlink_url=None, sitl_command=stand_in, startup_timeout=0.3
    )
    with pytest.raises(AutopilotSilentError), ArduSubInTheLoop(config) as sut:
        try:
            sut.start()
        finally:
            sitl = sut.sitl
            process = sitl.process if sitl is not None else None
    assert process is not None and process.returncode is not None
    sut.close()  # a second close is harmless


def test_a_missing_sitl_binary_is_a_clear_error(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from hilbench.ardupilot.sitl import SitlProcess

    with pytest.raises(OSError, match="cannot start the ArduSub SITL '/nonexistent/ardusub'"):
        SitlProcess(("/nonexistent/ardusub", "--model", "JSON"), tmp_path / "log")


def test_the_dvl_installation_comes_from_the_control_configuration() -> None:
    from hilbench.ardupilot.control_system import with_dvl_mounting
    from hilbench.control.contract import SensorMounting

    dvl = SensorMounting("dvl", "dvl", np.array([-0.79, 0.0, -0.10]), np.array([0, 0, -0.785]), 4.0)
    base = ArduSubConfig(dvl_url="udpout:127.0.0.1:9", parameters={"VISO_POS_Z": 0.05})
    cfg = with_dvl_mounting(base, [dvl])
    assert cfg.dvl_mounting_rpy == pytest.approx((0.0, 0.0, -0.785)) and cfg.dvl_rate == 4.0
    # the lever arm goes to ArduSub; a value the test case set itself wins
    assert cfg.parameters == {"VISO_POS_X": -0.79, "VISO_POS_Y": 0.0, "VISO_POS_Z": 0.05}
    assert with_dvl_mounting(ArduSubConfig(), [dvl]) == ArduSubConfig()  # no DVL link: as is


# -- ArduSub as the real SITL behaves (issue 23): each of these failed on the adapter before


def test_the_first_frames_at_1200_hz_are_let_through_until_the_rate_follows_the_replies(
    bench: Bench,
) -> None:
    # SIM_JSON says 1200 Hz until a reply's timestamp advances; then the physics' step
    cs = ArduSubControlSystem(bench.sut, truth=bench.truth)
    bench.json.send(frame_count=0)
    cs.reset(_control_config(1.0 / RATE))
    dts = []
    for _ in range(5):
        bench.frame += 1
        bench.json.absorb()
        bench.json.send(frame_count=bench.frame)
        cs.step(ControlInput(t=bench.frame / RATE, measurements=()))
        dts.append(bench.json.frame_rate)
    assert dts[0] >= 1199 and dts[-1] == RATE  # ~1200 Hz, then the replies' 50 Hz
    assert cs.rate_settled


def test_the_dvl_port_opened_after_boot_is_connected_without_blocking_the_frames(
    bench: Bench,
) -> None:
    port = FakeDvlPort()
    bench.dvl_port = port
    bench.sut.dvl = None
    bench.sut.config = replace_config(bench.sut.config, dvl_url=port.url, startup_timeout=2.0)
    try:
        bench.json.send(frame_count=0)
        wall0 = time.monotonic()
        bench.sut.start()  # the port refuses connections now
        assert time.monotonic() - wall0 < 0.5
        bench.run_until(BOOT)
        assert bench.sut.status().signals["dvl.connected"] == 0.0
        port.open()  # the SITL opens SERIAL1 once its boot has run on frames
        deadline = time.monotonic() + 5.0
        while not bench.sut.status().signals["dvl.connected"] and time.monotonic() < deadline:
            bench.step()  # the frames go on while the connection is made
        t0 = bench.frame / RATE
        reading = DvlReading("dvl", 0.0, 0.0, True, True, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0)
        for k in range(1, 11):  # 2 s at 5 Hz
            bench.run_until(t0 + 0.2 * k)
            bench.step(measurements=[replace_reading(reading, t=bench.frame / RATE)])
        bench.step()
        assert len(port.deltas) == 10
        assert port.deltas[-1].position_delta[0] == pytest.approx(0.2 * 0.2, rel=0.05)
    finally:
        port.close()


def test_mode_and_arm_wait_for_ardusub_to_report_its_boot_done(bench: Bench) -> None:
    # sent while it boots, ALT_HOLD is refused and the ground-station link falls silent
    bench.json.send(frame_count=0)
    bench.sut.start()
    bench.run_until(0.3)
    assert bench.sut.link.signals["system_status"] == 1.0  # MAV_STATE_BOOT
    commands = [OperatorCommand("mode", {"mode": "ALT_HOLD"}), OperatorCommand("arm")]
    bench.step(commands=commands)
    bench.run_until(BOOT + 1.5)
    assert bench.mav.refused_during_boot == [] and not bench.mav.silenced
    status = bench.sut.status()
    assert status.mode == "ALT_HOLD" and status.signals["armed"] == 1.0
    bench.sut.close()
    record = bench.sut.record  # what the run record keeps of it
    texts = [s["text"] for s in record["statustexts"]]  # type: ignore[index]
    assert "ArduPilot Ready" in texts
    beats = record["heartbeats"]  # type: ignore[index]
    assert (beats[0]["system_status"], beats[-1]["mode"], beats[-1]["armed"]) == (
        1,
        "ALT_HOLD",
        True,
    )
    sent = {p["name"]: p for p in record["parameters_sent"]}  # type: ignore[union-attr]
    assert sent["BARO_SPEC_GRAV"]["echo"] == pytest.approx(SEA_WATER_SG)
    assert record["ekf_flags"] and record["booted"]


def test_a_depth_target_is_sent_until_ardusub_holds_it_not_clamped(bench: Bench) -> None:
    # ALT_HOLD clamps a target to its error limit and keeps the clamped value
    bench.follow = True
    bench.json.send(frame_count=0)
    bench.sut.start()
    bench.run_until(BOOT + 0.2)
    bench.step(commands=[OperatorCommand("mode", {"mode": "ALT_HOLD"}), OperatorCommand("arm")])
    bench.run_until(BOOT + 0.6)
    bench.step(commands=[OperatorCommand("setpoint", {"depth": 5.0})])
    bench.run_until(BOOT + 1.0)
    assert bench.mav.depth_target == pytest.approx(bench.depth + DEPTH_ERROR_MAX, abs=0.1)
    bench.run_until(BOOT + 14.0)  # 4.8 m at 0.5 m/s, and settling
    assert bench.depth == pytest.approx(5.0, abs=0.05)
    assert bench.mav.depth_target == pytest.approx(5.0, abs=1e-3)


def test_ardusubs_depth_reads_the_true_depth_with_the_sea_water_specific_gravity(
    bench: Bench,
) -> None:
    bench.follow, bench.depth = True, 10.0
    bench.json.send(frame_count=0)
    bench.sut.start()
    bench.run_until(BOOT + 1.5)
    status = bench.sut.status()
    assert status.eta_hat[2] == pytest.approx(10.0, abs=0.005)  # not 10.24
    assert status.signals["depth"] == pytest.approx(10.0, abs=0.005)


def replace_config(config: ArduSubConfig, **changes: object) -> ArduSubConfig:
    from dataclasses import replace

    return replace(config, **changes)  # type: ignore[arg-type]


def replace_reading(reading: DvlReading, **changes: object) -> DvlReading:
    from dataclasses import replace

    return replace(reading, **changes)  # type: ignore[arg-type]


def test_an_ardusub_that_never_finishes_booting_is_a_clear_error_with_its_messages(
    bench: Bench,
) -> None:
    bench.mav.boot_time = 1e9  # never
    bench.sut.config = replace_config(bench.sut.config, boot_timeout=1.0)
    bench.json.send(frame_count=0)
    bench.sut.start()
    bench.run_until(0.5)
    bench.mav._say(4, "PreArm: Compass not calibrated")
    with pytest.raises(MavlinkTimeoutError, match=r"boot done in 1 s.*Compass not calibrated"):
        bench.run_until(1.5)
