"""A real Dask cluster for the campaign tests: `dask scheduler` and two `dask worker`
processes on 127.0.0.1, started by the tests and stopped after them."""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).parent / "data"


def cli(*args: str, cwd: Path = ROOT, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    """`hilbench ...` from this tree, as a user runs it."""
    return subprocess.run(
        [sys.executable, "-c", "import sys;from hilbench.cli import main;sys.exit(main())", *args],
        cwd=cwd,
        env=env(),
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="session")
def dask_cluster() -> Iterator[str]:
    pytest.importorskip("distributed", reason="the campaign extra: pip install hilbench[campaign]")
    dask = shutil.which("dask")
    if dask is None:
        pytest.skip("no `dask` command (pip install hilbench[campaign])")
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "env": env()}
    procs = [
        subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
            start_new_session=True,
            **quiet,  # type: ignore[call-overload]
        )
    ]
    try:
        from distributed import Client

        deadline = time.monotonic() + 60
        client = None
        while client is None:
            try:
                client = Client(address, timeout=2, set_as_default=False)
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.2)
        worker = [dask, "worker", address, "--nworkers", "1", "--nthreads", "1"]
        worker += ["--no-dashboard", "--host", "127.0.0.1"]
        for _ in range(2):
            procs.append(
                subprocess.Popen(worker, start_new_session=True, **quiet)  # type: ignore[call-overload]
            )
        client.wait_for_workers(2, timeout=60)
        client.close()
        yield address
    finally:
        for p in reversed(procs):
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                continue
        for p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
