"""Properties of the parser: any text gives an expression or an ExpressionError, never another
exception; printed arithmetic trees parse back to the value computed directly."""

import contextlib
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hilbench.scenario.expression import ExpressionError, parse_expression

ALPHABET = "abcxyz.0123456789 +-*/<>=!()',_tnormaxsdegh\"\t"


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet=ALPHABET, max_size=40))
def test_any_text_parses_or_is_an_expression_error(text: str) -> None:
    try:
        expr = parse_expression(text)
    except ExpressionError:
        return
    with contextlib.suppress(ExpressionError):
        expr.evaluate_row({}, 0.0)


@settings(max_examples=100, deadline=None)
@given(st.text(max_size=60))
def test_any_unicode_parses_or_is_an_expression_error(text: str) -> None:
    with contextlib.suppress(ExpressionError):
        parse_expression(text)


numbers = st.integers(min_value=0, max_value=50).map(float)
trees = st.recursive(
    numbers,
    lambda sub: st.tuples(st.sampled_from("+-*/"), sub, sub),
    max_leaves=12,
)


def text_of(tree: object) -> str:
    if isinstance(tree, float):
        return repr(tree)
    op, a, b = tree  # type: ignore[misc]
    return f"({text_of(a)} {op} {text_of(b)})"


def value_of(tree: object) -> float:
    if isinstance(tree, float):
        return tree
    op, a, b = tree  # type: ignore[misc]
    x, y = value_of(a), value_of(b)
    if op == "+":
        return x + y
    if op == "-":
        return x - y
    if op == "*":
        return x * y
    if y == 0:
        return (
            math.nan
            if x == 0 or math.isnan(x)
            else math.copysign(math.inf, x) * (math.copysign(1.0, y))
        )
    return x / y


@settings(max_examples=100, deadline=None)
@given(trees)
def test_printed_arithmetic_parses_back_to_its_value(tree: object) -> None:
    want = value_of(tree)
    got = parse_expression(text_of(tree)).evaluate_row({}, 0.0)
    assert isinstance(got, float)
    if math.isnan(want):
        assert math.isnan(got)
    else:
        assert got == pytest.approx(want, rel=1e-12, abs=1e-12)
