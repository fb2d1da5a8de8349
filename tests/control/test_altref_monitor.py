"""AltDP's sensor health: freeze after identical values, timeout, and its config errors."""

from __future__ import annotations

import numpy as np
import pytest

from hilbench.control.altref.config import tuning_from
from hilbench.control.altref.monitor import SensorHealth
from hilbench.sensors.messages import DepthReading
from hilbench.yamlload import InputError


def depth(t: float, value: float) -> DepthReading:
    return DepthReading("pressure", t, t + 0.05, True, 0.0, value)


def test_identical_values_make_a_frozen_sensor_and_a_new_value_clears_it():
    h = SensorHealth("pressure", timeout=1.0, repeats_for_freeze=8)
    values = np.random.default_rng(0).normal(100.0, 0.03, 20)
    assert all(h.observe(depth(0.25 * k, v)) for k, v in enumerate(values))
    usable = [h.observe(depth(5.0 + 0.25 * k, 100.0)) for k in range(10)]
    assert usable.index(False) == 8  # the first value and 8 repeats: the 9th message
    assert h.frozen
    assert h.observe(depth(8.0, 100.01)) and not h.frozen


def test_timeout_counts_from_the_last_valid_message():
    h = SensorHealth("pressure", timeout=1.0, repeats_for_freeze=8)
    h.observe(depth(10.0, 100.0))
    assert not h.lost(11.0)
    assert h.lost(11.1)


def test_a_bad_tuning_field_is_named():
    with pytest.raises(InputError, match=r"altref\.controller\.bandwidht"):
        tuning_from({"altref": {"controller": {"bandwidht": [1, 1, 1, 1]}}})
