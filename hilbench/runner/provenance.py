"""Configuration control: what exactly was tested, pinned in the record.

Per item: SHA-256 of the test-case file and every base it `extends`, of each fixture file
(vessel, propulsion, sensors), of the control system's module file(s) or of the files its
command names, its distribution's version where it has one, and every override of a fixture
value. Per run: hilbench's version and git commit (with a dirty flag) when run from a
checkout, the program file and the FMEA worksheet.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib
import inspect
import subprocess
from functools import lru_cache
from importlib import metadata
from pathlib import Path
from typing import Any

from hilbench import __version__
from hilbench.runner.record import FileDigest, ItemRecord
from hilbench.scenario.setup import ControlSetup

CHUNK = 1 << 20
GIT_TIMEOUT = 10.0  # s; a slow or locked repository never holds up the record
REFERENCE_CLASS = "hilbench.control.reference:ReferenceDP"  # as sim/build.py names it
SKIPPED = "not substitutable"  # how hilbench.runner.substitute starts its skip reasons
MAX_BASES = 64  # an `extends` chain longer than this is a cycle the loader already refused


def sha256_file(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as f:
        while chunk := f.read(CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


def shown_path(path: Path) -> str:
    """Relative to the working folder when under it (as the user named it), else absolute."""
    resolved = path.resolve()
    try:
        return str(resolved.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(resolved)


def file_digest(role: str, path: Path) -> FileDigest:
    """The file's digest; a file that is gone is recorded with an empty digest."""
    try:
        return FileDigest(
            role=role, path=shown_path(path), sha256=sha256_file(path), size=path.stat().st_size
        )
    except OSError:
        return FileDigest(role=role, path=shown_path(path), sha256="")


# -- test-case files ------------------------------------------------------------------------


def case_files(source: str) -> list[tuple[str, Path]]:
    """The test-case file and the chain of bases it extends, nearest first."""
    if not source:
        return []
    from hilbench.scenario.merge import read_doc
    from hilbench.yamlload import InputError

    out = [("test case", Path(source))]
    path = Path(source)
    for _ in range(MAX_BASES):
        try:
            ref = read_doc(path).data.get("extends")
        except (InputError, OSError):
            break
        if not isinstance(ref, str) or not ref.strip():
            break
        path = (path.parent / ref).resolve()
        out.append(("base", path))
    return out


# -- fixture files --------------------------------------------------------------------------


def fixture_files(case: Any, setup: dict[str, Any]) -> list[tuple[str, Path]]:
    """Vessel, propulsion and sensor files, from the item's setup (a skipped item's: the case).

    A `path` in a setup section (a resolver that records where it found the file) is used as
    it is; otherwise the name is resolved as the rooms resolve it."""
    resolved = setup.get("fixture_files")  # where the build found them (hilbench.project)
    if isinstance(resolved, dict):
        roles = ("vessel", "propulsion", "sensors")
        return [(role, Path(str(resolved[role]))) for role in roles if resolved.get(role)]
    out: list[tuple[str, Path]] = []
    vessel = setup.get("vessel") or {"fixture": case.vessel.fixture}
    for role, section, resolve in (
        ("vessel", vessel, _vessel_path),
        ("sensors", setup.get("sensors"), _sensors_path),
    ):
        path = _section_path(section, resolve)
        if path is not None:
            out.append((role, path))
    propulsion = setup.get("propulsion")
    if isinstance(propulsion, str | dict):
        path = _section_path(propulsion, _propulsion_path)
        if path is not None:
            out.insert(1, ("propulsion", path))
    return out


def _section_path(section: Any, resolve: Any) -> Path | None:
    if isinstance(section, str):
        section = {"fixture": section}
    if not isinstance(section, dict):
        return None
    if section.get("path"):
        return Path(str(section["path"]))
    name = section.get("fixture")
    if not name:
        return None
    try:
        path: Path = resolve(str(name))
    except Exception:  # an unknown fixture: the item's own error says so
        return None
    return path


def _vessel_path(name: str) -> Path:
    from hilbench.vessel.params import resolve_vessel_path

    return resolve_vessel_path(name)


def _propulsion_path(name: str) -> Path:
    from hilbench.vessel.thrusters import PROPULSION_DIR

    p = Path(name)
    named_by_path = p.suffix in (".yaml", ".yml") or len(p.parts) > 1
    return p if named_by_path else PROPULSION_DIR / f"{name}.yaml"


def _sensors_path(name: str) -> Path:
    from hilbench.sensors.config import FIXTURE_DIR

    p = Path(name)
    named_by_path = p.suffix in (".yaml", ".yml") or p.parent != Path(".")
    return p if named_by_path else FIXTURE_DIR / f"{name}.yaml"


def fixture_overrides(case: Any) -> dict[str, Any]:
    """Every fixture value the case overrides (`vessel.overrides`, `sensors.overrides`)."""
    out: dict[str, Any] = {}
    if case.vessel.overrides:
        out["vessel"] = dict(case.vessel.overrides)
    if case.sensors.overrides:
        out["sensors"] = {k: dict(v) for k, v in case.sensors.overrides.items()}
    return out


# -- the control system ---------------------------------------------------------------------


def control_provenance(control: ControlSetup) -> tuple[list[tuple[str, Path]], dict[str, str]]:
    """(files, facts): the module's source file(s) or the files a command names; the
    version of the distribution that ships the module, where there is one."""
    if control.module or control.reference is not None:
        return _module_provenance(control.module or REFERENCE_CLASS)
    if control.command:
        files = [Path(a) for a in control.command if _is_file(a)]
        return [("control command", f) for f in files], {}
    if control.ardupilot is not None and control.ardupilot.binary:
        binary = Path(control.ardupilot.binary)
        return ([("control system", binary)] if binary.is_file() else []), {}
    return [], {}


