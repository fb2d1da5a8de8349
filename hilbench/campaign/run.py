"""`hilbench campaign FILE`: run a campaign; `hilbench campaign query DIR SQL`; `... report DIR`.

The coordinator holds the plan (the fixed samples, or one bisection per point), hands
samples to an executor, and writes each result the moment it comes back. Started again on
the same directory it resumes: a sample whose row is already there is never run again
(rows are keyed by the sample's content), and a search replays its probes from them.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hilbench.campaign.executors import DaskExecutor, Done, Executor, LocalExecutor
from hilbench.campaign.search import Bisection
from hilbench.campaign.space import Sample, make_sample, points, template_doc, validate_sample
from hilbench.campaign.spec import Campaign, load_campaign
from hilbench.campaign.store import InUse, Store, write_manifest
from hilbench.campaign.worker import slug
from hilbench.scenario.sources import Doc
from hilbench.yamlload import InputError, Problem

EXIT_OK, EXIT_ERRORS, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130
FLUSH_S = 60.0


@dataclass
class Plan:
    """What to run: every point once, or a bisection per point."""

    campaign: Campaign
    template: Doc
    points: list[dict[str, Any]]
    searches: list[Bisection] = field(default_factory=list)
    order: list[str] = field(default_factory=list)  # sample keys in the order first seen
    samples: dict[str, Sample] = field(default_factory=dict)

    def __post_init__(self) -> None:
        s = self.campaign.search
        if s is not None:
            self.searches = [Bisection(i, p, s) for i, p in enumerate(self.points)]

    def _sample(self, values: dict[str, Any], point: int, group: int | None) -> Sample:
        sample = make_sample(self.campaign, self.template, values, point, group)
        if sample.key not in self.samples:
            self.samples[sample.key] = sample
            self.order.append(sample.key)
        return sample

    def check(self) -> None:
        """Every sample validates before anything runs (a search: at its bracket's ends)."""
        s = self.campaign.search
        for i, p in enumerate(self.points):
            values = [p] if s is None else [{**p, s.parameter: s.low}, {**p, s.parameter: s.high}]
            for v in values:
                validate_sample(self.campaign, self.template, make_sample(
                    self.campaign, self.template, v, i, None))  # fmt: skip

    def initial(self) -> list[Sample]:
        if self.campaign.search is None:
            return [self._sample(p, i, None) for i, p in enumerate(self.points)]
        return [self._probe(b) for b in self.searches if b.next_value() is not None]

    def _probe(self, b: Bisection) -> Sample:
        assert self.campaign.search is not None
        value = b.next_value()
        values = {**b.point, self.campaign.search.parameter: value}
        return self._sample(values, b.group, b.group)

    def on_row(self, sample: Sample, row: dict[str, Any]) -> list[Sample]:
        """A finished sample; the probes it makes ready (a search's next value)."""
        if sample.group is None or self.campaign.search is None:
            return []
        b = self.searches[sample.group]
        value = sample.values[self.campaign.search.parameter]
        if b.done or value != b.next_value():
            return []
        b.record(float(value), row.get("status") == "passed")
        return [] if b.done else [self._probe(b)]


def criteria_columns(template: Doc) -> dict[str, str]:
    names = [c.get("name", "") for c in template.data.get("criteria", []) if isinstance(c, dict)]
    out: dict[str, str] = {}
    for name in names:
        s, n = slug(str(name)), 2
        base = s
        while s in out.values():
            s, n = f"{base}_{n}", n + 1
        out[str(name)] = s
    return out


def manifest(campaign: Campaign, criteria: dict[str, str]) -> dict[str, Any]:
    return {
        "id": campaign.id,
        "title": campaign.title,
        "description": campaign.description,
        "file": str(campaign.file),
        "template": str(campaign.template_path),
        "parameters": {
            n: {
                "unit": p.unit,
                "description": p.description,
                "paths": [t.path for t in p.targets()],
            }
            for n, p in campaign.parameters.items()
        },
        "grid": list(campaign.grid),
        "drawn": sorted(
            set(campaign.latin_hypercube.ranges if campaign.latin_hypercube else ())
            | set(campaign.monte_carlo.draws if campaign.monte_carlo else ())
        ),
        "search": campaign.search.model_dump() if campaign.search else None,
        "angle": campaign.report.angle,
        "criteria": criteria,
        "keep_logs": campaign.keep_logs.model_dump(),
    }


@dataclass
class Summary:
    out: Path
    samples: int = 0
    ran: int = 0
    cached: int = 0
    retried: int = 0
    errors: int = 0
    wall: float = 0.0


def run_campaign(
    campaign: Campaign,
    out: Path,
    executor: Executor,
    progress: Callable[[str], None] | None = None,
) -> Summary:
    """Run (or resume) the campaign into out; returns what happened."""
    t0 = time.monotonic()
    template = template_doc(campaign)
    plan = Plan(campaign, template, points(campaign))
    plan.check()
    criteria = criteria_columns(template)
    out.mkdir(parents=True, exist_ok=True)
    write_manifest(out, manifest(campaign, criteria))
    keep = campaign.keep_logs
    try:
        store = Store(out, criteria, keep.failures, keep.worst, keep.max_failures)
    except InUse:
        executor.close()
        raise
    summary = Summary(out)
    waiting: dict[str, list[Sample]] = {}  # key -> the plan's samples awaiting that result
    last_flush = time.monotonic()
    params = list(campaign.parameters)

    followups: set[str] = set()  # a search's next probes: run before new searches start

    def hand_out(samples: list[Sample], follow: bool = False) -> None:
        ready = list(samples)
        if follow:
            followups.update(s.key for s in ready)
        while ready:
            s = ready.pop(0)
            if store.has(s.key):
                summary.cached += s.key not in waiting
                more = plan.on_row(s, store.rows[s.key])
                followups.update(m.key for m in more)
                ready += more
                continue
            if s.key in waiting:
                waiting[s.key].append(s)
                continue
            waiting[s.key] = [s]
            executor.submit(s.payload(campaign.timeout), first=s.key in followups)

    try:
        hand_out(plan.initial())
        while waiting:
            for done in executor.wait():
                samples = waiting.pop(done.key)
                row = _row(samples[0], done)
                store.add(row, done.result["log"] if done.result else b"")
                summary.ran += 1
                summary.retried += done.attempts > 1
                summary.errors += row["status"] == "error"
                nxt: list[Sample] = []
                for s in samples:
                    nxt += plan.on_row(s, row)
                hand_out(nxt, follow=True)
                if progress is not None:
                    progress(_progress_line(summary, plan, row))
            if time.monotonic() - last_flush > FLUSH_S:
                store.write_samples(plan.order, params)
                last_flush = time.monotonic()
    finally:
        executor.close()
        store.write_samples(plan.order, params)
        store.write_limits([b.result() for b in plan.searches if b.done])
        store.close()
    summary.samples = len(plan.order)
    summary.wall = time.monotonic() - t0
    return summary


def _row(sample: Sample, done: Done) -> dict[str, Any]:
    if done.result is not None:
        body = dict(done.result["row"])
    else:
        body = {"status": "error", "reason": done.error, "seed": sample.seed}
        body |= {"sim_time": 0.0, "wall_time": 0.0}
    row: dict[str, Any] = {
        "key": sample.key,
        "case_id": sample.case_id,
        "point": sample.point,
        "group": sample.group,
        **{f"p_{k}": v for k, v in sample.values.items()},
        "attempts": done.attempts,
        "lost": list(done.lost),
    }
    row.update(body)
    return row


def _progress_line(s: Summary, plan: Plan, row: dict[str, Any]) -> str:
    searches = ""
    if plan.searches:
        ended = sum(b.done for b in plan.searches)
        searches = f", searches {ended}/{len(plan.searches)} ended"
    retry = f" (attempt {row['attempts']})" if row.get("attempts", 1) > 1 else ""
    return (
        f"[{s.ran + s.cached}] {row['status']:<7} {row['case_id']}{retry}  "
        f"{row.get('wall_time', 0):.1f} s{searches}"
    )


def _scheduler_from_project(start: Path) -> tuple[str | None, int | None]:
    from hilbench.project.config import find_project

    project = find_project(start) or find_project()
    table = (project.settings.campaign or {}) if project else {}
    scheduler = table.get("scheduler")
    workers = table.get("workers")
    return (
        str(scheduler) if scheduler else None,
        int(workers) if isinstance(workers, int) and workers > 0 else None,
    )


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="hilbench campaign",
        description="Run a campaign (campaigns/*.yaml): samples over a test case, searches, "
        "results in DIR (resumed when DIR holds part of the same campaign). "
        "Also: `hilbench campaign query DIR SQL`, `hilbench campaign report DIR`.",
    )
    p.add_argument("file", metavar="FILE", help="the campaign file")
    p.add_argument("--out", help="campaign directory (default reports/campaign-<id>)")
    p.add_argument(
        "--workers", type=int, help="local worker processes (default: the machine's cores)"
    )
    p.add_argument(
        "--scheduler",
        metavar="tcp://HOST:8786",
        help="run on this Dask scheduler (default: [campaign] scheduler of hilbench.toml; "
        "none: local worker processes)",
    )
    p.add_argument("--local", action="store_true", help="local processes even if configured")
    p.add_argument("--no-report", action="store_true", help="do not write report.html")
    p.add_argument("-q", "--quiet", action="store_true", help="no line per sample")
    return p


