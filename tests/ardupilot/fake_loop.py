"""ArduSub's adapter in hilbench's closed loop against the fake autopilot: the loop assembled
as the builder assembles it (plant, thrusters, supply, still water, sensors), and the run
with the fake answering in lockstep from its own thread."""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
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
from hilbench.sim.events import ScheduledEvent
from hilbench.sim.loop import Parts, SimResult, Simulation, Timing
from hilbench.vessel.params import VesselParams, load_vessel
from hilbench.vessel.plant import Plant, nominal_model
from hilbench.vessel.power import PowerSupply
from hilbench.vessel.thruster_params import PropulsionParams
from hilbench.vessel.thrusters import ThrusterBank, load_propulsion

RATE = 50  # Hz, ArduPilot's frame rate = 1 / control period = the plant step
START_DEPTH = 5.0  # m


@dataclass
class FakeLoop:
    sim: Simulation
    sut: ArduSubInTheLoop
    physics: ArduPilotJsonPhysics
    vessel: VesselParams
    propulsion: PropulsionParams
    sensors: SensorSuite
    duration: float

    def run(
        self,
        pwm: dict[int, int],
        helpers: Sequence[Callable[[threading.Event], None]] = (),
        linger: float = 0.0,
    ) -> tuple[SimResult, list[dict]]:
        """Run with the fake holding `pwm` (output index -> us); `helpers` run in threads
        of their own until `linger` s after the run (a DVL driver reading its last lines,
        say). The result and the fake's replies."""
        autopilot = FakeJsonAutopilot(self.physics.address, frame_rate=RATE)
        for i, us in pwm.items():
            autopilot.pwm[i] = us
        stop = threading.Event()
        replies: list[list[dict]] = []
        frames = round(self.duration * RATE) + 2  # start() takes frame 0; each tick one more
        threads = [
            threading.Thread(
                target=lambda: replies.append(autopilot.run_lockstep(frames, 1.0, 60.0, stop))
            ),
            *(threading.Thread(target=h, args=(stop,)) for h in helpers),
        ]
        for t in threads:
            t.start()
        try:
            result = self.sim.run()
            time.sleep(linger)
        finally:
            stop.set()
            for t in threads:
                t.join(timeout=10.0)
            self.sut.close()
            autopilot.close()
        return result, replies[0] if replies else []


def fake_loop(
    vessel_name: str,
    sensors_name: str,
    config: ArduSubConfig,
    *,
    seed: int,
    seabed_depth: float,
    duration: float,
    events: Sequence[ScheduledEvent] = (),
) -> FakeLoop:
    vessel = load_vessel(vessel_name)
    propulsion = load_propulsion(vessel.propulsion)
    rng = np.random.default_rng(seed)
    plant = Plant(vessel)
    thrusters = ThrusterBank(list(propulsion.thrusters), rng)
    sensors = SensorSuite(load_sensor_suite(sensors_name), rng)
    physics = ArduPilotJsonPhysics(("127.0.0.1", 0), timeout=5.0)
    sut = ArduSubInTheLoop(config, physics=physics)
    sim_box: list[Simulation] = []
    parts = Parts(
        plant=plant,
        thrusters=thrusters,
        supply=PowerSupply(propulsion.power),
        current=CurrentModel(CurrentConfig(), rng),
        ship=ShipModel(ShipConfig()),
        seabed=SeabedConfig(depth=seabed_depth),
        sensors=sensors,
        control=ArduSubControlSystem(sut, truth=lambda: sim_box[0]._truth()),
        control_config=ControlConfig(
            vessel=nominal_model(vessel),
            thrusters=thrusters.info(),
            sensors=sensors.mountings(),
            control_period=1.0 / RATE,
        ),
    )
    timing = Timing(step=1.0 / RATE, control_period=1.0 / RATE, log_period=0.1, duration=duration)
    initial = plant.initial_state([0.0, 0.0, START_DEPTH, 0.0, 0.0, 0.0])
    sim_box.append(Simulation(parts, timing, initial, events=list(events)))
    return FakeLoop(sim_box[0], sut, physics, vessel, propulsion, sensors, duration)


def heave_terminal_velocity(loop: FakeLoop, verticals: int, command: float) -> float:
    """w at steady state, level, no current, with `verticals` T200s at `command` (a shaft
    speed fraction) pushing down (eq. 3.18, heave row, g(eta) of eq. 3.12; thrust with inflow
    loss T = rho D^3 n (K_T D n - a w)):

        D_L,33 w + d_NL,3 w^2 = verticals T(w) - net_buoyancy
    """
    t200, vessel = loop.propulsion.thrusters[4], loop.vessel
    rho, D, K_T, a = 1025.0, t200.diameter, t200.K_T_forward, t200.inflow_slope
    n = command * t200.max_speed
    thrust0 = verticals * rho * D**4 * K_T * n**2  # N, the bollard thrusts at this command
    loss = verticals * rho * D**3 * n * a  # N s/m, their inflow loss
    d_l, d_nl = vessel.damping.D_L[2][2], vessel.damping.D_NL[2]
    b, c = d_l + loss, -(thrust0 - vessel.net_buoyancy)
    return (-b + math.sqrt(b * b - 4 * d_nl * c)) / (2 * d_nl)
