"""The jinja2 environment of the report pages: templates folder, autoescaping always on.

Every string a page shows may come from a test case or a control system, so autoescaping is
on for every template (whatever its file name) and no template marks user data `|safe`.
The style sheet is our own template text, pulled in with `{% include %}`.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

import jinja2

TEMPLATES = Path(__file__).parent / "templates"


@cache
def environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        autoescape=True,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    return env


def render(template: str, **context: Any) -> str:
    return environment().get_template(template).render(**context)
