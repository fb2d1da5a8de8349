"""Run the shipped functional and FMEA programs against AltDP, the second known-good system.

    PYTHONPATH=$PWD python benchmarks/altref_program.py [--seeds N] [-k SUBSTR] [-j JOBS]

Every test item of testcases/functional and testcases/fmea is run with its `control` replaced
by `hilbench.control.altref:AltDP` (the case's own criteria unchanged), at its own seed and
at the seeds 1..N. Prints one line per item and seed that fails, with the failing criteria
and their measured values, then a table per item: passed/run, and its tightest criterion
over all seeds (worst value, limit, margin as a share of the limit; negative: failed).
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
PROGRAMS = ("testcases/functional", "testcases/fmea")
ALTDP = "hilbench.control.altref:AltDP"


def altref_cases(pattern: str = "") -> list[Any]:
    from hilbench.scenario import load_testcases
    from hilbench.scenario.setup import ControlSetup

    cases = []
    for program in PROGRAMS:
        for case in load_testcases(ROOT / program):
            if pattern and pattern not in case.id:
                continue
            cases.append(case.model_copy(update={"control": ControlSetup(module=ALTDP)}))
    return cases


Row = tuple[str, float, float, float]  # criterion, measured, limit, margin (share of limit)


def margin_of(measured: float | None, limit: float | None, sense: str) -> float | None:
    """How far a passing value is from its limit, as a share of the limit (negative: fails)."""
    if measured is None or limit is None or not sense or limit == 0:
        return None
    gap = limit - measured if sense.startswith("<") else measured - limit
    return gap / abs(limit)


def run_one(args: tuple[Any, int | None]) -> tuple[str, int, str, list[str], list[Row]]:
    from hilbench.runner.execute import judge, simulate

    case, seed = args
    with tempfile.TemporaryDirectory() as tmp:
        outcome = simulate(case, Path(tmp), seed, timeout=900.0)
        record = judge(case, outcome)
    bad = [
        f"{c.verdict} {c.name}: {c.measured} {c.sense} {c.limit} {c.detail}"
        for c in record.criteria
        if c.verdict in ("fail", "error")
    ]
    if record.status != "passed" and not bad:
        bad = [f"{record.status}: {record.reason}"]
    rows = []
    for c in record.criteria:
        m = margin_of(c.measured, c.limit, c.sense)
        if m is not None and c.measured is not None and c.limit is not None:
            rows.append((c.name, float(c.measured), float(c.limit), m))
    return case.id, record.seed, record.status, bad, rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=0, help="also run seeds 1..N")
    parser.add_argument("-k", default="", help="only items whose id contains this")
    parser.add_argument("-j", type=int, default=2, help="processes")
    ns = parser.parse_args(argv)
    jobs: list[tuple[Any, int | None]] = []
    for case in altref_cases(ns.k):
        jobs.append((case, None))
        jobs += [(case, s) for s in range(1, ns.seeds + 1) if s != case.seed]
    table: dict[str, list[int]] = {}
    tightest: dict[str, Row] = {}
    with ProcessPoolExecutor(max_workers=ns.j) as pool:
        for item, seed, status, bad, rows in pool.map(run_one, jobs):
            row = table.setdefault(item, [0, 0])
            row[1] += 1
            row[0] += status == "passed"
            for line in bad:
                print(f"{item} seed {seed}: {line}", flush=True)
            for r in rows:
                if item not in tightest or r[3] < tightest[item][3]:
                    tightest[item] = r
    print("\n| item | passed / run | tightest criterion | worst value | limit | margin |")
    print("| --- | --- | --- | --- | --- | --- |")
    for item, (ok, n) in table.items():
        name, value, limit, m = tightest.get(item, ("(none numeric)", math.nan, math.nan, math.nan))
        print(f"| {item} | {ok} / {n} | {name} | {value:.4g} | {limit:.4g} | {100 * m:.0f} % |")
    total_ok = sum(r[0] for r in table.values())
    total = sum(r[1] for r in table.values())
    print(f"\n{total_ok} / {total} item runs passed")
    return 0 if total_ok == total else 1


if __name__ == "__main__":
    sys.exit(main())
