"""The findings register: `hilbench findings list|update|apply` and what `hilbench run` does
with it (hilbench.findings.model for the file, .lifecycle for the rules, .store for the
comment-keeping write)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import yaml
from pydantic import ValidationError

from hilbench.findings.lifecycle import PROPOSALS_FILE, Proposals, apply, propose, transition
from hilbench.findings.model import ALLOWED, STATUSES, Finding, Register
from hilbench.findings.store import load_register, write_register
from hilbench.printable import visible
from hilbench.yamlload import InputError, Problem, load_model

__all__ = ["Finding", "Register", "after_run", "findings_main", "load_register"]

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


def default_register_path(start: Path | None = None) -> Path:
    """findings.yaml at the project root (hilbench.toml's folder), else here."""
    from hilbench.project.config import find_project

    project = find_project(start)
    root = project.root if project is not None and project.file is not None else Path.cwd()
    return root / "findings.yaml"


def _severities(fmea: Path | None) -> dict[str, str]:
    if fmea is None:
        return {}
    from hilbench.report.traceability import load_worksheets

    try:
        return {e.id: e.severity for e in load_worksheets(fmea).items}
    except InputError:
        return {}


def after_run(run_dir: Path, register_path: Path | None, fmea: Path | None = None) -> list[str]:
    """After `hilbench run`: proposals into the run directory; with a register, applied to
    it. The lines to print. A register that cannot be read is an InputError."""
    from hilbench.runner.record import RunRecord

    record_file = run_dir / "record.json"
    if not record_file.is_file():
        return []
    record = RunRecord.model_validate_json(record_file.read_bytes())
    register = load_register(register_path) if register_path else Register()
    proposals = propose(record, register, _severities(fmea))
    text = yaml.safe_dump(proposals.model_dump(mode="json"), sort_keys=False, allow_unicode=True)
    from hilbench.runner.results import write_atomically

    write_atomically(run_dir / PROPOSALS_FILE, text)
    lines = [visible(n) for n in proposals.notes]
    if register_path is None:
        if proposals.new or proposals.changes:
            lines.append(
                f"hilbench: {len(proposals.new)} new finding(s), {len(proposals.changes)} "
                f"retest(s) proposed in {run_dir / PROPOSALS_FILE} "
                f"(hilbench findings apply {run_dir})"
            )
        return lines
    new, done = apply(register, proposals)
    if new != register or not register_path.exists():
        # an empty register is written too: the file then says the run was checked, and
        # `hilbench package` (which refuses a register that is missing) can name it
        write_register(register_path, new)
    for fid in done.added:
        f = new.by_id(fid)
        assert f is not None
        lines.append(visible(f"hilbench: finding {fid} raised: {f.title}"))
    lines += [visible(f"hilbench: finding {c}") for c in done.changed]
    lines += [visible(f"hilbench: {s}") for s in done.skipped]
    return lines


def _list(register: Register, status: str | None, as_json: bool) -> int:
    shown = [f for f in register.findings if status is None or f.status == status]
    if as_json:
        print(json.dumps([f.model_dump(mode="json") for f in shown], indent=2))
        return EXIT_OK
    rows = [("id", "status", "severity", "owner", "item", "raised in", "verified in", "title")]
    rows += [
        (f.id, f.status, f.severity, f.owner or "-", f.item, f.raised_in or "-",
         f.verified_in or "-", f.title)
        for f in shown
    ]  # fmt: skip
    cells = [[visible(c) for c in r] for r in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(rows[0]))]
    for r in cells:
        print("  ".join(c.ljust(widths[i]) for i, c in enumerate(r)).rstrip())
    counts = {s: sum(f.status == s for f in register.findings) for s in STATUSES}
    print(", ".join(f"{n} {s}" for s, n in counts.items()))
    return EXIT_OK


