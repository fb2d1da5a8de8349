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

    def log_row(self, north: float, east: float) -> dict[str, float]:
        """The path's log columns: the cross-track error and its leg, the nearest point of
        the path (the path-mode setpoint the error is measured to) and that leg's two
        waypoints, so a report can draw the commanded path from the log alone."""
        d, leg = self.cross_track(north, east)
        row = {"cmd.path.cross_track": d, "cmd.path.leg": leg}
        if self.points is None:
            return row | dict.fromkeys(PATH_POINT_COLUMNS, math.nan)
        k = int(leg)
        a, b = self.points[k], self.points[k + 1]
        ab = b - a
        s = float(np.clip(np.dot([north, east] - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0, 1))
        nearest = a + s * ab
        values = (*nearest, *a, *b)
        return row | {c: float(v) for c, v in zip(PATH_POINT_COLUMNS, values, strict=True)}


PATH_POINT_COLUMNS = (
    "cmd.path.north",
    "cmd.path.east",
    "cmd.path.from.north",
    "cmd.path.from.east",
    "cmd.path.to.north",
    "cmd.path.to.east",
)
