import math

import pytest
from pydantic import ValidationError

from hilbench.environment.seabed import SeabedConfig
from hilbench.environment.ship import ShipConfig, ShipModel


def test_stationary_ship_keeps_position_and_heading() -> None:
    ship = ShipModel(ShipConfig(north=10.0, east=-5.0, heading=45.0))
    for t in (0.0, 100.0):
        s = ship.state(t)
        assert (s.north, s.east, s.u, s.v) == (10.0, -5.0, 0.0, 0.0)
        assert s.heading == pytest.approx(math.pi / 4)


def test_ship_follows_waypoints_at_its_speed_then_holds() -> None:
    cfg = ShipConfig.model_validate(
        {
            "heading_mode": "along_path",
            "path": {"waypoints": [[100, 0], [100, 50]], "speed": 0.5},
        }
    )
    ship = ShipModel(cfg)
    s = ship.state(100.0)  # 50 m along the first (northward) leg
    assert (s.north, s.east) == pytest.approx((50.0, 0.0))
    assert (s.u, s.v) == pytest.approx((0.5, 0.0))
    assert s.heading == pytest.approx(0.0)
    s = ship.state(250.0)  # 125 m: 25 m along the eastward leg
    assert (s.north, s.east) == pytest.approx((100.0, 25.0))
    assert s.heading == pytest.approx(math.pi / 2)
    assert (s.u, s.v) == pytest.approx((0.0, 0.5))
    s = ship.state(1000.0)  # past the end (150 m): holds the last waypoint
    assert (s.north, s.east, s.u, s.v) == pytest.approx((100.0, 50.0, 0.0, 0.0))
    assert s.heading == pytest.approx(math.pi / 2)


def test_fixed_heading_while_moving_and_repeated_waypoints() -> None:
    cfg = ShipConfig.model_validate(
        {"heading": 270, "path": {"waypoints": [[0, 0], [0, -10], [0, -10]], "speed": 1.0}}
    )
    s = ShipModel(cfg).state(4.0)
    assert (s.north, s.east, s.v) == pytest.approx((0.0, -4.0, -1.0))
    assert s.heading == pytest.approx(1.5 * math.pi)


def test_along_path_needs_a_path() -> None:
    with pytest.raises(ValidationError, match="needs a path"):
        ShipConfig(heading_mode="along_path")


# seabed (hilbench/environment/seabed.py) -------------------------------------------------


def test_flat_and_sloping_seabed() -> None:
    assert SeabedConfig(depth=80.0).depth_at(123.0, -45.0) == 80.0
    bed = SeabedConfig(depth=80.0, slope=(0.1, -0.05))
    assert bed.depth_at(10.0, 20.0) == pytest.approx(80.0 + 1.0 - 1.0)
    assert bed.depth_at(-100.0, 0.0) == pytest.approx(70.0)
    with pytest.raises(ValidationError):
        SeabedConfig(depth=-1.0)
