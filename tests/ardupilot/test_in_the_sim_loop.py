"""ArduSub's adapter inside hilbench's closed loop, against the fake autopilot.

The fake holds the four vertical thrusters of the BlueROV2 Heavy at 1600 us; the plant
must then sink at the heave terminal velocity fixed by the thrust and damping balance.
"""

import pytest
from fake_loop import fake_loop, heave_terminal_velocity

from hilbench.ardupilot.system import ArduSubConfig

DURATION = 10.0  # s


def test_vertical_thrust_from_ardusub_pwm_sinks_the_heavy_at_its_terminal_velocity() -> None:
    loop = fake_loop(
        "bluerov2-heavy",
        "minerva",  # ArduSub uses its own sensors
        ArduSubConfig(mavlink_url=None),
        seed=11,
        seabed_depth=30.0,  # the DVL in range
        duration=DURATION,
    )
    # motors 5-8, the verticals: command +0.25, thrust down
    result, replies = loop.run({4: 1600, 5: 1600, 6: 1600, 7: 1600})
    assert result.error is None
    w_terminal = heave_terminal_velocity(loop, verticals=4, command=0.25)
    # 4 x 51.4 N / 16 = 12.85 N less 2.3 N of net buoyancy drives the sink: w = 0.151 m/s
    assert w_terminal == pytest.approx(0.151, abs=2e-3)

    log = result.log
    assert log["cmd.thruster.5"].iloc[-1] == pytest.approx(0.25)
    assert log["cmd.thruster.1"].iloc[-1] == 0.0
    assert log["truth.w"].iloc[-1] == pytest.approx(w_terminal, rel=1e-3)
    last = replies[-1]  # what ArduSub was told at the end: NED velocity, level attitude
    assert last["velocity"][2] == pytest.approx(w_terminal, rel=1e-3)
    assert last["accel_body"][2] == pytest.approx(-9.81, abs=1e-3)  # steady: f = -g
    assert last["timestamp"] == pytest.approx(DURATION)
