"""program.yaml of a HIL test package: what the three documents say about themselves.

The bench cannot find out the project, the vessel, the documents' numbers and revisions,
the phases planned, or who signs: this file says so. Read safely (hilbench.yamlload),
validated with unknown keys refused, errors at file:line:field.

    project: Minerva DP upgrade 2026
    vessel: ROV Minerva (NTNU AUR-Lab), 30 m class work ROV
    system_under_test: {name: Minerva DP, version: 4.2.2, supplier: NTNU AUR-Lab}
    scope: >
      HIL testing of the DP control system of ROV Minerva against the hilbench simulator...
    documents:
      program:
        number: HIL-MIN-001
        revision: B
        changes: [{revision: A, date: 2026-11-02, text: first issue}]
      procedures: {number: HIL-MIN-002, revision: A}
      report:     {number: HIL-MIN-003, revision: A}
    phases:
      - {name: FAT, title: Factory acceptance test, location: supplier's lab}
      - {name: retest, title: Retest after software change 4.2.2}
    signoff:
      - {role: test leader, name: A. Engineer, organisation: NTNU AUR-Lab}
      - {role: class surveyor, name: B. Surveyor, organisation: DNV}
    findings: findings.yaml     # the register, relative to this file (optional)
    fmea: fixtures/fmea         # the FMEA worksheet(s), relative to this file (optional)
"""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator

from hilbench.runner.record import PHASES
from hilbench.yamlload import InputError, load_model, read_yaml, validate


def _date_text(value: Any) -> Any:
    return value.isoformat() if isinstance(value, dt.date) else value


DateText = Annotated[str, BeforeValidator(_date_text)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Change(_Strict):
    revision: str = Field(min_length=1)
    date: DateText = ""
    by: str = ""
    text: str = Field(min_length=1, description="what changed in this revision")


class Document(_Strict):
    number: str = Field(min_length=1, description="the document number, e.g. HIL-MIN-001")
    revision: str = Field(min_length=1)
    date: DateText = ""
    title: str = ""
    changes: list[Change] = Field(
        default_factory=list,
        description="the change log, oldest first; the current "
        "revision is added when it is not listed",
    )


class Documents(_Strict):
    program: Document
    procedures: Document
    report: Document


class Phase(_Strict):
    name: str = Field(description=f"the runs' phase: {', '.join(PHASES)}")
    title: str = ""
    location: str = ""
    description: str = ""

    @model_validator(mode="after")
    def _known(self) -> Phase:
        if self.name not in PHASES:
            raise ValueError(f"unknown phase {self.name!r}; phases are {', '.join(PHASES)}")
        return self


class Signatory(_Strict):
    role: str = Field(min_length=1)
    name: str = ""
    organisation: str = ""


class SystemUnderTest(_Strict):
    name: str = ""
    version: str = Field("", description="empty: as the runs recorded it")
    supplier: str = ""
    dp_class: str = ""
    description: str = ""


class PackageProgram(_Strict):
    project: str = Field(min_length=1)
    vessel: str = Field(min_length=1)
    system_under_test: SystemUnderTest = Field(default_factory=SystemUnderTest)
    scope: str = ""
    simulator: str = Field("", description="free text added to the simulator description")
    documents: Documents
    phases: list[Phase] = Field(min_length=1)
    signoff: list[Signatory] = Field(min_length=1)
    findings: str | None = Field(None, description="findings register, relative to this file")
    fmea: str | None = Field(None, description="FMEA worksheet file or folder, ditto")

    @model_validator(mode="after")
    def _unique_phases(self) -> PackageProgram:
        names = [p.name for p in self.phases]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"phase {twice[0]!r} listed twice")
        return self


def load_package_program(path: str | Path) -> PackageProgram:
    """program.yaml, or InputError naming its file, line and field."""
    return load_model(PackageProgram, path)


def load_package_program_with_files(
    path: str | Path,
) -> tuple[PackageProgram, Path | None, Path | None]:
    """program.yaml with its `findings:` and `fmea:` resolved against its folder, each
    checked to exist: a misspelt register path would otherwise read as "no findings" and
    the package say ACCEPTED. InputError at the key's line."""
    loaded = read_yaml(path)
    program = validate(PackageProgram, loaded)
    resolved: list[Path | None] = []
    problems = []
    for key, what in (("findings", "findings register"), ("fmea", "FMEA worksheet")):
        value = getattr(program, key)
        if not value:
            resolved.append(None)
            continue
        file = Path(value) if Path(value).is_absolute() else Path(path).parent / value
        if not file.exists():
            message = f"no {what} at {file}"
            if key == "findings":
                message += " (`hilbench run --findings` writes it; leave the key out if none)"
            problems.append(loaded.problem((key,), message))
        resolved.append(file)
    if problems:
        raise InputError(problems)
    return program, resolved[0], resolved[1]
