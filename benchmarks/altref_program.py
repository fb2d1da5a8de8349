"""Run the shipped functional and FMEA programs against AltDP, the second known-good system.

    PYTHONPATH=$PWD python benchmarks/altref_program.py [--seeds N] [-k SUBSTR] [-j JOBS]

Every test item of testcases/functional and testcases/fmea is run with its `control` replaced
by `hilbench.control.altref:AltDP` (the case's own criteria unchanged), at its own seed and
at the seeds 1..N. Prints one line per item and seed that fails, with the failing criteria
and their measured values, then a pass table per item (passed/run and the worst value of
each criterion that ever failed).
"""

from __future__ import annotations

import argparse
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


def run_one(args: tuple[Any, int | None]) -> tuple[str, int, str, list[tuple[str, str, str]]]:
    from hilbench.runner.execute import judge, simulate

    case, seed = args
    with tempfile.TemporaryDirectory() as tmp:
        outcome = simulate(case, Path(tmp), seed, timeout=600.0)
        record = judge(case, outcome)
    bad = [
        (c.name, c.verdict, f"{c.measured} {c.sense} {c.limit} {c.detail}")
        for c in record.criteria
        if c.verdict in ("fail", "error")
    ]
    return (
        case.id,
        record.seed,
        record.status if not bad else "failed",
        bad or ([("", record.status, record.reason)] if record.status != "passed" else []),
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=0, help="also run seeds 1..N")
    parser.add_argument("-k", default="", help="only items whose id contains this")
    parser.add_argument("-j", type=int, default=2, help="processes")
    ns = parser.parse_args(argv)
    cases = altref_cases(ns.k)
    jobs: list[tuple[Any, int | None]] = []
    for case in cases:
        jobs.append((case, None))
        jobs += [(case, s) for s in range(1, ns.seeds + 1) if s != case.seed]
    table: dict[str, list[int]] = {}
    failures: dict[str, list[str]] = {}
    with ProcessPoolExecutor(max_workers=ns.j) as pool:
        for item, seed, status, bad in pool.map(run_one, jobs):
            row = table.setdefault(item, [0, 0])
            row[1] += 1
            if status == "passed":
                row[0] += 1
            else:
                for name, verdict, observed in bad:
                    line = f"{item} seed {seed}: {verdict} {name}: {observed}"
                    print(line, flush=True)
                    failures.setdefault(item, []).append(line)
    print("\n| item | passed / run |\n| --- | --- |")
    for item, (ok, n) in table.items():
        print(f"| {item} | {ok} / {n} |")
    total_ok = sum(r[0] for r in table.values())
    total = sum(r[1] for r in table.values())
    print(f"\n{total_ok} / {total} item runs passed")
    return 0 if total_ok == total else 1


if __name__ == "__main__":
    sys.exit(main())
