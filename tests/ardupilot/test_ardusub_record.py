"""ArduSub's own account of a run (STATUSTEXT, mode/arm history, EKF status, parameters as
sent) in the item's record, in the published schema, and in the HTML report."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("pymavlink")

from fake_autopilot import FakeMavlinkAutopilot

from hilbench.ardupilot.mavlink_link import MavlinkLink
from hilbench.report import write_report
from hilbench.runner.record import ArduSubRecord, ItemRecord, RunRecord


def _ardusub_history() -> dict[str, object]:
    """A link's history after a boot, a refused-then-accepted arm, a mode change."""
    fake = FakeMavlinkAutopilot(boot_time=0.5)
    link = MavlinkLink(fake.url("gcs"))
    try:
        for k in range(150):  # 3 s at 50 Hz
            t = k * 0.02
            if k == 60:
                link.set_parameter("BARO_SPEC_GRAV", 1.024)
                link.set_mode("ALT_HOLD")
                link.arm()
            link.tick(t)
            fake.service(t)
        fake._say(4, 'PreArm: <EKF> & "not" healthy')  # markup must arrive escaped
        link.tick(3.0)
        fake.service(3.0)
        link.poll()
        return link.history()
    finally:
        link.close()
        fake.close()


def test_the_history_is_an_ardusub_record_and_shows_in_the_report(tmp_path: Path) -> None:
    history = _ardusub_history()
    record = ArduSubRecord.model_validate(history)
    assert [h["system_status"] for h in record.heartbeats][:2] == [1, 3]  # BOOT, STANDBY
    assert record.heartbeats[-1]["mode"] == "ALT_HOLD" and record.heartbeats[-1]["armed"]
    assert any(m["text"] == "ArduPilot Ready" for m in record.statustexts)
    assert record.parameters_sent == [
        {"t": pytest.approx(1.18), "name": "BARO_SPEC_GRAV", "value": pytest.approx(1.024),
         "echo": pytest.approx(1.024)}
    ]  # fmt: skip
    assert [c["command"] for c in record.commands_sent] == ["mode ALT_HOLD", "arm"]

    item = ItemRecord(
        id="ardusub-case",
        status="passed",
        setup={"control_system": {"name": "ArduSub SITL", "kind": "ardupilot", "ardusub": history}},
    )
    other = ItemRecord(id="reference-case", status="passed", setup={"control_system": "reference"})
    run = RunRecord(run_id="r1", started="2026-12-20T08:00:00Z", items=[item, other])
    (tmp_path / "record.json").write_text(run.model_dump_json(), encoding="utf-8")
    html = write_report(tmp_path).read_text(encoding="utf-8")
    assert html.count("<h4>ArduSub</h4>") == 1  # the ArduSub item only
    assert "ArduPilot Ready" in html and "BOOT" in html and "ALT_HOLD" in html
    assert "PreArm: &lt;EKF&gt; &amp; &#34;not&#34; healthy" in html
    assert "BARO_SPEC_GRAV" in html
