"""Figures a surveyor can trust: the limit and window of each criterion drawn, event labels
that never collide, sensor values at their sample times with the plant's truth at every row,
the planned path in path mode, axes scaled to the data; and the printed report."""

from __future__ import annotations

import itertools
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from report_synthetic import criterion, events, item, mixed_items, synthetic_log, write_run

from hilbench.report import canvas, criterionplots, plots, views
from hilbench.report.report import write_report
from hilbench.runner.record import CriterionResult, EventRecord
from hilbench.sim.path import PathMonitor


def captured(monkeypatch: pytest.MonkeyPatch, module: object) -> list[Figure]:
    drawn: list[Figure] = []
    real = canvas.to_svg

    def keep(fig: Figure) -> str:
        drawn.append(fig)
        return real(fig)

    monkeypatch.setattr(module, "to_svg", keep)
    return drawn


def test_a_criterion_figure_draws_its_limit_over_its_window_and_shades_the_window(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    log = synthetic_log(seed=1, duration=120.0)
    c = CriterionResult(
        name="position kept",
        expression="rms(hypot(truth.north - cs.setpoint.north, truth.east)) < 0.5 m",
        measured=21.0,
        limit=50.0,
        sense="<",
        unit="cm",
        verdict="pass",
        window=(40.0, 110.0),
    )
    drawn = captured(monkeypatch, criterionplots)
    plot = criterionplots.criterion_figure(canvas.Figures(), log, c, events(), [], "c")
    assert isinstance(plot, canvas.Plot)
    (fig,) = drawn
    ax = fig.axes[0]
    # the limit, in the criterion's report unit (0.5 m = 50 cm), across the window only
    limits = [
        col
        for col in ax.collections
        if isinstance(col, LineCollection) and str(col.get_label()).startswith("limit")
    ]
    (segment,) = limits[0].get_segments()
    assert segment.tolist() == [[40.0, 50.0], [110.0, 50.0]]
    assert limits[0].get_label() == "limit on rms < 50 cm"
    # rms bounds the mean square, not every sample: the measured value drawn beside it
    assert any(str(col.get_label()) == "measured rms = 21 cm" for col in ax.collections)
    (window,) = [p for p in ax.patches if p.get_label() == "window"]
    x0, x1 = window.get_bbox().x0, window.get_bbox().x1  # type: ignore[attr-defined]
    assert (x0, x1) == (40.0, 110.0)
    # the signal drawn is the one inside the reduction, in cm: 5 m step -> up to 500 cm
    (signal,) = [line for line in ax.lines if line.get_label() == "judged signal"]
    assert np.nanmax(signal.get_ydata()) > 100.0
    svg = plot.svg
    assert "limit on rms &lt; 50 cm" in svg and "window" in svg
    assert "fill: #2ca02c" in svg  # the window's rectangle


def test_temporal_and_settling_criteria_draw_their_band_and_condition() -> None:
    (settle,) = criterionplots.judged_signals(
        "settles(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), "
        "3 m, within=90 s)"
    )
    assert (settle.form, settle.band, settle.due) == ("settles", 3.0, 90.0)
    (always,) = criterionplots.judged_signals("always(abs(truth.yaw) < 5 deg)")
    assert always.form == "always" and always.limit == pytest.approx(math.radians(5.0))
    (alarm,) = criterionplots.judged_signals("raised(cs.alarm.x, within=5 s, after=fault)")
    assert alarm.form == "raised"
    both = criterionplots.judged_signals("max(abs(truth.north)) < 2 m and final(truth.east) < 1")
    assert [j.form for j in both] == ["max", "final"]
    assert criterionplots.judged_signals("not a valid expression (") == []


def _extent(t: float, text: str, per_pt: float) -> tuple[float, float]:
    return t, t + (len(text) * canvas._CHAR_PT + 4.0) * per_pt


def test_event_labels_are_grouped_and_staggered_so_that_none_overlap() -> None:
    # events ten seconds apart on a 210 s axis 210 pt wide once ran together ("E2E3")
    times = [0.0, 60.0, 70.0, 70.2, 71.0, 85.5, 130.0, 131.0, 132.0]
    labels = canvas.event_labels(list(enumerate(times, start=1)), (0.0, 210.0), 210.0)
    texts = [text for _, text, _ in labels]
    assert texts == ["E1", "E2–E5", "E6", "E7–E9"]  # closer than a label: labelled once
    per_pt = 1.0
    for row in range(canvas.EVENT_LEVELS):
        spans = sorted(_extent(t, s, per_pt) for t, s, r in labels if r == row)
        assert all(a[1] <= b[0] for a, b in itertools.pairwise(spans)), spans
    assert [r for _, _, r in labels] == [0, 0, 1, 0]  # E6 would overlap E2-E5: a row down


def dropout_frame() -> dict[str, np.ndarray]:
    """10 Hz log, a 1 Hz sensor held between messages, no message from 30 s to 60 s while
    the vehicle keeps moving (north = 0.1 t); the sensor sits 0.65 m off the CoG."""
    t = np.round(np.arange(0.0, 100.0, 0.1), 10)
    north = 0.1 * t
    sample = np.floor(t)
    sample = np.where((sample > 30.0) & (sample < 60.0), 30.0, sample)  # the dropout: held
    at_sensor = 0.1 * sample + 0.65
    return {
        "t": t,
        "truth.north": north,
        "sensor.hipap.north": at_sensor + 0.05,  # a 5 cm error of the sensor
        "sensor.hipap.north_true": at_sensor,
        "sensor.hipap.fault": ((t >= 30.0) & (t < 60.0)).astype(float),
    }


def test_sensor_values_are_markers_at_their_samples_and_a_dropout_is_a_gap() -> None:
    frame = dropout_frame()
    rows = plots.sample_rows(frame, "sensor.hipap.north")
    sampled = frame["t"][rows]
    assert sampled.tolist() == [float(k) for k in range(100) if not 30 < k < 60]


def test_the_fault_figure_truth_is_the_plant_at_every_row_moved_to_the_sensor(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    frame = dropout_frame()
    drawn = captured(monkeypatch, plots)
    plots.sensor_fault_figure(
        canvas.Figures(),
        frame,
        {"sensor.hipap.north": "sensor.hipap.north_true"},
        None,
        "sensor.hipap.fault",
        (0.0, 99.9),
        [EventRecord(name="hipap_out", kind="sensor_fault", t=30.0)],
        "hipap",
    )
    (fig,) = drawn
    ax = fig.axes[0]
    truth = next(line for line in ax.lines if line.get_label() == "true (plant)")
    tt, yt = np.asarray(truth.get_xdata()), np.asarray(truth.get_ydata())
    inside = (tt > 31.0) & (tt < 59.0)
    assert inside.sum() > 100  # drawn through the dropout, at every row
    # the plant's 0.1 t plus the sensor's 0.65 m lever arm, still moving: not held flat
    assert yt[inside] == pytest.approx(0.1 * tt[inside] + 0.65, abs=1e-9)
    dots = next(line for line in ax.lines if line.get_solid_capstyle() == "round")
    td = np.asarray(dots.get_xdata())[0::3]
    assert not ((td > 30.0) & (td < 60.0)).any()  # the gap, where no message came


def test_axes_are_scaled_to_the_data_not_to_a_zero_first_sample() -> None:
    depth = np.full(1000, 100.0) + 0.2 * np.sin(np.arange(1000) / 50.0)
    estimate = depth.copy()
    estimate[0] = 0.0  # before the control system ran
    raw = depth.copy()
    raw[500] = 101.5  # a wild point stays in view
    lo, hi = plots.data_limits([depth, raw], [estimate], 0.5)  # type: ignore[misc]
    assert 99.5 < lo < 99.8 and 101.5 < hi < 101.7


def test_path_mode_draws_the_planned_path_and_its_waypoints_from_the_log() -> None:
    monitor = PathMonitor()
    monitor.set([[0.0, 0.0], [10.0, 0.0], [10.0, 5.0]])
    row = monitor.log_row(4.0, 3.0)  # beside the first leg
    assert row["cmd.path.cross_track"] == pytest.approx(3.0) and row["cmd.path.leg"] == 0.0
    assert (row["cmd.path.north"], row["cmd.path.east"]) == (4.0, 0.0)
    assert (row["cmd.path.to.north"], row["cmd.path.to.east"]) == (10.0, 0.0)
    assert math.isnan(PathMonitor().log_row(1.0, 1.0)["cmd.path.north"])
    rows = [monitor.log_row(n, e) for n, e in ((1.0, 0.0), (5.0, 0.1), (10.1, 2.0), (9.9, 4.0))]
    frame = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    assert plots.planned_legs(frame) == [(0.0, 0.0, 10.0, 0.0), (10.0, 0.0, 10.0, 5.0)]
    # in path mode the setpoint drawn is the path's nearest point, not the stale DP setpoint
    frame["cmd.setpoint.north"] = np.zeros(4)
    assert plots.setpoint_series(frame, "north", "cmd.setpoint.north").tolist() == [
        1.0,
        5.0,
        10.0,
        10.0,
    ]


def test_the_overall_verdict_line_counts_every_outcome() -> None:
    v = views.overall_verdict({"passed": 3, "failed": 1, "skipped": 1}, 1, 5)
    assert (v.word, v.counts) == ("FAILED", "5 items: 3 passed (1 marginal), 1 failed, 1 skipped")
    assert views.overall_verdict({"passed": 2, "error": 1}, 0, 3).word == "INCOMPLETE"
    assert views.overall_verdict({"passed": 2}, 0, 2).word == "PASSED"


def test_the_report_prints_on_a4_with_every_setup_table_open_and_figures_inline(
    tmp_path: Path,
) -> None:
    few = [it for it in mixed_items() if it.id in ("hold-pass", "hold-fail", "cs-crash")]
    run = write_run(tmp_path / "run", few, duration=50.0)
    html = write_report(run, workers=1).read_text(encoding="utf-8")
    assert "@page { size: A4;" in html
    assert "Overall verdict: <span" in html and "FAILED" in html.split("</header>")[0]
    setup = html.split("<h4>Setup</h4>")[1:]
    assert setup and all("<details>" not in s.split("<h4>")[0] for s in setup)
    assert "<thead>" in html.split('id="summary"')[1]  # the header repeats on every page
    # figures inline as SVG, each with ids of its own: no two elements of the page share one
    ids = pd.Series(re.findall(r'\bid="([^"]+)"', html))
    assert not ids.duplicated().any()
    assert "FIGURE-ID-" not in html and "<img" not in html and html.count("<svg") > 10


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Debian's chromium not installed")
def test_the_printed_pdf_is_a4_and_holds_every_items_setup_and_criteria(tmp_path: Path) -> None:
    pypdf = pytest.importorskip("pypdf", reason="pypdf is in the dev extra")
    import subprocess

    items = [
        item("hold-a", "passed", [criterion("position error", 0.8, 2.0, "pass")]),
        item("hold-b", "failed", [criterion("heading error", 6.0, 5.0, "fail", unit="deg")]),
    ]
    run = write_run(tmp_path / "run", items, duration=50.0)
    page = write_report(run, workers=1)
    pdf = tmp_path / "report.pdf"
    subprocess.run(
        [
            "chromium",
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-pdf-header-footer",
            f"--print-to-pdf={pdf}",
            str(page),
        ],
        check=True,
        capture_output=True,
        timeout=120,
    )
    reader = pypdf.PdfReader(pdf)
    box = reader.pages[0].mediabox
    assert (round(float(box.width)), round(float(box.height))) == (595, 842)  # A4 in pt
    text = " ".join(p.extract_text() for p in reader.pages)
    for expected in ("hold-a", "hold-b", "position error", "heading error", "sigma_m", "M_A"):
        assert expected in text
    assert "Overall verdict" in reader.pages[0].extract_text()
