"""The native controller FMU of the FMI tests: tests/fmi/c/pd_keeper.c compiled against the
FMI 2.0 headers fmpy ships (fmpy/c-code) and zipped with its modelDescription.xml (the
value references in the order of the C source's enums)."""

from __future__ import annotations

import platform
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
IDENTIFIER = "PdKeeper"
REAL_INPUTS = [
    "sensor.hipap.north", "sensor.hipap.east", "sensor.imu.heading", "sensor.imu.r",
    "sensor.pressure.depth", "sensor.dvl.u", "sensor.dvl.v", "sensor.dvl.w",
    "cmd.setpoint.north", "cmd.setpoint.east", "cmd.setpoint.depth", "cmd.setpoint.heading",
]  # fmt: skip
PARAMETERS = {
    "kp_xy": 60.0, "kd_xy": 340.0, "kp_z": 120.0, "kd_z": 600.0, "kp_psi": 20.0,
    "kd_psi": 60.0, "arm_x": -0.65, "arm_y": 0.0, "arm_z_depth": 0.2, "dvl_yaw": 0.0,
    "gain": 0.25, "gate": 2.5, "crash_at": 1e300,
}  # fmt: skip
N_THRUSTERS, N_DOF = 5, 4
BOOLEAN_INPUTS = ["sensor.hipap.new", "sensor.hipap.valid", "sensor.dvl.valid",
                  "sensor.imu.valid", "sensor.pressure.new"]  # fmt: skip


def real_parameters() -> list[str]:
    names = list(PARAMETERS)
    names += [f"alloc_{j}_{d}" for j in range(N_THRUSTERS) for d in range(N_DOF)]
    names += [f"max_forward_{j}" for j in range(N_THRUSTERS)]
    names += [f"max_reverse_{j}" for j in range(N_THRUSTERS)]
    return names


def real_outputs() -> list[str]:
    thrusters = [f"cmd.thruster.{j + 1}" for j in range(N_THRUSTERS)]
    return [*thrusters, "cs.estimate.north", "cs.estimate.east", "cs.estimate.down",
            "cs.estimate.yaw"]  # fmt: skip


def model_description() -> str:
    rows: list[str] = []
    vr = 0

    def var(name: str, causality: str, kind: str, ref: int, start: str | None) -> None:
        variability = {"parameter": "tunable"}.get(
            causality, "discrete" if kind != "Real" else "continuous"
        )
        initial = ' initial="exact"' if causality == "parameter" else ""
        attr = f' start="{start}"' if start is not None else ""
        rows.append(f'    <ScalarVariable name="{name}" valueReference="{ref}" '
                    f'causality="{causality}" variability="{variability}"{initial}>'
                    f"<{kind}{attr}/></ScalarVariable>")  # fmt: skip

    for name in REAL_INPUTS:
        var(name, "input", "Real", vr, "0")
        vr += 1
    for name in real_parameters():
        var(
            name,
            "parameter",
            "Real",
            vr,
            repr(PARAMETERS.get(name, 0.0 if "alloc" in name else 1.0)),
        )
        vr += 1
    outputs = []
    for name in real_outputs():
        var(name, "output", "Real", vr, None)
        vr += 1
        outputs.append(len(rows))
    var("cmd.mode", "input", "Integer", 0, "0")
    for i, name in enumerate(BOOLEAN_INPUTS):
        var(name, "input", "Boolean", i, "false")
    unknowns = "".join(f'      <Unknown index="{i}"/>\n' for i in outputs)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<fmiModelDescription fmiVersion="2.0" modelName="{IDENTIFIER}" '
        'guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}" generationTool="hilbench tests" '
        'variableNamingConvention="structured">\n'
        f'  <CoSimulation modelIdentifier="{IDENTIFIER}" '
        'canHandleVariableCommunicationStepSize="true"/>\n'
        "  <ModelVariables>\n" + "\n".join(rows) + "\n  </ModelVariables>\n"
        f"  <ModelStructure>\n    <Outputs>\n{unknowns}    </Outputs>\n  </ModelStructure>\n"
        "</fmiModelDescription>\n"
    )


def build_native_fmu(out: Path) -> Path | None:
    """PdKeeper.fmu at out, or None where it cannot be built (no C compiler, not Linux)."""
    import fmpy

    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None or not sys.platform.startswith("linux") or platform.machine() != "x86_64":
        return None
    headers = Path(fmpy.__file__).parent / "c-code"
    binary = out.with_suffix(".so")
    subprocess.run([compiler, "-O2", "-shared", "-fPIC", "-I", str(headers), "-o", str(binary),
                    str(HERE / "c" / "pd_keeper.c"), "-lm"], check=True)  # fmt: skip
    with zipfile.ZipFile(out, "w") as fmu:
        fmu.writestr("modelDescription.xml", model_description())
        fmu.write(binary, f"binaries/linux64/{IDENTIFIER}.so")
        fmu.write(HERE / "c" / "pd_keeper.c", "sources/pd_keeper.c")
    return out


def native_parameters(config: dict[str, object]) -> dict[str, float]:
    """The installation data of tests/fmi/conftest.py's keeper_config as the native FMU's
    parameters (set from the test case's control.parameters)."""
    import numpy as np

    alloc = np.linalg.pinv(np.array(config["B"]))  # 5 x 4
    params = {
        f"alloc_{j}_{d}": float(alloc[j, d]) for j in range(N_THRUSTERS) for d in range(N_DOF)
    }
    for j in range(N_THRUSTERS):
        params[f"max_forward_{j}"] = float(config["max_forward"][j])  # type: ignore[index]
        params[f"max_reverse_{j}"] = float(config["max_reverse"][j])  # type: ignore[index]
    hipap, pressure = config["hipap_position"], config["pressure_position"]
    params.update(
        arm_x=hipap[0],
        arm_y=hipap[1],
        arm_z_depth=pressure[2],  # type: ignore[index]
        dvl_yaw=float(config["dvl_yaw"]),
    )  # type: ignore[arg-type]
    return params
