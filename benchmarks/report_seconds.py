"""Report generation time for a 50-item synthetic run: prints `report_seconds <value>`.

The run mixes outcomes as a real FMEA program does (mostly passed, some failed, marginal,
errored and skipped) with 10-minute logs at 10 Hz; the time covers reading the record and
logs, drawing every figure and writing index.html. Target: below 15 s on the CI machine.
Also printed: the CPU seconds of the report and its worker processes, and the size of
index.html. `--workers 1` draws serially, for comparison.
"""

from __future__ import annotations

import argparse
import resource
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "report"))

from report_synthetic import criterion, item, write_run

from hilbench.report import write_report

N_ITEMS = 50
DURATION_S = 600.0


def fifty_items() -> list:  # type: ignore[type-arg]
    items = []
    for k in range(N_ITEMS):
        if k % 10 == 3:
            items.append(item(f"fail-{k}", "failed", [criterion("pos", 2.5, 2.0, "fail")]))
        elif k % 10 == 6:
            items.append(
                item(f"marg-{k}", "passed", [criterion("pos", 1.9, 2.0, "marginal", marginal=1.6)])
            )
        elif k == 49:
            items.append(item(f"err-{k}", "error", [], reason="hung", log_file=None))
        else:
            items.append(item(f"pass-{k}", "passed", [criterion("pos", 0.8, 2.0, "pass")]))
    return items


def cpu_seconds() -> float:
    """User and system CPU time of this process and of its finished children (the report's
    worker processes are joined before write_report returns)."""
    own, children = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, help="as hilbench report --workers")
    workers = parser.parse_args().workers
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = write_run(Path(tmp), fifty_items(), duration=DURATION_S)
        start, cpu = time.perf_counter(), cpu_seconds()
        out = write_report(run_dir, workers=workers)
        wall = time.perf_counter() - start
        print(f"report_seconds {wall:.2f}")
        # on a shared machine the CPU time says more than the wall time
        print(f"report_cpu_seconds {cpu_seconds() - cpu:.2f}")
        print(f"report_bytes {out.stat().st_size}")


if __name__ == "__main__":
    main()
