"""The `hilbench` command. Each subcommand is thin and calls into its room.

Exit codes: 0 all passed, 1 failures or errors (or items not run after -x or a crash),
2 usage or validation error, 3 interrupted (Ctrl-C, SIGTERM): record and report are
written, the items left out are listed as not run.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from hilbench import __version__
from hilbench.runner.record import PHASES

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 3


def _cmd_run(args: argparse.Namespace, extra: list[str]) -> int:
    import pytest

    from hilbench.runner.invoke import parallel_problem, program_argv, substitution_argv
    from hilbench.runner.results import default_run_dir, holds_a_run

    out = Path(args.out) if args.out else default_run_dir()
    in_use = holds_a_run(out) and not args.overwrite
    parallel = parallel_problem(args.n) or _size_problem(args.memory_limit)
    if in_use:  # before the validation, which may take a while
        parallel = (
            f"{out}: already holds a run; choose another --out, or give --overwrite to replace it"
        )
    problems = [parallel] if parallel else _program_problems(args.program)
    paths, sub, found = _program_and_substitution(args)
    watched = bool(getattr(args, "live", False))
    problems = problems or found or (_live_problems(args, paths) if watched else [])
    if not watched and (getattr(args, "record_case", None) or getattr(args, "paused", False)):
        problems = problems or ["--record-case and --paused need --live (a watched session)"]
    problems = problems or _validation_problems(paths, sub)
    live: list[str] = []
    if not problems and watched:
        live, problems = _live_argv(args, paths)
    if problems:
        for p in problems:
            print(p, file=sys.stderr)
        print(f"hilbench: {len(problems)} problem(s); nothing was run", file=sys.stderr)
        return EXIT_USAGE
    pytest_args = program_argv(paths, out, k=args.k, m=args.m, n=args.n, timeout=args.timeout)
    pytest_args += substitution_argv(
        args.control,
        args.control_command,
        args.link,
        verbose=bool(args.verbose),
        vessel=getattr(args, "vessel", None),
        sensors=getattr(args, "sensors", None),
    )
    if not args.fmea and paths != args.paths and not (Path("fixtures") / "fmea").is_dir():
        args.fmea = _shipped_worksheet()  # hilbench:fmea traces to the shipped worksheet
    if args.overwrite:
        pytest_args.append("--hilbench-overwrite")
    if args.memory_limit is not None:
        pytest_args += ["--hilbench-memory-limit", args.memory_limit]
    if args.junitxml:
        pytest_args += ["--junitxml", args.junitxml]
    if args.seed is not None:
        pytest_args += ["--hilbench-seed", str(args.seed)]
    if args.seeds != 1:
        pytest_args += ["--hilbench-seeds", str(args.seeds)]
    fmea = args.fmea or _project_worksheet(args.paths)
    if fmea:
        pytest_args += ["--hilbench-report-fmea", str(fmea)]
    if args.program:
        pytest_args += ["--hilbench-program", str(Path(args.program).resolve())]
    if args.x:
        pytest_args.append("-x")
    if getattr(args, "phase", None):  # `hilbench console` has no --phase
        pytest_args += ["--hilbench-phase", args.phase]
    pytest_args += live
    code = int(pytest.main(pytest_args + extra))
    if code == 5:
        print("hilbench: no test cases found in " + " ".join(paths), file=sys.stderr)
        return EXIT_USAGE
    if code in (0, 1, 2):  # 2: pytest's INTERRUPTED, which the plugin keeps for Ctrl-C
        if _findings_after_run(out, getattr(args, "findings", None), fmea) and code == 0:
            code = EXIT_USAGE
        recorded = Path(args.record_case) if getattr(args, "record_case", None) else None
        if live and recorded is not None and recorded.is_file():
            print(f"hilbench: session recorded as {recorded} (hilbench run {recorded} replays it)")
        report = out / "index.html"
        print(
            f"hilbench: report in {report}" if report.is_file() else f"hilbench: results in {out}"
        )
        return EXIT_INTERRUPTED if code == 2 else code
    print(f"hilbench: pytest ended with exit code {code}", file=sys.stderr)
    return EXIT_FAILED if code == 3 else EXIT_USAGE


def _findings_after_run(out: Path, register: str | None, fmea: str | Path | None) -> bool:
    """Findings the run proposes (into the run directory; with --findings, into the
    register, retests marked). True when the register could not be read or written."""
    from hilbench.findings import after_run
    from hilbench.yamlload import InputError

    try:
        lines = after_run(out, Path(register) if register else None, Path(fmea) if fmea else None)
    except (InputError, OSError, RuntimeError) as exc:
        print(f"hilbench: findings not updated: {exc}", file=sys.stderr)
        return True
    for line in lines:
        print(line)
    return False


def _live_problems(args: argparse.Namespace, paths: list[str]) -> list[str]:
    """The live console watches one item at one seed (before every item is built)."""
    from hilbench.scenario import load_testcases
    from hilbench.yamlload import InputError

    try:
        cases = [c for p in paths for c in load_testcases(Path(p))]
    except InputError:
        return []  # the validation says what is wrong
    if len(cases) != 1 or args.seeds != 1 or (args.n and args.n != "0"):
        what = f"{len(cases)} test items" if len(cases) != 1 else "-n or --seeds"
        return [f"--live watches one test item at one seed, without -n; {what} given"]
    if not 0 <= args.port <= 65535 or not 0 < args.pace <= 1000:
        return ["--port is 0-65535 (0: a free one); --pace is in (0, 1000]"]
    if getattr(args, "record_case", None):
        from hilbench.live.recording import record_case_problem

        problem = record_case_problem(paths[0], args.record_case)
        return [problem] if problem else []
    return []


def _live_argv(args: argparse.Namespace, paths: list[str]) -> tuple[list[str], list[str]]:
    """The plugin's --hilbench-live options for `run --live` and `console` (hilbench.live),
    or the problem with the address; the URL is printed."""
    from hilbench.live.server import free_port, is_loopback, new_token, url
    from hilbench.live.session import LiveOptions

    try:
        port = args.port or free_port(args.host)
    except OSError as exc:
        return [], [f"--host {args.host}: cannot serve there: {exc.strerror or exc}"]
    token = "" if is_loopback(args.host) else new_token()
    options = LiveOptions(
        host=args.host,
        port=port,
        token=token,
        rate=float("inf") if args.pace >= 1000 else args.pace,
        paused=args.paused,
        record_case=str(Path(args.record_case).resolve()) if args.record_case else None,
        open_ended=args.command == "console",
    )
    print(f"hilbench: live console at {url(args.host, port, token)}", flush=True)
    argv = ["--hilbench-live", options.to_json()]
    if args.timeout is None:
        argv += ["--hilbench-timeout", "0"]  # a watched run lasts as long as it is watched
    return argv, []


def _cmd_console(args: argparse.Namespace, extra: list[str]) -> int:
    """An open-ended live session on one case: it runs until End on the page."""
    defaults = {
        "verbose": 0, "control": None, "control_command": None, "link": None, "k": None,
        "m": None, "n": None, "x": False, "junitxml": None, "seed": None, "seeds": 1,
        "timeout": None, "memory_limit": None, "fmea": None, "program": None, "live": True,
    }  # fmt: skip
    for key, value in defaults.items():
        setattr(args, key, getattr(args, key, value))
    args.paths = [args.case]
    return _cmd_run(args, extra)


def _add_live_options(parser: argparse.ArgumentParser, console: bool) -> None:
    if not console:
        parser.add_argument(
            "--live",
            action="store_true",
            help="watch the run on a local web page and act by hand (docs/live.md)",
        )
    parser.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to serve the page on (default 127.0.0.1; elsewhere the URL has a token)",
    )
    parser.add_argument("--port", type=int, default=0, help="port (default: a free one)")
    parser.add_argument(
        "--pace",
        type=float,
        default=1.0,
        help="simulated seconds per wall second of a lockstep run (default 1; 1000: as fast "
        "as it goes); Faster/Slower on the page change it",
    )
    parser.add_argument(
        "--paused", action="store_true", help="start paused (a lockstep run waits for Resume)"
    )
    parser.add_argument(
        "--record-case",
        metavar="OUT.yaml",
        help="write the session as a scripted test case that replays it (same seed, times)",
    )


def _program_and_substitution(args: argparse.Namespace) -> tuple[list[str], Any, list[str]]:
    """(paths with `hilbench:NAME` resolved, the substitution, problems with either)."""
    from hilbench.runner.substitute import (
        Substitution,
        SubstitutionError,
        check_substitution,
        parse_substitution,
        resolve_program_paths,
    )

    try:
        paths = resolve_program_paths(args.paths)
        sub = parse_substitution(
            getattr(args, "control", None),
            getattr(args, "control_command", None),
            getattr(args, "link", None),
            getattr(args, "vessel", None),
            getattr(args, "sensors", None),
        )
    except SubstitutionError as exc:
        return args.paths, Substitution(), [str(exc)]
    return paths, sub, check_substitution(sub)


def _shipped_worksheet() -> str | None:
    from hilbench.runner.substitute import shipped_worksheet

    sheet = shipped_worksheet()
    return str(sheet) if sheet else None


def _size_problem(text: str | None) -> str | None:
    from hilbench.runner.limits import parse_size

    try:
        if text is not None:
            parse_size(text)
    except ValueError as exc:
        return f"--memory-limit: {exc}"
    return None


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


def _validation_problems(paths: list[str], sub: Any = None) -> list[str]:
    from hilbench.scenario import validate_paths

    missing = [p for p in paths if not Path(p).exists()]
    if missing:
        return [f"{p}: no such file or directory" for p in missing]
    vessel, sensors = getattr(sub, "vessel", None), getattr(sub, "sensors", None)
    found = validate_paths([Path(p) for p in paths], vessel=vessel, sensors=sensors)
    problems = [str(p) for p in found]
    return problems or _setup_problems(paths, sub)


def _setup_problems(paths: list[str], sub: Any = None) -> list[str]:
    """Build (without running) every item, so unknown fixtures, thrusters and sensors are
    found before anything runs; with --control/--link, every item as it will run."""
    from hilbench.runner.substitute import Substitution, substitute_case
    from hilbench.scenario import load_testcases
    from hilbench.sim.build import BuildSkipped, build_simulation
    from hilbench.yamlload import InputError

    problems: list[str] = []
    for path in paths:
        vessel, sensors = getattr(sub, "vessel", None), getattr(sub, "sensors", None)
        for original in load_testcases(Path(path), vessel=vessel, sensors=sensors):
            case, _, skip = substitute_case(original, sub or Substitution())
            if skip:
                continue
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
    declared = case.control.reference is not None or case.control.fmu is not None  # (an FMU's
    # outputs are its modelDescription's, every one logged from the first step)
    checked = ("cs.alarm.", "cs.estimate.") if declared else ()
    known |= {n for n in used if n.startswith("cs.") and not n.startswith(checked)}
    return list(validate_signals(case, known))


def _project_worksheet(paths: list[str]) -> Path | None:
    """The FMEA worksheet of the project the first path is in (hilbench.project)."""
    from hilbench.project import default_worksheet

    return default_worksheet(paths[0] if paths else None)


def _worksheet_problems(paths: list[str]) -> list[str]:
    """The project's FMEA worksheet (hilbench.toml's fmea, else fixtures/fmea/), which the
    report reads."""
    folder = _project_worksheet(paths)
    if folder is None:
        return []
    from hilbench.report.traceability import load_worksheets
    from hilbench.yamlload import InputError

    try:
        load_worksheets(folder)
    except InputError as exc:
        return [str(p) for p in exc.problems]
    return []


def _cmd_validate(args: argparse.Namespace, extra: list[str]) -> int:
    paths, sub, problems = _program_and_substitution(args)
    problems = problems or _validation_problems(paths, sub) + _worksheet_problems(paths)
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        return EXIT_USAGE
    print(f"hilbench: {' '.join(args.paths)}: valid")
    return EXIT_OK


def _cmd_list(args: argparse.Namespace, extra: list[str]) -> int:
    from hilbench.runner.substitute import SubstitutionError, resolve_program_paths
    from hilbench.scenario import load_testcases
    from hilbench.yamlload import InputError

    rows = [("id", "category", "tags", "fmea")]
    try:
        paths = resolve_program_paths(args.paths)
    except SubstitutionError as exc:
        print(exc, file=sys.stderr)
        return EXIT_USAGE
    try:
        for path in paths:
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


RUN_EPILOG = """\
substitution (docs/control.md, "Running a program against your system"):
  --control, --control-command and --link replace every case's control system and link.
  A case on ArduSub's SITL (control: ardupilot), or one written for a tcp or serial link
  when --link names another, is SKIPPED with the reason. The record and the report say
  which system ran and what it replaced. --vessel NAME puts every case on that vessel
  (its propulsion and sensor pack too); a case whose `requires:` the vehicle does not
  meet is SKIPPED with the reason (docs/vehicles.md). --sensors NAME gives every case
  that sensor pack instead of its vessel's own (a BlueROV2 with a USBL: bluerov2-ugps).

