"""YAML test cases: schema, line-numbered loading, events, the acceptance-criteria language.

    cases = load_testcases("testcases/fmea/")          # InputError lists every problem
    results = evaluate_criteria(case, log, events)     # list[CriterionResult]
    trigger = case.events[0].condition()               # (values, t) -> bool, for when:

Where things are:
    testcase.py    TestCase, the root of the schema; setup.py, environment.py, events.py,
                   actions.py, criteria.py its parts; base.py and units.py the quantities,
                   fields.py the fields that hold expressions and times
    loader.py      files -> items: merge.py (extends), matrix.py, sources.py (positions),
                   errors.py (pydantic errors), checks.py (across fields, names)
    tokens.py, syntax.py, functions.py   the criteria language: tokens, grammar, functions
    evaluate.py, temporal.py, verdict.py evaluation on a row or a window; verdicts
    expression.py  Expression, the object the rest of hilbench holds
    jsonschema.py  the JSON Schema for editors
"""

from hilbench.scenario.checks import validate_references, validate_signals
from hilbench.scenario.criteria import Criterion
from hilbench.scenario.events import Event
from hilbench.scenario.expression import Expression, ExpressionError, parse_expression
from hilbench.scenario.jsonschema import testcase_json_schema
from hilbench.scenario.loader import is_testcase_file, load_testcases, validate_paths
from hilbench.scenario.testcase import TestCase
from hilbench.scenario.verdict import evaluate_criteria, evaluate_criterion

__all__ = [
    "Criterion",
    "Event",
    "Expression",
    "ExpressionError",
    "TestCase",
    "evaluate_criteria",
    "evaluate_criterion",
    "is_testcase_file",
    "load_testcases",
    "parse_expression",
    "testcase_json_schema",
    "validate_paths",
    "validate_references",
    "validate_signals",
]
