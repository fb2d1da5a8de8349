"""Configuration control: the record pins every file a run used, and every override."""

from __future__ import annotations

import hashlib
import json
import re
import textwrap
from pathlib import Path

from hilbench.cli import main
from hilbench.runner.provenance import case_files

REPO = Path(__file__).resolve().parents[2]

BASE = """
vessel: minerva-kirkeby-master
environment: {seabed: {depth: 150}}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 4 s
seed: 1
"""

CASE = """
extends: bases/_hold.yaml
id: heavy-hold
vessel: {overrides: {net_buoyancy: -35}}
sensors: {overrides: {hipap: {behaviour: []}}}
control: {module: "hilbench.control.example:MinimalDP"}
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
criteria:
  - name: depth kept
    expect: max(abs(truth.down - 100)) < 2 m
"""

PROGRAM = "title: Provenance test program\nrevision: '3'\nphase: FAT\n"


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def write_project(folder: Path) -> Path:
    (folder / "bases").mkdir()
    (folder / "bases" / "_outer.yaml").write_text(textwrap.dedent(BASE), encoding="utf-8")
    inner = "extends: _outer.yaml\ntags: [provenance]\n"
    (folder / "bases" / "_hold.yaml").write_text(inner, encoding="utf-8")
    case = folder / "heavy-hold.yaml"
    case.write_text(textwrap.dedent(CASE), encoding="utf-8")
    (folder / "program.yaml").write_text(PROGRAM, encoding="utf-8")
    return case


def test_case_files_follow_the_extends_chain(tmp_path: Path) -> None:
    case = write_project(tmp_path)
    named = case_files(str(case))
    assert [(role, p.resolve()) for role, p in named] == [
        ("test case", case.resolve()),
        ("base", (tmp_path / "bases" / "_hold.yaml").resolve()),
        ("base", (tmp_path / "bases" / "_outer.yaml").resolve()),
    ]


def test_record_pins_files_overrides_program_and_hilbench(tmp_path: Path) -> None:
    case = write_project(tmp_path)
    out = tmp_path / "out"
    fmea = REPO / "fixtures" / "fmea"
    args = ["run", str(case), "--out", str(out), "-p", "no:cacheprovider"]
    args += ["--program", str(tmp_path / "program.yaml"), "--fmea", str(fmea)]
    assert main(args) == 0
    record = json.loads((out / "record.json").read_text())
    item = record["items"][0]

    files = {(f["role"], Path(f["path"]).resolve()): f["sha256"] for f in item["files"]}
    expected = {
        ("test case", case.resolve()),
        ("base", (tmp_path / "bases" / "_hold.yaml").resolve()),
        ("base", (tmp_path / "bases" / "_outer.yaml").resolve()),
        ("vessel", REPO / "fixtures/vessels/minerva-kirkeby-master.yaml"),
        ("propulsion", REPO / "fixtures/propulsion/minerva.yaml"),
        ("sensors", REPO / "fixtures/sensors/minerva.yaml"),
        ("control system", REPO / "hilbench/control/example.py"),
    }
    assert set(files) == expected
    for (_, path), digest in files.items():
        assert digest == sha256(path), path

    assert item["setup"]["overrides"] == {
        "vessel": {"net_buoyancy": -35},
        "sensors": {"hipap": {"behaviour": []}},
    }
    assert item["setup"]["control_system"]["distribution"].startswith("hilbench ")

    prov = record["provenance"]
    assert prov["program"]["sha256"] == sha256(tmp_path / "program.yaml")
    sheet = {Path(f["path"]).resolve(): f["sha256"] for f in prov["fmea_worksheet"]}
    assert sheet == {p.resolve(): sha256(p) for p in fmea.glob("*.yaml")}
    bench = prov["hilbench"]
    if (REPO / ".git").exists():  # from a checkout: its commit and whether it is modified
        assert re.fullmatch(r"[0-9a-f]{40}", bench["commit"]) and bench["dirty"] in (True, False)

    html = (out / "index.html").read_text(encoding="utf-8")
    assert sha256(case) in html and "net_buoyancy" in html
    files_pinned = 7 + 1 + len(list(fmea.glob("*.yaml")))  # the item's 7, program, worksheets
    assert f"Configuration control: {files_pinned} files (SHA-256)" in html
