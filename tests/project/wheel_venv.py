"""hilbench built as a wheel and installed into a fresh virtual environment outside the
checkout, as a user installs a tool (shared by the tests that run it there)."""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# What the wheel is built from: the package, the shipped data and the packaging files, so
# that nothing else of the checkout (tests, build leftovers) can make the test pass.
SOURCES = ("hilbench", "fixtures", "testcases", "pyproject.toml", "setup.py", "MANIFEST.in")
SOURCES += ("README.md",)


def clean_env(venv: Path | None = None) -> dict[str, str]:
    """The environment a user has: no PYTHONPATH pointing into a checkout; the venv first."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "PYTEST"))}
    env["PYTHONNOUSERSITE"] = "1"
    if venv is not None:
        env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
        env["VIRTUAL_ENV"] = str(venv)
    return env


def build_wheel(work: Path) -> Path:
    """`pip wheel --no-deps` of a copy of the sources; offline when `wheel` is installed."""
    src = work / "src"
    for name in SOURCES:
        origin = ROOT / name
        if origin.is_dir():
            shutil.copytree(origin, src / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(origin, src / name)
    out = work / "wheel"
    offline = ["--no-build-isolation"] if importlib.util.find_spec("wheel") else []
    command = [sys.executable, "-m", "pip", "wheel", "--no-deps", *offline, "-q", "-w", str(out)]
    subprocess.run([*command, str(src)], check=True, env=clean_env(), cwd=work, timeout=300)
    [wheel] = out.glob("hilbench-*.whl")
    return wheel


def install(wheel: Path, venv: Path) -> None:
    """A fresh venv seeing the machine's packages (offline: hilbench's dependencies are
    there), with the wheel installed into it without its dependencies."""
    subprocess.run(
        [sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True, timeout=120
    )
    pip = [str(venv / "bin" / "python"), "-m", "pip", "install", "-q", "--no-deps", str(wheel)]
    subprocess.run(pip, check=True, env=clean_env(venv), timeout=300)


def imported_from(venv: Path, cwd: Path) -> Path:
    """Where the venv's python imports hilbench from, run outside the checkout."""
    code = "import hilbench; print(hilbench.__file__)"
    done = subprocess.run(
        [str(venv / "bin" / "python"), "-c", code],
        check=True, capture_output=True, text=True, env=clean_env(venv), cwd=cwd, timeout=120,
    )  # fmt: skip
    return Path(done.stdout.strip())
