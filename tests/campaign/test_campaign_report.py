"""The capability plot's curves: one per failure case, intact named, the worst marked."""

from __future__ import annotations

import numpy as np
import pandas as pd

from hilbench.campaign.report import _round, capability, polar_svg


def limits() -> pd.DataFrame:
    rows = []
    for failure, scale in (("none", 1.0), ("2", 0.9), ("4", 0.3)):
        for d in range(0, 360, 10):
            rows.append({"p_failure": failure, "p_direction": float(d), "limit": 0.4 * scale})
    rows.append({"p_failure": "5", "p_direction": 0.0, "limit": None})  # failed at low
    return pd.DataFrame(rows)


def test_curves_name_intact_and_mark_the_smallest_envelope_worst() -> None:
    curves = capability(limits(), {"angle": "direction", "grid": ["failure", "direction"]})
    by = {c["label"]: c for c in curves}
    assert set(by) == {"intact", "failure=2", "failure=4", "failure=5"}
    assert by["intact"]["intact"] and not by["intact"]["worst"]
    # failure 5 failed at the search's low (limit 0) where it was probed: the worst
    assert by["failure=5"]["worst"] and by["failure=5"]["limit"].tolist() == [0.0]
    assert not by["failure=4"]["worst"]
    assert polar_svg(curves, "m/s", "t").startswith("<svg")  # draws, inline vector


def test_a_curve_closes_only_around_the_whole_circle() -> None:
    assert _round(np.arange(0, 360, 10.0))
    assert not _round(np.array([0.0, 90.0]))
    assert not _round(np.array([0.0, 30.0, 60.0, 90.0]))
