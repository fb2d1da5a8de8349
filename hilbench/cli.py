"""The `hilbench` command. Each subcommand is thin and calls into its room.

Exit codes: 0 all passed, 1 failures or errors, 2 usage or validation error.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path

from hilbench import __version__

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


def _cmd_run(args: argparse.Namespace, extra: list[str]) -> int:
    import pytest

    from hilbench.runner.invoke import parallel_problem, program_argv
    from hilbench.runner.results import default_run_dir

    parallel = parallel_problem(args.n)
    problems = [parallel] if parallel else _program_problems(args.program)
    problems = problems or _validation_problems(args.paths)
    if problems:
        for p in problems:
            print(p, file=sys.stderr)
        print(f"hilbench: {len(problems)} problem(s); nothing was run", file=sys.stderr)
        return EXIT_USAGE
    out = Path(args.out) if args.out else default_run_dir()
    pytest_args = program_argv(args.paths, out, k=args.k, m=args.m, n=args.n, timeout=args.timeout)
    if args.junitxml:
        pytest_args += ["--junitxml", args.junitxml]
    if args.seed is not None:
        pytest_args += ["--hilbench-seed", str(args.seed)]
    if args.seeds != 1:
        pytest_args += ["--hilbench-seeds", str(args.seeds)]
    if args.fmea:
        pytest_args += ["--hilbench-report-fmea", args.fmea]
    if args.program:
        pytest_args += ["--hilbench-program", str(Path(args.program).resolve())]
    if args.x:
        pytest_args.append("-x")
    code = int(pytest.main(pytest_args + extra))
    if code == 5:
        print("hilbench: no test cases found in " + " ".join(args.paths), file=sys.stderr)
        return EXIT_USAGE
    if code in (0, 1):
        report = out / "index.html"
        print(
            f"hilbench: report in {report}" if report.is_file() else f"hilbench: results in {out}"
        )
        return code
    print(f"hilbench: pytest ended with exit code {code}", file=sys.stderr)
    return EXIT_FAILED if code == 3 else EXIT_USAGE


def _program_problems(program: str | None) -> list[str]:
    if not program:
        return []
    from hilbench.runner.program import load_program
    from hilbench.yamlload import InputError

    try:
        load_program(program)
    except InputError as exc:
        return [str(p) for p in exc.problems]
    return []


def _validation_problems(paths: list[str]) -> list[str]:
    from hilbench.scenario import validate_paths

    missing = [p for p in paths if not Path(p).exists()]
    if missing:
        return [f"{p}: no such file or directory" for p in missing]
    problems = [str(p) for p in validate_paths([Path(p) for p in paths])]
    return problems or _setup_problems(paths)


def _setup_problems(paths: list[str]) -> list[str]:
    """Build (without running) every item, so unknown fixtures, thrusters and sensors are
    found before anything runs."""
    from hilbench.scenario import load_testcases
    from hilbench.sim.build import BuildSkipped, build_simulation
    from hilbench.yamlload import InputError

    problems: list[str] = []
    for path in paths:
        for case in load_testcases(Path(path)):
            try:
                built = build_simulation(case, case.seed)
            except InputError as exc:
                problems += [str(p) for p in exc.problems]
                continue
            except BuildSkipped:
                continue
            if case.link.kind == "inprocess" and case.control.ardupilot is None:
                problems += [str(p) for p in _signal_problems(case, built.simulation)]
            close = getattr(built.simulation.parts.control, "close", None)
            if callable(close):
                close()
    return problems


def _signal_problems(case: object, sim: object) -> list[object]:
    """Unknown signals in criteria and conditions, from the columns of a zero-length run.

    A control system's own signals may first appear later in a run, so `cs.*` names are
    checked only for the reference system's alarms and estimates (declared at reset)."""
    from hilbench.scenario import TestCase, parse_expression
    from hilbench.scenario.checks import validate_signals
    from hilbench.sim.loop import Simulation, Timing

    assert isinstance(case, TestCase) and isinstance(sim, Simulation)
    sim.timing = Timing(sim.timing.step, sim.timing.control_period, sim.timing.log_period, 0.0)
    result = sim.run()
    if result.error is not None:
        return []  # the run itself will report it
    known = {str(c) for c in result.log.columns}
    texts = [c.expect for c in case.criteria] + [ev.when for ev in case.events if ev.when]
    used = set().union(*(parse_expression(t).signals() for t in texts)) if texts else set()
    checked = ("cs.alarm.", "cs.estimate.") if case.control.reference is not None else ()
    known |= {n for n in used if n.startswith("cs.") and not n.startswith(checked)}
    return list(validate_signals(case, known))


def _worksheet_problems() -> list[str]:
    """The project's FMEA worksheet (fixtures/fmea/), which the report reads."""
    folder = Path("fixtures") / "fmea"
    if not folder.is_dir():
        return []
    from hilbench.report.traceability import load_worksheets
    from hilbench.yamlload import InputError

    try:
        load_worksheets(folder)
    except InputError as exc:
        return [str(p) for p in exc.problems]
    return []


def _cmd_validate(args: argparse.Namespace, extra: list[str]) -> int:
    problems = _validation_problems(args.paths) + _worksheet_problems()
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        return EXIT_USAGE
    print(f"hilbench: {' '.join(args.paths)}: valid")
    return EXIT_OK


