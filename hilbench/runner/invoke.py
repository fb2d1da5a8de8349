"""The pytest command line that runs a test program, shared by `hilbench run` and `qualify`."""

from __future__ import annotations

import importlib.util
from pathlib import Path

# A crashed worker costs one item (the one it ran); the rest go to a fresh worker. xdist's
# default (4 per worker) would leave a program with many crashing items half run.
MAX_WORKER_RESTARTS = 1_000_000


def has_xdist() -> bool:
    return importlib.util.find_spec("xdist") is not None


def parallel_problem(n: str | None) -> str | None:
    """Why `-n` cannot run here (pytest-xdist missing from a hand-made install), or None."""
    if n and n != "0" and not has_xdist():
        return "-n needs pytest-xdist, a dependency of hilbench: pip install pytest-xdist"
    return None


def program_argv(
    paths: list[str],
    out: Path,
    *,
    k: str | None = None,
    m: str | None = None,
    n: str | None = None,
    timeout: float | None = None,
) -> list[str]:
    """pytest arguments that collect every given YAML file and write one run directory.

    The project's own pytest settings (addopts, testpaths) are cleared so that only the given
    paths run, whatever folder the user runs from. With workers, a crashed one is replaced
    as often as it takes (each crash costs only the item it ran)."""
    argv = [*paths, "--hilbench-collect-all", "--hilbench-out", str(out)]
    argv += ["--rootdir", str(Path.cwd()), "-o", "addopts=", "-o", "testpaths=", "-q"]
    # pytest-benchmark, where installed, warns once per worker that xdist disables it; a
    # run of test cases has no benchmarks to disable
    argv += ["-p", "no:benchmark"]
    # installed from a wheel, hilbench is imported before pytest loads its plugin entry point;
    # its modules are not test files, so the assertion-rewrite warning says nothing to a user
    argv += ["-W", "ignore::pytest.PytestAssertRewriteWarning"]
    if n and n != "0":
        argv += ["-n", str(n), "--max-worker-restart", str(MAX_WORKER_RESTARTS)]
    for flag, value in (("-k", k), ("-m", m)):
        if value:
            argv += [flag, str(value)]
    if timeout is not None:
        argv += ["--hilbench-timeout", str(timeout)]
    return argv


def substitution_argv(
    control: str | None,
    control_command: str | None,
    link: str | None,
    *,
    verbose: bool = False,
    vessel: str | None = None,
    sensors: str | None = None,
) -> list[str]:
    """The plugin's options for `hilbench run --control/--control-command/--link/--vessel/
    --sensors/-v`."""
    argv: list[str] = []
    for flag, value in (
        ("--hilbench-control", control),
        ("--hilbench-control-command", control_command),
        ("--hilbench-link", link),
        ("--hilbench-vessel", vessel),
        ("--hilbench-sensors", sensors),
    ):
        if value is not None:
            argv.append(f"{flag}={value}")  # one token: a command may start with '-'
    if verbose:  # hilbench's item lines instead of pytest's letters and percentages
        argv += ["--hilbench-verbose", "-o", "console_output_style=classic"]
    return argv
