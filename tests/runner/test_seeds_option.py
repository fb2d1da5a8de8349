"""`hilbench run --seeds N` and the seed-robustness table of `hilbench seeds`."""

from __future__ import annotations

import hashlib
import json
import textwrap
from pathlib import Path

import pytest

from hilbench.cli import main
from hilbench.qualify.seeds import Row, rows_of, seeds_main
from hilbench.runner.record import CriterionResult, ItemRecord
from hilbench.runner.seeds import SEED_STRIDE, derived_seeds, seeded_id, split_seeded_id

CASE = """
id: hold
title: hold
vessel: minerva-kirkeby-master
initial: {north: 0, east: 0, depth: 50, heading: 0}
duration: 6 s
seed: 7
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 50, heading: 0}}
criteria:
  - name: depth kept
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 1 m
    description: "seed margin: a test of the note"
"""


def test_the_seeds_are_the_case_s_own_then_a_fixed_stride() -> None:
    assert derived_seeds(7, 3) == [7, 7 + SEED_STRIDE, 7 + 2 * SEED_STRIDE]
    assert derived_seeds(7, 1) == [7]
    with pytest.raises(ValueError):
        derived_seeds(7, 0)
    assert split_seeded_id(seeded_id("loss[thruster=4]", 1003)) == ("loss[thruster=4]", 1003)
    assert split_seeded_id("loss[thruster=4]") == ("loss[thruster=4]", None)


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_every_item_runs_at_each_seed_and_one_seed_reproduces_alone(tmp_path: Path) -> None:
    case = tmp_path / "hold.yaml"
    case.write_text(textwrap.dedent(CASE), encoding="utf-8")
    many, one = tmp_path / "many", tmp_path / "one"
    common = ["-p", "no:cacheprovider", "--hilbench-no-report"]
    assert main(["run", str(case), "--seeds", "3", "--out", str(many), *common]) == 0
    items = json.loads((many / "record.json").read_text())["items"]
    assert sorted(i["id"] for i in items) == ["hold[seed=1007]", "hold[seed=2007]", "hold[seed=7]"]
    assert {i["seed"] for i in items} == {7, 1007, 2007}
    # the item at a derived seed is the run at that seed, bit for bit
    assert main(["run", str(case), "--seed", "1007", "--out", str(one), *common]) == 0
    (alone,) = json.loads((one / "record.json").read_text())["items"]
    (again,) = [i for i in items if i["seed"] == 1007]
    assert _digest(one / alone["log_file"]) == _digest(many / again["log_file"])
    # and the logs of different seeds differ (the sensors' noise)
    logs = {_digest(many / i["log_file"]) for i in items}
    assert len(logs) == 3
    # the table reads the run: one row, three seeds, the written reason found
    assert seeds_main(["--record", str(many)]) == 0


def test_a_seed_count_below_one_is_a_usage_error(tmp_path: Path, capsys) -> None:
    case = tmp_path / "hold.yaml"
    case.write_text(textwrap.dedent(CASE), encoding="utf-8")
    with pytest.raises(SystemExit) as exc:
        main(["run", str(case), "--seeds", "0"])
    assert exc.value.code == 2
    assert "at least 1" in capsys.readouterr().err


def _item(
    seed: int,
    measured: float | None,
    verdict: str = "pass",
    status: str = "passed",
    sense: str = "<",
    limit: float = 1.0,
    kind: str = "system",
) -> ItemRecord:
    crit = CriterionResult(
        name="c",
        expression="x",
        measured=measured,
        limit=limit,
        sense=sense,
        unit="m",
        verdict=verdict,
        kind=kind,
    )  # type: ignore[arg-type]
    return ItemRecord(id=seeded_id("case", seed), status=status, seed=seed, criteria=[crit])  # type: ignore[arg-type]


def test_the_worst_value_and_margin_over_seeds() -> None:
    # worst of 0.3, 0.7, 0.5 against < 1 m is 0.7: (1 - 0.7) / 1 = 30 % to spare
    (row,) = rows_of([_item(1, 0.3), _item(2, 0.7), _item(3, 0.5)], {})
    assert row.seeds == 3 and row.worst() == 0.7
    assert row.margin() == pytest.approx(0.3)
    assert row.status(0.2) == "ok"
    # against > 2 the worst is the smallest: 2.2 leaves (2.2 - 2) / 2 = 10 %
    (low,) = rows_of([_item(1, 2.2, sense=">", limit=2.0), _item(2, 3.0, sense=">", limit=2.0)], {})
    assert low.worst() == 2.2 and low.margin() == pytest.approx(0.1)
    assert low.status(0.2) == "LOW"
    noted = Row("case", "c", sense="<", limit=1.0, values=[0.9], seeds=1, note="physics")
    assert noted.status(0.2) == "noted"


def test_one_failed_seed_fails_the_row_and_no_limit_has_no_margin() -> None:
    (row,) = rows_of([_item(1, 0.3), _item(2, 1.2, verdict="fail", status="failed")], {})
    assert row.status(0.2) == "FAIL" and row.failed == [2]
    (flag,) = rows_of([_item(1, None, limit=0.0)], {})
    assert flag.margin() is None and flag.status(0.2) == "ok"
