import math
import sys
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pytest

pytest.importorskip("pymavlink")

from fake_autopilot import FakeJsonAutopilot, FakeMavlinkAutopilot

from hilbench.ardupilot.dvl_mavlink import DvlDeltaEncoder, DvlMavlinkSender
from hilbench.ardupilot.json_physics import ArduPilotJsonPhysics
from hilbench.ardupilot.mavlink_link import MavlinkLink
from hilbench.ardupilot.system import ArduSubConfig, ArduSubInTheLoop, sitl_command
from hilbench.control.contract import OperatorCommand
from hilbench.sensors.messages import DvlReading
from hilbench.sensors.truth import ShipState, VehicleTruth

RATE = 50  # Hz: ArduPilot's SIM_RATE_HZ as the fake sends it; dt = 0.02 s


@dataclass
class Bench:
    sut: ArduSubInTheLoop
    json: FakeJsonAutopilot
    mav: FakeMavlinkAutopilot
    frame: int = 0

    def truth(self) -> VehicleTruth:
        t = self.frame / RATE
        return VehicleTruth(
            t=t,
            eta=np.array([0.0, 0.0, 2.0 + t, 0.0, 0.0, 0.0]),
            nu=np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
            nu_dot=np.zeros(6),
            current_ned=np.zeros(3),
            ship=ShipState(0.0, 0.0, 0.0),
            seabed_depth=30.0,
        )

    def step(self, measurements=(), commands=()):  # type: ignore[no-untyped-def]
        """One ArduPilot frame: the fake sends the next servo packet, the bench answers."""
        self.frame += 1
        self.json.send(frame_count=self.frame)
        out = self.sut.exchange(self.truth(), measurements, commands)
        self.mav.service(self.frame / RATE)
        return out


@pytest.fixture
def bench() -> Iterator[Bench]:
    mav = FakeMavlinkAutopilot()
    physics = ArduPilotJsonPhysics(("127.0.0.1", 0), timeout=1.0)
    fake_json = FakeJsonAutopilot(physics.address, frame_rate=RATE)
    link = MavlinkLink(mav.url("gcs"))
    dvl = DvlMavlinkSender(mav.url("dvl"), DvlDeltaEncoder(rate=5.0))
    config = ArduSubConfig(
        parameters={"SIM_GPS1_ENABLE": 0.0}, ekf_origin=(math.radians(63.4), math.radians(10.4))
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
    first = bench.sut.start(mavlink_timeout=0)
    assert first.dt == pytest.approx(0.02) and set(first.thruster_commands.values()) == {0.0}
    bench.json.pwm[0], bench.json.pwm[4] = 1900, 1300
    out = bench.step()
    assert out.thruster_commands["1"] == 1.0 and out.thruster_commands["5"] == -0.5
    reply = bench.json.read_reply()
    assert reply["timestamp"] == pytest.approx(0.02)
    assert reply["position"] == pytest.approx([0.0, 0.0, 2.02])
    assert reply["velocity"] == pytest.approx([0.0, 0.0, 1.0])
    assert bench.mav.params["SIM_GPS1_ENABLE"] == 0.0  # set at start
    assert bench.mav.intervals  # streams requested
    assert bench.mav.origin == (634_000_000, 104_000_000, 0)  # degE7, degE7, mm at the surface


def test_operator_commands_and_dvl_reach_ardusub_and_come_back_as_cs_signals(
    bench: Bench,
) -> None:
    bench.json.send(frame_count=0)
    bench.sut.start(mavlink_timeout=0)
    for _ in range(25):
        bench.step()
    bench.step(commands=[OperatorCommand("arm"), OperatorCommand("mode", {"mode": "dp"})])
    reading = DvlReading("dvl", 0.5, 0.51, True, True, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0)
    bench.step(measurements=[reading])
    bench.step(commands=[OperatorCommand("parameter", {"name": "SIM_BARO_DISABLE", "value": 1})])
    for _ in range(60):
        bench.step()
    status = bench.sut.status()
    assert status.mode == "POSHOLD" and status.signals["cs.armed"] == 1.0
    assert status.signals["cs.param.SIM_BARO_DISABLE"] == 1.0
    assert status.alarms["ekf_velocity_lost"]  # the fake's EKF without its baro
    assert status.signals["cs.ardupilot.frames"] == 1 + 88
    assert status.signals["cs.dvl.sent"] == 1.0
    (delta,) = bench.mav.deltas
    assert delta.position_delta[0] == pytest.approx(0.2 * 0.2)  # 0.2 m/s over 1/5 s


def test_link_cut_command_brings_surface_mode_from_the_gcs_failsafe(bench: Bench) -> None:
    bench.json.send(frame_count=0)
    bench.sut.start(mavlink_timeout=0)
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
    stand_in = (sys.executable, "-c", "import time; print('sitl up', flush=True); time.sleep(60)")
    config = ArduSubConfig(mavlink_url=None, sitl_command=stand_in, sitl_log=tmp_path / "sitl.log")
    sut = ArduSubInTheLoop(config, physics=physics)
    try:
        fake_json.send(frame_count=0)
        sut.start()
        process = sut._process
        assert process is not None and process.poll() is None
    finally:
        sut.close(timeout=5.0)
        fake_json.close()
    assert process.returncode is not None  # terminated, not left running
    assert (tmp_path / "sitl.log").exists()
