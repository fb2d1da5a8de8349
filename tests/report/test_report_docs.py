"""docs/report.md's YAML examples are valid inputs, and the shipped FMEA worksheet loads."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from hilbench.report.external import Mapping
from hilbench.report.rawlog import read_raw_log
from hilbench.report.traceability import Worksheet, load_worksheets
from hilbench.runner.program import Program
from hilbench.yamlload import parse_yaml, validate

ROOT = Path(__file__).resolve().parents[2]


def yaml_blocks() -> list[str]:
    text = (ROOT / "docs" / "report.md").read_text(encoding="utf-8")
    return re.findall(r"```yaml\n(.*?)```", text, flags=re.S)


def test_the_program_worksheet_and_mapping_examples_validate() -> None:
    program_text, sheet_text, mapping_text, raw_mapping_text = yaml_blocks()
    program = validate(Program, parse_yaml(program_text, "docs/report.md"))
    assert program.phase == "FAT" and program.system_under_test.commit == "3f9c2ab"
    sheet = validate(Worksheet, parse_yaml(sheet_text, "docs/report.md"))
    assert [e.id for e in sheet.items] == ["FMEA-HIPAP-FREEZE"]
    mapping = validate(Mapping, parse_yaml(mapping_text, "docs/report.md"))
    assert [s.unit for s in mapping.signals] == ["m", "cm", "deg"]
    # x_SI = (raw * scale + offset) * unit: (100 cm + 250 cm) * 0.01 = 3.5 m
    assert mapping.signals[1].to_si(np.array([100.0]))[0] == pytest.approx(3.5)
    raw = validate(Mapping, parse_yaml(raw_mapping_text, "docs/report.md"))
    assert [s.column for s in raw.signals] == ["psimssb.y", "psimssb.x", "hdt.heading"]


def test_the_raw_log_example_decodes_but_for_its_elided_navipac_string(tmp_path: Path) -> None:
    text = (ROOT / "docs" / "report.md").read_text(encoding="utf-8")
    blocks = re.split(r"^```.*$", text, flags=re.M)[1::2]  # the insides of the fences
    (block,) = [b for b in blocks if "$GNGGA" in b]
    log = tmp_path / "example.nmea"
    log.write_text(block, encoding="ascii")
    raw = read_raw_log(log)
    assert raw.bad_lines == 1 and "Navipac" in str(raw.problems[0])  # the "..." line
    row = raw.frame.dropna(subset=["psimssb.y"]).iloc[0]
    assert row["psimssb.y"] == pytest.approx(5.678) and row["time"] == pytest.approx(0.125)
    assert raw.frame["rov.d"].dropna().tolist() == [pytest.approx(98.712)]


def test_the_shipped_fmea_worksheets_load_with_unique_ids() -> None:
    sheet = load_worksheets(ROOT / "fixtures" / "fmea")
    ids = [e.id for e in sheet.items]
    assert ids and len(ids) == len(set(ids))
