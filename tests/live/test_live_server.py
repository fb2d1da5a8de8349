"""The live server: what it refuses from a page it did not serve, what it streams."""

from __future__ import annotations

import http.client
import itertools
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from hilbench.live.server import MAX_BODY, LiveServer
from hilbench.live.session import LiveOptions, LiveSession
from hilbench.scenario import load_testcases
from hilbench.sim.build import build_simulation

HERE = Path(__file__).parent
PAGE = {"Content-Type": "application/json", "X-Hilbench": "1"}


@pytest.fixture(scope="module")
def served() -> Iterator[LiveServer]:
    case = load_testcases(HERE / "live-station.yaml")[0].model_copy(update={"duration": 1.0})
    sim = build_simulation(case, case.seed).simulation
    server = LiveServer(LiveSession(case, sim, LiveOptions(linger=0.0))).start()
    yield server
    server.stop()


def _ask(
    server: LiveServer,
    method: str,
    path: str,
    body: Any = None,
    headers: dict[str, str] | None = None,
    host: str | None = None,
) -> tuple[int, dict[str, Any], dict[str, str]]:
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=10)
    data = body if isinstance(body, bytes) or body is None else json.dumps(body).encode()
    hdrs = {"Host": host or f"127.0.0.1:{server.port}", **(headers or {})}
    conn.request(method, path, body=data, headers=hdrs)
    r = conn.getresponse()
    raw = r.read()
    conn.close()
    text = json.loads(raw) if r.getheader("Content-Type") == "application/json" else {}
    return r.status, text, dict(r.getheaders())


def test_the_page_and_its_files_are_served_with_a_strict_policy(served: LiveServer) -> None:
    status, _, headers = _ask(served, "GET", "/")
    assert status == 200 and headers["Content-Type"].startswith("text/html")
    assert "script-src 'self'" in headers["Content-Security-Policy"]
    assert headers["X-Content-Type-Options"] == "nosniff"
    assert _ask(served, "GET", "/static/uPlot.iife.min.js")[0] == 200
    for path in ("/static/../server.py", "/static/LICENSE.uPlot", "/etc/passwd", "/api/nope"):
        assert _ask(served, "GET", path)[0] == 404, path


def test_info_lists_the_declared_actions(served: LiveServer) -> None:
    status, info, _ = _ask(served, "GET", "/api/info")
    assert status == 200
    assert [m["name"] for m in info["manual"]] == [
        "freeze_hipap", "lose_thruster", "move", "more_current",
    ]  # fmt: skip
    assert info["thrusters"] == ["1", "2", "3", "4", "5"]


def test_another_host_name_is_refused(served: LiveServer) -> None:
    # DNS rebinding: a page at evil.example resolving to 127.0.0.1 sends its own Host
    assert _ask(served, "GET", "/api/info", host=f"evil.example:{served.port}")[0] == 403


@pytest.mark.parametrize(
    ("headers", "status"),
    [
        ({}, 403),  # a form post from another site: no JSON, no X-Hilbench
        ({"Content-Type": "text/plain", "X-Hilbench": "1"}, 403),
        ({**PAGE, "Origin": "http://evil.example"}, 403),
    ],
)
def test_a_post_not_from_the_page_is_refused(
    served: LiveServer, headers: dict[str, str], status: int
) -> None:
    body = {"name": "freeze_hipap", "values": {}}
    assert _ask(served, "POST", "/api/action", body, headers)[0] == status


def test_bad_requests_are_refused_with_a_reason(served: LiveServer) -> None:
    big = json.dumps({"name": "move", "values": {"x": "y" * MAX_BODY}}).encode()
    assert _ask(served, "POST", "/api/action", big, PAGE)[0] == 413
    assert _ask(served, "POST", "/api/action", b"[1, 2]", PAGE)[0] == 400
    assert _ask(served, "POST", "/api/action", b"{not json", PAGE)[0] == 400
    status, answer, _ = _ask(served, "POST", "/api/action", {"name": "rm", "values": {}}, PAGE)
    assert (status, answer["error"]) == (400, "not a manual action of this test case")
    bad = {"name": "move", "values": {"setpoint.north": 1e300}}
    status, answer, _ = _ask(served, "POST", "/api/action", bad, PAGE)
    assert status == 400 and answer["error"].startswith("command.setpoint.north:")
    assert _ask(served, "POST", "/api/control", {"op": "reboot"}, PAGE)[0] == 400


