"""`hilbench qualify PATH...`: run the test program against every mutant and score it.

1. the unmodified reference system runs the program; anything short of all-pass aborts
   (a test that fails the known-good system cannot tell a bug from itself);
2. each mutant runs the program (`--fast`: stop at its first failing item), once per seed
   with `--seeds N`: pass k (k = 0 .. N - 1) runs every case at the k-th of the seeds that
   `hilbench run --seeds N` gives it (its own, then its own + 1000 k: the rule of
   hilbench.runner.seeds.derived_seeds, so qualify's seeds are the ones the seed-robustness
   check has run the reference at). A mutant counts as caught only when it is caught at
   every seed;
3. the mutant-by-test matrix, the score, the mutants no test catches (gaps in the
   program), the marginal catches (every failing value within 10 % of its limit) and the
   tests that catch nothing (weak tests) are printed and written to `<out>/qualify.json`
   and `<out>/qualify.html`; the last lines are `qualify_marginal <n>/<caught>` and
   `qualify_score <caught>/<total>`.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from hilbench.qualify.mutants import MUTANTS, Mutant, mutant_by_id
from hilbench.qualify.table import Qualification, write_html
from hilbench.runner.seeds import SEED_STRIDE

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="hilbench qualify", description=__doc__.split("\n")[0])
    p.add_argument("paths", nargs="*", metavar="PATH")
    p.add_argument("--mutants", help="comma-separated mutant ids (default: all)")
    p.add_argument("--list", action="store_true", help="list the mutants and exit")
    p.add_argument("-k", help="only test items matching this pytest -k expression")
    p.add_argument("-m", help="only test items with these tags (pytest -m expression)")
    p.add_argument("-n", help="parallel workers (pytest-xdist)")
    p.add_argument("--fast", action="store_true", help="stop each mutant at its first catch")
    p.add_argument("--out", default="reports/qualify", help="folder for runs and the summary")
    p.add_argument("--timeout", type=float, default=300.0, help="wall-clock limit per item, s")
    p.add_argument(
        "--seeds",
        type=int,
        default=1,
        help="run every mutant at N seeds, those of hilbench run --seeds N: each case's own, "
        f"then its own + {SEED_STRIDE}, + {2 * SEED_STRIDE}, ... (default 1)",
    )
    return p


def seed_list(n: int) -> list[int]:
    """The seed indices of the passes, 0 .. n - 1: pass k runs every case at
    derived_seeds(its seed, n)[k] (`--hilbench-seed-index k`; 0 is the case's own)."""
    return list(range(max(n, 1)))


def seed_label(index: int) -> str:
    """How a pass is named in the table and its run folder: `case`, `case+1000`, ..."""
    return "case" if index == 0 else f"case+{SEED_STRIDE * index}"


def catch_margins(run_dir: Path) -> dict[str, float | None]:
    """Item -> how far past its limit its most decisive failing criterion is, as a share of
    the limit; None where a failing criterion has no value against a limit (an alarm never
    raised, a condition never true): such a catch is never marginal."""
    record = run_dir / "record.json"
    if not record.is_file():
        return {}
    out: dict[str, float | None] = {}
    for item in json.loads(record.read_text(encoding="utf-8"))["items"]:
        if item["status"] != "failed":
            continue
        shares: list[float | None] = []
        for c in item.get("criteria", []):
            if c.get("verdict") != "fail":
                continue
            measured, limit = c.get("measured"), c.get("limit")
            if measured is None or limit is None or limit == 0:
                shares.append(None)
            else:
                shares.append(abs(float(measured) - float(limit)) / abs(float(limit)))
        known = [x for x in shares if x is not None]
        out[item["id"]] = None if (None in shares or not known) else max(known)
    return out


def _run_program(
    paths: list[str],
    out: Path,
    args: argparse.Namespace,
    mutant: str | None,
    stop_first: bool,
    seed_index: int = 0,
) -> dict[str, str]:
    """Item id -> status for one pass over the program (pytest in this process)."""
    import pytest

    from hilbench.runner.invoke import program_argv

    argv = program_argv(paths, out, k=args.k, m=args.m, n=args.n, timeout=args.timeout)
    argv += ["--hilbench-no-report", "--hilbench-overwrite", "-p", "no:cacheprovider"]
    if seed_index:
        argv += ["--hilbench-seed-index", str(seed_index)]
    if mutant is not None:
        argv += ["--hilbench-mutant", mutant]
    if stop_first:
        argv.append("-x")
    pytest.main(argv)
    record = out / "record.json"
    if not record.is_file():
        return {}
    items = json.loads(record.read_text(encoding="utf-8"))["items"]
    return {item["id"]: item["status"] for item in items}


def _selected(spec: str | None) -> list[Mutant]:
    if not spec:
        return list(MUTANTS)
    return [mutant_by_id(s.strip()) for s in spec.split(",") if s.strip()]


def qualify_main(argv: list[str]) -> int:
    args = _parser().parse_args(argv)
    if args.list:
        for m in MUTANTS:
            print(f"{m.id:32s} {m.description}")
        return EXIT_OK
    if not args.paths:
        print("hilbench qualify: give the test cases to qualify (PATH...)", file=sys.stderr)
        return EXIT_USAGE
    try:
        mutants = _selected(args.mutants)
    except KeyError as exc:
        print(f"hilbench qualify: {exc.args[0]}", file=sys.stderr)
        return EXIT_USAGE
    from hilbench.runner.invoke import parallel_problem

    problem = parallel_problem(args.n)
    if problem:
        print(f"hilbench qualify: {problem}", file=sys.stderr)
        return EXIT_USAGE
    out = Path(args.out)
    seeds = seed_list(args.seeds)
    print("hilbench qualify: the unmodified reference system first")
    baseline: dict[str, str] = {}
    for seed in seeds:
        label = "baseline" if seed == 0 else f"baseline-{seed_label(seed)}"
        statuses = _run_program(args.paths, out / label, args, None, False, seed)
        if not statuses:
            print("hilbench qualify: no test items ran", file=sys.stderr)
            return EXIT_USAGE
        for item, status in statuses.items():  # the worst status over the seeds counts
            if baseline.get(item) in (None, "passed", "skipped"):
                baseline[item] = status
    skipped = sorted(i for i, s in baseline.items() if s == "skipped")
    if skipped:  # e.g. ArduSub cases without a SITL binary: nothing to qualify them against
        print(f"hilbench qualify: left out, skipped here: {', '.join(skipped)}")
    bad = sorted(i for i, s in baseline.items() if s not in ("passed", "skipped"))
    if bad:
        print(
            f"hilbench qualify: aborted: the reference system does not pass {len(bad)} "
            f"item(s): {', '.join(bad)}; fix the program or the reference first",
            file=sys.stderr,
        )
        return EXIT_USAGE
    q = Qualification(items=sorted(set(baseline) - set(skipped)), fast=args.fast)
    for m in mutants:
        print(f"hilbench qualify: mutant {m.id}: {m.description}")
        for seed in seeds:
            run_dir = out / (m.id if seed == 0 else f"{m.id}-{seed_label(seed)}")
            statuses = _run_program(args.paths, run_dir, args, m.id, args.fast, seed)
            q.add(
                m.id, m.description, statuses, seed=seed_label(seed), margins=catch_margins(run_dir)
            )
    for line in q.lines():
        print(line)
    (out / "qualify.json").write_text(json.dumps(q.to_dict(), indent=2), encoding="utf-8")
    write_html(q, out / "qualify.html")
    print(f"qualify_marginal {len(q.marginal())}/{q.caught}")
    print(f"qualify_score {q.caught}/{q.total}")
    return EXIT_OK if q.caught == q.total else EXIT_FAILED
