"""ArduSub behind the bench's ControlSystem contract, for the sim loop."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from hilbench.ardupilot.system import ArduSubConfig, ArduSubFrame, ArduSubInTheLoop
from hilbench.control.contract import ControlConfig, ControlInput, ControlOutput, SensorMounting
from hilbench.sensors.truth import VehicleTruth

# SIM_JSON starts at its Aircraft default of 1200 Hz and writes that rate into its servo
# packets; it takes the physics' step from the first reply whose timestamp advances
# (SIM_JSON.cpp: adjust_frame_time(1 / deltat)), so its first two or three packets say
# ~1200 Hz. Frames are let through at another rate until the rate first matches, for at
# most this many frames; after that a frame at another rate is an error.
RATE_SETTLE_FRAMES = 20


def with_dvl_mounting(config: ArduSubConfig, sensors: Sequence[SensorMounting]) -> ArduSubConfig:
    """The DVL's mounting as ArduSub needs it: its orientation and rate for the encoder, and
    its lever arm as VISO_POS_X/Y/Z (parameters the test case sets itself are kept)."""
    dvl = next((m for m in sensors if m.kind == "dvl"), None)
    if dvl is None or (config.dvl_url is None and config.waterlinked is None):
        return config
    arm = {f"VISO_POS_{axis}": float(dvl.position[i]) for i, axis in enumerate("XYZ")}
    return replace(
        config,
        dvl_mounting_rpy=(float(dvl.orientation[0]), float(dvl.orientation[1]),
                          float(dvl.orientation[2])),
        dvl_rate=float(dvl.rate),
        parameters={**arm, **config.parameters},
    )  # fmt: skip


class ArduSubControlSystem:
    """ArduSub behind the bench's ControlSystem contract (reset/step), for the sim loop.

    The one exception to the wall: ArduPilot's JSON interface is fed the plant's state, so
    the builder hands this adapter `truth`, a callable returning the loop's VehicleTruth
    at the current step (ArduSub simulates its own IMU, compass, baro and GPS from it).
    The loop's control period must equal ArduPilot's frame period (1 / SIM_RATE_HZ): each
    step() answers the frame ArduSub is waiting on and returns the PWM of the next one.
    """

    def __init__(self, sut: ArduSubInTheLoop, truth: Callable[[], VehicleTruth]) -> None:
        self.sut = sut
        self.truth = truth
        self.period = 0.0
        self.rate_settled = False  # ArduSub's frame rate has matched the control period
        self.frames_checked = 0

    def reset(self, config: ControlConfig) -> None:
        """Take the DVL's installation from the control configuration, then start."""
        self.period = config.control_period
        self.rate_settled, self.frames_checked = False, 0
        self.sut.config = with_dvl_mounting(self.sut.config, config.sensors)
        self._check(self.sut.start())

    def step(self, inp: ControlInput) -> ControlOutput:
        frame = self.sut.exchange(self.truth(), inp.measurements, inp.commands)
        self._check(frame)
        return ControlOutput(thruster_commands=frame.thruster_commands, status=self.sut.status())

    def _check(self, frame: ArduSubFrame) -> None:
        if frame.restarted:
            raise RuntimeError("ArduSub restarted during the run (its frame count went back)")
        self.frames_checked += 1
        matches = abs(frame.dt - self.period) <= 1e-6
        if matches:
            self.rate_settled = True
        elif self.rate_settled or self.frames_checked > RATE_SETTLE_FRAMES:
            when = (
                "after it had matched"
                if self.rate_settled
                else (f"for its first {RATE_SETTLE_FRAMES} frames")
            )
            raise RuntimeError(
                f"ArduSub runs frames of {frame.dt:g} s (SIM_RATE_HZ {1 / frame.dt:g}) {when}, "
                f"but the test case's control period is {self.period:g} s; make them equal"
            )
