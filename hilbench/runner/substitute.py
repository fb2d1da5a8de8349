"""Any program against any system: `hilbench run PATH --control / --control-command / --link`.

One substitution replaces the control system (and, with `--link`, the link) of every case of
the program, so that the shipped program runs against a user's system without one wrapper
YAML per case. The rule for what can be substituted (docs/control.md, *Running a program
against your system*):

- the control system of a case is replaced when it is a general one (`reference`, `module`,
  `command` or `external`); a case on ArduSub's SITL (`control: ardupilot`) tests that
  system and its own MAVLink link, and is SKIPPED with the reason;
- the link of a case written for the default in-process link is replaced by `--link`; a case
  written for `tcp` or `serial` tests that link, and is SKIPPED when `--link` names another;
- `--control-command` needs a link to reach its process: an in-process case runs over `tcp`
  unless `--link serial` is given;
- `--vessel NAME` puts every case on that vessel, its propulsion and its sensor pack
  (hilbench.scenario.onvessel: applied as the cases load, before their matrices expand);
  a case whose `requires:` the vehicle does not meet is SKIPPED with the reason, with or
  without a substitution.

Named shipped programs (`hilbench:fmea`) are resolved here too, through one function.
"""

from __future__ import annotations

import importlib
import os
import re
import shlex
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hilbench.scenario.setup import FIXTURE_NAME, MODULE_CLASS, ControlSetup, LinkSetup

LINK_KINDS = ("inprocess", "tcp", "serial")
PATH_FORM = re.compile(r"^(?P<file>.+\.py):(?P<cls>[A-Za-z_][A-Za-z0-9_]*)$")


PRECONDITION = "precondition not met: "  # the start of every skip reason from `requires:`


class SubstitutionError(Exception):
    """A usage error in --control, --control-command or --link (exit 2)."""


@dataclass(frozen=True)
class Substitution:
    """What replaces every case's control system and link; all None: nothing replaced."""

    control: str | None = None  # package.module:Class, importable (path form resolved)
    given: str | None = None  # --control as the user wrote it
    command: tuple[str, ...] | None = None
    link: str | None = None
    vessel: str | None = None  # a vessel fixture name (the cases load on it)
    sensors: str | None = None  # a sensor pack name (every case uses it)

    @property
    def active(self) -> bool:
        return bool(self.control or self.command or self.link or self.vessel or self.sensors)

    @property
    def replaces_control(self) -> bool:
        return bool(self.control or self.command)

    def options_text(self) -> str:
        """The options as a user types them, for the record."""
        parts = []
        if self.given:
            parts.append(f"--control {self.given}")
        if self.command:
            parts.append(f"--control-command {shlex.quote(shlex.join(self.command))}")
        if self.link:
            parts.append(f"--link {self.link}")
        if self.vessel:
            parts.append(f"--vessel {self.vessel}")
        if self.sensors:
            parts.append(f"--sensors {self.sensors}")
        return " ".join(parts)


def parse_substitution(
    control: str | None,
    command: str | None,
    link: str | None,
    vessel: str | None = None,
    sensors: str | None = None,
) -> Substitution:
    """The options checked and the path form resolved (its folder put on sys.path and on
    PYTHONPATH, so that a control process of a tcp or serial link finds it too).

    Raises SubstitutionError with a message for the user."""
    if control and command:
        raise SubstitutionError("--control and --control-command: give one of the two")
    if link is not None and link not in LINK_KINDS:
        raise SubstitutionError(f"--link {link!r}: expected one of {', '.join(LINK_KINDS)}")
    argv: tuple[str, ...] | None = None
    if command is not None:
        argv = _command_argv(command)
        if link == "inprocess":
            raise SubstitutionError(
                "--control-command runs the system as its own process: it needs --link tcp "
                "or serial (default tcp), not inprocess"
            )
    if vessel is not None and not re.match(FIXTURE_NAME, vessel):
        raise SubstitutionError(
            f"--vessel {vessel!r}: expected a vessel fixture name (found in the project's "
            "fixtures/vessels/ or hilbench's), such as bluerov2"
        )
    if sensors is not None and not re.match(FIXTURE_NAME, sensors):
        raise SubstitutionError(
            f"--sensors {sensors!r}: expected a sensor pack fixture name (found in the "
            "project's fixtures/sensors/ or hilbench's), such as bluerov2-ugps"
        )
    module = resolve_control_spec(control) if control else None
    return Substitution(
        control=module, given=control, command=argv, link=link, vessel=vessel, sensors=sensors
    )


