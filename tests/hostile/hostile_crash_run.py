"""Writing small test cases that use tests/hostile/hostile_systems_crash.py, and running them."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time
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


START = "import sys; from hilbench.cli import main; sys.exit(main())"


def hilbench_process(args: list[str], cwd: Path) -> subprocess.Popen[bytes]:
    """`hilbench ARGS` in a process of its own, importing this checkout and the hostile systems."""
    env = dict(os.environ)
    root = HERE.parent.parent
    env["PYTHONPATH"] = os.pathsep.join([str(root), str(HERE), env.get("PYTHONPATH", "")])
    return subprocess.Popen(
        [sys.executable, "-c", START, *args],
        cwd=cwd,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )


def wait_for_start(out: Path, item: str, timeout: float = 180.0) -> None:
    journal = out / "journal.jsonl"
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if journal.is_file() and f'"event":"start","id":"{item}"' in journal.read_text():
            return
        time.sleep(0.1)
    raise AssertionError(f"{item} never started")
