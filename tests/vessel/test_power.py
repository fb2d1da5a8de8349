import pytest

from hilbench.vessel.power import PowerSupply
from hilbench.vessel.thruster_params import PowerParams


def supply(trip_after: float = 2.0) -> PowerSupply:
    return PowerSupply(PowerParams(hotel_load=1000.0, limit=5000.0, trip_after=trip_after))


def test_total_power_adds_the_hotel_load() -> None:
    s = supply()
    assert s.step(0.1, 3000.0)
    assert s.total_power == 4000.0


def test_sustained_overload_trips_after_the_set_time_and_not_before() -> None:
    s = supply(trip_after=2.0)
    h = 0.05
    steps_to_trip = round(2.0 / h)  # 40 steps = 2.0 s above the limit
    for k in range(1, steps_to_trip):
        assert s.step(h, 4500.0), f"tripped early, after {k * h:.2f} s"
    assert not s.step(h, 4500.0)
    assert s.tripped
    assert s.events[-1][0] == pytest.approx(2.0)
    assert s.events[-1][1].startswith("trip: 5500 W above the 5000 W limit")
    # stays tripped even when the load goes away, and draws nothing
    assert not s.step(h, 0.0)
    assert s.total_power == 0.0
    s.restore(3.0)
    assert s.step(h, 0.0)
    assert s.events[-1] == (3.0, "restored")


def test_short_peaks_do_not_accumulate() -> None:
    s = supply(trip_after=1.0)
    for _ in range(10):
        for _ in range(9):  # 0.9 s over, then 0.1 s under: the timer restarts
            assert s.step(0.1, 4500.0)
        assert s.step(0.1, 1000.0)
    assert not s.tripped


def test_load_at_the_limit_does_not_trip() -> None:
    s = supply(trip_after=0.5)
    for _ in range(100):
        assert s.step(0.1, 4000.0)  # exactly 5000 W


def test_injected_trip_and_restore() -> None:
    s = supply()
    s.trip(1.5)
    assert s.tripped and not s.step(0.1, 0.0)
    assert s.events == [(1.5, "trip: injected")]
    s.restore(4.0)
    assert s.powered


def test_minerva_at_full_power_trips_its_supply_and_the_thrust_dies_away() -> None:
    # 5 x 2 hp shaft / 0.7 + 1.5 kW hotel = 12.15 kW > the 11 kW limit, for 2 s
    import numpy as np

    from hilbench.vessel.thrusters import ThrusterBank, load_propulsion

    p = load_propulsion("minerva")
    bank = ThrusterBank(p.thrusters, np.random.default_rng(0))
    s = PowerSupply(p.power)
    h, powered = 0.01, True
    t_over: float | None = None
    t_trip: float | None = None
    for k in range(1, 1001):
        bank.step(h, np.ones(5), np.zeros(6), powered)
        total = float(bank.electrical_power.sum()) + p.power.hotel_load
        if total > p.power.limit and t_over is None:
            t_over = (k - 1) * h  # the step that ends at k h is the first one over
        powered = s.step(h, float(bank.electrical_power.sum()))
        if not powered and t_trip is None:
            t_trip = k * h
    assert t_over is not None and t_trip is not None
    assert t_trip == pytest.approx(t_over + p.power.trip_after)
    assert s.events[0][1].startswith("trip: 12")
    assert np.all(np.abs(bank.thrust) < 1e-3 * bank.max_thrust_forward)  # 30 tau later
    assert np.all(bank.electrical_power == 0.0)


def test_log_row_reports_the_overload_timer() -> None:
    s = supply(trip_after=2.0)
    s.step(0.5, 4500.0)
    assert s.log_row() == {
        "power.hotel": 1000.0,
        "power.limit": 5000.0,
        "power.over_limit_for": 0.5,
    }
