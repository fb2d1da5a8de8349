"""The grammar of the criteria language and its parser (recursive descent, no eval).

    expr       := or
    or         := and ("or" and)*
    and        := not ("and" not)*
    not        := "not" not | comparison
    comparison := sum (("<" | "<=" | ">" | ">=" | "==" | "!=") sum)?     (no chaining)
    sum        := product (("+" | "-") product)*
    product    := unary (("*" | "/") unary)*
    unary      := ("-" | "+") unary | power
    power      := atom ("**" unary)?                                      (right-assoc)
    atom       := NUMBER [UNIT] | STRING | "true" | "false" | NAME
                | NAME "(" [arg ("," arg)*] ")" | "(" expr ")"
    arg        := expr | WORD "=" expr

Numbers carry their unit into SI at parse time (`5 deg` is 0.0873). The parser builds a
tree of the node classes below; `hilbench.scenario.functions` checks calls against the
table of functions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from hilbench.scenario.tokens import ExpressionError, Token, tokenize

MAX_DEPTH = 60
COMPARISONS = frozenset({"<", "<=", ">", ">=", "==", "!="})


@dataclass(frozen=True)
class Node:
    pos: int  # 0-based offset in the expression text


@dataclass(frozen=True)
class Num(Node):
    value: float  # SI
    text: str
    unit: str | None = None  # as written: `0.3 m` -> "m"


@dataclass(frozen=True)
class Str(Node):
    value: str


@dataclass(frozen=True)
class Bool(Node):
    value: bool


@dataclass(frozen=True)
class Name(Node):
    name: str  # a signal (a log column), or an event where a function expects one


@dataclass(frozen=True)
class Unary(Node):
    op: str  # "-" | "+" | "not"
    operand: Node


@dataclass(frozen=True)
class Binary(Node):
    op: str  # "+" "-" "*" "/" "**" "and" "or"
    left: Node
    right: Node


@dataclass(frozen=True)
class Compare(Node):
    op: str
    left: Node
    right: Node


@dataclass(frozen=True)
class Call(Node):
    func: str
    args: tuple[Node, ...]
    kwargs: tuple[tuple[str, Node], ...]


def parse(text: str) -> Node:
    parser = _Parser(text, tokenize(text))
    node = parser.expr()
    tok = parser.peek()
    if tok.kind != "end":
        raise ExpressionError(f"unexpected {_describe(tok)} after a complete expression", tok.pos)
    return node


def _describe(tok: Token) -> str:
    return "end of expression" if tok.kind == "end" else repr(tok.text)


class _Parser:
    def __init__(self, text: str, tokens: list[Token]) -> None:
        self.text = text
        self.tokens = tokens
        self.i = 0
        self.depth = 0

    def peek(self, ahead: int = 0) -> Token:
        return self.tokens[min(self.i + ahead, len(self.tokens) - 1)]

    def take(self) -> Token:
        tok = self.tokens[self.i]
        self.i = min(self.i + 1, len(self.tokens) - 1)
        return tok

    def at(self, *texts: str) -> bool:
        tok = self.peek()
        return tok.kind in ("op", "keyword") and tok.text in texts

    def expect(self, text: str, what: str) -> Token:
        if not self.at(text):
            tok = self.peek()
            raise ExpressionError(f"expected {what}, found {_describe(tok)}", tok.pos)
        return self.take()

    def expr(self) -> Node:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise ExpressionError("expression nested too deeply", self.peek().pos)
        node = self.or_()
        self.depth -= 1
        return node

    def or_(self) -> Node:
        node = self.and_()
        while self.at("or"):
            tok = self.take()
            node = Binary(tok.pos, "or", node, self.and_())
        return node

    def and_(self) -> Node:
        node = self.not_()
        while self.at("and"):
            tok = self.take()
            node = Binary(tok.pos, "and", node, self.not_())
        return node

    def not_(self) -> Node:
        if self.at("not"):
            tok = self.take()
            return Unary(tok.pos, "not", self.nested(self.not_))
        return self.comparison()

    def comparison(self) -> Node:
        node = self.sum_()
        if self.at(*COMPARISONS):
            tok = self.take()
            node = Compare(tok.pos, tok.text, node, self.sum_())
            if self.at(*COMPARISONS):
                raise ExpressionError(
                    "comparisons do not chain; write (a < b) and (b < c)", self.peek().pos
                )
        return node

    def sum_(self) -> Node:
        node = self.product()
        while self.at("+", "-"):
            tok = self.take()
            node = Binary(tok.pos, tok.text, node, self.product())
        return node

    def product(self) -> Node:
        node = self.unary()
        while self.at("*", "/"):
            tok = self.take()
            node = Binary(tok.pos, tok.text, node, self.unary())
        return node

    def unary(self) -> Node:
        if self.at("-", "+"):
            tok = self.take()
            return Unary(tok.pos, tok.text, self.nested(self.unary))
        return self.power()

    def power(self) -> Node:
        node = self.atom()
        if self.at("**"):
            tok = self.take()
            node = Binary(tok.pos, "**", node, self.nested(self.unary))
        return node

    def nested(self, rule: Callable[[], Node]) -> Node:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise ExpressionError("expression nested too deeply", self.peek().pos)
        node = rule()
        self.depth -= 1
        return node

    def atom(self) -> Node:
        tok = self.take()
        if tok.kind == "number":
            assert isinstance(tok.value, float)
            return Num(tok.pos, tok.value, tok.text, tok.unit)
        if tok.kind == "string":
            assert isinstance(tok.value, str)
            return Str(tok.pos, tok.value)
        if tok.kind == "keyword" and tok.text in ("true", "false"):
            return Bool(tok.pos, tok.text == "true")
        if tok.kind == "name":
            if self.at("("):
                return self.call(tok)
            return Name(tok.pos, tok.text)
        if tok.kind == "op" and tok.text == "(":
            node = self.expr()
            self.expect(")", "')' to close the '(' at character " + str(tok.pos + 1))
            return node
        raise ExpressionError(
            f"expected a number, a signal or '(', found {_describe(tok)}", tok.pos
        )

    def call(self, name: Token) -> Node:
        if "." in name.text:
            raise ExpressionError(f"{name.text!r} is not a function", name.pos)
        self.take()  # "("
        args: list[Node] = []
        kwargs: list[tuple[str, Node]] = []
        while not self.at(")"):
            tok, nxt = self.peek(), self.peek(1)
            if tok.kind == "name" and nxt.kind == "op" and nxt.text == "=":
                self.take()
                self.take()
                if any(k == tok.text for k, _ in kwargs):
                    raise ExpressionError(f"argument {tok.text!r} given twice", tok.pos)
                kwargs.append((tok.text, self.expr()))
            elif kwargs:
                raise ExpressionError("a positional argument after a named one", tok.pos)
            else:
                args.append(self.expr())
            if not self.at(")"):
                self.expect(",", "',' or ')' in the call of " + name.text)
        self.take()  # ")"
        return Call(name.pos, name.text, tuple(args), tuple(kwargs))
