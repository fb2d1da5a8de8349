"""The standard BlueROV2 (ArduSub `vectored`) in hilbench's closed loop, against the fake
autopilot: motors 5 and 6 at 1700 us must drive its two verticals, and only them, and sink
the vehicle at the heave terminal velocity its thrust, damping and buoyancy fix."""

import math
import threading

import numpy as np
import pytest
from fake_autopilot import FakeJsonAutopilot

from hilbench.ardupilot.control_system import ArduSubControlSystem
from hilbench.ardupilot.json_physics import ArduPilotJsonPhysics
from hilbench.ardupilot.system import ArduSubConfig, ArduSubInTheLoop
from hilbench.control.contract import ControlConfig
from hilbench.environment.current import CurrentConfig, CurrentModel
from hilbench.environment.seabed import SeabedConfig
from hilbench.environment.ship import ShipConfig, ShipModel
from hilbench.sensors.config import load_sensor_suite
from hilbench.sensors.suite import SensorSuite
from hilbench.sim.loop import Parts, Simulation, Timing
from hilbench.vessel.params import load_vessel
from hilbench.vessel.plant import Plant, nominal_model
from hilbench.vessel.power import PowerSupply
from hilbench.vessel.thrusters import ThrusterBank, load_propulsion

RATE = 50  # Hz
DURATION = 10.0  # s


def test_vertical_pwm_on_the_vectored_frame_sinks_the_bluerov2_at_its_terminal_velocity() -> None:
    vessel = load_vessel("bluerov2")
    propulsion = load_propulsion(vessel.propulsion)
    rng = np.random.default_rng(3)
    plant = Plant(vessel)
    thrusters = ThrusterBank(list(propulsion.thrusters), rng)
    sensors = SensorSuite(load_sensor_suite("bluerov2"), rng)
    physics = ArduPilotJsonPhysics(("127.0.0.1", 0), timeout=5.0)
    sut = ArduSubInTheLoop(ArduSubConfig(frame="vectored", mavlink_url=None), physics=physics)
    sim_box: list[Simulation] = []
    control = ArduSubControlSystem(sut, truth=lambda: sim_box[0]._truth())
    parts = Parts(
        plant=plant,
        thrusters=thrusters,
        supply=PowerSupply(propulsion.power),
        current=CurrentModel(CurrentConfig(), rng),
        ship=ShipModel(ShipConfig()),
        seabed=SeabedConfig(depth=60.0),
        sensors=sensors,
        control=control,
        control_config=ControlConfig(
            vessel=nominal_model(vessel),
            thrusters=thrusters.info(),
            sensors=sensors.mountings(),
            control_period=1.0 / RATE,
        ),
    )
    timing = Timing(step=1.0 / RATE, control_period=1.0 / RATE, log_period=0.1, duration=DURATION)
    sim = Simulation(parts, timing, plant.initial_state([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]))
    sim_box.append(sim)

    autopilot = FakeJsonAutopilot(physics.address, frame_rate=RATE)
    autopilot.pwm[4:6] = [1700] * 2  # motors 5, 6: command +0.5, thrust down
    autopilot.pwm[6:8] = [1900] * 2  # outputs 7, 8 drive nothing on the vectored frame
    stop = threading.Event()
    frames = round(DURATION * RATE) + 2
    runner = threading.Thread(target=lambda: autopilot.run_lockstep(frames, 1.0, 60.0, stop))
    runner.start()
    try:
        result = sim.run()
    finally:
        stop.set()
        runner.join(timeout=10.0)
        sut.close()
        autopilot.close()
    assert result.error is None

    # heave balance, level, no current: D_L,33 w + d_NL,3 w^2 = 2 T(w) - (B - W), each
    # vertical T(w) = rho D^3 n (K_T D n - a w) at n = 0.5 n_max (the command is shaft speed)
    t200 = propulsion.thrusters[4]
    rho, D, K_T, a = 1025.0, t200.diameter, t200.K_T_forward, t200.inflow_slope
    n = 0.5 * t200.max_speed
    thrust0 = 2 * rho * D**4 * K_T * n**2  # N: two T200s at a quarter of 51.4 N
    assert thrust0 == pytest.approx(2 * 0.25 * 51.4, rel=2e-3)
    loss = 2 * rho * D**3 * n * a
    d_l, d_nl = vessel.damping.D_L[2][2], vessel.damping.D_NL[2]
    b, c = d_l + loss, -(thrust0 - vessel.net_buoyancy)
    w_terminal = (-b + math.sqrt(b * b - 4 * d_nl * c)) / (2 * d_nl)
    # 25.7 N of thrust less 4.86 N of net buoyancy drives the sink: w = 0.593 m/s
    assert w_terminal == pytest.approx(0.593, abs=2e-3)
    log = result.log
    assert [log[f"cmd.thruster.{k}"].iloc[-1] for k in "123456"] == [0, 0, 0, 0, 0.5, 0.5]
    assert log["truth.w"].iloc[-1] == pytest.approx(w_terminal, rel=1e-3)
    assert abs(log["truth.u"].iloc[-1]) < 1e-9 and abs(log["truth.v"].iloc[-1]) < 1e-9
    assert abs(log["truth.roll"].iloc[-1]) < 1e-9 and abs(log["truth.pitch"].iloc[-1]) < 1e-9
