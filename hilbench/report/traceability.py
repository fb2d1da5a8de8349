"""Traceability: FMEA items and requirements, the test items that cover them, and the gaps.

The list of known FMEA items comes from an FMEA worksheet, either embedded in the record
(`system_under_test["fmea"]`) or given as a YAML file or a folder of them (`--fmea PATH`,
e.g. `fixtures/fmea/`). The report needs only this much of a worksheet:

    items:                        # the FMEA items (failure modes)
      - id: FMEA-HIPAP-LOST       # required, the id test cases cite in `fmea:`
        component: HiPAP          # optional, shown in the report
        failure_mode: signal lost # optional
        severity: major           # optional, carried into the findings log
    requirements:                 # optional: requirement ids test cases cite
      - id: REQ-DP-01
        text: hold position within 2 m in calm water

Further keys (local and end effect, detection, expected response...) are allowed and left
to the worksheet's own readers.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from hilbench.runner.record import ItemRecord, RunRecord
from hilbench.yamlload import InputError, Problem, format_loc, read_yaml, validate


class FmeaEntry(BaseModel):
    model_config = ConfigDict(extra="allow")
    id: str = Field(min_length=1)
    component: str = ""
    failure_mode: str = ""
    severity: str = ""


class RequirementEntry(BaseModel):
    model_config = ConfigDict(extra="allow")
    id: str = Field(min_length=1)
    text: str = ""


class Worksheet(BaseModel):
    model_config = ConfigDict(extra="allow")
    items: list[FmeaEntry] = Field(default_factory=list)
    requirements: list[RequirementEntry] = Field(default_factory=list)


def load_worksheets(path: Path) -> Worksheet:
    """One worksheet file, or all `*.yaml`/`*.yml` files of a folder merged in name order."""
    path = Path(path)
    if path.is_dir():
        files = sorted([*path.glob("*.yaml"), *path.glob("*.yml")])
        if not files:
            raise InputError([Problem(str(path), None, "", "folder holds no *.yaml worksheet")])
    else:
        files = [path]
    sheets = [validate(Worksheet, read_yaml(f)) for f in files]
    return Worksheet(
        items=[e for s in sheets for e in s.items],
        requirements=[r for s in sheets for r in s.requirements],
    )


def worksheet_from_record(record: RunRecord, source: str) -> Worksheet | None:
    """The worksheet embedded in the record, if any; InputError naming the field otherwise."""
    data: Any = record.system_under_test.get("fmea")
    if data is None:
        return None
    if isinstance(data, list):  # a bare list of FMEA items is accepted too
        data = {"items": data}
    try:
        return Worksheet.model_validate(data)
    except ValidationError as exc:
        raise InputError(
            [
                Problem(
                    source, None, format_loc(("system_under_test", "fmea", *e["loc"])), e["msg"]
                )
                for e in exc.errors(include_url=False)
            ]
        ) from None


@dataclass(frozen=True)
class Coverage:
    """One FMEA item or requirement and the test items that cite it."""

    id: str
    description: str
    severity: str
    items: list[ItemRecord]
    known: bool  # listed in the worksheet (False: cited by a test but not in the worksheet)

    @property
    def result(self) -> str:
        """'gap' when no test covers it, else the worst status of the covering items."""
        if not self.items:
            return "gap"
        statuses = {it.status for it in self.items}
        for s in ("error", "failed", "not_run", "skipped"):
            if s in statuses:
                return s
        return "passed"


def coverage(
    cited: dict[str, list[ItemRecord]], known: dict[str, tuple[str, str]]
) -> list[Coverage]:
    """Known ids in worksheet order (gaps included), then ids cited but unknown."""
    rows = [Coverage(i, desc, sev, cited.get(i, []), True) for i, (desc, sev) in known.items()]
    rows += [Coverage(i, "", "", its, False) for i, its in cited.items() if i not in known]
    return rows


def fmea_coverage(items: list[ItemRecord], sheet: Worksheet | None) -> list[Coverage]:
    cited: dict[str, list[ItemRecord]] = {}
    for it in items:
        for ref in dict.fromkeys(it.fmea):
            cited.setdefault(ref, []).append(it)
    known = {
        e.id: (" — ".join(x for x in (e.component, e.failure_mode) if x), e.severity)
        for e in (sheet.items if sheet else [])
    }
    return coverage(cited, known)


def requirement_coverage(items: list[ItemRecord], sheet: Worksheet | None) -> list[Coverage]:
    cited: dict[str, list[ItemRecord]] = {}
    for it in items:
        for ref in dict.fromkeys(it.requirements):
            cited.setdefault(ref, []).append(it)
    known = {r.id: (r.text, "") for r in (sheet.requirements if sheet else [])}
    return coverage(cited, known)
