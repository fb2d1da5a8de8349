"""`hilbench seeds PATH...`: does every case pass the reference at N seeds, with margin?

A gate that flips with the seed is not a gate. This runs the program at N seeds
(`hilbench run --seeds N`, see hilbench/runner/seeds.py), or reads such a run (`--record`),
and prints one row per criterion of every test item over its seeds: the worst measured
value, the limit and the margin, the distance of the worst value from the limit as a
fraction of the limit (0.25: a quarter of the limit to spare). A row is

- `ok`     every seed passed and the margin is at least `--margin` (default 0.2);
- `noted`  every seed passed, the margin is smaller, and the criterion's `description`
           gives the reason in writing (it contains "seed margin:");
- `LOW`    every seed passed but with too small a margin and no written reason;
- `FAIL`   a seed failed or errored.

A criterion with no measured value (`always(not alarm)`) or a limit of 0 has no margin: it
is `ok` when every seed passed. A statistical criterion (`over_seeds: {at_least: 0.95}`) is
judged on the share of seeds passing its check, not on its worst seed: `ok` or `FAIL` by
that verdict, `not judged` with fewer seeds than it needs (not a failure of the gate; the
verdict lines below the table say so). Bench self-checks (`kind: bench`) are listed apart.
The exit code is 1 when any row is LOW or FAIL (or an item errored), so CI can gate on it.
The run's record holds the same table (`seed_robustness`, at a 20 % margin) and its report
shows it ("Seed robustness"): `hilbench report RUN_DIR` draws it from the record.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from hilbench.cli import positive_count
from hilbench.runner.record import RunRecord
from hilbench.runner.seeds import MARGIN_WANTED, Row, rows_of, verdict_line

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2
__all__ = ["Row", "check", "rows_of", "seeds_main", "table"]


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.4g}"


def table(rows: list[Row], wanted: float) -> list[str]:
    """The printed table: case, criterion, seeds, worst, limit, margin, status."""
    head = ("case", "criterion", "seeds", "worst", "limit", "margin", "status")
    lines: list[tuple[str, ...]] = [head]
    for kind in ("system", "bench"):
        chosen = [r for r in rows if r.kind == kind]
        if kind == "bench" and chosen:
            lines.append(
                ("-- bench self-checks (not verdicts on the system) --", "", "", "", "", "", "")
            )
        for r in chosen:
            m = r.margin()
            lines.append(
                (
                    r.item,
                    r.criterion[:60],
                    str(r.seeds),
                    f"{_fmt(r.worst())} {r.unit}".rstrip(),
                    f"{r.sense} {_fmt(r.limit)} {r.unit}".strip(),
                    "-" if m is None else f"{100 * m:.0f} %",
                    r.status(wanted) + (f" (seeds {r.failed[:5]})" if r.failed else ""),
                )
            )
    cells = [line for line in lines if line[1]]  # the bench heading spans the row
    widths = [max(len(line[i]) for line in cells) for i in range(7)]
    return ["  ".join(c.ljust(widths[i]) for i, c in enumerate(line)).rstrip() for line in lines]


def check(run_dir: Path, wanted: float) -> tuple[list[Row], list[str], list[str]]:
    """The rows, the written reasons of the `noted` ones, and the statistical verdicts."""
    record = RunRecord.model_validate_json((run_dir / "record.json").read_text(encoding="utf-8"))
    rows = rows_of(record.items)
    notes = [
        f"{r.item} / {r.criterion}: {r.note.strip()}" for r in rows if r.status(wanted) == "noted"
    ]
    verdicts = [verdict_line(r.over_seeds) for r in rows if r.over_seeds is not None]
    return rows, notes, verdicts


def _fraction(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        x = math.nan
    if not 0 <= x < 1:  # a share of the limit: 0.2 is 20 %
        raise argparse.ArgumentTypeError(f"a fraction of the limit in [0, 1), not {text!r}")
    return x


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="hilbench seeds", description=__doc__.split("\n")[0])
    p.add_argument("paths", nargs="*", metavar="PATH", help="test cases to run")
    p.add_argument("--seeds", type=positive_count, default=20, help="seeds per item (default 20)")
    p.add_argument("--record", help="check this run directory instead of running")
    p.add_argument(
        "--margin",
        type=_fraction,
        default=MARGIN_WANTED,
        help=f"margin wanted (default {MARGIN_WANTED})",
    )
    p.add_argument(
        "--report",
        action="store_true",
        help="also write the run's HTML report (long for a big program; else: hilbench report)",
    )
    p.add_argument("-n", help="parallel workers (pytest-xdist)")
    p.add_argument("--out", default="reports/seeds", help="run directory")
    p.add_argument("--markdown", help="also write the table to this file")
    p.add_argument(
        "--control",
        help="run every case against this system (hilbench run --control), e.g. the second "
        "known-good system hilbench.control.altref:AltDP",
    )
    return p


def seeds_main(argv: list[str]) -> int:
    args = _parser().parse_args(argv)
    if args.record:
        run_dir = Path(args.record)
        if not (run_dir / "record.json").is_file():
            print(
                f"hilbench seeds: {run_dir}: no record.json (not a run directory)", file=sys.stderr
            )
            return EXIT_USAGE
    elif not args.paths:
        print("hilbench seeds: give the test cases (PATH...) or --record RUN_DIR", file=sys.stderr)
        return EXIT_USAGE
    else:
        from hilbench.cli import main as hilbench

        run_dir = Path(args.out)
        argv_run = ["run", *args.paths, "--seeds", str(args.seeds), "--out", str(run_dir)]
        argv_run += ["-n", args.n] if args.n else []
        argv_run += [f"--control={args.control}"] if args.control else []
        code = hilbench([*argv_run] if args.report else [*argv_run, "--hilbench-no-report"])
        if code == EXIT_USAGE or not (run_dir / "record.json").is_file():
            return EXIT_USAGE
    rows, notes, verdicts = check(run_dir, args.margin)
    lines = table(rows, args.margin)
    print("\n".join(lines))
    for note in notes:
        print(f"noted: {note}")
    for line in verdicts:
        print(f"over seeds: {line}")
    bad = [r for r in rows if r.status(args.margin) in ("LOW", "FAIL")]
    seeds = max((r.seeds for r in rows), default=0)
    print(f"seed_robustness {len(rows) - len(bad)}/{len(rows)} criteria at {seeds} seeds")
    if args.markdown:
        try:
            markdown = Path(args.markdown)
            markdown.parent.mkdir(parents=True, exist_ok=True)
            markdown.write_text("\n".join(_markdown(rows, args.margin)) + "\n", encoding="utf-8")
        except OSError as exc:
            print(f"hilbench seeds: {args.markdown}: cannot write: {exc.strerror}", file=sys.stderr)
            return EXIT_USAGE
    return EXIT_FAILED if bad else EXIT_OK


def _markdown(rows: list[Row], wanted: float) -> list[str]:
    out = [
        "| case | criterion | kind | seeds | worst | limit | margin | status |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        m = r.margin()
        out.append(
            f"| {r.item} | {r.criterion} | {r.kind} | {r.seeds} | {_fmt(r.worst())} {r.unit} | "
            f"{r.sense} {_fmt(r.limit)} {r.unit} | {'-' if m is None else f'{100 * m:.0f} %'} | "
            f"{r.status(wanted)} |"
        )
    return out


def main() -> None:  # python -m hilbench.qualify.seeds
    sys.exit(seeds_main(sys.argv[1:]))


if __name__ == "__main__":
    main()