def _is_file(arg: str) -> bool:
    try:
        return Path(arg).is_file()
    except (OSError, ValueError):
        return False


@lru_cache(maxsize=64)
def _module_provenance(spec: str) -> tuple[list[tuple[str, Path]], dict[str, str]]:
    module_name, _, class_name = spec.partition(":")
    try:
        module = importlib.import_module(module_name)
    except Exception:  # the item's own error reports it; nothing to pin
        return [], {}
    files: list[Path] = []
    if getattr(module, "__file__", None):
        files.append(Path(str(module.__file__)))
    try:
        source = inspect.getsourcefile(getattr(module, class_name))
    except (TypeError, AttributeError):
        source = None
    if source and Path(source) not in files:
        files.append(Path(source))
    facts: dict[str, str] = {}
    top = module_name.split(".")[0]
    dists = _distributions().get(top, [])
    if dists:
        with contextlib.suppress(metadata.PackageNotFoundError):
            facts["distribution"] = f"{dists[0]} {metadata.version(dists[0])}"
    version = getattr(module, "__version__", None)
    if version:
        facts["module_version"] = str(version)
    return [("control system", f) for f in files], facts


@lru_cache(maxsize=1)
def _distributions() -> dict[str, list[str]]:
    return dict(metadata.packages_distributions())


# -- one item --------------------------------------------------------------------------------


def pin_item(record: ItemRecord, case: Any, substitution: dict[str, Any] | None) -> ItemRecord:
    """The record with its files' digests, its overrides and its substitution in its setup."""
    setup = dict(record.setup)
    if substitution:
        setup["substitution"] = substitution
    overrides = fixture_overrides(case)
    if overrides:
        setup["overrides"] = overrides
    control_files, facts = control_provenance(case.control)
    if facts and isinstance(setup.get("control_system"), dict):
        setup["control_system"] = {**setup["control_system"], **facts}
    named = case_files(case.source) + fixture_files(case, setup) + control_files
    files = [file_digest(role, path) for role, path in dict.fromkeys(named)]
    return record.model_copy(update={"setup": setup, "files": files})


# -- the run ----------------------------------------------------------------------------------


def hilbench_identity() -> dict[str, Any]:
    """hilbench's version; from a checkout its commit and whether it had local changes."""
    import hilbench

    root = Path(hilbench.__file__).resolve().parents[1]
    info: dict[str, Any] = {"version": __version__, "location": str(root / "hilbench")}
    if (root / ".git").exists():
        commit = _git(root, "rev-parse", "HEAD")
        if commit:
            info["commit"] = commit
            status = _git(root, "status", "--porcelain", "--untracked-files=no")
            info["dirty"] = None if status is None else bool(status)
            return info
    with contextlib.suppress(metadata.PackageNotFoundError):
        info["installed"] = metadata.version("hilbench")
    return info


def _git(root: Path, *args: str) -> str | None:
    try:
        done = subprocess.run(
            ["git", "-C", str(root), *args],
            capture_output=True,
            text=True,
            timeout=GIT_TIMEOUT,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def worksheet_files(fmea: str | Path | None) -> list[FileDigest]:
    if not fmea:
        return []
    p = Path(fmea)
    files = sorted(p.glob("*.y*ml")) if p.is_dir() else [p]
    return [file_digest("fmea worksheet", f) for f in files]


def run_provenance(
    items: list[ItemRecord], program: str | Path | None, fmea: str | Path | None
) -> dict[str, Any]:
    """The run's configuration control: hilbench, program, worksheet, systems, all files."""
    files: dict[tuple[str, str, str], FileDigest] = {}
    for it in items:
        for f in it.files:
            files.setdefault((f.role, f.path, f.sha256), f)
    systems: dict[str, dict[str, Any]] = {}
    for it in items:
        cs = it.setup.get("control_system")
        if isinstance(cs, dict) and cs.get("name"):
            keep = ("name", "kind", "link", "version", "distribution", "module_version")
            systems.setdefault(str(cs["name"]), {k: cs[k] for k in keep if cs.get(k)})
    out: dict[str, Any] = {
        "hilbench": hilbench_identity(),
        "control_systems": list(systems.values()),
        "files": [f.model_dump() for f in files.values()],
    }
    if program:
        out["program"] = file_digest("program", Path(program)).model_dump()
    sheet = worksheet_files(fmea)
    if sheet:
        out["fmea_worksheet"] = [f.model_dump() for f in sheet]
    return out


def run_substitution(items: list[ItemRecord]) -> dict[str, Any]:
    """The substitution every item ran under (one per run), with the items it skipped."""
    notes = [it.setup.get("substitution") for it in items]
    given = [n for n in notes if isinstance(n, dict)]
    if not given:
        return {}
    out = {k: v for k, v in given[0].items() if k in ("options", "system", "given")}
    skipped = [it.id for it in items if it.status == "skipped" and it.reason.startswith(SKIPPED)]
    out["items"] = len(given)
    out["not_substitutable"] = skipped
    vessel = given[0].get("vessel")  # --vessel: the vehicle every case was put on
    if isinstance(vessel, dict):
        keys = ("vessel", "vessel_name", "propulsion", "sensors", "sensors_given")
        out["vessel"] = {k: vessel[k] for k in keys if k in vessel}
    return out
