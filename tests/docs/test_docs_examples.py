"""The docs cannot rot: every YAML block parses (and every test case in one validates and
builds), and every `hilbench ...` command line in a shell block parses with the real CLI;
the cheap ones (validate, list, schema, --help) are run."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
import yaml

from hilbench.cli import DELEGATED, build_parser, main
from hilbench.scenario import load_testcases
from hilbench.sim.build import build_simulation

ROOT = Path(__file__).resolve().parents[2]
DOCS = sorted([*(ROOT / "docs").glob("*.md"), ROOT / "README.md"])
BLOCK = re.compile(r"```(\w+)\n(.*?)```", re.S)


def blocks(kind: str) -> list[tuple[str, int, str]]:
    out = []
    for doc in DOCS:
        text = doc.read_text(encoding="utf-8")
        for m in BLOCK.finditer(text):
            if m.group(1) == kind:
                line = text[: m.start()].count("\n") + 1
                out.append((doc.name, line, m.group(2)))
    return out


def command_lines() -> list[tuple[str, int, str]]:
    out = []
    for name, line, body in blocks("bash"):
        for i, raw in enumerate(body.splitlines()):
            cmd = raw.split("#")[0].strip().removeprefix("$ ")
            for part in cmd.split("&&"):
                part = part.strip()
                if part.startswith("hilbench "):
                    out.append((name, line + 1 + i, part))
    return out


@pytest.mark.parametrize(("doc", "line", "body"), blocks("yaml"), ids=lambda v: str(v)[:40])
def test_yaml_blocks_parse_and_test_cases_build(
    doc: str, line: int, body: str, tmp_path: Path
) -> None:
    data = yaml.safe_load(body)
    if isinstance(data, dict) and "vessel" in data and "duration" in data and "extends" not in data:
        path = tmp_path / "case.yaml"
        path.write_text(body, encoding="utf-8")
        for case in load_testcases(path):
            build_simulation(case, case.seed)


@pytest.mark.parametrize(("doc", "line", "cmd"), command_lines(), ids=lambda v: str(v)[:50])
def test_command_lines_parse_with_the_real_cli(doc: str, line: int, cmd: str) -> None:
    argv = shlex.split(cmd)[1:]
    if argv[0] in DELEGATED:
        try:
            code = main([argv[0], "--help"])
        except SystemExit as done:
            code = int(done.code or 0)
        assert code == 0
        return
    args, extra = build_parser().parse_known_args(argv)
    assert args.command == argv[0]
    bad = [a for a in extra if a.startswith("-") and not a.startswith("--hilbench")]
    assert not bad, f"{doc}:{line}: unknown options {bad}"
    if args.command in ("validate", "list") and all((ROOT / p).exists() for p in args.paths):
        assert main([args.command, *[str(ROOT / p) for p in args.paths]]) == 0


def test_the_first_example_of_the_language_runs_and_passes_on_the_reference_system(
    tmp_path: Path,
) -> None:
    from hilbench.runner.execute import judge, simulate

    (_, _, body) = next(b for b in blocks("yaml") if b[0] == "testcases.md")
    path = tmp_path / "station-keeping.yaml"
    path.write_text(body, encoding="utf-8")
    (case,) = load_testcases(path)
    record = judge(case, simulate(case, tmp_path / "run", seed=None, timeout=300.0))
    assert record.status == "passed", record.reason
