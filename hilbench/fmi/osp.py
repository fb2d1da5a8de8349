"""OSP Interface Specification (OSP-IS) files: the vessel FMU's OspModelDescription.xml
(its variables in typed variable groups: Force, LinearVelocity, AngularDisplacement,
NmeaGgaFix, ...) and an OspSystemStructure.xml that connects it to a controller FMU by
the variables' names (hilbench.fmi.variables: the vessel's outputs carry the names a
controller's inputs have, and the other way round)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

from hilbench.control.contract import ControlConfig

OSP_MD_NS = "https://open-simulation-platform.com/OspModelDescription/1.0.0"
OSP_SS_NS = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"
UNITS = {  # name: (kg, m, s, rad) exponents
    "m": (0, 1, 0, 0), "m/s": (0, 1, -1, 0), "rad": (0, 0, 0, 1), "rad/s": (0, 0, -1, 1),
    "N": (1, 1, -2, 0), "s": (0, 0, 1, 0), "Pa": (1, -1, -2, 0),
}  # fmt: skip


def _group(tag: str, name: str, refs: Iterable[tuple[str, str | None]], indent: str) -> str:
    inner = "".join(
        f"{indent}  <Variable ref={quoteattr(ref)}"
        + (f" unit={quoteattr(u)}" if u else "")
        + "/>\n"
        for ref, u in refs
    )
    return f"{indent}<{tag} name={quoteattr(name)}>\n{inner}{indent}</{tag}>\n"


def osp_model_description(variables: Sequence[dict[str, Any]], config: ControlConfig) -> str:
    """The vessel FMU's OspModelDescription.xml."""
    names = {v["name"] for v in variables}
    g = ""
    ind = "    "

    def some(refs: Iterable[tuple[str, str | None]]) -> list[tuple[str, str | None]]:
        return [(r, u) for r, u in refs if r in names]

    for t in config.thrusters:
        g += _group("Generic", f"thruster_{t.id}_command", [(f"cmd.thruster.{t.id}", None)], ind)
        g += _group("Force", f"thruster_{t.id}_thrust", [(f"thruster.{t.id}.thrust", "N")], ind)
    truth = "truth."
    g += _group("LinearDisplacement", "truth_position",
                [(truth + x, "m") for x in ("north", "east", "down")], ind)  # fmt: skip
    g += _group("AngularDisplacement", "truth_attitude",
                [(truth + x, "rad") for x in ("roll", "pitch", "yaw")], ind)  # fmt: skip
    g += _group("LinearVelocity", "truth_linear_velocity",
                [(truth + x, "m/s") for x in ("u", "v", "w")], ind)  # fmt: skip
    g += _group("AngularVelocity", "truth_angular_velocity",
                [(truth + x, "rad/s") for x in ("p", "q", "r")], ind)  # fmt: skip
    for s in config.sensors:
        p = f"sensor.{s.name}."
        if s.kind in ("hipap", "pressure"):
            refs = some((p + x, "m") for x in ("north", "east", "depth"))
            g += _group("LinearDisplacement", f"{s.name}_position", refs, ind)
        elif s.kind == "gps":
            position = [(p + "latitude", "rad"), (p + "longitude", "rad")]
            fix = _group("NmeaGgaLatitudeLongitude", f"{s.name}_latitude_longitude",
                         position, ind + "  ")  # fmt: skip
            fix += _group("NmeaGgaGpsQualityIndicator", f"{s.name}_quality",
                          [(p + "fix_quality", None)], ind + "  ")  # fmt: skip
            fix += _group("NmeaGgaNumberOfSatellites", f"{s.name}_satellites",
                          [(p + "satellites", None)], ind + "  ")  # fmt: skip
            fix += _group("NmeaGgaHorizontalDilutionOfPosition", f"{s.name}_hdop",
                          [(p + "hdop", None)], ind + "  ")  # fmt: skip
            g += f'{ind}<NmeaGgaFix name="{s.name}_fix">\n{fix}{ind}</NmeaGgaFix>\n'
            g += _group("AngularDisplacement", f"{s.name}_heading", [(p + "heading", "rad")], ind)
        elif s.kind == "imu":
            attitude = some((p + x, "rad") for x in ("roll", "pitch", "heading"))
            g += _group("AngularDisplacement", f"{s.name}_attitude", attitude, ind)
            g += _group("AngularVelocity", f"{s.name}_rates",
                        some((p + x, "rad/s") for x in ("p", "q", "r")), ind)  # fmt: skip
        elif s.kind == "dvl":
            g += _group("LinearVelocity", f"{s.name}_bottom_velocity",
                        some((p + x, "m/s") for x in ("u", "v", "w")), ind)  # fmt: skip
        g += _group("Generic", f"{s.name}_status",
                    some((p + x, None) for x in ("valid", "new", "age")), ind)  # fmt: skip
    units = "".join(
        f'    <Unit name="{n}"><BaseUnit kg="{kg}" m="{m}" s="{s_}" rad="{rad}"/></Unit>\n'
        for n, (kg, m, s_, rad) in UNITS.items()
    )
    return (
        '<?xml version="1.0" encoding="utf-8"?>\n'
        f'<OspModelDescription xmlns="{OSP_MD_NS}" version="1.0">\n'
        f"  <UnitDefinitions>\n{units}  </UnitDefinitions>\n"
        f"  <VariableGroups>\n{g}  </VariableGroups>\n"
        "</OspModelDescription>\n"
    )


def system_structure(
    simulators: dict[str, Path], step_size: float, out: Path, start_time: float = 0.0
) -> Path:
    """An OspSystemStructure.xml at `out` with every input of each simulator connected to
    the output of the same name of another (the hilbench names, hilbench.fmi.variables),
    except the vessel's truth.* (ARCHITECTURE.md: the control system never sees it); FMU
    paths relative to `out`'s folder where they can be."""
    from fmpy import read_model_description

    outputs: dict[str, tuple[str, str]] = {}  # variable name -> (simulator, type)
    inputs: list[tuple[str, str]] = []
    for sim, path in simulators.items():
        for v in read_model_description(str(path), validate=False).modelVariables:
            if v.causality == "output":
                outputs.setdefault(v.name, (sim, v.type))
            elif v.causality == "input":
                inputs.append((sim, v.name))
    connections = ""
    for sim, name in inputs:
        source = outputs.get(name)
        if source is None or source[0] == sim or name.startswith("truth."):
            continue  # the truth is for observers: a system under test never sees it
        connections += (
            "    <VariableConnection>\n"
            f"      <Variable simulator={quoteattr(source[0])} name={quoteattr(name)}/>\n"
            f"      <Variable simulator={quoteattr(sim)} name={quoteattr(name)}/>\n"
            "    </VariableConnection>\n"
        )
    sims = ""
    for sim, path in simulators.items():
        try:
            where = str(path.resolve().relative_to(out.parent.resolve()))
        except ValueError:
            where = path.resolve().as_uri()
        sims += f"    <Simulator name={quoteattr(sim)} source={quoteattr(where)}/>\n"
    out.write_text(
        '<?xml version="1.0" encoding="utf-8"?>\n'
        f'<OspSystemStructure xmlns="{OSP_SS_NS}" version="0.1">\n'
        f"  <StartTime>{start_time!r}</StartTime>\n"
        f"  <BaseStepSize>{step_size!r}</BaseStepSize>\n"
        "  <Algorithm>fixedStep</Algorithm>\n"
        f"  <Simulators>\n{sims}  </Simulators>\n"
        f"  <Connections>\n{connections}  </Connections>\n"
        "</OspSystemStructure>\n"
    )
    return out
