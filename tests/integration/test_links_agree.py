"""SIL is honest only if the wire changes nothing but round-off: the same test case over
link: inprocess and link: tcp (lockstep) gives the same verdict and nearly the same log."""

from __future__ import annotations

import socket
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hilbench.runner.execute import judge, simulate
from hilbench.scenario import load_testcases

CASE = """
id: twin
vessel: minerva-kirkeby-master
environment: {{seabed: {{depth: 150}}}}
initial: {{north: 0, east: 0, depth: 100, heading: 0}}
duration: 20 s
seed: 3
link: {link}
events:
  - name: dp_on
    at: 0 s
    command: {{mode: dp, setpoint: {{north: 1, east: 0, depth: 100, heading: 0}}}}
criteria:
  - name: moving toward the setpoint
    expect: final(truth.north) > 0.2 m
"""


def _run(tmp_path: Path, link: str, name: str):  # type: ignore[no-untyped-def]
    path = tmp_path / f"{name}.yaml"
    path.write_text(textwrap.dedent(CASE.format(link=link)), encoding="utf-8")
    (case,) = load_testcases(path)
    outcome = simulate(case, tmp_path / name, seed=None, timeout=120.0)
    return outcome, judge(case, outcome)


def test_inprocess_and_tcp_lockstep_give_the_same_verdict_and_log(tmp_path: Path) -> None:
    a_outcome, rec_a = _run(tmp_path, "{kind: inprocess}", "inprocess")
    b_outcome, rec_b = _run(tmp_path, "{kind: tcp, pacing: lockstep}", "tcp")
    assert rec_a.status == rec_b.status == "passed", (rec_a.reason, rec_b.reason)
    # the outcome holds only the criteria's columns; the whole log is the item's file
    a = pd.read_parquet(tmp_path / "inprocess" / a_outcome.log_file)
    b = pd.read_parquet(tmp_path / "tcp" / b_outcome.log_file)
    assert len(a) == len(b)
    for col in ("truth.north", "truth.east", "truth.down", "truth.yaw"):
        # the wire formats carry positions to 1 cm and angles to 0.01 deg: the closed loop
        # may differ by that much, not more
        np.testing.assert_allclose(a[col], b[col], atol=0.05)
    # the thruster commands are quantised by the telegram's 16-bit fields: 1/32767
    np.testing.assert_allclose(a["cmd.thruster.4"], b["cmd.thruster.4"], atol=0.05)


def test_nmea_streams_decode_with_an_independent_parser(tmp_path: Path) -> None:
    pynmea2 = pytest.importorskip("pynmea2")
    receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    receiver.bind(("127.0.0.1", 0))
    receiver.settimeout(0.0)
    receiver.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
    port = receiver.getsockname()[1]
    try:
        _, record = _run(
            tmp_path, f"{{kind: inprocess, options: {{udp_targets: ['127.0.0.1:{port}']}}}}", "nmea"
        )
        sentences: list[str] = []
        while True:
            try:
                data = receiver.recv(65536)
            except BlockingIOError:
                break
            sentences += [s for s in data.decode("ascii").split("\r\n") if s]
    finally:
        receiver.close()
    assert record.status == "passed"
    kinds: dict[str, int] = {}
    for text in sentences:
        msg = pynmea2.parse(text, check=True)  # raises on a bad checksum
        kinds[msg.sentence_type if hasattr(msg, "sentence_type") else type(msg).__name__] = (
            kinds.get(getattr(msg, "sentence_type", ""), 0) + 1
        )
        if isinstance(msg, pynmea2.types.talker.GGA):
            # the ship sits on the geodetic origin of the Minerva fixture, 63.46 N 10.38 E
            assert msg.latitude == pytest.approx(63.46, abs=1e-4)
            assert msg.longitude == pytest.approx(10.38, abs=1e-4)
    for kind in ("GGA", "RMC", "ZDA", "HDT"):
        assert kinds.get(kind, 0) >= 15, kinds  # 1 Hz over 20 s
    assert any(s.startswith("$PSIMSSB") for s in sentences)
