"""The HTML report of a synthetic run: contents, escaping, links, bad run directories."""

from __future__ import annotations

import json
import re
from html.parser import HTMLParser
from pathlib import Path
from typing import ClassVar

import pytest
from report_synthetic import FMEA_SHEET, criterion, item, mixed_items, write_run

from hilbench.report import report_main, write_report
from hilbench.report.verdicts import fmt
from hilbench.yamlload import InputError


class Collector(HTMLParser):
    """Ids, internal hrefs, images and the text of a page, failing on unbalanced tags."""

    VOID: ClassVar[set[str]] = {"meta", "img", "br", "link", "input", "hr", "col"}

    def __init__(self) -> None:
        super().__init__()
        self.ids: list[str] = []
        self.hrefs: list[str] = []
        self.srcs: list[str] = []
        self.stack: list[str] = []
        self.text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if a.get("id"):
            self.ids.append(a["id"] or "")
        if tag == "a" and a.get("href"):
            self.hrefs.append(a["href"] or "")
        if tag == "img":
            self.srcs.append(a.get("src") or "")
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag: str) -> None:
        assert self.stack and self.stack[-1] == tag, f"</{tag}> closes <{self.stack[-1:]}>"
        self.stack.pop()

    def handle_data(self, data: str) -> None:
        self.text.append(data)


def parse(html: str) -> Collector:
    c = Collector()
    c.feed(html)
    c.close()
    assert c.stack == [], f"unclosed tags {c.stack}"
    return c


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str, Collector]:
    run = write_run(tmp_path_factory.mktemp("run"))
    sheet = run / "fmea.yaml"
    sheet.write_text(FMEA_SHEET, encoding="utf-8")
    path = write_report(run, fmea=sheet)
    html = path.read_text(encoding="utf-8")
    return path, html, parse(html)


def test_report_is_written_into_the_run_directory(report: tuple[Path, str, Collector]) -> None:
    path, _, _ = report
    assert path == path.parent / "index.html"
    assert (path.parent / "record.json").is_file()


def test_every_item_and_criterion_appears_with_measured_value_and_limit(
    report: tuple[Path, str, Collector],
) -> None:
    _, _, page = report
    text = " ".join(page.text)
    for it in mixed_items():
        assert it.id in text
        for c in it.criteria:
            assert c.name in text
            assert fmt(c.measured) in text and fmt(c.limit) in text
    # the marginal criterion's verdict and the failed one's first violation time
    assert "marginal" in text
    assert "64.2 s" in text


def test_traceability_lists_untested_fmea_items_and_requirements_as_gaps(
    report: tuple[Path, str, Collector],
) -> None:
    _, html, _ = report
    gaps = html.split('id="fmea-gaps"', 1)[1].split("</ul>", 1)[0]
    # the worksheet has four items; the run covers all but FMEA-DVL-LOST
    assert "FMEA-DVL-LOST" in gaps
    assert "FMEA-HIPAP-FREEZE" not in gaps and "FMEA-THR-1-LOST" not in gaps
    req_gaps = html.split("Gaps: requirements covered by no test (1)", 1)[1].split("</ul>")[0]
    assert "REQ-DP-03" in req_gaps


def test_html_is_self_contained_and_has_no_broken_internal_links(
    report: tuple[Path, str, Collector],
) -> None:
    _, html, page = report
    assert len(page.ids) == len(set(page.ids)), "duplicate ids"
    internal = [h for h in page.hrefs if h.startswith("#")]
    assert internal, "the summary links into the details"
    missing = {h for h in internal if h[1:] not in set(page.ids)}
    assert not missing
    assert all(h.startswith("#") for h in page.hrefs), "no external links"
    assert not page.srcs, "figures are inline SVG, no <img> at all"
    assert html.count('<figure role="img"') == html.count("<svg") > 0
    assert "http://" not in html and "https://" not in html
    assert "<script" not in html


def test_findings_log_holds_each_failed_and_marginal_criterion_and_the_error(
    report: tuple[Path, str, Collector],
) -> None:
    _, html, _ = report
    log = html.split('id="findings"', 1)[1]
    assert log.count('id="finding-') == 3
    assert "hold-fail" in log and "hold-marginal" in log and "cs-crash" in log
    assert "major" in log and "minor" in log
    assert "critical" in log  # FMEA-THR-1-LOST's severity from the worksheet


def test_plots_are_drawn_for_items_with_logs_and_skipped_with_a_note_otherwise(
    tmp_path: Path,
) -> None:
    bare = item("no-thrusters", "passed", [criterion("e", 0.1, 1.0, "pass")])
    run = write_run(tmp_path, [bare])
    # drop the thruster and force columns: those figures must be skipped with a note
    import pandas as pd

    log = pd.read_parquet(run / "logs/no-thrusters.parquet")
    keep = [c for c in log.columns if not c.startswith(("cmd.", "thruster.", "force."))]
    log[keep].to_parquet(run / "logs/no-thrusters.parquet")
    html = write_report(run).read_text(encoding="utf-8")
    assert "Thrust per thruster: commanded and actual: not drawn" in html
    assert "Force breakdown: not drawn" in html
    # pose, track, the criterion, velocities, alarms, hipap fault
    assert html.count("<svg") == 6


def test_strings_from_a_test_case_are_escaped(tmp_path: Path) -> None:
    evil = "<script>alert('x')</script>"
    it = item(
        "esc",
        "failed",
        [criterion(evil, 3.0, 2.0, "fail")],
        title=f"Hold {evil}",
        purpose=evil,
        reason=evil,
        setup={"vessel": {"name": evil}},
    )
    run = write_run(tmp_path, [it], system_under_test={"name": evil, "commit": "x"})
    html = write_report(run).read_text(encoding="utf-8")
    assert "<script" not in html
    assert "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;" in html
    parse(html)


