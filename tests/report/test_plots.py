"""Figures: decimation keeps extremes, headings wrap sensibly, reused figures match fresh."""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.figure import Figure
from report_synthetic import events, synthetic_log

from hilbench.report import canvas, plots, series, signals
from hilbench.report.itemplots import alarm_from_log, fault_windows, windows_from_flag
from hilbench.runner.record import EventRecord


def test_decimation_bounds_the_points_and_keeps_a_single_wild_point() -> None:
    t = np.arange(100_000, dtype=float)
    y = np.zeros_like(t)
    y[54_321] = 7.0  # one wild point among 100 000 samples
    y[77_777] = -3.0
    td, yd = series.decimate(t, y, max_points=1000)
    assert len(td) <= 1000
    assert yd.max() == 7.0 and td[yd.argmax()] == 54_321.0
    assert yd.min() == -3.0 and td[yd.argmin()] == 77_777.0
    assert np.all(np.diff(td) > 0)


def test_track_decimation_keeps_north_and_east_paired_and_their_wild_points() -> None:
    k = np.arange(50_000, dtype=float)
    north, east = np.sin(k / 5000.0), np.cos(k / 5000.0)
    north[12_345] += 9.0  # a wild point in north only
    keep = series.envelope_indices([east, north], max_points=1000)
    assert len(keep) <= 1000 and np.all(np.diff(keep) > 0)
    assert 12_345 in keep
    # paired: every kept point lies on the circle except the wild one
    radius = np.hypot(north[keep], east[keep])
    assert np.sum(np.abs(radius - 1.0) > 1e-12) == 1


def test_decimation_leaves_short_series_alone_and_survives_nan_buckets() -> None:
    t = np.arange(10.0)
    assert np.array_equal(series.decimate(t, t, max_points=100)[0], t)
    y = np.full(5000, np.nan)
    y[:10] = 1.0
    td, yd = series.decimate(np.arange(5000.0), y, max_points=100)
    assert len(td) <= 100 and np.nanmax(yd) == 1.0


def test_heading_is_wrapped_around_its_mean_without_jumps() -> None:
    # a heading oscillating around north: 359 deg and 1 deg are neighbours, not 358 apart
    yaw = np.radians(np.array([359.0, 0.5, 1.0, 358.0, 2.0])) % (2 * math.pi)
    centre = series.circular_mean_deg(yaw)
    w = series.wrap_degrees(yaw, centre)
    assert not np.isnan(w).any()
    assert np.ptp(w) == pytest.approx(4.0)


def test_heading_band_breaks_the_line_where_it_really_wraps() -> None:
    yaw = np.radians(np.array([170.0, 179.0, 181.0, 190.0]))
    w = series.wrap_degrees(yaw, centre_deg=0.0)  # band -180..180: 181 deg wraps to -179
    assert np.isnan(w[2]) and w[1] == pytest.approx(179.0)


def test_a_reused_figure_renders_the_same_svg_as_a_fresh_one() -> None:
    a = {c: v.to_numpy(float) for c, v in synthetic_log(seed=1, duration=60).items()}
    b = {c: v.to_numpy(float) for c, v in synthetic_log(seed=2, duration=90).items()}
    ev = events()
    fresh = canvas.Figures()
    kept = canvas.Figures(reuse=True)

    def pngs(figs: canvas.Figures, frame: dict[str, np.ndarray]) -> list[str]:
        out = [
            plots.dof_figure(figs, frame, signals.DOF_POSE, plots.POSE_LABELS, ev, "p"),
            plots.track_figure(figs, frame, "t"),
            plots.thrust_figure(figs, frame, ev, "th"),
            plots.alarm_figure(figs, frame, signals.alarms(frame), ev, "al"),
            plots.dof_figure(figs, frame, ["north"], plots.POSE_LABELS, ev, "one row"),
        ]
        return [f.svg for f in out if isinstance(f, canvas.Plot)]

    # draw another item first (normalised commands: twin thrust axes): its lines, limits,
    # legends and twin axes must not linger
    pngs(kept, a)
    assert pngs(kept, b) == pngs(fresh, b)
    assert pngs(kept, a) == pngs(fresh, a)


def test_fault_windows_pair_each_fault_with_the_clear_naming_its_sensor() -> None:
    evs = [
        EventRecord(name="freeze hipap", kind="fault", t=10.0),
        EventRecord(name="dvl lost", kind="fault", t=12.0, detail="sensor dvl"),
        EventRecord(name="restore", kind="clear", t=20.0, detail="dvl"),
        EventRecord(name="restore", kind="clear", t=30.0, detail="hipap"),
    ]
    windows = fault_windows(evs, ["dvl", "hipap", "imu"])
    assert [(w.sensor, w.start, w.end) for w in windows] == [
        ("hipap", 10.0, 30.0),
        ("dvl", 12.0, 20.0),
    ]
    (w,) = fault_windows(evs[:1], ["hipap"])
    assert math.isinf(w.end)


