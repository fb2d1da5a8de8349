"""`hilbench run --control / --control-command / --link`, and shipped programs by name."""

from __future__ import annotations

import json
import os
import re
import shlex
import sys
import textwrap
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

from hilbench.cli import main
from hilbench.runner.substitute import shipped_program_path

REPO = Path(__file__).resolve().parents[2]
MINIMAL = "hilbench.control.example:MinimalDP"

# A shipped-style case (the reference system by default, the FMEA program's setting), short
CASE = """
id: hold-short
title: Minerva holds station for a few seconds
vessel: minerva-kirkeby-master
sensors: {overrides: {hipap: {behaviour: []}}}
environment: {seabed: {depth: 150}}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 5 s
seed: 1
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
criteria:
  - name: depth kept
    expect: max(abs(truth.down - 100)) < 2 m
"""


def write_case(folder: Path) -> Path:
    path = folder / "hold-short.yaml"
    path.write_text(textwrap.dedent(CASE), encoding="utf-8")
    return path


def run(args: list[str]) -> int:
    return main(["run", *args, "-p", "no:cacheprovider", "--hilbench-no-report"])


def items(out: Path) -> dict[str, dict[str, Any]]:
    data = json.loads((out / "record.json").read_text())
    return {item["id"]: item for item in data["items"]}


def test_module_substitution_runs_that_system_in_process(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case, out = write_case(tmp_path), tmp_path / "out"
    assert run([str(case), "--control", MINIMAL, "--out", str(out), "-v"]) == 0
    line = re.search(
        r"^\[1/1\] PASSED  hold-short  depth kept: (\S+) m < 2 m  \(", capsys.readouterr().out, re.M
    )
    assert line is not None  # -v: one line per item, its worst criterion's comparison
    item = items(out)["hold-short"]
    assert float(line[1]) == pytest.approx(item["criteria"][0]["measured"], rel=1e-3)
    system = item["setup"]["control_system"]
    assert (system["name"], system["kind"]) == (MINIMAL, "module")
    assert item["setup"]["link"]["kind"] == "inprocess"
    note = item["setup"]["substitution"]
    assert note["system"] == MINIMAL and note["replaced_system"] == "hilbench reference DP"
    assert note["options"] == f"--control {MINIMAL}"
    # MinimalDP publishes no alarms; the reference system declares its alarms at reset
    log = pd.read_parquet(out / item["log_file"])
    assert not [c for c in log.columns if str(c).startswith("cs.alarm.")]
    run_sub = json.loads((out / "record.json").read_text())["substitution"]
    assert run_sub["system"] == MINIMAL and run_sub["not_substitutable"] == []


def test_path_form_over_tcp_reaches_the_control_process(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """path/to/file.py:Class: found in-process and by the link's own control process."""
    monkeypatch.setattr(sys, "path", list(sys.path))  # the run puts the file's folder on both
    monkeypatch.setenv("PYTHONPATH", os.environ.get("PYTHONPATH", ""))
    mine = tmp_path / "elsewhere"
    mine.mkdir()
    (mine / "mydp_sub.py").write_text(
        "from hilbench.control.example import MinimalDP\n\nclass MyDP(MinimalDP):\n    pass\n",
        encoding="utf-8",
    )
    case, out = write_case(tmp_path), tmp_path / "out"
    spec = f"{mine / 'mydp_sub.py'}:MyDP"
    assert run([str(case), "--control", spec, "--link", "tcp", "--out", str(out)]) == 0
    item = items(out)["hold-short"]
    assert item["setup"]["control_system"]["name"] == "mydp_sub:MyDP"
    assert item["setup"]["link"]["kind"] == "tcp"
    assert item["setup"]["substitution"]["given"] == spec
    log = pd.read_parquet(out / item["log_file"])
    assert log["link.telegrams"].iloc[-1] > 0  # thruster telegrams crossed the socket


def test_control_command_runs_its_own_process_over_tcp(tmp_path: Path) -> None:
    case, out = write_case(tmp_path), tmp_path / "out"
    argv = [sys.executable, "-m", "hilbench.cli", "control", "--connect", "{host}:{port}"]
    command = shlex.join([*argv, "--system", MINIMAL])
    assert run([str(case), "--control-command", command, "--out", str(out)]) == 0
    item = items(out)["hold-short"]
    assert item["setup"]["control_system"]["kind"] == "command"
    assert item["setup"]["link"]["kind"] == "tcp"  # a process needs a link: tcp by default
    assert item["setup"]["substitution"]["system"] == command


def test_cases_that_are_not_substitutable_are_skipped_with_the_reason(tmp_path: Path) -> None:
    ardusub = REPO / "testcases/integration/ardusub/depth-hold-alt-hold.yaml"
    tcp = REPO / "testcases/integration/sil-station-keeping-tcp.yaml"
    out = tmp_path / "out"
    args = [str(ardusub), str(tcp), "--control", MINIMAL, "--link", "serial", "--out", str(out)]
    assert run(args) == 0
    got = items(out)
    assert {k: v["status"] for k, v in got.items()} == {
        "ardusub-depth-hold-alt-hold": "skipped",
        "sil-station-keeping-tcp": "skipped",
    }
    assert "ArduSub's SITL (control: ardupilot)" in got["ardusub-depth-hold-alt-hold"]["reason"]
    assert "tests the tcp link" in got["sil-station-keeping-tcp"]["reason"]
    skipped = json.loads((out / "record.json").read_text())["substitution"]["not_substitutable"]
    assert sorted(skipped) == ["ardusub-depth-hold-alt-hold", "sil-station-keeping-tcp"]


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--control", "no_such_module_xyz:DP"], "cannot import 'no_such_module_xyz'"),
        (["--control", "hilbench.control.example:NoSuch"], "has no 'NoSuch'"),
        (["--control", "missing/dir/mydp.py:DP"], "no such file missing/dir/mydp.py"),
        (["--control", "not a spec"], "expected package.module:Class"),
        (["--control-command", "x 'unclosed"], "No closing quotation"),
        (["--control-command", "./mydp", "--link", "inprocess"], "needs --link tcp"),
        (["--control", MINIMAL, "--control-command", "./mydp"], "give one of the two"),
    ],
)
def test_a_bad_substitution_is_a_usage_error_before_anything_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], options: list[str], message: str
) -> None:
    case, out = write_case(tmp_path), tmp_path / "out"
    assert run([str(case), *options, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and "nothing was run" in err
    assert err.count("\n") == 2  # one problem, once: not one per item
    assert not out.exists()
    assert main(["validate", str(case), *options]) == 2  # validate takes the same options
    assert message in capsys.readouterr().err


def test_shipped_program_by_name_from_another_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    assert shipped_program_path("fmea") == REPO / "testcases" / "fmea"
    assert main(["list", "hilbench:fmea"]) == 0
    assert "fmea-link-silent" in capsys.readouterr().out
    assert main(["list", "hilbench:nonesuch"]) == 2
    assert "known: hilbench:all, hilbench:fmea" in capsys.readouterr().err
    out = tmp_path / "out"
    args = ["hilbench:fmea", "-k", "fmea-link-silent", "--control", MINIMAL, "--out", str(out)]
    assert run(args) == 0
    got = items(out)
    assert list(got) == ["fmea-link-silent"] and got["fmea-link-silent"]["status"] == "passed"
    assert got["fmea-link-silent"]["source"] == str(REPO / "testcases/fmea/link-silent.yaml")
