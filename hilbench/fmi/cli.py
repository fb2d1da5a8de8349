"""`hilbench fmu export | scenario | system` (docs/fmi.md)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from hilbench.yamlload import InputError

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hilbench fmu",
        description="FMI and the Open Simulation Platform: the vessel as an FMU, a case's "
        "faults as a libcosim scenario, an OspSystemStructure.xml (extra hilbench[fmi])",
    )
    sub = parser.add_subparsers(dest="what", required=True)
    export = sub.add_parser("export", help="write the vessel (and its sensors) as an FMU")
    export.add_argument("--case", type=Path, help="a test case: its vessel, sensors, sea, "
                        "start and operator commands")  # fmt: skip
    export.add_argument("--vessel", help="vessel fixture (name or file), without --case")
    export.add_argument("--propulsion", help="propulsion fixture (default: the vessel's)")
    export.add_argument("--sensors", help="sensor pack fixture (default: the vessel's)")
    export.add_argument("--seabed-depth", type=float, help="m, without --case (default 150)")
    export.add_argument("--out", type=Path, required=True, help="the .fmu file to write")
    scenario = sub.add_parser("scenario", help="a case's timed faults as a libcosim scenario")
    scenario.add_argument("case", type=Path, metavar="CASE.yaml")
    scenario.add_argument("--model", default="vessel", help="the vessel FMU's simulator name")
    scenario.add_argument("--out", type=Path, help="the .json to write (default: stdout)")
    system = sub.add_parser("system", help="an OspSystemStructure.xml connecting FMUs by name")
    system.add_argument("fmus", nargs="+", metavar="NAME=FILE.fmu", help="each simulator")
    system.add_argument("--step", type=float, default=0.1, help="s, base step (control period)")
    system.add_argument("--out", type=Path, required=True, help="the .xml to write")
    return parser


def fmu_main(argv: list[str]) -> int:
    from hilbench.fmi.export import ExportError

    args = _parser().parse_args(argv)
    try:
        if args.what == "export":
            return _export(args)
        if args.what == "scenario":
            return _scenario(args)
        return _system(args)
    except InputError as exc:  # a bad case or fixture: usage, as in hilbench run/validate
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return EXIT_USAGE
    except ExportError as exc:
        print(f"hilbench fmu {args.what}: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except ImportError as exc:
        print(f"hilbench fmu: the FMI extra is missing ({exc}): pip install 'hilbench[fmi]'",
              file=sys.stderr)  # fmt: skip
        return EXIT_USAGE
    except OSError as exc:  # an --out that cannot be written (a file where a folder goes)
        where = exc.filename or args.out
        print(f"hilbench fmu {args.what}: {where}: cannot write: {exc.strerror}", file=sys.stderr)
        return EXIT_USAGE


def _export(args: argparse.Namespace) -> int:
    from hilbench.fmi.export import export_vessel

    if args.case is not None and (args.vessel or args.propulsion or args.sensors):
        print("hilbench fmu export: give --case or --vessel/--propulsion/--sensors",
              file=sys.stderr)  # fmt: skip
        return EXIT_USAGE
    done = export_vessel(args.out, case_file=args.case, vessel=args.vessel,
                         propulsion=args.propulsion, sensors=args.sensors,
                         seabed_depth=args.seabed_depth)  # fmt: skip
    print(f"wrote {done.fmu}")
    print(f"wrote {done.osp_description}")
    for name in done.dropped_events:
        print(f"not in the FMU: event {name} (a fault: hilbench fmu scenario writes it)")
    return EXIT_OK


def _scenario(args: argparse.Namespace) -> int:
    from hilbench.fmi.scenario import scenario_for_file

    case, sc = scenario_for_file(args.case, args.model)
    text = json.dumps(sc.document(case.id), indent=2) + "\n"
    for why in sc.skipped:
        print(f"{args.case}: not in the scenario: {why}", file=sys.stderr)
    if args.out is None:
        sys.stdout.write(text)
    else:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text)
        print(f"wrote {args.out} ({len(sc.events)} events)")
    return EXIT_OK if sc.events else EXIT_FAILED


def _system(args: argparse.Namespace) -> int:
    from hilbench.fmi.osp import system_structure

    simulators: dict[str, Path] = {}
    for item in args.fmus:
        name, sep, file = item.partition("=")
        if not sep or not name or not Path(file).is_file():
            print(f"hilbench fmu system: {item!r}: expected NAME=FILE.fmu, an existing file",
                  file=sys.stderr)  # fmt: skip
            return EXIT_USAGE
        simulators[name] = Path(file)
    if not (math.isfinite(args.step) and args.step > 0):
        print(f"hilbench fmu system: --step {args.step}: a base step of more than 0 s",
              file=sys.stderr)  # fmt: skip
        return EXIT_USAGE
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    out = system_structure(simulators, args.step, args.out)
    print(f"wrote {out}")
    return EXIT_OK
