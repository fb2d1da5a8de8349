"""`control: {fmu: ...}` of a test case made into a running system, with its problems at
their lines (hilbench.sim.build calls these; `hilbench validate` reports what they raise)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hilbench.control.contract import ControlConfig
from hilbench.yamlload import InputError

EXTRA = "the FMI extra is not installed: pip install 'hilbench[fmi]' (fmpy, pythonfmu, libcosimpy)"


def fmu_path(case: Any) -> Path:
    """control.fmu: an absolute path, or one relative to the file it is written in."""
    ref = Path(case.control.fmu)
    if ref.is_absolute():
        return ref
    written_in = case.where(("control", "fmu"))[0] or case.source or ""
    base = Path(written_in).resolve().parent if written_in else Path.cwd()
    return base / ref


def make_fmu_control(case: Any) -> tuple[Any, dict[str, Any]]:
    c = case.control
    loc = ("control", "fmu")
    if case.link.kind != "inprocess":
        message = "an FMU is stepped by the bench: link kind inprocess (process: own isolates it)"
        raise InputError([case.problem(("link", "kind"), message)])
    try:
        import fmpy  # noqa: F401
    except ImportError:
        raise InputError([case.problem(loc, EXTRA)]) from None
    from hilbench.fmi.control import FmuError, fmu_control_system

    path = fmu_path(case)
    if not path.is_file():
        raise InputError([case.problem(loc, f"no FMU at {path}")])
    try:
        return fmu_control_system(path, dict(c.variables), dict(c.parameters), c.process, c.timing)
    except FmuError as exc:
        raise InputError([case.problem(loc, str(exc))]) from None


def check_fmu_binding(case: Any, control: Any, config: ControlConfig) -> None:
    """The FMU's variables against the vessel's thrusters and the sensor pack: every
    unknown or unconnected variable an InputError at its line in the case."""
    binding = control.binding(config)
    if binding.problems:
        raise InputError([case.problem(loc, message) for loc, message in binding.problems])
