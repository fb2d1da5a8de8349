"""The standard BlueROV2 (ArduSub `vectored`) in hilbench's closed loop, against the fake
autopilot: motors 5 and 6 at 1700 us must drive its two verticals, and only them, and sink
the vehicle at the heave terminal velocity its thrust, damping and buoyancy fix."""

import pytest
from fake_loop import fake_loop, heave_terminal_velocity

from hilbench.ardupilot.system import ArduSubConfig

DURATION = 10.0  # s


def test_vertical_pwm_on_the_vectored_frame_sinks_the_bluerov2_at_its_terminal_velocity() -> None:
    loop = fake_loop(
        "bluerov2",
        "bluerov2",
        ArduSubConfig(frame="vectored", mavlink_url=None),
        seed=3,
        seabed_depth=60.0,
        duration=DURATION,
    )
    # motors 5, 6: command +0.5, thrust down; outputs 7, 8 drive nothing on the vectored frame
    result, _ = loop.run({4: 1700, 5: 1700, 6: 1900, 7: 1900})
    assert result.error is None
    t200 = loop.propulsion.thrusters[4]
    bollard = 2 * 1025.0 * t200.diameter**4 * t200.K_T_forward * (0.5 * t200.max_speed) ** 2
    assert bollard == pytest.approx(2 * 0.25 * 51.4, rel=2e-3)  # two T200s at a quarter
    w_terminal = heave_terminal_velocity(loop, verticals=2, command=0.5)
    # 25.7 N of thrust less 4.86 N of net buoyancy drives the sink: w = 0.593 m/s
    assert w_terminal == pytest.approx(0.593, abs=2e-3)
    log = result.log
    assert [log[f"cmd.thruster.{k}"].iloc[-1] for k in "123456"] == [0, 0, 0, 0, 0.5, 0.5]
    assert log["truth.w"].iloc[-1] == pytest.approx(w_terminal, rel=1e-3)
    assert abs(log["truth.u"].iloc[-1]) < 1e-9 and abs(log["truth.v"].iloc[-1]) < 1e-9
    assert abs(log["truth.roll"].iloc[-1]) < 1e-9 and abs(log["truth.pitch"].iloc[-1]) < 1e-9