def test_signal_roles_prefer_documented_names_and_accept_synonyms() -> None:
    cols = ["t", "truth.north", "cs.eta_hat.north", "cs.desired.north", "sensor.hipap.north"]
    assert signals.roles(cols, "north") == {
        "desired": "cs.desired.north",
        "estimated": "cs.eta_hat.north",
        "raw": "sensor.hipap.north",
        "truth": "truth.north",
    }
    assert signals.thrusters(["cmd.thruster.10", "cmd.thruster.2", "thruster.2.thrust"]) == {
        "2": {"commanded": "cmd.thruster.2", "actual": "thruster.2.thrust"},
        "10": {"commanded": "cmd.thruster.10"},
    }
    assert signals.forces(["force.umbilical.y", "force.damping_linear.x"]) == {
        "x": {"damping_linear": "force.damping_linear.x"},
        "y": {"umbilical": "force.umbilical.y"},
    }


def test_faults_no_event_names_are_found_from_the_sensor_fault_column() -> None:
    t = np.arange(0.0, 100.0, 1.0)
    flag = ((t >= 10) & (t < 20) | (t >= 25) & (t < 30) | (t >= 70) & (t < 75)).astype(float)
    windows = windows_from_flag("dvl", t, flag)
    # 20 -> 25 s is closer than twice the 10 s padding: merged
    assert [(w.start, w.end) for w in windows] == [(10.0, 30.0), (70.0, 75.0)]


def test_force_breakdown_leaves_out_thrust_and_all_zero_terms() -> None:
    frame = {c: v.to_numpy(float) for c, v in synthetic_log(seed=2, duration=60).items()}
    frame["force.thrust.x"] = np.ones_like(frame["t"])
    frame["force.waves.x"] = np.zeros_like(frame["t"])
    terms = plots.force_terms(frame)
    assert list(terms) == ["x", "y", "n"]
    assert list(terms["x"]) == ["damping_linear", "damping_nonlinear", "umbilical"]
    zero_only = {"t": frame["t"], "force.waves.x": frame["force.waves.x"]}
    assert isinstance(plots.force_figure(canvas.Figures(), zero_only, [], "f"), canvas.Skipped)


def test_alarm_raise_and_clear_times_come_from_the_log_column() -> None:
    t = np.arange(0.0, 10.0, 0.5)
    active = ((t >= 2.0) & (t < 4.5) | (t >= 8.0)).astype(float)
    a = alarm_from_log("hipap_lost", t, active)
    assert (a.raised, a.cleared) == (2.0, 4.5)
    assert series.active_intervals(t, active) == [(2.0, 2.5), (8.0, 1.5)]
    assert alarm_from_log("quiet", t, np.zeros_like(t)).raised is None


def test_plot_units_follow_the_quantity() -> None:
    assert signals.plot_unit("sensor.imu.heading_true") == "deg"
    assert signals.plot_unit("sensor.imu.r") == "deg/s"
    assert signals.plot_unit("sensor.hipap.depth") == "m"
    assert signals.plot_unit("sensor.dvl.u_b") == "m/s"
    assert signals.plot_unit("sensor.gps.fix_quality") == ""


def test_a_long_log_is_drawn_decimated_with_its_wild_point_and_its_whole_span(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # 10 min at 10 Hz: 6000 samples per line, drawn as at most MAX_POINTS
    frame = {c: v.to_numpy(float) for c, v in synthetic_log(seed=2, duration=600).items()}
    drawn: list[Figure] = []
    monkeypatch.setattr(plots, "to_svg", lambda fig: drawn.append(fig) or "")
    plots.dof_figure(canvas.Figures(), frame, ["north"], plots.POSE_LABELS, events(), "north")
    (fig,) = drawn
    # the raw HiPAP values: dots, one zero-length stroke per sample (x, x, NaN triplets)
    raw = next(line for line in fig.axes[0].lines if line.get_solid_capstyle() == "round")
    t, north = np.asarray(raw.get_xdata())[0::3], np.asarray(raw.get_ydata())[0::3]
    assert len(t) <= series.MAX_POINTS < len(frame["t"])
    # the HiPAP wild point (+6 m at 45 s), which a max position error criterion measures
    hipap = frame["sensor.hipap.north"]
    assert north.max() == hipap.max() and t[north.argmax()] == 45.0
    assert (t[0], t[-1]) == (frame["t"][0], frame["t"][-1])
