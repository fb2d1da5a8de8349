"""The FMI tests' FMUs, built once a session (pythonfmu, a C compiler), and their cases.

The test modules skip with the reason when the optional extra hilbench[fmi] is missing."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

MISSING = "the FMI extra is missing: pip install -e '.[fmi]'"


def needs_fmi() -> None:
    """Skip the calling test module without fmpy and pythonfmu (each module calls it: a
    conftest may not skip)."""
    pytest.importorskip("fmpy", reason=MISSING)
    pytest.importorskip("pythonfmu", reason=MISSING)


ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
VESSEL = ROOT / "fixtures" / "vessels" / "minerva-kirkeby-master.yaml"
PROPULSION = ROOT / "fixtures" / "propulsion" / "minerva.yaml"
SENSORS = ROOT / "fixtures" / "sensors" / "minerva.yaml"


def keeper_config() -> dict[str, object]:
    """The station keeper's installation data, from Minerva's fixtures: B = [X, Y, Z, N]
    per newton of each thruster (f along its direction at its position: N = x f_y - y f_x)."""
    from hilbench.sensors.config import load_sensor_suite
    from hilbench.vessel.thrusters import ThrusterBank, load_propulsion

    info = ThrusterBank(load_propulsion(PROPULSION).thrusters, np.random.default_rng(0)).info()
    B = [[float(t.direction[i]) for t in info] for i in range(3)]
    B.append([float(t.position[0] * t.direction[1] - t.position[1] * t.direction[0]) for t in info])
    sensors = {s.name: s for s in load_sensor_suite(SENSORS).sensors}
    return {
        "thrusters": [t.id for t in info],
        "B": B,
        "max_forward": [t.max_thrust_forward for t in info],
        "max_reverse": [t.max_thrust_reverse for t in info],
        "hipap_position": list(sensors["hipap"].position),
        "pressure_position": list(sensors["pressure"].position),
        "dvl_position": list(sensors["dvl"].position),
        "dvl_yaw": float(sensors["dvl"].orientation[2]),
    }


def build_fmu(script: Path, out: Path, resources: list[Path]) -> Path:
    from pythonfmu import FmuBuilder

    return Path(FmuBuilder.build_FMU(script, dest=out, project_files=resources))


@pytest.fixture(scope="session")
def keeper_resources(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("keeper")
    (folder / "station_keeper.json").write_text(json.dumps(keeper_config()))
    return folder


@pytest.fixture(scope="session")
def keeper_fmu(tmp_path_factory: pytest.TempPathFactory, keeper_resources: Path) -> Path:
    """StationKeeper.fmu (tests/fmi/station_keeper.py)."""
    out = tmp_path_factory.mktemp("fmu") / "StationKeeper.fmu"
    return build_fmu(HERE / "station_keeper.py", out, [keeper_resources / "station_keeper.json"])


def slave(resources: Path) -> object:
    """The same station keeper as a plain Python object (no FMI)."""
    import sys

    sys.path.insert(0, str(HERE))
    from station_keeper import StationKeeper

    return StationKeeper(instance_name="keeper", resources=str(resources))


@pytest.fixture(scope="session")
def crashing_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Crashing.fmu (tests/fmi/crashing.py): aborts its process at t = 1 s."""
    out = tmp_path_factory.mktemp("fmu") / "Crashing.fmu"
    return build_fmu(HERE / "crashing.py", out, [])


def fmu_case(path: Path, fmu: Path, **control: object) -> object:
    """The test case at path with `control: {fmu: fmu, **control}`, as the case would
    write it (its lines kept for the problems)."""
    from hilbench.scenario import load_testcases
    from hilbench.scenario.setup import ControlSetup

    (case,) = load_testcases(path)
    return case.model_copy(update={"control": ControlSetup(fmu=str(fmu), **control)})  # type: ignore[arg-type]


@pytest.fixture(scope="session")
def vessel_fmu(tmp_path_factory: pytest.TempPathFactory) -> object:
    """Minerva in the setpoint-step-north case as an FMU (hilbench fmu export --case)."""
    from hilbench.fmi.export import export_vessel

    out = tmp_path_factory.mktemp("vessel") / "Minerva.fmu"
    return export_vessel(
        out, case_file=ROOT / "testcases" / "functional" / "setpoint-step-north.yaml"
    )


@pytest.fixture(scope="session")
def native_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """PdKeeper.fmu, compiled from tests/fmi/c/pd_keeper.c against fmpy's FMI headers."""
    from native import build_native_fmu

    built = build_native_fmu(tmp_path_factory.mktemp("native") / "PdKeeper.fmu")
    if built is None:
        pytest.skip("no C compiler for a linux64 FMU here")
    return built
