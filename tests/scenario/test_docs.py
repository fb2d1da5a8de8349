"""The examples in docs/testcases.md are valid: every file loads, every criterion parses."""

import re
from pathlib import Path

from hilbench.scenario.expression import parse_expression
from hilbench.scenario.loader import load_testcases

DOC = Path(__file__).parents[2] / "docs" / "testcases.md"


def test_every_example_file_in_the_docs_loads(tmp_path: Path) -> None:
    blocks = re.findall(r"```yaml\n# file: (\S+)\n(.*?)```", DOC.read_text(), re.S)
    assert len(blocks) >= 5
    for name, text in blocks:
        (tmp_path / name).write_text(text)
    cases = load_testcases(tmp_path)
    ids = [c.id for c in cases]
    assert "station-keeping" in ids and "strong-current" in ids
    assert sum(i.startswith("thruster-loss[") for i in ids) == 15


def test_every_example_criterion_in_the_docs_parses() -> None:
    text = DOC.read_text()
    section = text[text.index("### Examples") : text.index("## Reuse")]
    rows = re.findall(r"^\| `([^`]+)` \|", section, re.M)
    assert len(rows) >= 10
    for row in rows:
        parse_expression(row)
