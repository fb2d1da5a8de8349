"""A live session as a scripted test case (`--record-case out.yaml`).

The recorded case is the session's case written out whole (its `extends:` base merged in,
a matrix item's values substituted) with the operator's actions appended to its events as
`at:` events at the times they were applied, and the same seed and duration: run as any
case, it fires the same events at the same steps and so gives the same log, bit for bit
(tests/live/test_recording.py). An `end` from the console is an `end:` event.

Fixture references that are paths are rewritten relative to the recorded file (they must
still lie in the project the file is written in: hilbench.project confines them); fixture
names are kept as they are.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import yaml

from hilbench.project.fixtures import is_path_reference
from hilbench.scenario import TestCase
from hilbench.scenario.events import Event

HEADER = (
    "# Recorded by the hilbench live console: the session of {id} (seed {seed}) with the\n"
    "# operator's actions as scripted events at the times they were applied.\n"
    "# Replay: hilbench run {name}\n"
)


def recorded_case(case: TestCase, used: list[Event], out: Path, seed: int) -> dict[str, Any]:
    """The data of the recorded test case (as its YAML will hold it)."""
    data = case.model_dump(mode="json", exclude_none=True)
    for key in ("extends", "matrix"):
        data.pop(key, None)
    data["id"] = _recorded_id(case.id)
    data["title"] = f"Recorded live session of {case.id}"[:200]
    data["seed"] = seed
    data["events"] = [
        *data.get("events", []),
        *(ev.model_dump(mode="json", exclude_none=True) for ev in used),
    ]
    for key in ("vessel", "sensors"):
        ref = data.get(key, {}).get("fixture")
        if isinstance(ref, str) and is_path_reference(ref):
            data[key]["fixture"] = _relative_fixture(case, key, ref, out)
    return data


def record_case_problem(case_path: str | Path, out: str | Path) -> str | None:
    """Why `--record-case out` cannot hold a replayable case of the case at case_path, or
    None: it must lie in the case's project, whose fixtures (by name from hilbench.toml, by
    path confined to the project) the recorded case uses."""
    from hilbench.project.config import find_project

    here = find_project(case_path)
    if here is None:
        return None
    there = find_project(Path(out).resolve().parent)
    if there is not None and there.root == here.root:
        return None
    return (
        f"--record-case {out}: outside the case's project {here.root}; the recorded case "
        "would not find its fixtures there: record it inside that folder"
    )


def write_recorded_case(case: TestCase, used: list[Event], out: Path, seed: int) -> Path:
    data = recorded_case(case, used, out, seed)
    text = HEADER.format(id=case.id, seed=seed, name=out.name)
    text += yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".part")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(out)
    return out


def _recorded_id(case_id: str) -> str:
    """`thruster-loss[thruster=4]` -> `thruster-loss-thruster-4-session` (an id of its own)."""
    return re.sub(r"[^A-Za-z0-9_.\-]+", "-", case_id).strip("-")[:150] + "-session"


def _relative_fixture(case: TestCase, key: str, ref: str, out: Path) -> str:
    from hilbench.sim.build import case_fixture

    full = case_fixture(case, key, ref, (key, "fixture"))
    return os.path.relpath(full, out.resolve().parent)
