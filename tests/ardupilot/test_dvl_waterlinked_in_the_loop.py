"""The Water Linked DVL server inside hilbench's closed loop with ArduSub's adapter.

The fake autopilot holds the BlueROV2 Heavy's four verticals at 1600 us, so the vehicle
sinks at its heave terminal velocity (test_in_the_sim_loop.py: 0.151 m/s); a fake DVL
driver (as BlueOS's extension) reads the bench's TCP JSON meanwhile. The DVL model's
reports must carry that sinking as vz, at the suite's 4 Hz, and a dropout must stop them.
"""

import threading
import time

import numpy as np
import pytest
from fake_autopilot import FakeJsonAutopilot

from hilbench.ardupilot.control_system import ArduSubControlSystem
from hilbench.ardupilot.dvl_waterlinked import VelocityReport, decode_report
from hilbench.ardupilot.json_physics import ArduPilotJsonPhysics
from hilbench.ardupilot.system import ArduSubConfig, ArduSubInTheLoop, WaterLinkedConfig
from hilbench.control.contract import ControlConfig
from hilbench.environment.current import CurrentConfig, CurrentModel
from hilbench.environment.seabed import SeabedConfig
from hilbench.environment.ship import ShipConfig, ShipModel
from hilbench.sensors.config import load_sensor_suite
from hilbench.sensors.faults import SensorFaultSpec
from hilbench.sensors.suite import SensorSuite
from hilbench.sim.events import ScheduledEvent, Trigger
from hilbench.sim.loop import Parts, Simulation, Timing
from hilbench.vessel.params import load_vessel
from hilbench.vessel.plant import Plant, nominal_model
from hilbench.vessel.power import PowerSupply
from hilbench.vessel.thrusters import ThrusterBank, load_propulsion

RATE = 50  # Hz, ArduPilot's frame rate = 1 / control period
DURATION = 12.0  # s
DROPOUT_AT = 10.0  # s
W_TERMINAL = 0.151  # m/s, the Heavy's sink at 1600 us (test_in_the_sim_loop.py)


def _reader(sut: ArduSubInTheLoop, lines: list[bytes], stop: threading.Event) -> None:
    """A DVL driver: connect once the server is up, read lines until stopped."""
    while sut.waterlinked is None and not stop.is_set():
        time.sleep(0.01)
    if sut.waterlinked is None:
        return
    import socket

    with socket.create_connection(sut.waterlinked.server.address, timeout=5.0) as s:
        s.settimeout(0.05)
        buf = b""
        while not stop.is_set():
            try:
                chunk = s.recv(65536)
            except TimeoutError:
                continue
            if not chunk:
                break
            buf += chunk
        lines.extend(buf.splitlines(keepends=True))


def test_a_dvl_driver_reads_the_sinking_heavy_and_the_dropout_silences_it() -> None:
    vessel = load_vessel("bluerov2-heavy")
    propulsion = load_propulsion(vessel.propulsion)
    rng = np.random.default_rng(5)
    plant = Plant(vessel)
    thrusters = ThrusterBank(list(propulsion.thrusters), rng)
    sensors = SensorSuite(load_sensor_suite("bluerov2"), rng)  # the A50 at 4 Hz
    physics = ArduPilotJsonPhysics(("127.0.0.1", 0), timeout=5.0)
    epoch = sensors.utc_epoch.timestamp()
    config = ArduSubConfig(
        mavlink_url=None, waterlinked=WaterLinkedConfig(bind=("127.0.0.1", 0), utc_epoch=epoch)
    )
    sut = ArduSubInTheLoop(config, physics=physics)
    sim_box: list[Simulation] = []
    control = ArduSubControlSystem(sut, truth=lambda: sim_box[0]._truth())
    control_config = ControlConfig(
        vessel=nominal_model(vessel),
        thrusters=thrusters.info(),
        sensors=sensors.mountings(),
        control_period=1.0 / RATE,
    )
    parts = Parts(
        plant=plant,
        thrusters=thrusters,
        supply=PowerSupply(propulsion.power),
        current=CurrentModel(CurrentConfig(), rng),
        ship=ShipModel(ShipConfig()),
        seabed=SeabedConfig(depth=30.0),  # 25 m under the DVL: within the A50's 50 m
        sensors=sensors,
        control=control,
        control_config=control_config,
    )
    timing = Timing(step=1.0 / RATE, control_period=1.0 / RATE, log_period=0.1, duration=DURATION)
    dropout = ScheduledEvent(
        name="dvl_dropout",
        kind="sensor_fault",
        trigger=Trigger(at=DROPOUT_AT),
        action=lambda sim, t: sim.parts.sensors.inject("dvl", SensorFaultSpec(kind="dropout"), t),
    )
    sim = Simulation(
        parts, timing, plant.initial_state([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]), events=[dropout]
    )
    sim_box.append(sim)

    autopilot = FakeJsonAutopilot(physics.address, frame_rate=RATE)
    autopilot.pwm[4:8] = [1600] * 4  # motors 5-8, the verticals: command +0.25, thrust down
    stop = threading.Event()
    lines: list[bytes] = []
    frames = round(DURATION * RATE) + 2
    runner = threading.Thread(target=lambda: autopilot.run_lockstep(frames, 1.0, 60.0, stop))
    reader = threading.Thread(target=_reader, args=(sut, lines, stop))
    runner.start()
    reader.start()
    try:
        result = sim.run()
        time.sleep(0.2)  # the last lines on their way
    finally:
        stop.set()
        runner.join(timeout=10.0)
        reader.join(timeout=10.0)
        sut.close()
        autopilot.close()
    assert result.error is None

    reports = [decode_report(line) for line in lines]  # every line decodes strictly
    velocity = [r for r in reports if isinstance(r, VelocityReport)]
    valid_at = [(r.time_of_validity * 1e-6 - epoch) for r in velocity]
    # 4 Hz until the dropout (the reader may miss the first frames while it connects)
    assert 30 <= len(velocity) <= 4 * DROPOUT_AT + 1
    assert max(valid_at) < DROPOUT_AT  # nothing measured after the dropout is sent
    # sampled on the loop's 0.02 s grid: 0.25 s apart on average, each within one step
    assert np.diff(valid_at) == pytest.approx(0.25, abs=1.0 / RATE + 1e-6)
    assert np.mean(np.diff(valid_at)) == pytest.approx(0.25, abs=0.002)
    late = [r for r, t in zip(velocity, valid_at, strict=True) if t > 8.0]
    assert late and all(r.velocity_valid for r in late)
    # the DVL is mounted level: its vz is the heave velocity, within its 2 mm/s noise
    assert np.mean([r.vz for r in late]) == pytest.approx(W_TERMINAL, abs=0.004)
    assert np.mean([abs(r.vx) + abs(r.vy) for r in late]) < 0.01
    # altitude along z: seabed 30 m, DVL 0.12 m below the origin at the sinking depth
    depth = result.log["truth.down"]
    assert all(0 < r.altitude < 30.0 - float(depth.min()) for r in late)
