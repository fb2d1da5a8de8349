"""Writing small test cases that use tests/hostile/hostile_systems_crash.py, and running them."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path
from typing import Any

from hilbench.cli import main

HERE = Path(__file__).parent

CASE = """
id: {name}
title: {name}
vessel: minerva-kirkeby-master
initial: {{north: 0, east: 0, depth: 50, heading: 0}}
duration: {duration} s
control: {control}
criteria:
  - name: still afloat
    expect: final(truth.down) > 40 m
"""


def write_case(folder: Path, name: str, system: str | None = None, duration: float = 2) -> Path:
    """A case with the named hostile system (None: the passing Idle one)."""
    control = f"{{module: 'hostile_systems_crash:{system or 'Idle'}'}}"
    path = folder / f"{name}.yaml"
    path.write_text(textwrap.dedent(CASE.format(name=name, duration=duration, control=control)))
    return path


def run(args: list[str], report: bool = False) -> int:
    quiet = [] if report else ["--hilbench-no-report"]
    return main(["run", *args, "-p", "no:cacheprovider", *quiet])


def items(out: Path) -> dict[str, dict[str, Any]]:
    data = json.loads((out / "record.json").read_text())
    return {item["id"]: item for item in data["items"]}
