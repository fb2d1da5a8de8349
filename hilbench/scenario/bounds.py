"""What a test case may ask of the bench: the bounds that keep an item runnable and judgeable.

A test case is untrusted input (CI may run the files of a pull request), so every number
that sets how much work an item is has a bound, refused by validation at its line before
anything runs. The reasons (docs/testcases.md, *Limits*):

- MAX_DURATION, 7 days of simulated time: longer than any FAT, soak or endurance procedure
  (hours to a few days); about 3 h of wall time at the bench's 0.05 s step.
- MIN_STEP, 1e-4 s (10 kHz): ten times faster than the finest plant step any system uses
  (ArduSub's SITL at its maximum 4000 Hz steps at 2.5e-4 s); a smaller step only costs time.
- MAX_STEPS, 2e7 plant steps per item: 7 days at the default step; at about 1000 steps per
  second of wall time (the reference system in the loop) some 6 h of one core.
- MAX_LOG_ROWS, 1e6 rows: the log is judged in memory, about 2.3 KB per row for Minerva's
  286 columns, so 2.3 GB; 28 h at the default 0.1 s log period.
- MAX_EVENTS, MAX_CRITERIA: a `when:` condition is evaluated every control period and a
  criterion is a pass over the whole log; hand-written and generated test cases stay far
  below these.
- MAX_MATRIX_ITEMS: one file expands into at most this many items.
- MAX_DISTANCE, 1000 km from the NED origin (positions, setpoints, waypoints, the ship):
  the sensors convert NED to latitude and longitude on a flat earth around the origin,
  which is wrong long before that; MAX_DEPTH, 12 km, the deepest ocean (the seabed's
  bound too); MAX_SPEED 10 m/s and MAX_RATE 360 deg/s for the initial velocities, beyond any
  ROV. A number past these makes the plant overflow to NaN instead of testing anything.

The bounds are constants of this module; a project that needs others changes them here
(there is no option: a test case cannot lift its own bound).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from hilbench.scenario.testcase import TestCase
    from hilbench.yamlload import Problem

DAY = 86400.0  # s
MAX_DURATION = 7 * DAY  # s of simulated time
MIN_STEP = 1e-4  # s
MAX_STEPS = 20_000_000  # plant steps per item
MAX_LOG_ROWS = 1_000_000  # rows of the log of one item
MAX_EVENTS = 10_000
MAX_CRITERIA = 1_000
MAX_MATRIX_ITEMS = 10_000
MAX_DISTANCE = 1e6  # m from the NED origin, north or east
MAX_DEPTH = 12_000.0  # m
MAX_SPEED = 10.0  # m/s, initial u, v, w
MAX_RATE = 360.0  # deg/s, initial p, q, r
MAX_SEED = 2**63 - 1  # the record and Parquet readers hold it as a signed 64-bit integer

# the bench's defaults when a test case gives no step or control period (hilbench.vessel.plant
# DEFAULT_STEP, hilbench.sim.build DEFAULT_CONTROL_PERIOD; tests/scenario/test_bounds.py
# checks they agree)
BENCH_STEP = 0.05  # s
BENCH_CONTROL_PERIOD = 0.1  # s


def duration_message(value: float) -> str | None:
    """Why a duration is refused (None: it is within the bounds)."""
    if value > MAX_DURATION:
        return (
            f"{value:g} s is longer than {MAX_DURATION / DAY:g} days ({MAX_DURATION:g} s) of "
            "simulated time, the longest a test item may run"
        )
    return None


def period_message(value: float) -> str | None:
    """Why a step, control period or log period is refused (None: within the bounds)."""
    if value < MIN_STEP:
        return (
            f"{value:g} s is shorter than {MIN_STEP:g} s, the shortest step the bench takes "
            f"({1 / MIN_STEP:g} steps per simulated second)"
        )
    return None


def count_message(what: str, count: int, most: int) -> str | None:
    if count > most:
        return f"{count} {what}; a test case may have at most {most}"
    return None


def effective_timing(case: TestCase) -> tuple[float, float, float]:
    """(step, control period, log period) in s as the bench will run the case."""
    if case.control.ardupilot is not None:  # ArduSub paces the loop at 1 / sim_rate_hz
        control = 1.0 / case.control.ardupilot.sim_rate_hz
        step = case.step or control
    else:
        step = case.step or BENCH_STEP
        control = case.control_period or BENCH_CONTROL_PERIOD
    return step, control, case.log_period or control


def check_timing(case: TestCase) -> list[Problem]:
    """Periods no longer than the test, and no more steps or log rows than the bounds."""
    problems: list[Problem] = []
    for key in ("step", "control_period", "log_period"):
        value = getattr(case, key)
        if value is not None and value > case.duration:
            message = f"{value:g} s is longer than the test ({case.duration:g} s)"
            problems.append(case.problem((key,), message))
    for i, ev in enumerate(case.events):
        if ev.when is not None and ev.delay > case.duration:  # `at:` events: checks.py
            message = f"{ev.delay:g} s is longer than the test ({case.duration:g} s)"
            problems.append(case.problem(("events", i, "delay"), message))
    if problems:
        return problems
    step, _, log_period = effective_timing(case)
    steps = case.duration / step
    if steps > MAX_STEPS:
        where = "step" if case.step is not None else "duration"
        problems.append(
            case.problem(
                (where,),
                f"{case.duration:g} s at a step of {step:g} s is {math.ceil(steps)} plant "
                f"steps; an item may take at most {MAX_STEPS} (a longer step or a shorter "
                "duration)",
            )
        )
    rows = case.duration / log_period
    if rows > MAX_LOG_ROWS:
        where = "log_period" if case.log_period is not None else "duration"
        problems.append(
            case.problem(
                (where,),
                f"{case.duration:g} s logged every {log_period:g} s is {math.ceil(rows)} log "
                f"rows; an item's log may hold at most {MAX_LOG_ROWS} (give a longer "
                "log_period)",
            )
        )
    return problems
