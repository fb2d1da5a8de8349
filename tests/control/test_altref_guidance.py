"""AltDP's braking-curve reference and path carrot."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hilbench.control.altref.config import Guidance
from hilbench.control.altref.guidance import DpReference, PathTracker


def test_a_10_m_step_never_overshoots_and_respects_speed_and_acceleration():
    g = Guidance()
    ref = DpReference(g)
    ref.start(np.zeros(4))
    xs, vs, accs = [], [], []
    for _ in range(1200):
        ref.step(np.array([10.0, 0.0, 0.0, 0.0]), 0.1)
        x, v, a = ref.desired()
        xs.append(x[0])
        vs.append(v[0])
        accs.append(a[0])
    assert max(xs) <= 10.0 + 1e-9
    assert max(vs) <= g.speed + 1e-9
    assert max(abs(a) for a in accs) <= g.acceleration + 1e-9
    # a trapezoid with these limits needs d / v + v / a = 33 s; the braking margin adds a little
    arrival = next(i for i, x in enumerate(xs) if x > 9.9) * 0.1
    assert 10.0 / g.speed + g.speed / g.acceleration < arrival < 50.0


def test_heading_goes_the_short_way_through_north():
    ref = DpReference(Guidance())
    ref.start(np.array([0.0, 0.0, 0.0, math.radians(90.0)]))
    for _ in range(600):
        ref.step(np.array([0.0, 0.0, 0.0, math.radians(330.0)]), 0.1)
    x, _, _ = ref.desired()
    assert math.remainder(x[3] - math.radians(330.0), 2 * math.pi) == pytest.approx(0, abs=1e-3)
    assert x[3] < math.radians(90.0)  # went down through 0, not up through 180


def test_the_carrot_stops_at_each_corner_and_ends_at_the_last_waypoint():
    g = Guidance()
    track = PathTracker(g, [[0, 0, 100], [10, 0, 100], [10, 5, 100]], 0.3)
    corner_speeds = []
    for _ in range(3000):
        p, v, _, _ = track.desired()
        track.step(p, 0.1)  # a vehicle exactly on the carrot
        if abs(p[0] - 10.0) < 1e-6 and p[1] < 1e-6:
            corner_speeds.append(float(np.linalg.norm(v)))
        if track.done:
            break
    assert track.done
    assert min(corner_speeds) < 0.02
    assert track.desired()[0] == pytest.approx([10.0, 5.0, 100.0])