def test_fmea_worksheet_embedded_in_the_record_is_used(tmp_path: Path) -> None:
    sut = {"name": "cs", "fmea": [{"id": "FMEA-HIPAP-FREEZE"}, {"id": "FMEA-GPS-LOST"}]}
    run = write_run(tmp_path, mixed_items()[:1], system_under_test=sut)
    html = write_report(run).read_text(encoding="utf-8")
    gaps = html.split('id="fmea-gaps"', 1)[1].split("</ul>", 1)[0]
    assert "FMEA-GPS-LOST" in gaps and "FMEA-HIPAP-FREEZE" not in gaps


def test_report_main_writes_the_report_and_prints_its_path(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = write_run(tmp_path / "run", mixed_items()[3:])  # error and skipped: no logs
    out = tmp_path / "elsewhere.html"
    assert report_main([str(run), "--out", str(out)]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    assert "cs-crash" in out.read_text(encoding="utf-8")


def test_report_main_exits_2_with_a_clear_message_for_a_missing_run_dir(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert report_main([str(tmp_path / "nope")]) == 2
    err = capsys.readouterr().err
    assert "not a directory" in err and "Traceback" not in err


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        ("{not json", "not valid JSON"),
        (
            json.dumps({"run_id": "r", "started": "s", "items": [{"id": "a"}]}),
            "items[0].status: required field missing",
        ),
    ],
)
def test_corrupt_record_names_the_file_and_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: str, expected: str
) -> None:
    (tmp_path / "record.json").write_text(content, encoding="utf-8")
    assert report_main([str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "record.json" in err and expected in err and "Traceback" not in err


def test_bad_fmea_worksheet_names_file_line_and_field(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", mixed_items()[3:])
    sheet = tmp_path / "fmea.yaml"
    sheet.write_text("items:\n  - component: HiPAP\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"fmea.yaml:2:\d+: items\[0\]\.id: required field"):
        write_report(run, fmea=sheet)


def test_log_path_outside_the_run_directory_is_not_read(tmp_path: Path) -> None:
    it = item("sneaky", "passed", [], log_file="../../etc/passwd")
    run = write_run(tmp_path / "run", [])
    record = json.loads((run / "record.json").read_text())
    record["items"] = [json.loads(it.model_dump_json())]
    (run / "record.json").write_text(json.dumps(record))
    html = write_report(run).read_text(encoding="utf-8")
    assert "points outside the run directory" in html


def test_alarms_in_the_log_but_not_in_the_record_are_listed(tmp_path: Path) -> None:
    it = item("quiet-record", "passed", [criterion("e", 0.1, 1.0, "pass")], alarms=[])
    run = write_run(tmp_path, [it])
    html = write_report(run).read_text(encoding="utf-8")
    # the synthetic log raises cs.alarm.hipap_frozen from 63 s to 81 s
    row = html.split("<code>hipap_frozen</code>", 1)[1].split("</tr>", 1)[0]
    assert "63.0 s" in row and "81.0 s" in row and "in the log, not asserted" in row


def test_big_runs_limit_the_figures_of_passing_items_but_never_of_failed_ones(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import hilbench.report.report as report_module

    monkeypatch.setattr(report_module, "FULL_PLOTS_UP_TO", 1)  # two items make a "big" run
    items = [
        item("ok", "passed", [criterion("e", 0.5, 2.0, "pass")]),
        item("bad", "failed", [criterion("e", 3.0, 2.0, "fail")]),
    ]
    run = write_run(tmp_path, items, duration=100.0)
    html = write_report(run).read_text(encoding="utf-8")
    ok, bad = html.split('id="item-ok"', 1)[1].split('id="item-bad"', 1)
    assert ok.count("<svg") == 2 and "--full-plots" in ok  # pose and track
    # pose, track, the criterion, velocities, thrust, forces, alarms, the frozen HiPAP
    assert bad.count("<svg") == 8 and "--full-plots" not in bad
    full = write_report(run, full_plots=True).read_text(encoding="utf-8")
    assert full.split('id="item-ok"', 1)[1].split('id="item-bad"', 1)[0].count("<svg") == 8


def test_an_unreadable_log_is_noted_and_the_report_still_written(tmp_path: Path) -> None:
    run = write_run(tmp_path, mixed_items()[:1])
    (run / "logs/hold-pass.parquet").write_bytes(b"PAR1 not really parquet")
    html = write_report(run).read_text(encoding="utf-8")
    assert "log file logs/hold-pass.parquet is unreadable" in html
    assert "0.81" in html  # the criteria are still there


def test_report_main_takes_a_worker_count_and_refuses_zero(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = write_run(tmp_path / "run", mixed_items()[:2], duration=60.0)
    serial, pooled = tmp_path / "serial.html", tmp_path / "pooled.html"
    assert report_main([str(run), "--out", str(serial), "--workers", "1"]) == 0
    assert report_main([str(run), "--out", str(pooled), "--workers", "2"]) == 0
    # the same page but for the minute it was generated in
    same_minute = re.compile(r"\d{4}-\d\d-\d\d \d\d:\d\d UTC")
    assert same_minute.sub("", serial.read_text(encoding="utf-8")) == same_minute.sub(
        "", pooled.read_text(encoding="utf-8")
    )
    capsys.readouterr()
    assert report_main([str(run), "--workers", "0"]) == 2
    assert "must be 1 or more" in capsys.readouterr().err
