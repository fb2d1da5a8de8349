"""docs/own-system.md run as written, in a fresh venv outside the checkout into which the
wheel built from this checkout is installed (issue 17: a wheel that works, a user project,
a user vessel and a user control system, a CI step).

The walkthrough's ```bash blocks run in order in one shell (`set -euo pipefail`), except a
block preceded by `<!-- docs-test: skip ... -->` (the install, done here from the wheel)."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest

from tests.project.wheel_venv import ROOT, build_wheel, clean_env, imported_from, install

DOC = ROOT / "docs" / "own-system.md"
BLOCK = re.compile(r"(<!-- docs-test: skip[^>]*-->\s*)?```bash\n(.*?)```", re.DOTALL)


def shell_blocks(text: str) -> list[str]:
    """The ```bash blocks of a page that the test runs, in order."""
    return [m.group(2) for m in BLOCK.finditer(text) if not m.group(1)]


def test_shell_blocks_skip_only_what_is_marked() -> None:
    text = "```bash\na\n```\n<!-- docs-test: skip (why) -->\n```bash\nb\n```\n```text\nc\n```\n"
    assert shell_blocks(text) == ["a\n"]


@pytest.fixture(scope="module")
def venv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("wheel")
    wheel = build_wheel(work)
    names = subprocess.run(
        ["python", "-m", "zipfile", "-l", str(wheel)], capture_output=True, text=True, check=True
    ).stdout
    # the shipped data is in the wheel: a vessel, a propulsion layout, a case of the program
    for member in (
        "hilbench/data/fixtures/vessels/minerva-kirkeby-master.yaml",
        "hilbench/data/fixtures/propulsion/minerva.yaml",
        "hilbench/data/testcases/functional/station-keeping-calm.yaml",
        "hilbench/project/templates/hilbench.toml",
    ):
        assert member in names
    env = work / "venv"
    install(wheel, env)
    return env


def test_walkthrough_runs_in_a_fresh_venv_outside_the_checkout(venv: Path, tmp_path: Path) -> None:
    repo = tmp_path / "user-repo"
    repo.mkdir()
    assert imported_from(venv, repo).is_relative_to(venv)  # not the checkout's editable install
    script = "set -euo pipefail\n" + "".join(shell_blocks(DOC.read_text(encoding="utf-8")))
    done = subprocess.run(
        ["bash", "-c", script],
        cwd=repo, env=clean_env(venv), capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    vessel = (repo / "myproj" / "fixtures" / "vessels" / "my-rov.yaml").read_text()
    assert re.search(r"(?m)^mass: 490.0$", vessel)  # the user's vessel, changed
    reference = _items(repo / "reports" / "reference")
    mine = _items(repo / "reports" / "mine")
    assert [i["status"] for i in reference + mine] == ["passed", "passed"]
    assert reference[0]["setup"]["control_system"]["kind"] == "reference"
    system = mine[0]["setup"]["control_system"]
    assert (system["name"], system["kind"], system["version"]) == ("mydp:MyDP", "module", "0.1.0")
    assert mine[0]["setup"]["vessel"]["name"] == "my-rov"
    report = (repo / "reports" / "mine" / "index.html").read_text(encoding="utf-8")
    assert "REQ-STATION" in report  # the project's worksheet, found through hilbench.toml
    assert (repo / "reports" / "mine" / "junit.xml").is_file()
    # the shipped FMEA program, from the wheel, against the user's module by --control
    fmea = {i["id"]: i for i in _items(repo / "reports" / "fmea-mine")}
    assert sorted(fmea) == ["fmea-gps-lost", "fmea-hipap-lost"]
    for item in fmea.values():
        assert item["status"] == "passed", item
        assert item["setup"]["control_system"]["name"] == "mydp:MyDP"
        substitution = item["setup"]["substitution"]
        assert substitution["system"] == "mydp:MyDP"
        assert substitution["replaced_system"] == "module mydp:MyDP"  # the project default
        assert "/hilbench/data/testcases/fmea/" in str(item["source"])  # the wheel's program


def _items(run_dir: Path) -> list[dict[str, object]]:
    record = json.loads((run_dir / "record.json").read_text(encoding="utf-8"))
    assert (run_dir / "index.html").is_file()
    items: list[dict[str, object]] = record["items"]
    return items