pytest options pass through unchanged, for example:
  --lf, --ff            rerun the items that failed last time (first)
  --maxfail N           stop after N failures or errors
  -r fEs                short summary of failures, errors, skips (-rA: all)
  --tb=long|short|no    traceback style of an ERROR that is the bench's own
  -p no:cacheprovider   write no .pytest_cache
  --co                  list the items that would run, run nothing
  --durations N         the N slowest items

exit codes:
  0  every item passed (or was skipped)
  1  a criterion failed, or an item ended in ERROR (the system under test crashed,
     hung or broke the protocol)
  2  usage or validation error: nothing was run (bad option, unknown file or fixture,
     a --control module that cannot be imported)
"""


def _add_substitution_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--control",
        metavar="MODULE:CLASS",
        help="run every case against this system in-process (or over --link): "
        "package.module:Class (installed, on PYTHONPATH or in the current folder) or "
        "path/to/file.py:Class",
    )
    parser.add_argument(
        "--control-command",
        metavar="COMMAND",
        help='run every case against this process, e.g. "./mydp --port {port}" (split as '
        "a shell would, run without one); over --link tcp (default) or serial",
    )
    parser.add_argument(
        "--link",
        choices=("tcp", "serial", "inprocess"),
        help="every case's link to the control system (cases written for another "
        "tcp/serial link are skipped)",
    )
    parser.add_argument(
        "--vessel",
        metavar="NAME",
        help="run every case on this vessel fixture, with its propulsion and sensor pack "
        "(docs/vehicles.md); cases whose requires: it does not meet are skipped",
    )
    parser.add_argument(
        "--sensors",
        metavar="NAME",
        help="run every case with this sensor pack fixture instead of the vessel's own "
        "(with or without --vessel; docs/vehicles.md)",
    )


def positive_count(text: str) -> int:
    """argparse type: an integer of at least 1 (seeds, counts)."""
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

    run = sub.add_parser(
        "run",
        help="run YAML test cases and write a report",
        description="Run YAML test cases (files, folders, or a shipped program such as "
        "hilbench:fmea) and write a run directory: record.json, logs, index.html.",
        epilog=RUN_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    run.add_argument(
        "paths",
        nargs="+",
        metavar="PATH",
        help="test-case files or folders, or hilbench:fmea | functional | performance | "
        "integration | all (the shipped program)",
    )
    run.add_argument(
        "-v", "--verbose", action="count", default=0, help="one line per item as it ends: "
        "status, worst criterion with its comparison, wall time"
    )  # fmt: skip
    _add_substitution_options(run)
    run.add_argument("-k", help="only items whose id matches this pytest -k expression")
    run.add_argument("-m", help="only items with these tags/categories (pytest -m expression)")
    run.add_argument("-n", help="parallel workers (pytest-xdist), e.g. 2 or auto")
    run.add_argument("-x", action="store_true", help="stop at the first failure")
    run.add_argument("--junitxml", help="write JUnit XML here")
    run.add_argument("--seed", type=int, help="override every test case's seed")
    run.add_argument(
        "--seeds",
        type=positive_count,
        default=1,
        metavar="N",
        help="run every item at N seeds: its own and N-1 derived ones (ids end in [seed=S])",
    )
    run.add_argument("--out", help="run directory (default reports/run-<UTC time>)")
    run.add_argument("--timeout", type=float, help="wall-clock limit per item, s (default 600)")
    run.add_argument(
        "--memory-limit",
        metavar="SIZE",
        help="memory limit per item: resident size of the process running it, e.g. 4G, "
        "800M, none (default 4G)",
    )
    run.add_argument(
        "--overwrite", action="store_true", help="replace the run already in the --out folder"
    )
    run.add_argument("--fmea", help="FMEA worksheet for the report's traceability")
    run.add_argument(
        "--program",
        help="program file for the record's header: title, revision, phase (FAT...), "
        "the system under test's version and commit, the parties",
    )
    run.add_argument(
        "--phase",
        choices=PHASES,
        help="the run's test phase, recorded and used by `hilbench package` (over the "
        "program file's phase)",
    )
    run.add_argument(
        "--findings",
        metavar="FILE",
        help="the project's findings register (findings.yaml): new failures are raised as "
        "findings, retests of fixed findings marked; without it they are only proposed in "
        "the run directory (findings-proposed.yaml)",
    )
    _add_live_options(run, console=False)
    run.set_defaults(func=_cmd_run)

    console = sub.add_parser(
        "console",
        help="an open-ended live session on one test case (docs/live.md)",
        description="Run one test case with the live console until End is pressed on the "
        "page; then judge and report it like any run.",
    )
    console.add_argument("case", metavar="CASE", help="a test-case file")
    console.add_argument("--out", help="run directory (default reports/run-<UTC time>)")
    console.add_argument(
        "--overwrite", action="store_true", help="replace the run already in the --out folder"
    )
    _add_live_options(console, console=True)
    console.set_defaults(func=_cmd_console)

    validate = sub.add_parser("validate", help="check test cases without running them")
    validate.add_argument("paths", nargs="+", metavar="PATH", help="as for run (hilbench:fmea)")
    _add_substitution_options(validate)
    validate.set_defaults(func=_cmd_validate)

    lst = sub.add_parser("list", help="print ids, categories, tags and FMEA references")
    lst.add_argument("paths", nargs="+", metavar="PATH", help="as for run (hilbench:fmea)")
    lst.set_defaults(func=_cmd_list)

    schema = sub.add_parser("schema", help="print the JSON Schema of the test-case language")
    schema.add_argument("-o", "--output", help="write to this file")
    schema.set_defaults(func=_cmd_schema)

    for name, text in (
        ("report", "regenerate a run's HTML report (hilbench report --help)"),
        ("compare", "compare two runs: status changes and criteria, worst first"),
        (
            "compare-external",
            "compare a test item's log with a sea-trial log (CSV, Parquet, raw NMEA)",
        ),
        ("control", "serve a control system over a SIL/HIL link"),
        ("qualify", "score the test program on faulty control systems (mutants)"),
        ("init", "scaffold a test project: hilbench.toml, fixture folders, a case, CI"),
        ("seeds", "run the program at N seeds; worst value, limit and margin per criterion"),
        ("fmu", "FMI/OSP: the vessel as an FMU, a case's faults as a libcosim scenario"),
        ("package", "the HIL test package: test program, procedures and report (HTML, PDF)"),
        ("dossier", "the simulator qualification dossier (checks of the models, sensors)"),
        ("findings", "the findings register: list, update, apply a run's proposals"),
        ("campaign", "run a campaign: samples and capability searches over a test case"),
    ):
        sub.add_parser(name, help=text, add_help=False)
    return parser


DELEGATED = {
    "report": ("hilbench.report", "report_main"),
    "compare": ("hilbench.report", "compare_main"),
    "compare-external": ("hilbench.report", "compare_external_main"),
    "control": ("hilbench.protocol", "control_main"),
    "qualify": ("hilbench.qualify", "qualify_main"),
    "init": ("hilbench.project.scaffold", "init_main"),
    "seeds": ("hilbench.qualify.seeds", "seeds_main"),
    "fmu": ("hilbench.fmi.cli", "fmu_main"),
    "package": ("hilbench.package", "package_main"),
    "dossier": ("hilbench.package", "dossier_main"),
    "findings": ("hilbench.findings", "findings_main"),
    "campaign": ("hilbench.campaign.run", "campaign_main"),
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
    if extra and args.command in ("validate", "list", "schema", "console"):
        parser.error(f"unrecognised arguments: {' '.join(extra)}")
    try:
        return int(args.func(args, extra))
    except KeyboardInterrupt:  # before or after the run itself (validation, report)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
