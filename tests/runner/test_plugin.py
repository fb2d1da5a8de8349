"""The runner end to end: `hilbench run` on small YAML test cases in a temporary folder."""

from __future__ import annotations

import hashlib
import json
import textwrap
import xml.etree.ElementTree as ET
from pathlib import Path

import pandas as pd
import pytest

from hilbench.cli import main

BASE = """
vessel: minerva-kirkeby-master
initial: {{north: 0, east: 0, depth: 50, heading: 0}}
duration: {duration} s
seed: {seed}
control: {control}
events:
  - name: dp_on
    at: 0 s
    command: {{mode: dp, setpoint: {{north: 0, east: 0, depth: 50, heading: 0}}}}
criteria:
  - name: depth kept
    expect: max(abs(truth.down - cmd.setpoint.depth)) < {limit} m
"""


def write_case(
    folder: Path,
    name: str,
    *,
    control: str = "{reference: {}}",
    limit: float = 1.0,
    duration: float = 8,
    seed: int = 1,
) -> Path:
    path = folder / f"{name}.yaml"
    body = BASE.format(control=control, limit=limit, duration=duration, seed=seed)
    path.write_text(f"id: {name}\ntitle: {name}\n" + textwrap.dedent(body), encoding="utf-8")
    return path


def run(args: list[str], report: bool = False) -> int:
    quiet = [] if report else ["--hilbench-no-report"]
    return main(["run", *args, "-p", "no:cacheprovider", *quiet])


def record(out: Path) -> dict[str, dict]:  # type: ignore[type-arg]
    data = json.loads((out / "record.json").read_text())
    return {item["id"]: item for item in data["items"]}


def test_pass_fail_and_error_are_distinct_and_the_run_goes_on(tmp_path: Path) -> None:
    cases = tmp_path / "cases"
    cases.mkdir()
    write_case(cases, "a-pass")
    write_case(cases, "b-fail", limit=1e-6)
    write_case(cases, "c-crash", control="{module: 'runner_cs_samples:Crash'}")
    write_case(cases, "d-garbage", control="{module: 'runner_cs_samples:Garbage'}")
    write_case(cases, "e-pass-after-errors")
    out, junit = tmp_path / "out", tmp_path / "junit.xml"
    code = run([str(cases), "--out", str(out), "--junitxml", str(junit)], report=True)
    assert code == 1
    items = record(out)
    assert {k: v["status"] for k, v in items.items()} == {
        "a-pass": "passed",
        "b-fail": "failed",
        "c-crash": "error",
        "d-garbage": "error",
        "e-pass-after-errors": "passed",
    }
    assert "RuntimeError: observer matrix not positive definite" in items["c-crash"]["reason"]
    trace = items["c-crash"]["traceback"]  # the system's own frames, for its developer
    assert trace.startswith("Traceback") and "runner_cs_samples.py" in trace
    assert items["a-pass"]["traceback"] == ""
    assert "not ControlOutput" in items["d-garbage"]["reason"]
    (crit,) = items["b-fail"]["criteria"]
    assert crit["verdict"] == "fail" and crit["limit"] == pytest.approx(1e-6)
    assert crit["measured"] > 1e-6 and crit["first_violation"] is not None
    cases_xml = {c.get("name"): c for c in ET.parse(junit).getroot().iter("testcase")}
    assert cases_xml["b-fail"].find("failure") is not None
    assert cases_xml["c-crash"].find("error") is not None
    assert cases_xml["a-pass"].find("failure") is None and cases_xml["a-pass"].find("error") is None
    assert (out / "index.html").is_file() and (out / "logs" / "a-pass.parquet").is_file()
    assert "runner_cs_samples.py" in (out / "index.html").read_text()


def test_a_hanging_control_system_is_stopped_by_the_wall_clock_limit(tmp_path: Path) -> None:
    case = write_case(tmp_path, "hang", control="{module: 'runner_cs_samples:Hang'}", duration=30)
    out = tmp_path / "out"
    assert run([str(case), "--out", str(out), "--timeout", "2"]) == 1
    item = record(out)["hang"]
    assert item["status"] == "error" and "wall-clock limit of 2 s exceeded" in item["reason"]


def _log_hash(out: Path, item: str) -> str:
    return hashlib.sha256((out / "logs" / f"{item}.parquet").read_bytes()).hexdigest()


def test_same_seed_same_log_bit_for_bit_and_another_seed_differs(tmp_path: Path) -> None:
    case = write_case(tmp_path, "det", duration=5)
    outs = [tmp_path / n for n in ("one", "two", "three")]
    run([str(case), "--out", str(outs[0])])
    run([str(case), "--out", str(outs[1])])
    run([str(case), "--out", str(outs[2]), "--seed", "7"])
    a, b, c = (pd.read_parquet(o / "logs" / "det.parquet") for o in outs)
    pd.testing.assert_frame_equal(a, b)
    assert _log_hash(outs[0], "det") == _log_hash(outs[1], "det")
    assert not a["sensor.hipap.north"].equals(c["sensor.hipap.north"])


