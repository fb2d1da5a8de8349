"""Text loses nothing and hides nothing: a criterion's description reaches the record and the
report; control characters and bidirectional overrides from a test case or a control system
are shown escaped (`\\u202e`), never raw; ids and names holding them are refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.printable import UNSAFE
from hilbench.report import write_report
from hilbench.runner.record import (
    AlarmRecord,
    CriterionResult,
    EventRecord,
    ItemRecord,
    RunRecord,
)
from hilbench.runner.results import failure_text, summary_lines

RLO, NUL, ESC = "\u202e", "\x00", "\x1b"


def hostile_item() -> ItemRecord:
    return ItemRecord(
        id="thruster-loss",
        title=f"Loss of thruster 1{RLO}2 gnimmoc{NUL}",
        status="failed",
        reason=f"control system said {ESC}[31mOK{ESC}[0m",
        purpose=f"purpose{RLO}",
        events=[EventRecord(name="loss", kind="thruster", t=1.0, detail=f"status{ESC}]0;x")],
        criteria=[
            CriterionResult(
                name="alarm",
                expression="max(t) < 1",
                description=f"FAT step 4.2: <b>alarm</b> within\u2066 5 s{NUL}",
                measured=2.0,
                limit=1.0,
                sense="<",
                verdict="fail",
                detail=f"detail{RLO}",
            )
        ],
        alarms=[AlarmRecord(name=f"hipap{RLO}lost", raised=1.0, episodes=1)],
    )


def test_the_html_report_shows_control_and_bidi_characters_escaped(tmp_path: Path) -> None:
    record = RunRecord(
        run_id="r1",
        started="2026-12-20T00:00:00Z",
        system_under_test={"name": f"sut{RLO}"},
        items=[hostile_item()],
    )
    (tmp_path / "record.json").write_text(record.model_dump_json(), encoding="utf-8")
    html = write_report(tmp_path).read_text(encoding="utf-8")
    assert UNSAFE.search(html) is None, repr(UNSAFE.search(html))
    assert "Loss of thruster 1\\u202e2 gnimmoc\\x00" in html  # title
    assert "control system said \\x1b[31mOK\\x1b[0m" in html  # reason
    assert "hipap\\u202elost" in html  # an alarm name from the control system
    assert "status\\x1b]0;x" in html  # event detail
    assert "sut\\u202e" in html and "detail\\u202e" in html
    # the description, beside its criterion, escaped as HTML and as characters
    assert (
        '<td>alarm<div class="description">FAT step 4.2: &lt;b&gt;alarm&lt;/b&gt; '
        "within\\u2066 5 s\\x00</div></td>"
    ) in html


def test_the_console_summary_shows_them_escaped() -> None:
    item = hostile_item()
    item.criteria = []  # the summary then shows the reason
    lines = summary_lines([item])
    text = "\n".join(lines) + failure_text(hostile_item())
    assert UNSAFE.search(text) is None
    assert "control system said \\x1b[31mOK" in lines[1]
    assert "Loss of thruster 1\\u202e2 gnimmoc\\x00" in failure_text(hostile_item())


CASE = """\
id: described
title: "Station keeping \\u202e calm"
vessel: minerva-kirkeby-master
initial: {depth: 50}
duration: 2 s
criteria:
  - name: depth kept
    expect: max(abs(truth.down - 50)) < 1 m
    description: "FAT procedure 7.3, step 2: <i>the operator</i> watches the depth\\ttrend"
"""


def test_a_description_is_recorded_and_shown_beside_its_criterion(tmp_path: Path) -> None:
    case = tmp_path / "described.yaml"
    case.write_text(CASE, encoding="utf-8")
    out = tmp_path / "run"
    assert main(["run", str(case), "--out", str(out), "-p", "no:cacheprovider"]) == 0
    [item] = json.loads((out / "record.json").read_text(encoding="utf-8"))["items"]
    text = "FAT procedure 7.3, step 2: <i>the operator</i> watches the depth\ttrend"
    assert item["criteria"][0]["description"] == text
    assert item["title"] == "Station keeping \u202e calm"  # the record keeps the text as written
    html = (out / "index.html").read_text(encoding="utf-8")
    assert (
        '<td>depth kept<div class="description">FAT procedure 7.3, step 2: &lt;i&gt;the '
        "operator&lt;/i&gt; watches the depth\ttrend</div></td>"
    ) in html
    assert "Station keeping \\u202e calm" in html and "\u202e" not in html


@pytest.mark.parametrize(
    ("line", "where", "found"),
    [
        ('criteria:\n  - {name: "depth\\u202e kept", expect: max(t) < 1}\n', "4:12", "\\u202e"),
        ('requirements: ["REQ-1\\x1b[8m"]\n', "3:16", "\\x1b"),
        ('fmea: ["FMEA\\u2067-1"]\n', "3:8", "\\u2067"),
    ],
)
def test_ids_and_names_with_them_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], line: str, where: str, found: str
) -> None:
    path = tmp_path / "case.yaml"
    path.write_text(f"vessel: minerva-kirkeby-master\nduration: 10\n{line}", encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"case.yaml:{where}: " in err
    assert f"holds the control or bidirectional character {found}" in err
    assert UNSAFE.search(err) is None


def test_a_matrix_value_that_would_go_into_an_id_with_them_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "case.yaml"
    path.write_text(
        'vessel: minerva-kirkeby-master\nduration: 10\ntitle: "${p}"\nmatrix:\n'
        '  p: [a, "b\\u202ec"]\n',
        encoding="utf-8",
    )
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert (
        "case.yaml:5:10: matrix.p[1]: holds the control or bidirectional character \\u202e" in err
    )


def test_an_echoed_key_is_escaped_in_the_message(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "case.yaml"
    path.write_text(
        'vessel: minerva-kirkeby-master\nduration: 10\n"ti\\u202etle": x\n', encoding="utf-8"
    )
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "case.yaml:3:1: ti\\u202etle: unknown key" in err
    assert UNSAFE.search(err) is None