def _update(path: Path, register: Register, args: argparse.Namespace) -> int:
    f = register.by_id(args.id)
    if f is None:
        known = ", ".join(g.id for g in register.findings) or "none"
        print(f"{path}: no finding {args.id!r}; known: {known}", file=sys.stderr)
        return EXIT_USAGE
    fields: dict[str, object] = {}
    for name in ("owner", "severity", "fixed_in", "verified_in", "title"):
        value = getattr(args, name)
        if value is not None:
            fields[name] = value
    status = args.status or f.status
    if status != f.status and status not in ALLOWED[f.status] and not args.force:
        allowed = ", ".join(ALLOWED[f.status])
        print(
            f"{path}: {f.id}: {f.status} -> {status} is not a move of the findings "
            f"lifecycle (from {f.status}: {allowed}); give --force to make it anyway",
            file=sys.stderr,
        )
        return EXIT_USAGE
    try:
        if status != f.status or args.note:
            g = transition(f, status, run=args.run or "", note=args.note or "", **fields)
        else:
            g = Finding.model_validate({**f.model_dump(), **fields})
    except ValidationError as exc:
        for e in exc.errors(include_url=False):
            where = ".".join(str(x) for x in e["loc"]) or "finding"
            print(f"{path}: {f.id}: {where}: {e['msg']}", file=sys.stderr)
        return EXIT_USAGE
    register.findings[register.findings.index(f)] = g
    write_register(path, register)
    print(
        f"hilbench: {g.id}: {f.status} -> {g.status}"
        if g.status != f.status
        else f"hilbench: {g.id} updated"
    )
    return EXIT_OK


def _apply(path: Path, register: Register, run_dir: Path) -> int:
    proposals_file = run_dir / PROPOSALS_FILE
    if not proposals_file.is_file():
        print(f"{proposals_file}: no such file (was it a hilbench run?)", file=sys.stderr)
        return EXIT_USAGE
    proposals = load_model(Proposals, proposals_file)
    new, done = apply(register, proposals)
    if new != register:
        write_register(path, new)
    for line in [*(f"raised {i}" for i in done.added), *done.changed, *done.skipped]:
        print(visible(f"hilbench: {line}"))
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hilbench findings",
        description="The project's findings register (findings.yaml): list, update, apply "
        "the findings a run proposed. Lifecycle: open -> fixed -> retest-passed -> closed.",
    )
    parser.add_argument(
        "--file", help="the register (default findings.yaml at the project root, else here)"
    )
    sub = parser.add_subparsers(dest="action", metavar="ACTION")
    lst = sub.add_parser("list", help="list the findings (the default action)")
    lst.add_argument("--status", choices=STATUSES, help="only findings with this status")
    lst.add_argument("--json", action="store_true", help="as JSON")
    up = sub.add_parser("update", help="change a finding: status, owner, severity...")
    up.add_argument("id", help="the finding's id, e.g. F-001")
    up.add_argument("--status", choices=STATUSES)
    up.add_argument("--owner")
    up.add_argument("--severity", choices=("minor", "major", "critical"))
    up.add_argument("--title")
    up.add_argument("--fixed-in", help="the software version or change that fixes it")
    up.add_argument("--verified-in", help="run id of the retest that passed")
    up.add_argument("--run", help="the run this change rests on (history)")
    up.add_argument("--note", help="why (history)")
    up.add_argument("--force", action="store_true", help="allow a move outside the lifecycle")
    ap = sub.add_parser("apply", help="apply the findings a run proposed (its run directory)")
    ap.add_argument("run_dir", metavar="RUN_DIR")
    return parser


def findings_main(argv: list[str]) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return EXIT_OK if exc.code == 0 else EXIT_USAGE
    path = Path(args.file) if args.file else default_register_path()
    try:
        register = load_register(path)
        if args.action in (None, "list"):
            if not path.exists():  # a misspelt --file would otherwise list "0 open" in silence
                print(f"hilbench: no findings register at {path} yet", file=sys.stderr)
            return _list(register, getattr(args, "status", None), getattr(args, "json", False))
        if args.action == "update":
            return _update(path, register, args)
        return _apply(path, register, Path(args.run_dir))
    except InputError as exc:
        print(exc, file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:  # stdout closed early (`| head`): nothing to say, no one to hear
        return EXIT_FAILED
    except OSError as exc:
        print(
            InputError([Problem(str(path), None, "", f"cannot write: {exc.strerror}")]),
            file=sys.stderr,
        )
        return EXIT_FAILED
