"""Decimation for drawing: every bucket's extremes, the ends of the log, and its breaks."""

from __future__ import annotations

import math

import numpy as np

from hilbench.report import series


def test_every_bucket_keeps_its_min_and_max_and_the_log_keeps_its_ends() -> None:
    rng = np.random.default_rng(3)
    n, max_points = 10_007, 1000
    t = np.arange(n) * 0.1
    y = np.cumsum(rng.normal(size=n))
    # the buckets as documented: (1000 - 2) // 2 = 499 of ceil(10007 / 499) = 21 samples
    buckets = (max_points - 2) // 2
    width = math.ceil(n / buckets)
    # the first and the last sample are no extreme of their buckets
    y[0] = 0.5 * (y[1:width].min() + y[1:width].max())
    y[-1] = 0.5 * (y[-width:-1].min() + y[-width:-1].max())
    td, _ = series.decimate(t, y, max_points)
    assert len(td) <= max_points
    assert (td[0], td[-1]) == (t[0], t[-1])  # the line spans the whole log
    kept = set(np.round(td / 0.1).astype(int))
    for start in range(0, n, width):
        chunk = y[start : start + width]
        assert start + int(chunk.argmin()) in kept
        assert start + int(chunk.argmax()) in kept


def test_a_heading_wrapping_at_its_band_edge_keeps_its_breaks_when_decimated() -> None:
    # a heading wandering across 180 deg, drawn in the band -180..180: each crossing is
    # a NaN break; joining the kept samples across one would draw a 360 deg stroke
    t = np.arange(6000) * 0.1
    wrapped = series.wrap_degrees(np.radians(179.5 + np.sin(t / 5.0)), centre_deg=0.0)
    assert np.isnan(wrapped).sum() > 10
    td, yd = series.decimate(t, wrapped, max_points=800)
    assert len(td) < len(t) // 4
    strokes = np.abs(np.diff(yd))
    assert np.nanmax(strokes) < 5.0  # neighbours within the band's own side
    assert np.isnan(yd).sum() == np.isnan(wrapped).sum()  # one NaN kept per break


def test_a_track_keeps_a_break_in_either_coordinate() -> None:
    k = np.arange(20_000, dtype=float)
    north, east = np.sin(k / 3000.0), np.cos(k / 3000.0)
    north[5_000:5_010] = np.nan  # a position reference lost for a second
    keep = series.envelope_indices([east, north], max_points=500)
    assert np.isnan(north[keep]).any()
    lost = np.flatnonzero(np.isnan(north[keep]))
    assert keep[lost].min() >= 5_000 and keep[lost].max() < 5_010
