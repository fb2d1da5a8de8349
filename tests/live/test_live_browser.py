"""The live console in a real browser: Debian's Chromium driven by Playwright.

An open-ended session on tests/live/live-station.yaml is started with `hilbench console`
(`hilbench run --live` is the same run with the case's own duration); the test watches the
plots grow, freezes the HiPAP with its button, ends the session with End, and finds the
fault in the item's log, its record and its report, and the session in the recorded case.
About 20-30 s.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pandas as pd
import pytest
import yaml

from hilbench.scenario.bounds import DAY

sync_api = pytest.importorskip("playwright.sync_api", reason="pip install playwright")
CHROMIUM = os.environ.get("HILBENCH_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
if not Path(CHROMIUM).is_file():
    pytest.skip("no Chromium (apt-get install chromium)", allow_module_level=True)

HERE = Path(__file__).parent
ROOT = HERE.parents[1]
BROWSER_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def live_run(tmp_path: Path) -> Iterator[tuple[subprocess.Popen[str], str, Path]]:
    port = _free_port()
    out = tmp_path / "run"
    argv = [sys.executable, "-m", "hilbench.cli", "console", str(HERE / "live-station.yaml")]
    argv += ["--port", str(port), "--pace", "3", "--out", str(out)]
    argv += ["--record-case", str(tmp_path / "session.yaml")]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(argv, cwd=ROOT, env=env, stdout=subprocess.PIPE, text=True)
    try:
        yield proc, f"http://127.0.0.1:{port}/", out
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(10)


def _open(page: sync_api.Page, url: str) -> None:
    deadline = time.monotonic() + 30  # the run builds its simulation first
    while True:
        try:
            page.goto(url)
            return
        except sync_api.Error:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.3)


def test_a_fault_injected_from_the_page_is_in_the_log_and_the_report(
    live_run: tuple[subprocess.Popen[str], str, Path], tmp_path: Path
) -> None:
    proc, url, out = live_run
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=BROWSER_ARGS)
        try:
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            _open(page, url)
            page.wait_for_function(
                "() => Number(document.body.dataset.rows || 0) > 10", timeout=30_000
            )
            points = "window.hilbenchLive.plots.position.u.data[0].length"
            before = page.evaluate(f"() => {points}")
            grown = f"() => {points} > {before} + 5"
            page.wait_for_function(grown, timeout=10_000)  # the plots grow
            assert page.inner_text("#case-id") == "live-station"
            assert page.locator("#sensors .chip").count() == 5
            page.click("button[data-action=freeze_hipap]")
            page.wait_for_selector("#events li[data-name=freeze_hipap]", timeout=10_000)
            fired = page.inner_text("#events li[data-name=freeze_hipap]")
            page.click("#end")
            page.wait_for_selector("body[data-state=ended]", timeout=15_000)
            assert errors == []
        finally:
            browser.close()
    stdout, _ = proc.communicate(timeout=60)
    assert proc.returncode in (0, 1), stdout
    t_fault = float(fired.split(" s")[0])
    record = json.loads((out / "record.json").read_text())
    (item,) = record["items"]
    events = {e["name"]: e for e in item["events"]}
    assert events["freeze_hipap"]["t"] == pytest.approx(t_fault, abs=0.01)
    assert "operator_end" in events
    log = pd.read_parquet(out / item["log_file"])
    frozen = log[log["sensor.hipap.fault"] > 0]
    assert not frozen.empty and frozen["t"].iloc[0] == pytest.approx(t_fault, abs=0.11)
    report = (out / "index.html").read_text()
    assert "freeze_hipap" in report and "freeze on hipap" in report
    assert "session recorded as" in stdout
    assert item["sim_time"] < 30.0  # ended by hand, before the case's own 30 s
    recorded = yaml.safe_load((tmp_path / "session.yaml").read_text())
    assert recorded["duration"] == DAY  # the open-ended session's: the replay steps the same
    assert [e["name"] for e in recorded["events"]][-2:] == ["freeze_hipap", "operator_end"]
    assert recorded["events"][-1] == {
        "name": "operator_end",
        "at": item["sim_time"],
        "delay": 0.0,
        "edge": "rising",
        "once": True,
        "end": True,
    }
