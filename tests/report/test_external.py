"""Comparison with an external (sea-trial) log: RMS against hand-computed values, errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from report_synthetic import item, write_run

from hilbench.report.external import compare_external, compare_external_main
from hilbench.yamlload import InputError

MAPPING = """\
title: synthetic sea trial
time:
  column: time_ms
  unit: ms
  offset: -3.0
signals:
  - column: north_cm
    signal: sensor.hipap.north
    unit: cm
    offset: 250.0
  - column: heading_deg
    signal: cs.estimate.yaw
    unit: deg
"""


def setup_run(tmp_path: Path) -> Path:
    """Our log: north = 2 t, yaw = 6.2 + 0.01 t rad stored modulo 2 pi, t in [0, 20)."""
    run = write_run(tmp_path / "run", [item("trial", "passed", [], log_file="logs/trial.parquet")])
    t = np.round(np.arange(0.0, 20.0, 0.1), 10)
    log = pd.DataFrame(
        {
            "t": t,
            "sensor.hipap.north": 2.0 * t,
            "sensor.hipap.east": np.zeros_like(t),
            "cs.estimate.yaw": np.mod(6.2 + 0.01 * t, 2 * math.pi),
        }
    )
    log.to_parquet(run / "logs/trial.parquet")
    return run


def external_log(path: Path) -> Path:
    """External samples at t = k s (k = 0..24) after the -3 s offset, with known errors.

    north error e_k = +0.1 m for even k, -0.3 m for odd k; heading error +2 deg throughout;
    samples k >= 20 fall outside our log and carry huge errors that must not count; east is
    a constant 0.5 m.
    """
    k = np.arange(25)
    e = np.where(k % 2 == 0, 0.1, -0.3)
    e[k >= 20] = 100.0
    north_cm = 100.0 * (2.0 * k + e) - 250.0
    heading = np.mod(np.degrees(6.2 + 0.01 * k) + 2.0, 360.0)
    pd.DataFrame(
        {
            "time_ms": (k + 3) * 1000.0,
            "north_cm": north_cm,
            "heading_deg": heading,
            "east_m": np.full(k.size, 0.5),
            "comment": "x",
        }
    ).to_csv(path, index=False)
    return path


def test_rms_bias_and_max_match_the_hand_computed_values(tmp_path: Path) -> None:
    run = setup_run(tmp_path)
    ext = external_log(tmp_path / "trial.csv")
    mapping = tmp_path / "map.yaml"
    mapping.write_text(MAPPING, encoding="utf-8")
    result = compare_external(run, "trial", ext, mapping)
    north, heading = result.signals
    # k = 0..19 count; mean(e^2) = (0.1^2 + 0.3^2) / 2 = 0.05
    assert north.samples == 20
    assert north.rms == pytest.approx(math.sqrt(0.05), rel=1e-9)
    assert north.bias == pytest.approx(-0.1, rel=1e-9)
    assert north.max_abs == pytest.approx(0.3, rel=1e-9)
    assert north.display_unit == "m"
    # heading crosses 360 deg at t = 8.3 s; compared modulo 360 the error stays 2 deg
    assert heading.rms == pytest.approx(2.0, rel=1e-9)
    assert heading.bias == pytest.approx(2.0, rel=1e-9)
    assert heading.display_unit == "deg"
    page = result.page.read_text(encoding="utf-8")
    assert "<svg" in page and "synthetic sea trial" in page


def test_parquet_external_log_gives_the_same_result(tmp_path: Path) -> None:
    run = setup_run(tmp_path)
    csv = external_log(tmp_path / "trial.csv")
    pq = tmp_path / "trial.parquet"
    pd.read_csv(csv).to_parquet(pq)
    mapping = tmp_path / "map.yaml"
    mapping.write_text(MAPPING, encoding="utf-8")
    a = compare_external(run, "trial", csv, mapping, out=tmp_path / "a.html")
    b = compare_external(run, "trial", pq, mapping, out=tmp_path / "b.html")
    assert a.signals == b.signals


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        ("column: north_cm", "column: north_m", r"map.yaml:7:13: signals\[0\]\.column: no column"),
        ("unit: deg", "unit: degree", r"map.yaml:13:11: signals\[1\]\.unit: .*unknown unit"),
        (
            "signal: cs.estimate.yaw",
            "signal: cs.eta_hat.psi",
            r"map.yaml:12:13: signals\[1\]\.signal: no signal 'cs.eta_hat.psi'",
        ),
        ("  offset: -3.0\n", "  offset: -3.0\n  shift: 1\n", r"map.yaml:6:3: time\.shift: unknown"),
        ("column: heading_deg", "column: comment", r"signals\[1\]\.column: .*not numeric"),
    ],
)
def test_bad_mapping_names_file_line_and_field(
    tmp_path: Path, old: str, new: str, expected: str
) -> None:
    run = setup_run(tmp_path)
    ext = external_log(tmp_path / "trial.csv")
    mapping = tmp_path / "map.yaml"
    mapping.write_text(MAPPING.replace(old, new), encoding="utf-8")
    with pytest.raises(InputError, match=expected):
        compare_external(run, "trial", ext, mapping)


def test_cli_prints_rms_and_exits_2_on_unknown_item(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = setup_run(tmp_path)
    ext = external_log(tmp_path / "trial.csv")
    mapping = tmp_path / "map.yaml"
    mapping.write_text(MAPPING, encoding="utf-8")
    assert compare_external_main([str(run), "trial", str(ext), str(mapping)]) == 0
    assert "RMS    0.2236 m" in capsys.readouterr().out
    assert compare_external_main([str(run), "nope", str(ext), str(mapping)]) == 2
    err = capsys.readouterr().err
    assert "no item 'nope'" in err and "Traceback" not in err


def test_a_mapped_north_east_pair_gets_a_track_overlay(tmp_path: Path) -> None:
    run = setup_run(tmp_path)
    ext = external_log(tmp_path / "trial.csv")
    mapping = tmp_path / "map.yaml"
    east = "  - column: east_m\n    signal: sensor.hipap.east\n    unit: m\n"
    mapping.write_text(MAPPING + east, encoding="utf-8")
    result = compare_external(run, "trial", ext, mapping)
    assert result.signals[2].rms == pytest.approx(0.5)  # a constant 0.5 m offset
    page = result.page.read_text(encoding="utf-8")
    assert page.count("<svg") == 2
    assert "sensor.hipap in the north-east plane" in page
