"""Shared by the package tests: one small project run twice (a FAT that fails on a mutant
control system, a retest that passes on the reference one), its findings register driven
through its lifecycle on the way; built once per test session even under xdist (a lock
in the session's shared temporary folder).

Also installs hilbench.schema.checking for the whole session: every record.json the test
suite writes in-process is validated against the published schema."""

from __future__ import annotations

import fcntl
import json
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from hilbench.schema import checking

REPO = Path(__file__).resolve().parents[2]
MUTANT = "hilbench.qualify.mutants:Mutant_sensor_timeout_never"  # the alarm never fires


def pytest_configure(config: pytest.Config) -> None:
    checking.install()
    config.pluginmanager.register(checking, "hilbench-record-schema-check")


CASE = """\
id: tiny-hipap-lost
title: HiPAP lost for 8 s
category: failure
fmea: [FMEA-HIPAP-LOST]
requirements: [REQ-ALARM-LOST]
purpose: the DP system raises the alarm when the HiPAP fixes stop
preconditions: [DP on at the setpoint, HiPAP fixes valid]
vessel: minerva-kirkeby-master
sensors:
  overrides:
    hipap: {behaviour: []}
environment:
  current: {model: constant, speed: 0.15, direction: 45}
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 14 s
seed: 3
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: hipap_dropout
    at: 4 s
    sensor_fault: {sensor: hipap, kind: dropout, duration: 8}
criteria:
  - name: hipap_lost alarm within 5 s
    expect: raised(cs.alarm.hipap_lost, within=5 s, after=hipap_dropout)
  - name: drift below 2 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 2 m
    during: [hipap_dropout, hipap_dropout + 8 s]
"""

PROGRAM = """\
project: Minerva DP upgrade 2026
vessel: ROV Minerva (NTNU AUR-Lab)
system_under_test: {name: Minerva DP, version: 4.2.2, supplier: NTNU AUR-Lab}
scope: HIL testing of the DP control system of ROV Minerva against the hilbench simulator.
documents:
  program:
    number: HIL-MIN-001
    revision: B
    changes:
      - {revision: A, date: 2026-11-02, by: A. Engineer, text: first issue}
  procedures: {number: HIL-MIN-002, revision: A}
  report: {number: HIL-MIN-003, revision: A, title: "HIL test report: FAT and retest"}
phases:
  - {name: FAT, title: Factory acceptance test, location: the supplier's laboratory}
  - {name: retest, title: Retest after software change 4.2.2}
signoff:
  - {role: test leader, name: A. Engineer, organisation: NTNU AUR-Lab}
  - {role: class surveyor, name: B. Surveyor, organisation: DNV}
findings: findings.yaml
fmea: FMEA_PLACEHOLDER
"""

REGISTER = """\
# Findings of the Minerva DP upgrade: kept by the test leader
findings: []
"""


@dataclass(frozen=True)
class Project:
    root: Path
    fat: Path
    retest: Path
    program: Path
    register: Path
    snapshots: dict[str, str]  # findings.yaml after: fat, fixed, retest, closed
    codes: dict[str, int]  # exit codes of each step


def _hb(*args: str) -> int:
    from hilbench.cli import main

    return main(list(args))


def _build(root: Path) -> dict[str, object]:
    (root / "testcases").mkdir(parents=True)
    (root / "testcases" / "tiny-hipap-lost.yaml").write_text(CASE, encoding="utf-8")
    program = PROGRAM.replace("FMEA_PLACEHOLDER", str(REPO / "fixtures" / "fmea"))
    (root / "program.yaml").write_text(program, encoding="utf-8")
    register = root / "findings.yaml"
    register.write_text(REGISTER, encoding="utf-8")
    snaps: dict[str, str] = {}
    codes: dict[str, int] = {}
    case = str(root / "testcases")
    common = ["-p", "no:cacheprovider", "--findings", str(register)]
    codes["fat"] = _hb(
        "run", case, "--out", str(root / "fat"), "--phase", "FAT", "--control", MUTANT, *common
    )
    snaps["fat"] = register.read_text(encoding="utf-8")
    codes["fixed"] = _hb(
        "findings",
        "--file",
        str(register),
        "update",
        "F-001",
        "--status",
        "fixed",
        "--owner",
        "DP supplier",
        "--fixed-in",
        "4.2.2",
        "--note",
        "sensor timeout detection restored",
    )
    snaps["fixed"] = register.read_text(encoding="utf-8")
    codes["retest"] = _hb("run", case, "--out", str(root / "retest"), "--phase", "retest", *common)
    snaps["retest"] = register.read_text(encoding="utf-8")
    codes["closed"] = _hb(
        "findings",
        "--file",
        str(register),
        "update",
        "F-001",
        "--status",
        "closed",
        "--note",
        "retest witnessed",
    )
    snaps["closed"] = register.read_text(encoding="utf-8")
    return {"snapshots": snaps, "codes": codes}


def once(factory: pytest.TempPathFactory, name: str, build: Callable[[Path], Any]) -> Any:
    """build(folder) once per test session, under xdist too; its JSON result to every caller."""
    shared = factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        shared = shared.parent  # the folder all workers of this session share
    done = shared / f"{name}.json"
    with (shared / f"{name}.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not done.is_file():
            done.write_text(json.dumps(build(shared / name)), encoding="utf-8")
    return json.loads(done.read_text(encoding="utf-8")), shared / name


@pytest.fixture(scope="session")
def project(tmp_path_factory: pytest.TempPathFactory) -> Project:
    data, root = once(tmp_path_factory, "package-project", _build)
    return Project(
        root,
        root / "fat",
        root / "retest",
        root / "program.yaml",
        root / "findings.yaml",
        data["snapshots"],
        data["codes"],
    )


@dataclass(frozen=True)
class Written:
    out: Path
    code: int
    pdf: bool  # Chromium was there: the PDFs were printed


@pytest.fixture(scope="session")
def package(tmp_path_factory: pytest.TempPathFactory, project: Project) -> Written:
    """`hilbench package` on the FAT and the retest (PDFs when Chromium is installed)."""
    from hilbench.package.pdf import find_chromium

    pdf = find_chromium() is not None

    def build(out: Path) -> dict[str, int]:
        args = ["package", str(project.fat), str(project.retest)]
        args += ["--program", str(project.program), "--out", str(out)]
        return {"code": _hb(*args, *([] if pdf else ["--no-pdf"]))}

    data, out = once(tmp_path_factory, "package-out", build)
    return Written(out, data["code"], pdf)
