"""`hilbench console`'s duration and `--live`'s usage errors (the console end to end, in a
browser: test_live_browser.py)."""

from __future__ import annotations

import http.client
import json
import socket
from pathlib import Path

from hilbench.cli import EXIT_USAGE, main
from hilbench.live.run import open_ended
from hilbench.scenario import load_testcases
from hilbench.scenario.bounds import DAY

HERE = Path(__file__).parent
ROOT = HERE.parents[1]
PAGE = {"Content-Type": "application/json", "X-Hilbench": "1"}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _post(port: int, path: str, body: dict[str, object]) -> int:
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
    conn.request("POST", path, json.dumps(body), {**PAGE, "Host": f"127.0.0.1:{port}"})
    status = conn.getresponse().status
    conn.close()
    return status


def _rows(port: int) -> int:
    """Rows the session has logged, from its first stream update."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
    conn.request("GET", "/api/stream", headers={"Host": f"127.0.0.1:{port}"})
    r = conn.getresponse()
    line = r.fp.readline()
    conn.close()
    return int(json.loads(line[6:])["status"]["rows"])


def test_open_ended_is_a_day_within_the_bounds() -> None:
    case = load_testcases(HERE / "live-station.yaml")[0]
    assert open_ended(case).duration == DAY
    fine = case.model_copy(update={"step": 0.001, "control_period": 0.1})
    assert open_ended(fine).duration == 20_000  # MAX_STEPS at a 1 ms step
    logged = case.model_copy(update={"step": 0.001, "control_period": 0.001})
    assert open_ended(logged).duration == 1_000  # MAX_LOG_ROWS logged every 1 ms


def test_live_watches_one_item(capsys: object) -> None:
    case = str(HERE / "live-station.yaml")
    assert main(["run", case, case, "--live", "--out", "/nonexistent/never"]) == EXIT_USAGE
    err = capsys.readouterr().err  # type: ignore[attr-defined]
    assert "--live watches one test item at one seed, without -n; 2 test items given" in err
    assert main(["run", case, "--live", "--seeds", "3", "--out", "/nonexistent/x"]) == EXIT_USAGE
    assert main(["run", case, "--live", "--pace", "0", "--out", "/nonexistent/x"]) == EXIT_USAGE
    assert "--pace is in (0, 1000]" in capsys.readouterr().err  # type: ignore[attr-defined]
