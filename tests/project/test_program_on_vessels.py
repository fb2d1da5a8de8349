"""The shipped program on other vessels (`hilbench run ... --vessel NAME`, docs/vehicles.md):
every item passes or is SKIPPED with a stated precondition; none fails or errs because the
case was written for Minerva.

BlueROV2 runs the whole program twice: on its own sensor pack (bluerov2: no absolute
position reference, so the DP cases skip and what runs is cheap) and with a USBL
(`--sensors bluerov2-ugps`, a Water Linked UGPS G2), where the DP cases run against the
reference system's BlueROV2 tuning and the ones a BlueROV2 cannot meet skip with their
written `because:` (docs/vehicles.md). SF 30k runs every item whose precondition,
matrix or criterion is drawn from the vehicle (the skipped ones cost nothing): the whole
program on SF 30k takes about 14 min at -n 2 on the CI machine, over the budget of a unit
test; it is the nightly `hilbench run testcases/functional testcases/fmea
testcases/performance --vessel sf30k-berg` (docs/vehicles.md has its last result).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from hilbench.runner.substitute import PRECONDITION

ROOT = Path(__file__).resolve().parents[2]
PROGRAM = [str(ROOT / "testcases" / p) for p in ("functional", "fmea", "performance")]

# SF 30k: the cases drawn from the vehicle (a thruster matrix; a capability and a fragment
# over the horizontal thrusters) and those skipped by a precondition. (link-silent's
# fragment over every thruster runs on BlueROV2.)
SF30K_ITEMS = " or ".join(
    [
        "thruster-loss-vertical",  # matrix from the vessel's vertical thrusters: 5, 6
        "current-excess",  # 1.635 x the top sway speed; any horizontal thruster
        "fmea-thruster-loss",  # skipped: SF 30k's layout is redundant (...)
        "lawnmower",  # skipped: Minerva's manoeuvres (...)
        "setpoint-step",
        "tms-line-speed",
        "heavy-vehicle",
        "buoyancy-feedforward",
        "thesis-5-4",
    ]
)


def run_on(
    vessel: str, tmp_path: Path, k: str | None = None, sensors: str | None = None
) -> list[dict[str, object]]:
    out = tmp_path / (vessel + (f"+{sensors}" if sensors else ""))
    argv = [sys.executable, "-m", "hilbench.cli", "run", *PROGRAM, "--vessel", vessel]
    if sensors:
        argv += ["--sensors", sensors]
    argv += ["--out", str(out), "--hilbench-no-report", "-p", "no:cacheprovider"]
    if k:
        argv[argv.index("--vessel") : argv.index("--vessel")] = ["-k", k]
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    }
    done = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    record = out / "record.json"
    assert record.is_file(), done.stdout[-3000:] + done.stderr[-3000:]
    items: list[dict[str, object]] = json.loads(record.read_text())["items"]
    return items


def check(items: list[dict[str, object]], vessel: str) -> None:
    bad = [(i["id"], i["status"], i.get("reason")) for i in items if i["status"] != "passed"]
    bad = [b for b in bad if b[1] != "skipped"]
    assert not bad, f"on {vessel}: {bad}"
    for i in items:
        if i["status"] == "skipped":
            reason = str(i.get("reason") or "")
            assert reason.startswith(PRECONDITION) and len(reason) > len(PRECONDITION) + 10, i
        # every item ran on the vessel it was given, not the one its case names
        setup = i.get("setup") or {}
        assert isinstance(setup, dict)
        if i["status"] == "passed":
            assert setup["vessel"]["name"] == vessel, (i["id"], setup.get("vessel"))


def test_the_whole_program_on_bluerov2(tmp_path: Path) -> None:
    items = run_on("bluerov2", tmp_path)
    check(items, "bluerov2")
    by_id = {i["id"]: i for i in items}
    assert by_id["fmea-link-silent"]["status"] == "passed"  # the bench's watchdog, any vessel
    assert by_id["fmea-hipap-lost"]["reason"] == (
        PRECONDITION + "needs a HiPAP; sensor pack bluerov2 has: pressure, imu, dvl"
    )
    assert len(items) > 60  # the whole program: every item recorded


# what the USBL pack lets run on a BlueROV2: DP station keeping, the sensor and link faults,
# the vertical thruster losses (docs/vehicles.md has the table)
BLUEROV2_UGPS_RUN = {
    "station-keeping-calm",
    "depth-change",
    "dp-after-slack-water",
    "fmea-hipap-lost",
    "fmea-hipap-wild-points",
    "fmea-dvl-bias",
    "fmea-gps-lost",
    "fmea-link-silent",
    "fmea-thruster-loss-vertical[thruster=5]",
    "fmea-thruster-loss-vertical[thruster=6]",
}


def test_the_whole_program_on_bluerov2_with_a_usbl(tmp_path: Path) -> None:
    items = run_on("bluerov2", tmp_path, sensors="bluerov2-ugps")
    check(items, "bluerov2")
    by_id = {i["id"]: i for i in items}
    passed = {i["id"] for i in items if i["status"] == "passed"}
    assert passed >= BLUEROV2_UGPS_RUN, BLUEROV2_UGPS_RUN - passed
    assert len(passed) >= 20, sorted(passed)  # a meaningful part of the program ran
    # the sensor pack given, recorded with the vessel in every item's substitution
    setup = by_id["station-keeping-calm"]["setup"]
    assert isinstance(setup, dict)
    note = setup["substitution"]["vessel"]
    assert note["sensors"] == "bluerov2-ugps" and note["sensors_given"] == "bluerov2-ugps"
    assert "--sensors bluerov2-ugps" in setup["substitution"]["options"]
    # a skip for what the vehicle cannot do says why, from the case's `because:`
    assert "capsizes" in str(by_id["current-station-keeping"]["reason"])


def test_sensors_option_replaces_the_pack_and_says_so() -> None:
    from hilbench.runner.substitute import SubstitutionError, parse_substitution
    from hilbench.scenario import load_testcases

    case = ROOT / "testcases" / "fmea" / "hipap-lost.yaml"
    (item,) = load_testcases(case, sensors="bluerov2-ugps")  # on its own vessel, Minerva
    assert item.on_vessel["vessel_name"].startswith("minerva")
    assert item.on_vessel["sensors"] == "bluerov2-ugps"
    assert "dropped" not in item.on_vessel  # the pack has a hipap: its override is kept
    (item,) = load_testcases(case, vessel="bluerov2", sensors="bluerov2-ugps")
    assert item.on_vessel["sensors"] == "bluerov2-ugps" and not item.unmet
    (item,) = load_testcases(case, vessel="bluerov2")
    assert item.unmet.startswith("needs a HiPAP")  # bluerov2's own pack: no USBL
    try:
        parse_substitution(None, None, None, "bluerov2", "../sensors/x")
    except SubstitutionError as exc:
        assert "--sensors" in str(exc)
    else:
        raise AssertionError("a path as --sensors was accepted")


def test_bluerov2_tuning_is_chosen_by_name_and_leaves_the_others() -> None:
    from hilbench.control.reference.config import config_from_parameters, tuning_for_model

    assert tuning_for_model("bluerov2") == "bluerov2"
    assert tuning_for_model("minerva-kirkeby-master") == "minerva"
    assert tuning_for_model("sf30k-berg") == "sf30k"
    b2 = config_from_parameters({}, "bluerov2")
    minerva = config_from_parameters({}, "minerva-kirkeby-master")
    assert minerva.alarms.failure_min_impulse == 50.0  # Minerva's evidence, in N s, as before
    # the same 0.16 s of bollard thrust: 50 N s of a 317 N thruster, of a 51 N T200
    assert abs(b2.alarms.failure_min_impulse / 51.5 - 50.0 / 317.5) < 0.005
    assert max(b2.controller.integral_limit[:3]) < 129.0  # within the bollard thrust


def test_the_vehicle_drawn_items_on_sf30k(tmp_path: Path) -> None:
    items = run_on("sf30k-berg", tmp_path, k=SF30K_ITEMS)
    check(items, "sf30k-berg")
    by_id = {i["id"]: i for i in items}
    # the matrix drawn from SF 30k's vertical thrusters, not Minerva's 2 and 3
    assert {
        "fmea-thruster-loss-vertical[thruster=5]",
        "fmea-thruster-loss-vertical[thruster=6]",
    } <= set(by_id)
    assert by_id["fmea-current-excess"]["status"] == "passed"
    assert "redundant" in str(by_id["fmea-thruster-loss[thruster=1]"]["reason"])
