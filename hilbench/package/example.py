"""A small HIL test project to show (docs/package.md, scripts/screenshots.py) and test
(tests/package) the test package: one FMEA case run as a FAT against a mutant of the
reference DP system whose sensor timeouts never fire, then, after the "software change",
as a retest against the reference system; the findings register driven through its
lifecycle on the way (open -> fixed -> retest-passed -> closed).
"""

from __future__ import annotations

from pathlib import Path

MUTANT = "hilbench.qualify.mutants:Mutant_sensor_timeout_never"  # the alarm never fires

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


def _hb(*args: str) -> int:
    from hilbench.cli import main

    return main(list(args))


def build_example(root: Path, fmea: Path | None = None) -> dict[str, object]:
    """Write the project into root, run it twice, and return the findings register's text
    after each step (snapshots) and the exit code of each step (codes)."""
    from hilbench.runner.substitute import shipped_worksheet

    fmea = fmea or shipped_worksheet()
    (root / "testcases").mkdir(parents=True)
    (root / "testcases" / "tiny-hipap-lost.yaml").write_text(CASE, encoding="utf-8")
    program = PROGRAM.replace("FMEA_PLACEHOLDER", str(fmea))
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