def _cmd_list(args: argparse.Namespace, extra: list[str]) -> int:
    from hilbench.scenario import load_testcases
    from hilbench.yamlload import InputError

    rows = [("id", "category", "tags", "fmea")]
    try:
        for path in args.paths:
            for case in load_testcases(Path(path)):
                rows.append((str(case.id), case.category, ",".join(case.tags), ",".join(case.fmea)))
    except InputError as exc:
        print(exc, file=sys.stderr)
        return EXIT_USAGE
    widths = [max(len(r[i]) for r in rows) for i in range(4)]
    for r in rows:
        print("  ".join(c.ljust(widths[i]) for i, c in enumerate(r)).rstrip())
    return EXIT_OK


def _cmd_schema(args: argparse.Namespace, extra: list[str]) -> int:
    from hilbench.scenario import testcase_json_schema

    text = json.dumps(testcase_json_schema(), indent=2)
    if args.output:
        Path(args.output).write_text(text + "\n", encoding="utf-8")
        return EXIT_OK
    try:
        print(text)
    except BrokenPipeError:  # `hilbench schema | head`
        sys.stderr.close()
    return EXIT_OK


def _delegate(module: str, func: str) -> Callable[[argparse.Namespace, list[str]], int]:
    def run(args: argparse.Namespace, extra: list[str]) -> int:
        import importlib

        try:
            main: Callable[[list[str]], int] = getattr(importlib.import_module(module), func)
        except (ImportError, AttributeError) as exc:
            print(f"hilbench {args.command}: not available in this build: {exc}", file=sys.stderr)
            return EXIT_USAGE
        return int(main(list(args.rest) + extra))

    return run


def _seed_count(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"a count of at least 1, not {text!r}")
    return n


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="hilbench", description="ROV control HIL/SIL test bench")
    parser.add_argument("--version", action="version", version=f"hilbench {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    run = sub.add_parser("run", help="run YAML test cases and write a report")
    run.add_argument("paths", nargs="+", metavar="PATH")
    run.add_argument("-k", help="only items whose id matches this pytest -k expression")
    run.add_argument("-m", help="only items with these tags/categories (pytest -m expression)")
    run.add_argument("-n", help="parallel workers (pytest-xdist), e.g. 2 or auto")
    run.add_argument("-x", action="store_true", help="stop at the first failure")
    run.add_argument("--junitxml", help="write JUnit XML here")
    run.add_argument("--seed", type=int, help="override every test case's seed")
    run.add_argument(
        "--seeds",
        type=_seed_count,
        default=1,
        metavar="N",
        help="run every item at N seeds: its own and N-1 derived ones (ids end in [seed=S])",
    )
    run.add_argument("--out", help="run directory (default reports/run-<UTC time>)")
    run.add_argument("--timeout", type=float, help="wall-clock limit per item, s (default 600)")
    run.add_argument("--fmea", help="FMEA worksheet for the report's traceability")
    run.add_argument(
        "--program",
        help="program file for the record's header: title, revision, phase (FAT...), "
        "the system under test's version and commit, the parties",
    )
    run.set_defaults(func=_cmd_run)

    validate = sub.add_parser("validate", help="check test cases without running them")
    validate.add_argument("paths", nargs="+", metavar="PATH")
    validate.set_defaults(func=_cmd_validate)

    lst = sub.add_parser("list", help="print ids, categories, tags and FMEA references")
    lst.add_argument("paths", nargs="+", metavar="PATH")
    lst.set_defaults(func=_cmd_list)

    schema = sub.add_parser("schema", help="print the JSON Schema of the test-case language")
    schema.add_argument("-o", "--output", help="write to this file")
    schema.set_defaults(func=_cmd_schema)

    for name, text in (
        ("report", "regenerate a run's HTML report (hilbench report --help)"),
        ("compare", "compare two runs: status changes and criteria, worst first"),
        ("compare-external", "compare a test item's log with a sea-trial log (CSV/Parquet)"),
        ("control", "serve a control system over a SIL/HIL link"),
        ("qualify", "score the test program on faulty control systems (mutants)"),
        ("seeds", "run the program at N seeds; worst value, limit and margin per criterion"),
    ):
        sub.add_parser(name, help=text, add_help=False)
    return parser


DELEGATED = {
    "report": ("hilbench.report", "report_main"),
    "compare": ("hilbench.report", "compare_main"),
    "compare-external": ("hilbench.report", "compare_external_main"),
    "control": ("hilbench.protocol", "control_main"),
    "qualify": ("hilbench.qualify", "qualify_main"),
    "seeds": ("hilbench.qualify.seeds", "seeds_main"),
}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in DELEGATED:  # the room parses its own arguments
        module, func = DELEGATED[argv[0]]
        args = argparse.Namespace(command=argv[0], rest=argv[1:])
        return _delegate(module, func)(args, [])
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    if extra and args.command in ("validate", "list", "schema"):
        parser.error(f"unrecognised arguments: {' '.join(extra)}")
    try:
        return int(args.func(args, extra))
    except KeyboardInterrupt:
        return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
