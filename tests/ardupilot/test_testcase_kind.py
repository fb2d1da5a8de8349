"""The system-under-test kind `ardupilot` in the test-case language, end to end.

The schema takes and refuses `control: ardupilot:` at its file and line; a case against the
fake autopilot (tests/ardupilot/fake_autopilot.py, at its `address`) runs through
build_simulation and Simulation.run, its criteria judged as the runner judges them; without
an ArduSub binary the case is skipped with the reason.
"""

import threading
from pathlib import Path
from types import SimpleNamespace

import pytest

from hilbench.ardupilot.system import ArduSubFrame
from hilbench.control.contract import ControlInput, ControlStatus, OperatorCommand
from hilbench.runner.execute import simulate
from hilbench.scenario import evaluate_criteria, parse_expression
from hilbench.scenario.loader import load_testcases, validate_paths
from hilbench.sim.ardupilot_setup import ARDUSUB_ENV, ArduSubUnderTest, defaults_file
from hilbench.sim.build import BuildSkipped, build_simulation
from hilbench.yamlload import InputError

ROOT = Path(__file__).resolve().parents[2]
BASE = """\
id: ardusub-case
vessel: bluerov2-heavy
sensors: bluerov2
environment: {seabed: {depth: 20}}
duration: 10 s
control:
  ardupilot:
    sim_rate_hz: 400
    mode: ALT_HOLD
    arm: true
    parameters: {FS_GCS_ENABLE: 4, EK3_SRC1_VELXY: 6}
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "case.yaml"
    path.write_text(text)
    return path


def problems(tmp_path: Path, text: str) -> list[str]:
    write(tmp_path, text)
    return [str(p).replace(str(tmp_path) + "/", "") for p in validate_paths([tmp_path])]


# -- the schema -------------------------------------------------------------------------------
def test_the_key_is_taken_with_its_defaults(tmp_path: Path) -> None:
    [case] = load_testcases(write(tmp_path, BASE))
    a = case.control.ardupilot
    assert case.control.kind == "ardupilot" and a is not None
    assert (a.binary, a.address, a.frame, a.instance, a.arm) == (
        None,
        None,
        None,  # the ArduSub frame that fits the vessel's propulsion (built later)
        0,
        True,
    )
    assert a.dvl.protocol == "mavlink"
    assert a.parameters == {"FS_GCS_ENABLE": 4.0, "EK3_SRC1_VELXY": 6.0}


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (("sim_rate_hz: 400", "rate: 400"), "8:5: control.ardupilot.rate: unknown key"),
        (("sim_rate_hz: 400", "sim_rate_hz: 20"), "8:18: control.ardupilot.sim_rate_hz: Input"),
        (("mode: ALT_HOLD", "mode: HOVER"), "9:11: control.ardupilot.mode: Input should"),
        (("arm: true", "arm: true\n    frame: quad"), "11:12: control.ardupilot.frame: Input"),
        (("FS_GCS_ENABLE: 4", "fs_gcs: 4"), "11:17: control.ardupilot.parameters: 'fs_gcs': Ardu"),
        (("arm: true", "arm: true\n    binary: a\n    address: {mavlink: 'h:1'}"),
         "8:5: control.ardupilot: give binary or address, not both"),
        (("control:\n", "control:\n  reference: {}\n"), "7:3: control: give exactly one of"),
        (("arm: true", "arm: true\n    address: {mavlink: nohost}"),
         "11:24: control.ardupilot.address.mavlink: 'nohost': expected host:port"),
    ],
)  # fmt: skip
def test_mistakes_are_reported_at_their_line(
    tmp_path: Path, edit: tuple[str, str], expected: str
) -> None:
    old, new = edit
    assert old in BASE
    found = problems(tmp_path, BASE.replace(old, new, 1))
    assert len(found) == 1 and found[0].startswith("case.yaml:" + expected), found


def test_exactly_one_kind_names_ardupilot(tmp_path: Path) -> None:
    [p] = problems(tmp_path, BASE.replace("control:\n", "control:\n  module: 'a.b:C'\n"))
    kinds = "reference, module, command, external, ardupilot, fmu"
    assert f"give exactly one of {kinds} (found module, ardupilot)" in p


@pytest.mark.parametrize(
    ("event", "message"),
    [
        ("{at: 1, command: {mode: idle}}", "mode 'idle' is not an ArduSub mode"),
        ("{at: 1, command: {setpoint: {depth: 5, heading: 90}}}", "no heading setpoint"),
        ("{at: 1, command: {setpoint: {north: 1, depth: 5}}}", "needs north, east and depth"),
        ("{at: 1, link_fault: {kind: latency, params: {extra: 1}}}", "'latency' does not apply"),
    ],
)
def test_what_ardusub_cannot_be_asked_is_refused_at_its_line_without_a_binary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, event: str, message: str
) -> None:
    monkeypatch.delenv(ARDUSUB_ENV, raising=False)
    [case] = load_testcases(write(tmp_path, BASE + f"events:\n  - {event}\n"))
    with pytest.raises(InputError) as err:
        build_simulation(case, 0)
    [p] = err.value.problems
    assert str(p).startswith(f"{tmp_path}/case.yaml:13:") and message in str(p), str(p)


# -- skipped when ArduSub cannot run here -----------------------------------------------------
def test_without_a_binary_the_case_is_skipped_with_the_reason(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(ARDUSUB_ENV, raising=False)
    [case] = load_testcases(write(tmp_path, BASE))
    with pytest.raises(BuildSkipped, match=f"no ArduSub SITL binary configured.*{ARDUSUB_ENV}"):
        build_simulation(case, 0)
    outcome = simulate(case, tmp_path, None, timeout=30.0)  # as `hilbench run` does
    assert outcome.status == "skipped" and "no ArduSub SITL binary" in outcome.reason


def test_a_binary_that_is_not_there_is_a_skip_naming_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv(ARDUSUB_ENV, str(tmp_path / "ardusub"))
    [case] = load_testcases(write(tmp_path, BASE))
    with pytest.raises(BuildSkipped, match=rf"ardusub'? \({ARDUSUB_ENV}\) is not an executable"):
        build_simulation(case, 0)
    plain = tmp_path / "not-executable"
    plain.write_text("")
    [case] = load_testcases(write(tmp_path, BASE.replace("    arm: true", f"    binary: {plain}")))
    with pytest.raises(BuildSkipped, match=r"\(control.ardupilot.binary\) is not an executable"):
        build_simulation(case, 0)


def test_without_pymavlink_the_case_is_skipped(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "pymavlink" else real(name)
    )
    monkeypatch.setenv(ARDUSUB_ENV, "/bin/true")
    [case] = load_testcases(write(tmp_path, BASE))
    with pytest.raises(BuildSkipped, match="need pymavlink"):
        build_simulation(case, 0)


# -- the binary the bench starts --------------------------------------------------------------
def test_a_configured_binary_paces_the_loop_and_gets_the_defaults_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("pymavlink")
    monkeypatch.setenv(ARDUSUB_ENV, "/bin/true")
    text = BASE.replace("    arm: true", "    arm: true\n    instance: 3\n    defaults: [sub.parm]")
    [case] = load_testcases(write(tmp_path, text))
    built = build_simulation(case, 0)
    system = built.simulation.parts.control
    try:
        timing = built.simulation.timing
        assert timing.control_period == timing.step == 1 / 400  # one plant step per frame
        assert system.sut.physics.address[1] == 9002 + 30  # instance 3
        assert system.sut.config.mavlink_url == "tcp:127.0.0.1:5790"
        assert system.sut.config.dvl_url == "tcp:127.0.0.1:5792"
        assert system.sut.config.parameters == {}  # in the defaults file instead
        system.workdir = tmp_path
        cmd = system.command_line((63.46, 10.38, 0.0))
    finally:
        system.close()
    assert cmd[0] == "/bin/true" and cmd[cmd.index("--home") + 1] == "63.4600000,10.3800000,0,0"
    assert cmd[cmd.index("--defaults") + 1] == f"sub.parm,{tmp_path}/hilbench.parm"
    assert (tmp_path / "hilbench.parm").read_text() == (
        "SIM_RATE_HZ 400\nFRAME_CONFIG 2\nFS_GCS_ENABLE 4\nEK3_SRC1_VELXY 6\n"
    )
    assert built.setup["control_system"]["kind"] == "ardupilot"
    # frame left out: the one with the Heavy's eight motors, vectored_6dof (FRAME_CONFIG 2)
    assert system.setup.frame == "vectored_6dof"
    assert defaults_file(system.setup).startswith("SIM_RATE_HZ 400\n")


# -- end to end against the fake autopilot ----------------------------------------------------
RATE = 50  # Hz, the fake's frame rate = sim_rate_hz

FAKE_CASE = """\
id: ardusub-fake
vessel: bluerov2-heavy
sensors: bluerov2
environment: {{seabed: {{depth: 20}}}}
initial: {{depth: 2}}
duration: 12 s
log_period: 0.1 s
control:
  ardupilot:
    address: {{mavlink: "{gcs}", dvl: "{dvl}", json_port: 0}}
    sim_rate_hz: 50
    mode: ALT_HOLD
    arm: true
    parameters: {{FS_GCS_ENABLE: 4}}
