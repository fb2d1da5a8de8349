"""Statistical criteria (`over_seeds:`): judged on the share of seeds whose check passed."""

from __future__ import annotations

import json
import math
import textwrap
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.runner.record import CriterionResult, ItemRecord, OverSeedsSpec
from hilbench.runner.seeds import (
    lower_bound,
    over_seeds_verdicts,
    pooled,
    record_fields,
    seeded_id,
    single_seed,
)
from hilbench.scenario.overseeds import default_min_seeds


def _item(seed: int, passed: bool, at_least: float, min_seeds: int = 2) -> ItemRecord:
    spec = OverSeedsSpec(at_least=at_least, min_seeds=min_seeds)
    crit = CriterionResult(
        name="detected",
        expression="raised(cs.alarm.thruster_failure_4, within=10 s, after=thruster_loss)",
        verdict="pass" if passed else "fail",
        over_seeds=spec,
    )
    return ItemRecord(id=seeded_id("loss", seed), status="passed", seed=seed, criteria=[crit])


def _seeds(passing: int, total: int, at_least: float) -> list[ItemRecord]:
    return [_item(s, s < passing, at_least) for s in range(total)]


def test_a_check_passing_in_60_percent_of_seeds_fails_95_and_passes_50() -> None:
    (strict,) = over_seeds_verdicts(_seeds(12, 20, 0.95))
    assert (strict.passed, strict.seeds, strict.verdict) == (12, 20, "fail")
    assert strict.share == pytest.approx(0.6)
    assert strict.failed_seeds == list(range(12, 20))
    (loose,) = over_seeds_verdicts(_seeds(12, 20, 0.5))
    assert loose.verdict == "pass"
    # 19 of 20 meets "at least 95 %" on the share, though its bound is far below 95 %
    (edge,) = over_seeds_verdicts(_seeds(19, 20, 0.95))
    assert edge.verdict == "pass" and edge.lower_bound is not None and edge.lower_bound < 0.8


def test_the_lower_bound_is_clopper_pearson() -> None:
    # all n passed: P(X = n | p) = p^n = 1 - level  =>  p = (1 - level)^(1/n)
    assert lower_bound(20, 20) == pytest.approx(0.05 ** (1 / 20))  # 0.861
    assert lower_bound(59, 59) > 0.95 > lower_bound(58, 58)  # the zero-failure 59 rule
    assert lower_bound(0, 20) == 0.0
    # k of n: P(X >= k | n, p) = 1 - level at the bound (the binomial tail, summed by hand)
    k, n = 12, 20
    p = lower_bound(k, n)
    tail = sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k, n + 1))
    assert tail == pytest.approx(0.05, abs=1e-9)


def test_with_confidence_the_verdict_is_on_the_bound() -> None:
    items = _seeds(20, 20, 0.8)
    for it in items:
        assert it.criteria[0].over_seeds is not None
        it.criteria[0].over_seeds.confidence = 0.95
    (v,) = over_seeds_verdicts(items)
    assert v.verdict == "pass"  # 0.861 >= 0.8
    for it in items:
        assert it.criteria[0].over_seeds is not None
        it.criteria[0].over_seeds.at_least = 0.9
    assert over_seeds_verdicts(items)[0].verdict == "fail"  # 0.861 < 0.9: not shown


def test_fewer_seeds_than_needed_is_not_judged_and_says_how_many() -> None:
    assert default_min_seeds(0.95) == 20 and default_min_seeds(0.9) == 10
    assert default_min_seeds(0.5) == 2
    items = [_item(s, True, 0.95, min_seeds=20) for s in range(3)]
    (v,) = over_seeds_verdicts(items)
    assert v.verdict == "not_judged" and "needs --seeds N >= 20, ran 3" in v.reason
    assert record_fields(items[:1])["over_seeds"][0].verdict == "not_judged"  # type: ignore[index]


def test_a_seed_item_leaves_its_statistical_check_to_the_share() -> None:
    system = CriterionResult(name="held", expression="x", verdict="pass")
    stat = _item(1, False, 0.5).criteria[0]
    item = ItemRecord(id="loss[seed=1]", status="failed", reason="detected: fail", seed=1)
    item.criteria = [system, stat]
    alone = pooled(item)
    assert alone.status == "passed" and "judged over the seeds" in alone.criteria[1].detail
    assert alone.criteria[1].verdict == "fail"  # the per-seed observation is kept
    both = item.model_copy(
        update={"criteria": [system.model_copy(update={"verdict": "fail"}), stat]}
    )
    assert pooled(both).status == "failed"
    # at one seed the per-seed check decides the item, and the share says it was not judged
    one = single_seed(item)
    assert one.status == "failed" and "not judged, needs --seeds N >= 2" in one.criteria[1].detail


