"""pydantic validation errors as positioned problems a person can act on.

pydantic reports a value that fits no member of a union once per member, with the member's
tag in the location (`marginal.float`, `marginal.str`); these become one problem at the
value: "expected a number or text".
"""

from __future__ import annotations

from pydantic import BaseModel, ValidationError

from hilbench.scenario.sources import Doc, data_loc
from hilbench.yamlload import Loc, Problem, keys_at, unknown_key_message


def _member_word(tag: str) -> str:
    for prefix, word in (
        ("float", "a number"),
        ("int", "a whole number"),
        ("bool", "a boolean"),
        ("str", "text"),
        ("list", "a list"),
        ("tuple", "a list"),
        ("dict", "a mapping"),
        ("none", "null"),
    ):
        if tag.startswith(prefix):
            return word
    return f"a {tag} mapping" if tag[:1].isupper() else tag


def _expected(words: list[str]) -> str:
    unique = list(dict.fromkeys(words))
    if "a number" in unique and "a whole number" in unique:
        unique.remove("a whole number")
    if len(unique) == 1:
        return f"expected {unique[0]}"
    return "expected " + ", ".join(unique[:-1]) + " or " + unique[-1]


def problems_from_validation(
    exc: ValidationError, doc: Doc, model: type[BaseModel] | None = None
) -> list[Problem]:
    problems: list[Problem] = []
    unions: dict[Loc, list[str]] = {}
    for err in exc.errors(include_url=False):
        raw = tuple(err["loc"])
        kind = err["type"]
        loc = data_loc(doc.data, raw, keep_last=kind == "missing")
        message = str(err["msg"]).removeprefix("Value error, ")
        if kind == "extra_forbidden":
            known = keys_at(model, loc[:-1]) if model is not None and loc else []
            message = unknown_key_message(loc[-1] if loc else None, known)
            problems.append(doc.problem(loc, message, key=True))
        elif kind == "missing":
            problems.append(doc.problem(loc, "required field missing"))
        elif kind == "expression":
            offset = (err.get("ctx") or {}).get("offset")
            problems.append(doc.problem(loc, message, offset=offset))
        elif len(loc) < len(raw) and isinstance(raw[-1], str) and raw[-1] not in loc[-1:]:
            unions.setdefault(loc, []).append(_member_word(raw[-1]))
        else:
            problems.append(doc.problem(loc, message))
    problems += [doc.problem(loc, _expected(words)) for loc, words in unions.items()]
    return problems