def campaign_main(argv: list[str]) -> int:
    if argv and argv[0] == "query":
        return _query_main(argv[1:])
    if argv and argv[0] == "report":
        return _report_main(argv[1:])
    args = _parser().parse_args(argv)
    try:
        campaign = load_campaign(args.file)
        template_doc(campaign)
    except InputError as exc:
        print(exc, file=sys.stderr)
        return EXIT_USAGE
    out = Path(args.out) if args.out else Path("reports") / f"campaign-{campaign.id}"
    scheduler, workers = _scheduler_from_project(Path(args.file).parent)
    scheduler = None if args.local else (args.scheduler or scheduler)
    try:
        executor = _executor(scheduler, args.workers or workers, campaign.attempts, out)
    except (ImportError, OSError, TimeoutError, ValueError) as exc:
        print(
            f"hilbench campaign: cannot use the Dask scheduler {scheduler}: {exc}", file=sys.stderr
        )
        return EXIT_USAGE
    where = (
        f"Dask scheduler {scheduler}"
        if scheduler
        else f"{_local_count(args, workers)} local workers"
    )
    print(f"campaign {campaign.id}: {out} ({where})")
    progress = None if args.quiet else (lambda line: print(line, flush=True))
    try:
        summary = run_campaign(campaign, out, executor, progress)
    except (InputError, InUse) as exc:
        print(exc, file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"interrupted: the finished samples are in {out}; run again to resume")
        return EXIT_INTERRUPTED
    print(
        f"{summary.samples} samples: {summary.ran} run, {summary.cached} already done, "
        f"{summary.retried} retried after a lost worker, {summary.errors} in error; "
        f"{summary.wall:.1f} s"
    )
    if not args.no_report:
        from hilbench.campaign.report import write_report

        print(f"report: {write_report(out)}")
    return EXIT_ERRORS if summary.errors else EXIT_OK


