"""The findings register of a test project (`findings.yaml`): every finding a HIL test
raised, carried from run to run until it is verified closed.

A finding follows the life DNV's HIL practice asks for (ESV Pt.6 Ch.22 Sec.2; DNVGL-ST-0373
"findings"): raised by a failed test (`open`), corrected by the supplier (`fixed`), the
test passed again on the corrected software (`retest-passed`, with the run that showed it),
and accepted as closed by the witness (`closed`).

    # findings.yaml: comments at the top and between findings are kept when hilbench writes
    findings:
      - id: F-001
        title: "tiny-hipap-lost: hipap_lost alarm within 5 s failed"
        severity: major            # minor | major | critical (the FMEA item's, if any)
        owner: DP supplier
        status: open               # open | fixed | retest-passed | closed
        item: tiny-hipap-lost      # the test item that raised it
        criterion: hipap_lost alarm within 5 s
        raised_in: run-20261220T073742Z
        phase: FAT
        raised: "2026-12-20"
        verified_in: ""            # the run whose retest passed
        evidence: "measured - s, limit 5 s: never raised"
        history:
          - {date: "2026-12-20", status: open, run: run-20261220T073742Z, note: raised}
"""

from __future__ import annotations

import datetime as dt
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator

Status = Literal["open", "fixed", "retest-passed", "closed"]
Severity = Literal["minor", "major", "critical"]
STATUSES: tuple[Status, ...] = ("open", "fixed", "retest-passed", "closed")

# the moves a person may make with `hilbench findings update` (a run makes the
# fixed -> retest-passed and fixed -> open moves itself); anything else needs --force
ALLOWED: dict[Status, tuple[Status, ...]] = {
    "open": ("fixed",),
    "fixed": ("open", "retest-passed"),
    "retest-passed": ("closed", "open"),
    "closed": ("open",),
}


def _date_text(value: Any) -> Any:
    """An unquoted YAML date (2026-12-20) is read as a date: keep it as its ISO text."""
    return value.isoformat() if isinstance(value, dt.date) else value


DateText = Annotated[str, BeforeValidator(_date_text)]


class HistoryEntry(BaseModel):
    model_config = ConfigDict(extra="forbid")
    date: DateText = Field(description="ISO 8601 date (UTC) of the change")
    status: Status
    run: str = Field("", description="the run that caused the change, if a run did")
    note: str = ""


class Finding(BaseModel):
    model_config = ConfigDict(extra="forbid")
    id: str = Field(pattern=r"^[A-Za-z][A-Za-z0-9_.-]*$", max_length=40)
    title: str = Field(min_length=1)
    severity: Severity = "major"
    owner: str = Field("", description="who must act on it (empty: not yet assigned)")
    status: Status = "open"
    item: str = Field(min_length=1, description="the test item that raised it")
    criterion: str = Field("", description="the criterion that failed, if one did")
    raised_in: str = Field("", description="run id of the run that raised it")
    phase: str = Field("", description="that run's phase (FAT, onboard, retest...)")
    raised: DateText = Field("", description="ISO 8601 date it was raised")
    fixed_in: str = Field("", description="the software version or change that fixes it")
    verified_in: str = Field("", description="run id of the retest that passed")
    evidence: str = Field("", description="what the failing run measured")
    history: list[HistoryEntry] = Field(default_factory=list)

    @model_validator(mode="after")
    def _verified(self) -> Finding:
        if self.status in ("retest-passed", "closed") and not self.verified_in:
            raise ValueError(
                f"status {self.status!r} needs verified_in: the run whose retest passed"
            )
        return self


class Register(BaseModel):
    model_config = ConfigDict(extra="forbid")
    findings: list[Finding] = Field(default_factory=list)

    @model_validator(mode="after")
    def _unique(self) -> Register:
        seen: set[str] = set()
        for f in self.findings:
            if f.id in seen:
                raise ValueError(f"finding id {f.id!r} given twice")
            seen.add(f.id)
        return self

    def by_id(self, finding_id: str) -> Finding | None:
        return next((f for f in self.findings if f.id == finding_id), None)

    def next_id(self) -> str:
        numbers = [int(f.id[2:]) for f in self.findings if f.id[:2] == "F-" and f.id[2:].isdigit()]
        return f"F-{max(numbers, default=0) + 1:03d}"


def today() -> str:
    return dt.datetime.now(dt.UTC).date().isoformat()