def test_validation_errors_exit_2_with_file_and_line_and_nothing_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = write_case(tmp_path, "bad")
    case.write_text(case.read_text().replace("duration: 8 s", "duraton: 8 s"))
    out = tmp_path / "out"
    assert run([str(case), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{case}:" in err and "duraton: unknown key" in err
    assert not out.exists()
    assert main(["validate", str(case)]) == 2
    assert main(["validate", str(tmp_path / "missing.yaml")]) == 2


def test_parallel_workers_without_xdist_is_a_usage_error_not_a_pytest_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "xdist" else real(name, *a)
    )
    out = tmp_path / "out"
    assert run([str(write_case(tmp_path, "ok")), "-n", "2", "--out", str(out)]) == 2
    assert "-n needs pytest-xdist" in capsys.readouterr().err
    assert not out.exists()


def test_two_workers_give_the_same_verdicts_and_logs_as_one(tmp_path: Path) -> None:
    cases = tmp_path / "cases"
    cases.mkdir()
    for i, limit in enumerate((1.0, 1e-6, 1.0)):
        write_case(cases, f"p{i}", limit=limit, duration=4, seed=i + 1)
    serial, parallel = tmp_path / "serial", tmp_path / "parallel"
    assert run([str(cases), "--out", str(serial)]) == 1
    assert run([str(cases), "--out", str(parallel), "-n", "2"]) == 1
    a, b = record(serial), record(parallel)
    assert {k: v["status"] for k, v in a.items()} == {k: v["status"] for k, v in b.items()}
    for item in a:
        assert _log_hash(serial, item) == _log_hash(parallel, item)


def test_a_control_process_given_twice_is_refused_at_its_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = tmp_path / "twice.yaml"
    case.write_text(
        "id: twice\ntitle: t\nvessel: minerva-kirkeby-master\nduration: 1 s\n"
        "link: {kind: tcp, options: {control_command: [a, b]}}\ncontrol: {command: [c, d]}\n"
    )
    assert main(["validate", str(case)]) == 2
    assert f"{case}:5:" in capsys.readouterr().err


def test_a_control_system_beside_its_test_case_imports_without_pythonpath(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "beside_the_yaml_dp.py").write_text(
        "from hilbench.control.example import MinimalDP as Mine\n"
    )
    case = write_case(folder, "own", control="{module: 'beside_the_yaml_dp:Mine'}")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    monkeypatch.setattr("sys.path", list(__import__("sys").path))  # undone after the test
    assert main(["validate", str(case)]) == 0


def test_a_program_file_names_the_phase_the_system_and_the_witnesses(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    program = tmp_path / "program.yaml"
    program.write_text(
        "title: Minerva DP FAT\nrevision: '2'\nphase: FAT\nsystem_under_test:\n"
        "  version: 4.2.1\n  commit: 3f9c2ab\n"
        "  parties: [{role: witness, name: B. Surveyor, organisation: class society}]\n"
    )
    out = tmp_path / "out"
    case = write_case(tmp_path, "ok")
    assert run([str(case), "--out", str(out), "--program", str(program)], report=True) == 0
    head = json.loads((out / "record.json").read_text())
    assert (head["program_title"], head["program_revision"], head["phase"]) == (
        "Minerva DP FAT",
        "2",
        "FAT",
    )
    sut = head["system_under_test"]
    assert sut["name"] == "hilbench reference DP" and sut["commit"] == "3f9c2ab"
    page = (out / "index.html").read_text()
    assert "4.2.1" in page and "B. Surveyor" in page and "Minerva DP FAT" in page

    program.write_text("title: t\nphase: factory\n")
    assert run([str(case), "--out", str(tmp_path / "o2"), "--program", str(program)]) == 2
    assert f"{program}:2:" in capsys.readouterr().err and not (tmp_path / "o2").exists()


def test_an_external_system_started_by_hand_connects_and_validate_takes_no_port(
    tmp_path: Path,
) -> None:
    import io
    import socket
    import threading

    from hilbench.control.reference import ReferenceDP
    from hilbench.protocol.serve import serve_control_system

    with socket.create_server(("127.0.0.1", 0)) as probe:
        port = probe.getsockname()[1]
    control = "{external: {name: My DP, version: 4.2.1}}"
    case = write_case(tmp_path, "mine", control=control)
    case.write_text(
        case.read_text() + f"link: {{kind: tcp, options: {{port: {port}, connect_timeout: 30}}}}\n"
    )
    assert main(["validate", str(case)]) == 0
    with socket.create_server(("127.0.0.1", port)):
        pass  # validate built the item without listening: the port is free
    served: list[int] = []
    user = threading.Thread(
        target=lambda: served.append(
            serve_control_system(
                ReferenceDP(), "127.0.0.1", port, connect_timeout=30, log=io.StringIO()
            )
        )
    )
    user.start()  # the user's system first: it waits for the bench
    out = tmp_path / "out"
    try:
        assert run([str(case), "--out", str(out)]) == 0
    finally:
        user.join(timeout=30)
    assert served == [0]
    setup = record(out)["mine"]["setup"]["control_system"]
    assert (setup["kind"], setup["name"], setup["version"]) == ("external", "My DP", "4.2.1")
