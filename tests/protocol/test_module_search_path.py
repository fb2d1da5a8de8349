"""A user's control module that is not installed is found in the same folders over a tcp or
serial link (its own process) as in-process: the current folder, the case's own folder, the
project's root (issue 17)."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.protocol.serve import load_system

CASE = """
id: hold-own-module
title: Minerva holds station for a few seconds against a module in the project's root
vessel: minerva-kirkeby-master
sensors: {overrides: {hipap: {behaviour: []}}}
environment: {seabed: {depth: 150}}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 3 s
seed: 1
control: {module: "rootdp_{tag}:RootDP"}
link: {kind: tcp}
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
criteria:
  - name: depth kept
    expect: max(abs(truth.down - 100)) < 2 m
"""

MODULE = """
from hilbench.control.example import MinimalDP

class RootDP(MinimalDP):
    pass
"""


def _project(root: Path, tag: str) -> Path:
    (root / "cases").mkdir(parents=True)
    (root / "hilbench.toml").write_text("", encoding="utf-8")
    (root / f"rootdp_{tag}.py").write_text(MODULE, encoding="utf-8")

    case = root / "cases" / "hold.yaml"
    case.write_text(textwrap.dedent(CASE).replace("{tag}", tag), encoding="utf-8")
    return case


def test_a_module_in_the_project_root_runs_over_tcp_from_another_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    case = _project(tmp_path / "proj", "tcp")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # neither the module's folder nor the case's
    out = tmp_path / "out"
    args = ["run", str(case), "--out", str(out), "-p", "no:cacheprovider", "--hilbench-no-report"]
    assert main(args) == 0
    [item] = json.loads((out / "record.json").read_text())["items"]
    assert item["status"] == "passed", item.get("reason")
    assert item["setup"]["link"]["kind"] == "tcp"


def test_search_path_comes_after_what_is_installed(tmp_path: Path) -> None:
    shadow = tmp_path / "hilbench"  # a folder that would shadow the installed package
    shadow.mkdir()
    (shadow / "__init__.py").write_text("raise ImportError('shadowed')", encoding="utf-8")
    system = load_system("hilbench.control.example:MinimalDP", [str(tmp_path)])
    assert type(system).__name__ == "MinimalDP"