CASE = """
id: coin
title: coin
vessel: minerva-kirkeby-master
initial: {north: 0, east: 0, depth: 50, heading: 0}
duration: 1 s
seed: 7
criteria:
  - name: depth kept
    expect: max(abs(truth.down - 50)) < 1 m
  - name: always holds
    expect: max(abs(truth.down - 50)) < 1 m
    over_seeds: {at_least: 0.6, min_seeds: 3}
  - name: never holds
    expect: max(abs(truth.down - 50)) < 0 m
    over_seeds: {at_least: 0.5, min_seeds: 3}
"""


def _junit(path: Path) -> dict[str, str]:
    """test case name -> passed | failure | skipped"""
    out = {}
    for case in ET.parse(path).getroot().iter("testcase"):
        kids = {child.tag for child in case}
        out[case.get("name", "")] = next(
            (k for k in ("failure", "error", "skipped") if k in kids), "passed"
        )
    return out


def test_a_run_at_seeds_judges_the_share_in_record_junit_and_console(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    case = tmp_path / "coin.yaml"
    case.write_text(textwrap.dedent(CASE), encoding="utf-8")
    out, xml = tmp_path / "many", tmp_path / "many.xml"
    common = ["-p", "no:cacheprovider", "--hilbench-no-report"]
    argv = ["run", str(case), "--seeds", "3", "--out", str(out), "--junitxml", str(xml)]
    assert main([*argv, *common]) == 1  # "never holds" fails over the seeds
    record = json.loads((out / "record.json").read_text())
    assert {i["status"] for i in record["items"]} == {"passed"}  # each seed item passed
    verdicts = {v["criterion"]: v for v in record["over_seeds"]}
    assert verdicts["always holds"]["verdict"] == "pass"
    assert (verdicts["never holds"]["passed"], verdicts["never holds"]["seeds"]) == (0, 3)
    assert verdicts["never holds"]["verdict"] == "fail"
    assert record["seeds_per_case"] == 3 and len(record["seed_robustness"]) == 3
    junit = _junit(xml)
    assert junit["over_seeds[always holds]"] == "passed"
    assert junit["over_seeds[never holds]"] == "failure"
    console = capfd.readouterr().out
    assert "FAILED     coin / never holds: 0/3 seeds (0.0 %), at least 50.0 %" in console
    # a seed item's worst criterion is a verdict of its own, not a per-seed share check
    (line,) = [x for x in console.splitlines() if x.startswith("coin[seed=7] ")]
    assert "depth kept" in line and "never holds" not in line

    # at one seed: the per-seed checks decide the item; the shares are not judged (skipped)
    one, xml1 = tmp_path / "one", tmp_path / "one.xml"
    argv = ["run", str(case), "--out", str(one), "--junitxml", str(xml1)]
    assert main([*argv, *common]) == 1
    (item,) = json.loads((one / "record.json").read_text())["items"]
    assert item["status"] == "failed"
    assert {v["verdict"] for v in json.loads((one / "record.json").read_text())["over_seeds"]} == {
        "not_judged"
    }
    assert _junit(xml1)["over_seeds[never holds]"] == "skipped"
    assert "needs --seeds N >= 3" in capfd.readouterr().out


def test_a_bad_over_seeds_names_file_line_and_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = CASE.replace("{at_least: 0.6, min_seeds: 3}", "{at_least: 1.5}").replace(
        "{at_least: 0.5, min_seeds: 3}", "{at_leest: 0.5}"
    )
    case = tmp_path / "bad.yaml"
    case.write_text(textwrap.dedent(bad), encoding="utf-8")
    assert main(["validate", str(case)]) == 2
    err = capsys.readouterr().err
    assert (
        f"{case}:13:28:" in err and "criteria[1].over_seeds.at_least: Input should be less" in err
    )
    assert "criteria[2].over_seeds.at_leest: unknown key; did you mean at_least?" in err


def test_hilbench_seeds_gates_on_the_share_not_on_the_worst_seed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from hilbench.qualify.seeds import seeds_main
    from hilbench.runner.results import write_run_record

    for at_least, code in ((0.95, 1), (0.5, 0)):
        run = tmp_path / str(at_least)
        items = [_item(s, s < 6, at_least, min_seeds=10) for s in range(10)]  # 60 % pass
        write_run_record(run, items)
        assert seeds_main(["--record", str(run)]) == code
        out = capsys.readouterr().out
        word = "FAILED" if code else "PASSED"
        assert f"over seeds: {word}     loss / detected: 6/10 seeds (60.0 %)" in out