def _command_argv(command: str) -> tuple[str, ...]:
    try:
        argv = tuple(shlex.split(command))
    except ValueError as exc:  # an unclosed quote
        raise SubstitutionError(f"--control-command {command!r}: {exc}") from None
    if not argv:
        raise SubstitutionError("--control-command: empty command")
    return argv


def resolve_control_spec(spec: str) -> str:
    """`package.module:Class`, or `path/to/file.py:Class` made importable.

    The path form imports the file under its package's dotted name when its folder holds an
    `__init__.py` (so relative imports inside the package work), else under its own name;
    that folder is put first on sys.path: a file the user names explicitly wins over a
    module of the same name elsewhere."""
    if re.match(MODULE_CLASS, spec):
        return spec
    m = PATH_FORM.match(spec)
    if m is None:
        raise SubstitutionError(
            f"--control {spec!r}: expected package.module:Class (importable: installed, on "
            "PYTHONPATH or in the current folder) or path/to/file.py:Class"
        )
    file = Path(m["file"]).resolve()
    if not file.is_file():
        raise SubstitutionError(f"--control {spec!r}: no such file {m['file']}")
    root, dotted = _import_root(file)
    _put_on_path(root)
    return f"{dotted}:{m['cls']}"


def _import_root(file: Path) -> tuple[Path, str]:
    """The folder to import from and the module's dotted name (up through the packages)."""
    parts = [file.stem]
    folder = file.parent
    while (folder / "__init__.py").is_file() and folder.parent != folder:
        parts.insert(0, folder.name)
        folder = folder.parent
    return folder, ".".join(parts)


def _put_on_path(folder: Path) -> None:
    text = str(folder)
    if text not in sys.path:
        sys.path.insert(0, text)
    # the control process of a tcp or serial link (hilbench control --system ...) inherits it
    current = os.environ.get("PYTHONPATH", "")
    if text not in current.split(os.pathsep):
        os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (text, current) if p)


def check_substitution(sub: Substitution) -> list[str]:
    """Problems that would make every item an ERROR: found once, before anything runs."""
    if sub.control:
        return _module_problems(sub.control, sub.given or sub.control)
    if sub.command:
        exe = sub.command[0]
        if shutil.which(exe) is None and not Path(exe).is_file():
            return [f"--control-command: {exe!r} is not a file or a command on PATH"]
    return []


def _module_problems(spec: str, given: str) -> list[str]:
    module_name, _, class_name = spec.partition(":")
    if os.getcwd() not in sys.path:  # as a case's `control: module:` is found (sim/build.py)
        sys.path.append(os.getcwd())
    try:
        module = importlib.import_module(module_name)
    except Exception as exc:  # ImportError, or the module's own code raising on import
        return [
            f"--control {given}: cannot import {module_name!r}: {type(exc).__name__}: {exc} "
            "(the module must be installed, on PYTHONPATH or in the current folder; or give "
            "path/to/file.py:Class)"
        ]
    cls = getattr(module, class_name, None)
    if cls is None:
        found = getattr(module, "__file__", module_name)
        return [f"--control {given}: {found} has no {class_name!r}"]
    if not (callable(getattr(cls, "reset", None)) and callable(getattr(cls, "step", None))):
        return [f"--control {given}: {class_name} has no reset(config) and step(input) methods"]
    return []


def substitute_case(case: Any, sub: Substitution) -> tuple[Any, dict[str, Any] | None, str]:
    """(the case as it runs, the note for its setup, a skip reason or "").

    The case keeps its file, marks and id: a problem in it still points at its line. A case
    whose `requires:` its vehicle does not meet is skipped with that reason."""
    precondition = f"{PRECONDITION}{case.unmet}" if getattr(case, "unmet", "") else ""
    if not sub.active:
        return case, None, precondition
    control, link = case.control, case.link
    note = _note(case, sub)
    if precondition:
        return case, note, precondition
    if control.ardupilot is not None:
        reason = (
            "not substitutable: the case tests ArduSub's SITL (control: ardupilot) over its "
            f"own MAVLink link; {sub.options_text()} does not apply"
        )
        return case, note, reason
    kind = _link_kind(link.kind, sub)
    if kind != link.kind and link.kind != "inprocess":
        reason = (
            f"not substitutable: the case tests the {link.kind} link (link.kind: {link.kind}); "
            f"--link {sub.link} would replace what it tests"
        )
        return case, note, reason
    update: dict[str, Any] = {}
    if sub.replaces_control:
        update["control"] = _control(sub)
    if kind != link.kind or sub.replaces_control:
        update["link"] = _link(link, kind, sub)
    note["link"] = kind
    return case.model_copy(update=update), note, ""


