"""Time series made fit to draw: decimation that keeps extremes, angles that do not jump.

Pure numpy, no plotting: each function here can be checked against a hand-made series.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

MAX_POINTS = 800  # per line: about a min and a max per pixel column (418 px of plot width)


def envelope_indices(series: Sequence[FloatArray], max_points: int) -> NDArray[np.intp]:
    """Sample indices, in order, keeping each bucket's min and max of every series.

    The series are cut into `(max_points - 2) // (2 * len(series))` buckets of
    `ceil(n / buckets)` consecutive samples; the first and the last sample are kept too, so
    a line spans the time the log spans. The same indices serve all series, so points of
    several series stay paired (a track's north with its east), and a lone wild point in
    any of them survives the reduction. Breaks survive as well: see _keep_breaks.
    """
    n = len(series[0])
    if n <= max_points:
        return np.arange(n)
    buckets = max(1, (max_points - 2) // (2 * len(series)))
    b = math.ceil(n / buckets)
    base = np.arange(buckets) * b
    picked = [np.array([0, n - 1])]
    for y in series:
        yp = np.concatenate([y, np.full(buckets * b - n, np.nan)]).reshape(buckets, b)
        nan = np.isnan(yp)
        picked.append(base + np.where(nan, np.inf, yp).argmin(axis=1))
        picked.append(base + np.where(nan, -np.inf, yp).argmax(axis=1))
    keep = np.unique(np.minimum(np.concatenate(picked), n - 1))
    return _keep_breaks(keep, np.logical_or.reduce([np.isnan(y) for y in series]))


def _keep_breaks(keep: NDArray[np.intp], gap: NDArray[np.bool_]) -> NDArray[np.intp]:
    """keep, plus a NaN sample between any two kept finite samples that a NaN separates.

    A NaN breaks a line (a heading wrapping at the edge of its band, a sensor without
    data): drawn from the kept samples only, the line would jump across the break.
    """
    if not gap.any():
        return keep
    nans_before = np.concatenate([[0], np.cumsum(gap)])  # NaNs among samples [0, i)
    a, b = keep[:-1], keep[1:]
    broken = ~gap[a] & ~gap[b] & (nans_before[b] > nans_before[a + 1])
    if not broken.any():
        return keep
    nan_at = np.flatnonzero(gap)
    return np.union1d(keep, nan_at[np.searchsorted(nan_at, a[broken])])


def decimate(
    t: FloatArray, y: FloatArray, max_points: int = MAX_POINTS
) -> tuple[FloatArray, FloatArray]:
    """At most max_points samples (and a NaN per break): first, last, each bucket's min and
    max, in time order."""
    keep = envelope_indices([y], max_points)
    return t[keep], y[keep]


def wrap_degrees(y_rad: FloatArray, centre_deg: float) -> FloatArray:
    """Angle in degrees within centre ± 180, with NaN breaks where it wraps.

    Keeping the band centred on the typical heading avoids the 0/360 jumps of a heading
    that hovers around north (the artefact the thesis notes under figure 5.32).
    """
    deg = np.degrees(y_rad)
    w = (deg - centre_deg + 180.0) % 360.0 - 180.0 + centre_deg
    jumps = np.abs(np.diff(w)) > 180.0
    if not jumps.any():
        return w
    out = w.copy()
    out[1:][jumps] = np.nan
    return out


def circular_mean_deg(y_rad: FloatArray) -> float:
    finite = y_rad[np.isfinite(y_rad)]
    if finite.size == 0:
        return 0.0
    return math.degrees(math.atan2(np.sin(finite).mean(), np.cos(finite).mean()))


def active_intervals(t: FloatArray, active: FloatArray) -> list[tuple[float, float]]:
    """(start, duration) of each stretch where the signal is nonzero; open ends run to t[-1]."""
    on = np.nan_to_num(active) != 0
    if not on.any():
        return []
    edges = np.diff(np.concatenate([[False], on, [False]]).astype(np.int8))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    ends = np.where(stops < len(t), t[np.minimum(stops, len(t) - 1)], t[-1])
    return [(float(t[a]), float(e - t[a])) for a, e in zip(starts, ends, strict=True)]
