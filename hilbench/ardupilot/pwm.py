"""ArduSub's PWM outputs as normalised thruster commands, through the vehicle's frame.

ArduSub mixes pilot and controller demands into one thrust value per motor in [-1, 1] with
the factor table of its frame (AP_Motors6DOF::setup_motors) and writes it as PWM:
pwm = 1500 + 400 * thrust, limited to MOT_PWM_MIN..MOT_PWM_MAX (1100..1900 us). Motor n is
on servo output n (SERVOn_FUNCTION = Motor n, the default), so the PWM array's index is
the motor number minus one.

The inverse here is linear: command = (pwm - neutral) / half-range, limited to [-1, 1].
A thruster's positive direction in the propulsion fixture is the force it makes at a
positive command, so the fixture must agree with the factor table below for
MOT_n_DIRECTION = 1 (the SITL default); tests/ardupilot/test_pwm.py checks the BlueROV2
fixture against it. A pulse outside 500..2500 us (0 when the output is not driven) is no
signal, and an ESC without a signal stops: command 0.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

NO_SIGNAL_BELOW = 500  # us
NO_SIGNAL_ABOVE = 2500  # us


@dataclass(frozen=True)
class MotorFactors:
    """One motor's row of ArduSub's mixing table: its share of each demanded DOF."""

    roll: float
    pitch: float
    yaw: float
    throttle: float  # + is up (ArduSub's throttle), so a downward-pushing motor has -1
    forward: float
    lateral: float  # + is to starboard


# AP_Motors6DOF::setup_motors; FRAME_CONFIG 1 = vectored (BlueROV2), 2 = vectored_6dof (Heavy)
SUB_FRAMES: dict[str, tuple[MotorFactors, ...]] = {
    "vectored": (
        MotorFactors(0, 0, 1, 0, -1, 1),
        MotorFactors(0, 0, -1, 0, -1, -1),
        MotorFactors(0, 0, -1, 0, 1, 1),
        MotorFactors(0, 0, 1, 0, 1, -1),
        MotorFactors(1, 0, 0, -1, 0, 0),
        MotorFactors(-1, 0, 0, -1, 0, 0),
    ),
    "vectored_6dof": (
        MotorFactors(0, 0, 1, 0, -1, 1),
        MotorFactors(0, 0, -1, 0, -1, -1),
        MotorFactors(0, 0, -1, 0, 1, 1),
        MotorFactors(0, 0, 1, 0, 1, -1),
        MotorFactors(1, -1, 0, -1, 0, 0),
        MotorFactors(-1, -1, 0, -1, 0, 0),
        MotorFactors(1, 1, 0, -1, 0, 0),
        MotorFactors(-1, 1, 0, -1, 0, 0),
    ),
}
FRAME_CONFIG: dict[str, int] = {"vectored": 1, "vectored_6dof": 2}


@dataclass(frozen=True)
class PwmRange:
    """The ESC's view of a pulse (ArduSub's MOT_PWM_MIN/MAX; 1500 us is stop)."""

    neutral: int = 1500  # us
    minimum: int = 1100  # us, full reverse
    maximum: int = 1900  # us, full forward
    dead_band: int = 0  # us either side of neutral read as stop (0: the thruster model has it)

    def __post_init__(self) -> None:
        if not self.minimum < self.neutral < self.maximum:
            raise ValueError(f"PWM range needs min < neutral < max, got {self}")
        if not 0 <= self.dead_band < min(self.neutral - self.minimum, self.maximum - self.neutral):
            raise ValueError(f"dead band {self.dead_band} us does not fit the PWM range")


def command_from_pwm(pwm: int, rng: PwmRange = PwmRange()) -> float:
    """Normalised thruster command in [-1, 1] for one pulse width (us)."""
    if pwm < NO_SIGNAL_BELOW or pwm > NO_SIGNAL_ABOVE:
        return 0.0
    offset = pwm - rng.neutral
    if abs(offset) <= rng.dead_band:
        return 0.0
    half = rng.maximum - rng.neutral if offset > 0 else rng.neutral - rng.minimum
    return max(-1.0, min(1.0, offset / half))


@dataclass(frozen=True)
class FrameMap:
    """Which hilbench thruster each ArduSub motor drives: thrusters[n - 1] is motor n."""

    frame: str  # a key of SUB_FRAMES
    thrusters: tuple[str, ...]  # thruster ids in ArduSub motor order
    pwm: PwmRange = field(default_factory=PwmRange)

    def __post_init__(self) -> None:
        if self.frame not in SUB_FRAMES:
            raise ValueError(f"unknown ArduSub frame {self.frame!r}; known: {sorted(SUB_FRAMES)}")
        needed = len(SUB_FRAMES[self.frame])
        if len(self.thrusters) != needed:
            raise ValueError(
                f"frame {self.frame!r} has {needed} motors, {len(self.thrusters)} thrusters given"
            )
        if len(set(self.thrusters)) != needed:
            raise ValueError(f"thruster ids repeat in {self.thrusters}")

    def commands(self, pwm: Sequence[int]) -> dict[str, float]:
        """Thruster id -> normalised command, from one servo packet's PWM array."""
        if len(pwm) < len(self.thrusters):
            raise ValueError(f"{len(pwm)} PWM channels for {len(self.thrusters)} motors")
        return {tid: command_from_pwm(pwm[i], self.pwm) for i, tid in enumerate(self.thrusters)}
