"""The commanded path as the bench knows it, to judge tracking against the truth.

The cross-track error is the distance from the vehicle's true position to the nearest leg
of the commanded polyline (on a straight leg: the classic cross-track error), so a criterion
on it never trusts the control system's own estimate.
"""

from __future__ import annotations

import math

import numpy as np


class PathMonitor:
    def __init__(self) -> None:
        self.points: np.ndarray | None = None  # k x 2, north/east

    def set(self, points: list[list[float]]) -> None:
        pts = np.array([[p[0], p[1]] for p in points], dtype=float)
        self.points = pts if len(pts) >= 2 else None

    def cross_track(self, north: float, east: float) -> tuple[float, float]:
        """(distance to the nearest leg in m, index of that leg); NaN without a path."""
        if self.points is None:
            return math.nan, math.nan
        a, b = self.points[:-1], self.points[1:]
        ab = b - a
        p = np.array([north, east])
        length2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12)
        s = np.clip(np.einsum("ij,ij->i", p - a, ab) / length2, 0.0, 1.0)
        nearest = a + s[:, None] * ab
        d = np.hypot(*(p - nearest).T)
        leg = int(np.argmin(d))
        return float(d[leg]), float(leg)
