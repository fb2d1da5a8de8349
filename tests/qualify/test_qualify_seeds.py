"""`hilbench qualify --seeds N` runs its k-th pass at the k-th seed `hilbench run --seeds N`
gives each case (hilbench.runner.seeds.derived_seeds): one seed rule for the whole bench."""

from __future__ import annotations

import argparse
import json
import textwrap
from pathlib import Path

import pytest

from hilbench.qualify import run
from hilbench.runner.seeds import derived_seeds

CASES = """
id: {id}
title: {id}
vessel: minerva-kirkeby-master
initial: {{north: 0, east: 0, depth: 50, heading: 0}}
duration: 1 s
seed: {seed}
criteria:
  - name: depth kept
    expect: max(abs(truth.down - 50)) < 1 m
"""


def test_each_pass_runs_every_case_at_its_own_derived_seed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # two cases with different seeds: a global override (the old rule, 101 for every case)
    # would give both the same seed; the shared rule gives each its own + 1000 k
    for case_id, seed in (("a", 7), ("b", 40)):
        text = textwrap.dedent(CASES.format(id=case_id, seed=seed))
        (tmp_path / f"{case_id}.yaml").write_text(text, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    args = argparse.Namespace(k=None, m=None, n=None, timeout=60.0)
    seeds: dict[str, list[int]] = {"a": [], "b": []}
    for k in run.seed_list(3):
        out = tmp_path / f"pass{k}"
        statuses = run._run_program(["a.yaml", "b.yaml"], out, args, None, False, k)
        assert statuses == {"a": "passed", "b": "passed"}  # ids unchanged across passes
        for item in json.loads((out / "record.json").read_text())["items"]:
            seeds[item["id"]].append(item["seed"])
    assert seeds == {"a": derived_seeds(7, 3), "b": derived_seeds(40, 3)}
