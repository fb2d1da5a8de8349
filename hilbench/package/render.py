"""The package's HTML: jinja2 with autoescaping on for every template, values printed
through the report's `shown` (control characters and bidirectional overrides escaped), no
template marking user data safe; the style sheet inlined, so each document is one
self-contained file."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

import jinja2
import markupsafe

from hilbench import __version__
from hilbench.findings.model import Finding
from hilbench.package.documents import Package
from hilbench.report.templating import make_environment, shown
from hilbench.runner.record import RunRecord
from hilbench.runner.results import safe_name

TEMPLATES = Path(__file__).parent / "templates"

DOCUMENTS = (  # (key in program.yaml's documents, title, file stem, template)
    ("program", "Test program", "test-program", "program.html"),
    ("procedures", "Test procedures", "test-procedures", "procedures.html"),
    ("report", "Test report", "test-report", "report.html"),
)
STATUSES = ("passed", "failed", "error", "skipped", "not_run")


def css_string(value: Any) -> markupsafe.Markup:
    """A CSS string literal (for @page margin boxes): every character that could end the
    string or the style element written as a CSS escape."""
    text = str(shown(str(value)))
    out = []
    for ch in text:
        if ch.isalnum() or ch in " .,:;-_()/+#":
            out.append(ch)
        else:
            out.append(f"\\{ord(ch):x} ")
    return markupsafe.Markup('"' + "".join(out) + '"')


@cache
def environment() -> jinja2.Environment:
    env = make_environment(TEMPLATES)
    env.filters["css_string"] = css_string
    return env


def _fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.4g}"


def _sut(pkg: Package) -> str:
    sut = pkg.program.system_under_test
    if sut.name:
        return f"{sut.name} {sut.version}".strip()
    names = {str(r.record.system_under_test.get("name", "")) for r in pkg.runs}
    return ", ".join(sorted(n for n in names if n)) or "—"


def simulator_rows(pkg: Package) -> list[tuple[str, str]]:
    """What each model was configured as, over all the cases (distinct values)."""
    picks: dict[str, list[str]] = {}

    def add(name: str, value: Any) -> None:
        if value in (None, {}, [], ""):
            return
        text = value if isinstance(value, str) else json.dumps(value, sort_keys=True)
        picks.setdefault(name, [])
        if text not in picks[name]:
            picks[name].append(text)

    for it in pkg.items:
        s = it.setup
        add("vessel", (s.get("vessel") or {}).get("fixture"))
        add("propulsion", s.get("propulsion"))
        add("sensors", (s.get("sensors") or {}).get("fixture"))
        env = s.get("environment") or {}
        add("current", env.get("current"))
        add("waves", env.get("waves"))
        add("seabed", env.get("seabed"))
        add("link", s.get("link"))
        add("timing", s.get("timing"))
        add("uncertainty", s.get("uncertainty"))
    return [(k, "; ".join(v)) for k, v in picks.items()]


def case_status(record: RunRecord, case: str) -> str:
    """A case's status in a run: its item's, or over its seed items (--seeds N) the worst,
    `passed` only when every seed passed. "" when the run does not hold the case."""
    from hilbench.runner.seeds import split_seeded_id

    statuses = [it.status for it in record.items if split_seeded_id(it.id)[0] == case]
    order = ("error", "failed", "not_run", "skipped", "passed")
    return next((s for s in order if s in statuses), statuses[0] if statuses else "")


def render_document(pkg: Package, which: str) -> str:
    title = {k: t for k, t, _, _ in DOCUMENTS}[which]
    template = {k: tpl for k, _, _, tpl in DOCUMENTS}[which]
    runs_by_id = {r.record.run_id: r for r in pkg.runs}

    def verified(f: Finding) -> str:
        run = runs_by_id.get(f.verified_in)
        if run is None:
            return ""
        return case_status(run.record, f.item) or "item not in that run"

    return (
        environment()
        .get_template(template)
        .render(
            pkg=pkg,
            doc=pkg.document(which),
            which=which,
            doc_title=title,
            companions=[(k, t) for k, t, _, _ in DOCUMENTS if k != which],
            sut=_sut(pkg),
            version=__version__,
            simulator_rows=simulator_rows(pkg),
            statuses=STATUSES,
            fmt=_fmt,
            anchor=lambda item_id: "item-" + safe_name(item_id),
            verified=verified,
        )
    )


def render_dossier(dossier: Any, generated: str) -> str:
    return (
        environment()
        .get_template("dossier.html")
        .render(dossier=dossier, version=__version__, generated=generated)
    )