def _link_kind(case_kind: str, sub: Substitution) -> str:
    if sub.link:
        return sub.link
    if sub.command and case_kind == "inprocess":
        return "tcp"  # a process needs a link; tcp is the SIL one (docs/protocol.md)
    return case_kind


def _control(sub: Substitution) -> ControlSetup:
    # the case's parameters belong to the system it names, not to the one that replaces it
    if sub.control:
        return ControlSetup(module=sub.control)
    return ControlSetup(command=list(sub.command or ()))


def _link(link: LinkSetup, kind: str, sub: Substitution) -> LinkSetup:
    options = dict(link.options)
    if sub.replaces_control:  # the case's own control process is not the one that runs
        options.pop("control_command", None)
    if kind == "serial" and link.kind != "serial":
        options.setdefault("serial_device", "pty")  # a pseudo-terminal pair, as HIL without a cable
    return LinkSetup(kind=kind, pacing=link.pacing, options=options)  # type: ignore[arg-type]


def _note(case: Any, sub: Substitution) -> dict[str, Any]:
    """How this item's system was substituted, for its setup in the record and report."""
    c = case.control
    note: dict[str, Any] = {"options": sub.options_text()}
    if getattr(case, "on_vessel", None):
        note["vessel"] = case.on_vessel
    if sub.control:
        note["system"] = sub.control
        if sub.given and sub.given != sub.control:
            note["given"] = sub.given
    elif sub.command:
        note["system"] = shlex.join(sub.command)
    if sub.replaces_control:
        note["replaced_system"] = _system_text(c)
        params = c.reference if c.reference is not None else c.parameters
        if params:
            note["replaced_parameters"] = params
    note["case_link"] = case.link.kind
    return note


def _system_text(c: ControlSetup) -> str:
    if c.module:
        return f"module {c.module}"
    if c.command:
        return f"command {shlex.join(c.command)}"
    if c.external is not None:
        return f"external {c.external.name}"
    if c.ardupilot is not None:
        return "ArduSub SITL"
    if c.fmu is not None:
        return f"FMU {c.fmu}"
    return "hilbench reference DP"


def substitution_from_options(getoption: Any) -> Substitution:
    """The substitution a pytest run was given (--hilbench-control, ...); every process
    (xdist workers too) resolves the path form itself."""
    return parse_substitution(
        getoption("--hilbench-control"),
        getoption("--hilbench-control-command"),
        getoption("--hilbench-link"),
        getoption("--hilbench-vessel"),
        getoption("--hilbench-sensors"),
    )


# -- named shipped programs ----------------------------------------------------------------

SHIPPED_PROGRAMS = {
    "all": "",
    "fmea": "fmea",
    "functional": "functional",
    "performance": "performance",
    "integration": "integration",
}
PROGRAM_PREFIX = "hilbench:"


def shipped_root() -> Path:
    """Where the shipped test program and fixtures lie: package data in a wheel, the
    checkout beside the package otherwise (hilbench.project.shipped)."""
    from hilbench.project import shipped_root as root

    return root()


def shipped_program_path(name: str) -> Path:
    """`fmea` -> the shipped testcases/fmea/ folder (`all`: every shipped test case)."""
    if name not in SHIPPED_PROGRAMS:
        known = ", ".join(PROGRAM_PREFIX + n for n in SHIPPED_PROGRAMS)
        raise SubstitutionError(f"{PROGRAM_PREFIX}{name}: no such shipped program; known: {known}")
    path = shipped_root() / "testcases" / SHIPPED_PROGRAMS[name]
    if not path.is_dir():
        raise SubstitutionError(f"{PROGRAM_PREFIX}{name}: not found in this install ({path})")
    return path


def shipped_worksheet() -> Path | None:
    """The FMEA worksheet the shipped program traces to (fixtures/fmea/)."""
    path = shipped_root() / "fixtures" / "fmea"
    return path if path.is_dir() else None


def is_program_name(text: str) -> bool:
    return text.startswith(PROGRAM_PREFIX) and not Path(text).exists()


def resolve_program_paths(paths: list[str]) -> list[str]:
    """Paths as given, with every `hilbench:NAME` replaced by its folder."""
    return [
        str(shipped_program_path(p[len(PROGRAM_PREFIX) :])) if is_program_name(p) else p
        for p in paths
    ]
