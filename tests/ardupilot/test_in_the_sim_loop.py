"""ArduSub's adapter inside hilbench's closed loop, against the fake autopilot.

The fake holds the four vertical thrusters of the BlueROV2 Heavy at 1600 us; the plant
must then sink at the heave terminal velocity fixed by the thrust and damping balance.
"""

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

RATE = 50  # Hz, ArduPilot's frame rate = 1 / control period
DURATION = 10.0  # s


def test_vertical_thrust_from_ardusub_pwm_sinks_the_heavy_at_its_terminal_velocity() -> None:
    vessel = load_vessel("bluerov2-heavy")
    propulsion = load_propulsion(vessel.propulsion)
    rng = np.random.default_rng(11)
    plant = Plant(vessel)
    thrusters = ThrusterBank(list(propulsion.thrusters), rng)
    sensors = SensorSuite(load_sensor_suite("minerva"), rng)  # ArduSub uses its own sensors
    physics = ArduPilotJsonPhysics(("127.0.0.1", 0), timeout=5.0)
    sut = ArduSubInTheLoop(ArduSubConfig(mavlink_url=None), physics=physics)
    sim_box: list[Simulation] = []
    control = ArduSubControlSystem(sut, truth=lambda: sim_box[0]._truth())
    config = ControlConfig(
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
        seabed=SeabedConfig(depth=30.0),  # the DVL in range
        sensors=sensors,
        control=control,
        control_config=config,
    )
    timing = Timing(step=1.0 / RATE, control_period=1.0 / RATE, log_period=0.1, duration=DURATION)
    sim = Simulation(parts, timing, plant.initial_state([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]))
    sim_box.append(sim)

    autopilot = FakeJsonAutopilot(physics.address, frame_rate=RATE)
    autopilot.pwm[4:8] = [1600] * 4  # motors 5-8, the verticals: command +0.25, thrust down
    stop = threading.Event()
    replies: list[list[dict]] = []
    frames = round(DURATION * RATE) + 2  # start() takes frame 0; each of the n+1 ticks one more
    runner = threading.Thread(
        target=lambda: replies.append(autopilot.run_lockstep(frames, 1.0, 60.0, stop))
    )
    runner.start()
    try:
        result = sim.run()
    finally:
        stop.set()
        runner.join(timeout=10.0)
        sut.close()
        autopilot.close()
    assert result.error is None

    # Heave balance at steady state, level, no current (eq. 3.18 with g(eta) of eq. 3.12,
    # heave row -(W - B); thrust with inflow loss T = rho D^3 n (K_T D n - a w),
    # n = 0.25 n_max, the command being a shaft speed):
    #   D_L,33 w + d_NL,3 w^2 = 4 T(w) + (W - B) = 4 T(w) - net_buoyancy
    t200 = propulsion.thrusters[4]
    rho, D, K_T, a = 1025.0, t200.diameter, t200.K_T_forward, t200.inflow_slope
    n = 0.25 * t200.max_speed
    thrust0 = 4 * rho * D**4 * K_T * n**2  # N, four bollard thrusts at command 0.25
    loss = 4 * rho * D**3 * n * a  # N s/m, inflow loss of the four
    d_l, d_nl = vessel.damping.D_L[2][2], vessel.damping.D_NL[2]
    b, c = d_l + loss, -(thrust0 - vessel.net_buoyancy)
    w_terminal = (-b + math.sqrt(b * b - 4 * d_nl * c)) / (2 * d_nl)
    # 4 x 51.4 N / 16 = 12.85 N less 2.3 N of net buoyancy drives the sink: w = 0.151 m/s
    assert w_terminal == pytest.approx(0.151, abs=2e-3)

    log = result.log
    assert log["cmd.thruster.5"].iloc[-1] == pytest.approx(0.25)
    assert log["cmd.thruster.1"].iloc[-1] == 0.0
    assert log["truth.w"].iloc[-1] == pytest.approx(w_terminal, rel=1e-3)
    last = replies[0][-1]  # what ArduSub was told at the end: NED velocity, level attitude
    assert last["velocity"][2] == pytest.approx(w_terminal, rel=1e-3)
    assert last["accel_body"][2] == pytest.approx(-9.81, abs=1e-3)  # steady: f = -g
    assert last["timestamp"] == pytest.approx(DURATION)
