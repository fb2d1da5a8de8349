"""The HIL test package (`hilbench package`) and the simulator dossier (`hilbench dossier`).

    hilbench package RUN_DIR... --program program.yaml --out DIR

writes into DIR the three documents of a HIL test package in the spirit of DNVGL-ST-0373:
test-program, test-procedures and test-report, each as a self-contained HTML file and as
a PDF printed from that HTML by Chromium headless (A4, page numbers, table headers on
every page), plus inputs.json (every input with its SHA-256). The run directories are only
read.

Exit codes: 0 written; 2 a bad input (file, line and field named), nothing written;
4 the HTML is written but the PDF could not be printed (no Chromium: the message says how
to install it, or give --no-pdf).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict
from pathlib import Path

from hilbench.yamlload import InputError, Problem

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_NO_PDF = 0, 1, 2, 4


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="hilbench package",
        description="Write the HIL test package (test program, test procedures, test report; "
        "HTML and PDF) from run directories and program.yaml (docs/package.md).",
    )
    p.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run directories (record.json)")
    p.add_argument("--program", required=True, help="program.yaml: project, documents, phases")
    p.add_argument("--out", required=True, help="folder to write the documents into")
    p.add_argument("--findings", help="findings register (default: program.yaml's findings)")
    p.add_argument("--fmea", help="FMEA worksheet file or folder (default: program.yaml's)")
    p.add_argument("--no-pdf", action="store_true", help="write the HTML only")
    p.add_argument(
        "--no-dossier", action="store_true", help="leave the simulator qualification out"
    )
    return p


def _refuse_run_dirs(out: Path, runs: list[Path]) -> None:
    o = out.resolve()
    for r in runs:
        rr = r.resolve()
        if o == rr or rr in o.parents:
            raise InputError(
                [
                    Problem(
                        str(out),
                        None,
                        "",
                        f"is inside the run directory {r}: runs are only read, give another --out",
                    )
                ]
            )


def _dossier_for(items: list[object]) -> object:
    from hilbench.package.dossier import Check, Dossier, make_dossier

    vessels = [str((getattr(i, "setup", {}).get("vessel") or {}).get("fixture", "")) for i in items]
    suites = [str((getattr(i, "setup", {}).get("sensors") or {}).get("fixture", "")) for i in items]
    vessel = max(set(vessels) - {""}, key=vessels.count, default="minerva-kirkeby-master")
    sensors = max(set(suites) - {""}, key=suites.count, default="minerva")
    try:
        return make_dossier(vessel, sensors)
    except Exception as exc:  # a fixture the checks cannot use: say so in the dossier
        d = Dossier(vessel=vessel, sensors=sensors, hilbench_version="")
        d.checks.append(
            Check("dossier", "the checks ran", "", "", f"{type(exc).__name__}: {exc}", "", False)
        )
        return d


def package_main(argv: list[str]) -> int:
    try:
        args = _parser().parse_args(argv)
    except SystemExit as exc:
        return EXIT_OK if exc.code == 0 else EXIT_USAGE
    try:
        return _package(args)
    except InputError as exc:
        print(exc, file=sys.stderr)
        print("hilbench package: nothing written", file=sys.stderr)
        return EXIT_USAGE


def _package(args: argparse.Namespace) -> int:
    from hilbench.findings.model import Register
    from hilbench.findings.store import load_register
    from hilbench.package.documents import build_package
    from hilbench.package.inputs import load_runs, package_inputs
    from hilbench.package.pdf import PdfUnavailable, print_pdf
    from hilbench.package.program import load_package_program_with_files
    from hilbench.package.render import DOCUMENTS, render_document
    from hilbench.report.traceability import load_worksheets
    from hilbench.runner.results import now_utc, write_atomically

    program_file = Path(args.program)
    program, program_findings, program_fmea = load_package_program_with_files(program_file)
    out = Path(args.out)
    run_dirs = [Path(r) for r in args.runs]
    _refuse_run_dirs(out, run_dirs)
    runs = load_runs(run_dirs)
    findings = Path(args.findings) if args.findings else program_findings
    fmea = Path(args.fmea) if args.fmea else program_fmea
    for given, what in ((args.findings, "findings register"), (args.fmea, "FMEA worksheet")):
        if given and not Path(given).exists():
            raise InputError([Problem(given, None, "", f"no such file: the {what} to read")])
    register = load_register(findings) if findings else Register()
    sheet = load_worksheets(fmea) if fmea else None
    own: list[tuple[str, Path]] = [("program", program_file)]
    if findings and findings.is_file():
        own.append(("findings register", findings))
    if fmea:
        files = sorted([*fmea.glob("*.yaml"), *fmea.glob("*.yml")]) if fmea.is_dir() else [fmea]
        own += [("fmea worksheet", f) for f in files]
    inputs = package_inputs(own, runs)
    items = [it for r in runs for it in r.record.items]
    dossier = None if args.no_dossier else _dossier_for(list(items))
    pkg = build_package(
        program, runs, register, str(findings or ""), sheet, inputs, dossier, now_utc()
    )
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for key, _, stem, _ in DOCUMENTS:
        html = out / f"{stem}.html"
        write_atomically(html, render_document(pkg, key))
        written.append(html)
    write_atomically(out / "inputs.json", json.dumps([asdict(f) for f in inputs], indent=2) + "\n")
    for html in written:
        print(f"hilbench: {html}")
    if args.no_pdf:
        return EXIT_OK
    try:
        for html in written:
            pdf = print_pdf(html, html.with_suffix(".pdf"))
            print(f"hilbench: {pdf}")
    except PdfUnavailable as exc:
        print(f"hilbench package: PDF not written: {exc}", file=sys.stderr)
        return EXIT_NO_PDF
    return EXIT_OK


def dossier_main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(
        prog="hilbench dossier",
        description="Run the simulator qualification checks and write dossier.html (and .pdf).",
    )
    p.add_argument("--out", required=True, help="folder to write dossier.html/.pdf into")
    p.add_argument("--vessel", default="minerva-kirkeby-master", help="vessel fixture")
    p.add_argument("--sensors", default="minerva", help="sensor fixture")
    p.add_argument("--no-pdf", action="store_true", help="write the HTML only")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return EXIT_OK if exc.code == 0 else EXIT_USAGE
    from hilbench.package.dossier import make_dossier
    from hilbench.package.pdf import PdfUnavailable, print_pdf
    from hilbench.package.render import render_dossier
    from hilbench.runner.results import now_utc, write_atomically

    try:
        dossier = make_dossier(args.vessel, args.sensors)
    except InputError as exc:
        print(exc, file=sys.stderr)
        return EXIT_USAGE
    out = Path(args.out)
    html = out / "dossier.html"
    write_atomically(html, render_dossier(dossier, now_utc()))
    failed = dossier.failed
    print(
        f"hilbench: {html}: {dossier.passed_count} of {dossier.applicable_count} applicable "
        f"checks passed in {dossier.seconds:.1f} s"
    )
    for c in failed:
        print(
            f"  FAIL {c.group}: {c.name}: configured {c.configured}, measured {c.measured}, "
            f"tolerance {c.tolerance}"
        )
    if not args.no_pdf:
        try:
            print(f"hilbench: {print_pdf(html, html.with_suffix('.pdf'))}")
        except PdfUnavailable as exc:
            print(f"hilbench dossier: PDF not written: {exc}", file=sys.stderr)
            return EXIT_NO_PDF
    return EXIT_FAILED if failed else EXIT_OK