def _local_count(args: argparse.Namespace, workers: int | None) -> int:
    return int(args.workers or workers or os.cpu_count() or 1)


def _executor(scheduler: str | None, workers: int | None, attempts: int, out: Path) -> Executor:
    if scheduler:
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise ImportError(
                "Dask distributed is not installed: pip install 'hilbench[campaign]'"
            ) from None
        return DaskExecutor(scheduler, attempts)
    return LocalExecutor(workers or os.cpu_count() or 1, attempts)


def _query_main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(
        prog="hilbench campaign query",
        description="SQL over a campaign's results (DuckDB): tables `samples` and `limits`.",
    )
    p.add_argument("dir", metavar="DIR")
    p.add_argument("sql", metavar="SQL")
    p.add_argument("--csv", action="store_true", help="print CSV instead of a table")
    args = p.parse_args(argv)
    from hilbench.campaign.store import SAMPLES, query

    if not (Path(args.dir) / SAMPLES).is_dir():
        print(f"hilbench campaign query: {args.dir}: no campaign results here", file=sys.stderr)
        return EXIT_USAGE
    try:
        import duckdb
    except ImportError:
        print(
            "hilbench campaign query needs DuckDB: pip install 'hilbench[campaign]'",
            file=sys.stderr,
        )
        return EXIT_USAGE
    try:
        frame = query(Path(args.dir), args.sql)
    except duckdb.Error as exc:
        print(f"hilbench campaign query: {exc}", file=sys.stderr)
        return EXIT_USAGE
    import pandas as pd

    with pd.option_context(
        "display.max_rows", 500, "display.max_columns", 50, "display.width", 200
    ):
        print(frame.to_csv(index=False) if args.csv else frame.to_string(index=False))
    return EXIT_OK


def _report_main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(
        prog="hilbench campaign report", description="(re)write report.html"
    )
    p.add_argument("dir", metavar="DIR")
    args = p.parse_args(argv)
    from hilbench.campaign.report import write_report

    try:
        print(write_report(Path(args.dir)))
    except (OSError, ValueError) as exc:
        print(f"hilbench campaign report: {exc}", file=sys.stderr)
        return EXIT_USAGE
    return EXIT_OK


def problems_text(problems: list[Problem]) -> str:
    return "\n".join(str(p) for p in problems)
