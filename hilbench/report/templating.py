"""The jinja2 environment of the report pages: templates folder, autoescaping always on.

Every string a page shows may come from a test case or a control system, so autoescaping is
on for every template (whatever its file name) and no template marks user data `|safe`; and
every value a template prints first has its control characters and bidirectional overrides
written as escapes (`\u202e`, hilbench.printable), so that a title or an alarm name cannot
show other text than it holds. The style sheet is our own template text, pulled in with
`{% include %}`.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

import jinja2
import markupsafe

from hilbench.printable import visible

TEMPLATES = Path(__file__).parent / "templates"


def make_environment(*folders: Path) -> jinja2.Environment:
    """The one way hilbench's pages are rendered: every value escaped (autoescape, and its
    unsafe characters made visible by `shown`), an undefined name an error; templates looked
    up in folders, in order."""
    return jinja2.Environment(
        loader=jinja2.ChoiceLoader([jinja2.FileSystemLoader(f) for f in folders]),
        autoescape=True,
        finalize=shown,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
    )


@cache
def environment() -> jinja2.Environment:
    return make_environment(TEMPLATES)


def shown(value: Any) -> Any:
    """A value as a template prints it: text with its unsafe characters escaped."""
    if isinstance(value, markupsafe.Markup):  # made by a filter from escaped text
        return markupsafe.Markup(visible(str(value)))
    if isinstance(value, str):
        return visible(value)
    if value is None or isinstance(value, bool | int | float) or hasattr(value, "__html__"):
        return value
    return visible(str(value))


def render(template: str, **context: Any) -> str:
    return environment().get_template(template).render(**context)
