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

from hilbench.cli import main
from hilbench.package.example import build_example
from hilbench.schema import checking


def pytest_configure(config: pytest.Config) -> None:
    checking.install()
    config.pluginmanager.register(checking, "hilbench-record-schema-check")


@dataclass(frozen=True)
class Project:
    root: Path
    fat: Path
    retest: Path
    program: Path
    register: Path
    snapshots: dict[str, str]  # findings.yaml after: fat, fixed, retest, closed
    codes: dict[str, int]  # exit codes of each step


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
    data, root = once(tmp_path_factory, "package-project", build_example)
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
        return {"code": main([*args, *([] if pdf else ["--no-pdf"])])}

    data, out = once(tmp_path_factory, "package-out", build)
    return Written(out, data["code"], pdf)
