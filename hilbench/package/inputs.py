"""The inputs of a test package: the runs (record.json of each run directory) and every file
the package rests on, each pinned by its SHA-256."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from pydantic import ValidationError

from hilbench.runner.record import RunRecord
from hilbench.yamlload import InputError, Problem

MAX_RECORD_BYTES = 200_000_000


@dataclass(frozen=True)
class Run:
    directory: Path
    record: RunRecord
    sha256: str  # of record.json


@dataclass(frozen=True)
class InputFile:
    role: str
    path: str
    sha256: str  # as recorded (or as read now, for the package's own inputs)
    now: str  # "unchanged" | "changed" | "gone" | "read now"


def sha256_of(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def load_run(directory: Path) -> Run:
    """A run directory's record, or InputError naming the file and the field."""
    path = directory / "record.json"
    try:
        size = path.stat().st_size
    except OSError:
        raise InputError(
            [Problem(str(directory), None, "", "no record.json: not a hilbench run directory")]
        ) from None
    if size > MAX_RECORD_BYTES:
        raise InputError([Problem(str(path), None, "", f"larger than {MAX_RECORD_BYTES} bytes")])
    raw = path.read_bytes()
    try:
        record = RunRecord.model_validate_json(raw)
    except ValidationError as exc:
        raise InputError(
            [
                Problem(str(path), None, ".".join(str(x) for x in e["loc"]), e["msg"])
                for e in exc.errors(include_url=False)[:20]
            ]
        ) from None
    return Run(directory, record, hashlib.sha256(raw).hexdigest())


def load_runs(directories: list[Path]) -> list[Run]:
    """The runs in the order they started (a FAT before its retest)."""
    runs = [load_run(d) for d in directories]
    ids = [r.record.run_id for r in runs]
    twice = sorted({i for i in ids if ids.count(i) > 1})
    if twice:
        raise InputError([Problem(twice[0], None, "", "the same run given twice")])
    return sorted(runs, key=lambda r: (r.record.started, r.record.run_id))


def _state(path: Path, recorded: str) -> str:
    if not recorded or not path.is_file():
        return "gone"
    try:
        return "unchanged" if sha256_of(path) == recorded else "changed"
    except OSError:
        return "gone"


def _where(recorded: str, run_dir: Path) -> Path:
    """A recorded path: relative ones are relative to the folder the run was started in,
    which is not recorded; the usual ones (here, the run's parent and grandparent) are tried."""
    p = Path(recorded)
    if p.is_absolute():
        return p
    for base in (Path.cwd(), run_dir.parent, run_dir.parent.parent):
        if (base / p).is_file():
            return base / p
    return p


def package_inputs(own: list[tuple[str, Path]], runs: list[Run]) -> list[InputFile]:
    """The package's own inputs (read now), each run's record.json, and every file the runs
    recorded with its digest (whether it is still the same file now)."""
    out = [InputFile(role, str(p), sha256_of(p), "read now") for role, p in own]
    for run in runs:
        out.append(
            InputFile(
                f"run record ({run.record.run_id})",
                str(run.directory / "record.json"),
                run.sha256,
                "read now",
            )
        )
    seen: set[tuple[str, str]] = set()
    for run in runs:
        base = run.directory
        files = list(run.record.provenance.get("files", []))
        program = run.record.provenance.get("program")
        if isinstance(program, dict) and program.get("path"):
            files.append({"role": "program", **program})
        for f in files:
            if not isinstance(f, dict) or "path" not in f:
                continue
            key = (str(f["path"]), str(f.get("sha256", "")))
            if key in seen:
                continue
            seen.add(key)
            out.append(
                InputFile(
                    str(f.get("role", "")), key[0], key[1], _state(_where(key[0], base), key[1])
                )
            )
    return out
