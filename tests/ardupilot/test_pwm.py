import pytest

from hilbench.ardupilot.pwm import SUB_FRAMES, FrameMap, PwmRange, command_from_pwm


@pytest.mark.parametrize(
    ("pwm", "command"),
    [(1500, 0.0), (1900, 1.0), (1100, -1.0), (1700, 0.5), (1300, -0.5), (2000, 1.0), (1000, -1.0)],
)
def test_pwm_maps_linearly_about_1500_with_400_us_per_unit(pwm: int, command: float) -> None:
    # ArduSub writes pwm = 1500 + 400 * thrust (AP_Motors6DOF::calc_thrust_to_pwm)
    assert command_from_pwm(pwm) == pytest.approx(command)


@pytest.mark.parametrize("pwm", [0, 499, 2501, 65535])
def test_no_pulse_is_no_thrust(pwm: int) -> None:
    assert command_from_pwm(pwm) == 0.0


def test_dead_band_reads_as_stop_and_does_not_rescale_outside_it() -> None:
    rng = PwmRange(dead_band=25)
    assert command_from_pwm(1525, rng) == 0.0 and command_from_pwm(1475, rng) == 0.0
    assert command_from_pwm(1530, rng) == pytest.approx(30 / 400)


def test_bad_pwm_range_is_refused() -> None:
    with pytest.raises(ValueError, match="min < neutral < max"):
        PwmRange(neutral=1000)
    with pytest.raises(ValueError, match="dead band"):
        PwmRange(dead_band=400)


def test_frame_map_orders_commands_by_ardusub_motor_number() -> None:
    fmap = FrameMap("vectored", ("fr", "fl", "rr", "rl", "vr", "vl"))
    pwm = [1900, 1100, 1500, 1700, 1300, 1500] + [0] * 10
    assert fmap.commands(pwm) == {
        "fr": 1.0,
        "fl": -1.0,
        "rr": 0.0,
        "rl": 0.5,
        "vr": -0.5,
        "vl": 0.0,
    }


def test_frame_map_refuses_a_wrong_thruster_count_or_frame() -> None:
    with pytest.raises(ValueError, match="8 motors, 6 thrusters"):
        FrameMap("vectored_6dof", tuple("abcdef"))
    with pytest.raises(ValueError, match="unknown ArduSub frame 'quad'"):
        FrameMap("quad", ())
    with pytest.raises(ValueError, match="repeat"):
        FrameMap("vectored", tuple("aabcde"))


def test_heavy_frame_extends_the_vectored_horizontal_motors() -> None:
    # motors 1-4 are the same vectored horizontal thrusters on both frames
    assert SUB_FRAMES["vectored_6dof"][:4] == SUB_FRAMES["vectored"][:4]
