"""Regenerate docs/img/live-console.png: the live console during a session, in Chromium.

    PYTHONPATH=$PWD python scripts/live_screenshot.py [--out docs/img/live-console.png]

Starts `hilbench run tests/live/live-station.yaml --live` (paced at 4x real time), lets
Minerva hold station for a few seconds, moves the setpoint from the page's form, freezes the
HiPAP with its button, waits for the plots to show it, takes the screenshot and ends the
session. Needs `pip install playwright` and Debian's Chromium (`apt-get install chromium`);
about 40 s.
"""

from __future__ import annotations

import argparse
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "tests" / "live" / "live-station.yaml"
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


def _rows(page: object, n: int, timeout_ms: int = 60_000) -> None:
    page.wait_for_function(  # type: ignore[attr-defined]
        f"() => Number(document.body.dataset.rows || 0) >= {n}", timeout=timeout_ms
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "docs" / "img" / "live-console.png"))
    parser.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    args = parser.parse_args()
    from playwright.sync_api import Error, sync_playwright

    port = _free_port()
    with tempfile.TemporaryDirectory() as tmp:
        argv = [sys.executable, "-m", "hilbench.cli", "run", str(CASE), "--live"]
        argv += ["--port", str(port), "--pace", "4", "--out", str(Path(tmp) / "run")]
        env = {**os.environ, "PYTHONPATH": str(ROOT)}
        proc = subprocess.Popen(argv, cwd=ROOT, env=env)
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=args.chromium, args=BROWSER_ARGS)
                page = browser.new_page(viewport={"width": 1500, "height": 1180})
                deadline = time.monotonic() + 30
                while True:
                    try:
                        page.goto(f"http://127.0.0.1:{port}/")
                        break
                    except Error:
                        if time.monotonic() > deadline:
                            raise
                        time.sleep(0.3)
                _rows(page, 40)  # 4 s: holding station
                page.fill("input[data-path='setpoint.north']", "1.5")
                page.fill("input[data-path='setpoint.east']", "1")
                page.click("button[data-action=move]")
                _rows(page, 120)
                page.click("button[data-action=freeze_hipap]")
                _rows(page, 200)
                out = Path(args.out)
                out.parent.mkdir(parents=True, exist_ok=True)
                page.screenshot(path=str(out), full_page=True)
                print(f"wrote {out}")
                page.click("#end")
                browser.close()
            proc.wait(120)
        finally:
            if proc.poll() is None:
                proc.kill()
    return 0


if __name__ == "__main__":
    sys.exit(main())