events:
  - {{name: depth_target, at: 1 s, command: {{setpoint: {{depth: 3}}}}}}
  - {{name: link_cut, at: 4 s, link_fault: {{kind: disconnect}}}}
criteria:
  - name: ALT_HOLD and armed at start
    expect: eventually(cs.mode == 'ALT_HOLD' and cs.signal.armed == 1, within=3 s)
  - name: no SURFACE for the failsafe's 5 s
    expect: always(cs.mode != 'SURFACE')
    during: [start, link_cut + 4.9 s]
  - name: SURFACE after the GCS failsafe
    expect: eventually(cs.mode == 'SURFACE', within=6.1 s)
    after: link_cut
  - name: the link is cut
    expect: always(link.disconnected == 1)
    after: link_cut
"""


def test_a_case_runs_end_to_end_against_the_fake_autopilot(tmp_path: Path) -> None:
    pytest.importorskip("pymavlink")
    from fake_autopilot import FakeJsonAutopilot, FakeMavlinkAutopilot

    mav = FakeMavlinkAutopilot()
    text = FAKE_CASE.format(gcs=mav.url("gcs"), dvl=mav.url("dvl"))
    [case] = load_testcases(write(tmp_path, text))
    built = build_simulation(case, case.seed)
    system = built.simulation.parts.control
    autopilot = FakeJsonAutopilot(system.sut.physics.address, frame_rate=RATE)
    autopilot.pwm[4:8] = [1600] * 4  # the verticals: +0.25
    stop = threading.Event()
    frames = round(case.duration * RATE) + 2  # start() takes frame 0, each tick one more

    def ardusub() -> None:  # the fake's lockstep loop, its MAVLink side on the same clock
        for n in range(frames):
            autopilot.send(frame_count=n)
            while not autopilot.read_and_follow(timeout=1.0):
                if stop.is_set():
                    return
                autopilot.send(frame_count=n)
            mav.service(n / RATE)

    runner = threading.Thread(target=ardusub)
    runner.start()
    try:
        result = built.simulation.run()
    finally:
        stop.set()
        runner.join(timeout=10.0)
        autopilot.close()
        mav.close()
    assert result.error is None
    verdicts = {c.name: c.verdict for c in evaluate_criteria(case, result.log, result.events)}
    assert set(verdicts.values()) == {"pass"}, verdicts

    log = result.log
    assert log["cmd.thruster.5"].iloc[-1] == pytest.approx(0.25)  # (1600 - 1500) / 400
    assert log["cs.signal.ardupilot.frames"].iloc[-1] == frames  # every frame answered
    # what the bench told the fake: the case's parameter, the DVL's lever arm from the
    # bluerov2 suite, the EKF origin at the suite's origin, the depth target as -alt
    assert mav.params["FS_GCS_ENABLE"] == 4.0 and mav.params["VISO_POS_X"] == pytest.approx(-0.15)
    assert mav.origin == (634_600_000, 103_800_000, 0)
    targets = [m for m in mav.targets if m.get_type() == "SET_POSITION_TARGET_GLOBAL_INT"]
    assert len(targets) > 1 and all(m.alt == pytest.approx(-3.0) for m in targets)  # resent
    assert mav.deltas  # the DVL at 4 Hz over 2-2.6 m of water: bottom lock
    assert log["cs.signal.dvl.sent"].iloc[-1] == len(mav.deltas)
    # every signal the real ArduSub cases judge is one this run logs
    named = set()
    for real in load_testcases(ROOT / "testcases" / "integration" / "ardusub"):
        for c in real.criteria:
            named |= parse_expression(c.expect).signals()
    assert named and named - {"t"} <= set(log.columns), sorted(named - set(log.columns))


# -- the start sequence ------------------------------------------------------------------------
class StubSut:
    """ArduSubInTheLoop's surface as ArduSubUnderTest uses it, recording each frame's commands."""

    def __init__(self) -> None:
        self.configured = False  # ArduSub has sent its first HEARTBEAT
        self.link = SimpleNamespace(signals={})
        self.sent: list[list[tuple[str, object]]] = []

    def exchange(self, truth: object, measurements: object, commands: tuple) -> ArduSubFrame:
        self.sent.append([(c.kind, next(iter(c.payload.values()), None)) for c in commands])
        return ArduSubFrame({}, dt=0.01, frame_count=len(self.sent), restarted=False, lost=0)

    def status(self) -> ControlStatus:
        return ControlStatus()


def test_start_mode_and_arming_are_retried_each_second_until_reported(tmp_path: Path) -> None:
    [case] = load_testcases(write(tmp_path, BASE))
    sut = StubSut()
    system = ArduSubUnderTest(sut, lambda: None, case.control.ardupilot, None, 0.0, {})  # type: ignore[arg-type]
    system.period = 0.01  # as reset() takes it from the control configuration

    def step(t: float, *commands: OperatorCommand) -> list[tuple[str, object]]:
        system.step(ControlInput(t=t, measurements=(), commands=commands))
        return sut.sent[-1]

    depth = OperatorCommand("setpoint", {"depth": 5.0})
    assert step(0.0, depth) == []  # ArduSub not up yet: the test's command is held
    sut.configured = True
    assert step(0.01) == [("mode", "ALT_HOLD"), ("arm", True), ("setpoint", 5.0)]
    assert step(0.5) == []
    assert step(1.01) == [("mode", "ALT_HOLD"), ("arm", True)]  # not reported yet: again
    assert step(1.5, OperatorCommand("mode", {"mode": "dp"})) == [("mode", "dp")]
    assert step(2.01) == [("arm", True)]  # the test's own mode command ended the mode retries
    sut.link.signals.update(armed=1.0)
    assert step(3.02) == [] and step(4.03) == []