def test_a_declared_action_is_queued(served: LiveServer) -> None:
    good = {"name": "move", "values": {"setpoint.north": 4}}
    status, answer, _ = _ask(served, "POST", "/api/action", good, PAGE)
    assert status == 202 and "next control period" in answer["ok"]
    session = served.session
    fired = session.control_period(session.sim)
    assert [ev.name for ev in fired] == ["move"]


def test_the_stream_sends_updates_as_server_sent_events(served: LiveServer) -> None:
    session = served.session
    session.row({"t": 0.0, "truth.north": 1.5, "sensor.hipap.valid": 1.0}, {"cs.mode": "dp"})
    conn = http.client.HTTPConnection("127.0.0.1", served.port, timeout=10)
    conn.request("GET", "/api/stream", headers={"Host": f"127.0.0.1:{served.port}"})
    r = conn.getresponse()
    assert r.getheader("Content-Type") == "text/event-stream"
    line = r.fp.readline().decode()
    conn.close()
    assert line.startswith("data: ")
    update = json.loads(line[6:])
    assert update["series"]["truth.north"][-1] == 1.5
    assert update["mode"] == "dp" and update["valid"]["hipap"] is True


def test_off_loopback_every_request_needs_the_token() -> None:
    case = load_testcases(HERE / "live-station.yaml")[0].model_copy(update={"duration": 1.0})
    sim = build_simulation(case, case.seed).simulation
    # 127.0.0.1 with a token given stands in for another address (tests bind no other)
    server = LiveServer(LiveSession(case, sim, LiveOptions(token="s3cret", linger=0))).start()
    try:
        assert _ask(server, "GET", "/api/info")[0] == 403
        assert _ask(server, "GET", "/api/info?token=wrong")[0] == 403
        assert _ask(server, "GET", "/api/info?token=s3cret")[0] == 200
        # reached under the machine's name: the token decides, not the Host
        named = f"rov-bench.local:{server.port}"
        assert _ask(server, "GET", "/api/info?token=s3cret", host=named)[0] == 200
        assert _ask(server, "GET", "/api/info", host=named)[0] == 403
        body = {"name": "freeze_hipap", "values": {}}
        assert _ask(server, "POST", "/api/action", body, PAGE)[0] == 403
        with_token = {**PAGE, "X-Hilbench-Token": "s3cret"}
        assert _ask(server, "POST", "/api/action", body, with_token)[0] == 202
        cross = {**with_token, "Origin": "http://evil.example"}
        assert _ask(server, "POST", "/api/action", body, cross)[0] == 403
        assert server.url.endswith("/?token=s3cret")
    finally:
        server.stop()


def test_a_long_session_keeps_a_bounded_thinned_history(monkeypatch: pytest.MonkeyPatch) -> None:
    from hilbench.live import session as live_session

    monkeypatch.setattr(live_session, "MAX_STORED_ROWS", 10)
    case = load_testcases(HERE / "live-station.yaml")[0].model_copy(update={"duration": 1.0})
    sim = build_simulation(case, case.seed).simulation
    session = LiveSession(case, sim, LiveOptions())
    _, cursor, _, generation = session.update(0, 0, 0)
    for k in range(100):
        session.row({"t": float(k), "truth.north": float(k)}, {"cs.mode": "dp"})
    update, cursor, _, generation = session.update(cursor, 0, generation)
    t = update["series"]["t"]
    assert update["reset"] and session.rows == 100
    assert len(t) < 10 and t[0] == 0.0
    steps = {b - a for a, b in itertools.pairwise(t)}
    assert len(steps) == 1  # evenly thinned
    again, *_ = session.update(cursor, 0, generation)
    assert not again["reset"] and again["series"]["t"] == []
