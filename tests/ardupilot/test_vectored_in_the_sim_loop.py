"""The standard BlueROV2 (ArduSub `vectored`) in hilbench's closed loop, against the fake
autopilot: motors 5 and 6 at 1700 us must drive its two verticals, and only them, and sink
the vehicle at the heave terminal velocity its thrust, damping and buoyancy fix."""

import math

import pytest
from fake_loop import fake_loop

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
    vessel, propulsion = loop.vessel, loop.propulsion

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
