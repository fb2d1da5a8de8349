"""The Water Linked DVL server inside hilbench's closed loop with ArduSub's adapter.

The fake autopilot holds the BlueROV2 Heavy's four verticals at 1600 us, so the vehicle
sinks at its heave terminal velocity (test_in_the_sim_loop.py: 0.151 m/s); a fake DVL
driver (as BlueOS's extension) reads the bench's TCP JSON meanwhile. The DVL model's
reports must carry that sinking as vz, at the suite's 4 Hz, and a dropout must stop them.
"""

import socket
import threading
import time

import numpy as np
import pytest
from fake_loop import RATE, fake_loop

from hilbench.ardupilot.dvl_waterlinked import VelocityReport, decode_report
from hilbench.ardupilot.system import ArduSubConfig, ArduSubInTheLoop, WaterLinkedConfig
from hilbench.sensors.config import load_sensor_suite
from hilbench.sensors.faults import SensorFaultSpec
from hilbench.sim.events import ScheduledEvent, Trigger

DURATION = 12.0  # s
DROPOUT_AT = 10.0  # s
W_TERMINAL = 0.151  # m/s, the Heavy's sink at 1600 us (test_in_the_sim_loop.py)


def _reader(sut: ArduSubInTheLoop, lines: list[bytes], stop: threading.Event) -> None:
    """A DVL driver: connect once the server is up, read lines until stopped."""
    while sut.waterlinked is None and not stop.is_set():
        time.sleep(0.01)
    if sut.waterlinked is None:
        return
    with socket.create_connection(sut.waterlinked.server.address, timeout=5.0) as s:
        s.settimeout(0.05)
        buf = b""
        while not stop.is_set():
            try:
                chunk = s.recv(65536)
            except TimeoutError:
                continue
            if not chunk:
                break
            buf += chunk
        lines.extend(buf.splitlines(keepends=True))


def test_a_dvl_driver_reads_the_sinking_heavy_and_the_dropout_silences_it() -> None:
    epoch = load_sensor_suite("bluerov2").utc_epoch.timestamp()
    config = ArduSubConfig(
        mavlink_url=None, waterlinked=WaterLinkedConfig(bind=("127.0.0.1", 0), utc_epoch=epoch)
    )
    dropout = ScheduledEvent(
        name="dvl_dropout",
        kind="sensor_fault",
        trigger=Trigger(at=DROPOUT_AT),
        action=lambda sim, t: sim.parts.sensors.inject("dvl", SensorFaultSpec(kind="dropout"), t),
    )
    loop = fake_loop(
        "bluerov2-heavy",
        "bluerov2",  # the A50 at 4 Hz
        config,
        seed=5,
        seabed_depth=30.0,  # 25 m under the DVL: within the A50's 50 m
        duration=DURATION,
        events=[dropout],
    )
    lines: list[bytes] = []

    def driver(stop: threading.Event) -> None:
        _reader(loop.sut, lines, stop)

    # motors 5-8, the verticals: command +0.25, thrust down
    result, _ = loop.run({4: 1600, 5: 1600, 6: 1600, 7: 1600}, helpers=[driver], linger=0.2)
    assert result.error is None

    reports = [decode_report(line) for line in lines]  # every line decodes strictly
    velocity = [r for r in reports if isinstance(r, VelocityReport)]
    valid_at = [(r.time_of_validity * 1e-6 - epoch) for r in velocity]
    # 4 Hz until the dropout (the reader may miss the first frames while it connects)
    assert 30 <= len(velocity) <= 4 * DROPOUT_AT + 1
    assert max(valid_at) < DROPOUT_AT  # nothing measured after the dropout is sent
    # sampled on the loop's 0.02 s grid: 0.25 s apart on average, each within one step
    assert np.diff(valid_at) == pytest.approx(0.25, abs=1.0 / RATE + 1e-6)
    assert np.mean(np.diff(valid_at)) == pytest.approx(0.25, abs=0.002)
    late = [r for r, t in zip(velocity, valid_at, strict=True) if t > 8.0]
    assert late and all(r.velocity_valid for r in late)
    # the DVL is mounted level: its vz is the heave velocity, within its 2 mm/s noise
    assert np.mean([r.vz for r in late]) == pytest.approx(W_TERMINAL, abs=0.004)
    assert np.mean([abs(r.vx) + abs(r.vy) for r in late]) < 0.01
    # altitude along z: seabed 30 m, DVL 0.12 m below the origin at the sinking depth
    depth = result.log["truth.down"]
    assert all(0 < r.altitude < 30.0 - float(depth.min()) for r in late)
