"""The test program's identity for the FAT record: `hilbench run --program program.yaml`.

What a classification society asks a test record to name and the bench cannot find out by
itself: the program's title and revision, the phase, the system under test (version,
commit or checksum, configuration) and who witnessed the tests. Read safely and checked
(unknown keys refused at their line); the fields go into record.json's header.

    title: Minerva DP system, factory acceptance test
    revision: "2"
    phase: FAT
    system_under_test:
      name: Minerva DP
      version: 4.2.1
      commit: 3f9c2ab
      dp_class: DP1 (IMCA M 103)
      configuration: {gains: minerva-2024-03}
      parties:
        - {role: test leader, name: A. Engineer, organisation: NTNU AUR-Lab}
        - {role: witness, name: B. Surveyor, organisation: class society}
      independence: witness from the class society, not involved in the development
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from hilbench.runner.record import Phase
from hilbench.yamlload import load_model


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Party(_Strict):
    role: str
    name: str = ""
    organisation: str = ""


class SystemUnderTest(_Strict):
    name: str = Field("", description="empty: the control systems the items ran")
    version: str = ""
    commit: str = ""
    checksum: str = ""
    dp_class: str = ""
    configuration: dict[str, Any] = Field(default_factory=dict)
    parties: list[Party] = Field(default_factory=list)
    independence: str = ""


class Program(_Strict):
    title: str = "hilbench test program"
    revision: str = ""
    phase: Phase = "regression"  # the phases of record.PHASES, as `hilbench run --phase`
    system_under_test: SystemUnderTest = Field(default_factory=SystemUnderTest)

    def record_fields(self, detected_name: str) -> dict[str, Any]:
        """The RunRecord header fields; the system's name, if not given, as detected."""
        sut = self.system_under_test.model_dump(exclude_defaults=True)
        sut["name"] = self.system_under_test.name or detected_name
        return {
            "program_title": self.title,
            "program_revision": self.revision,
            "phase": self.phase,
            "system_under_test": sut,
        }


def load_program(path: str | Path) -> Program:
    """The program file, or InputError naming its file, line and field."""
    return load_model(Program, path)
