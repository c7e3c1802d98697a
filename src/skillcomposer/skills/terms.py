"""Programs as Stitch terms (nested lists of tokens) in the shared s-expression format of `program.sexpr`.

That format (schema-ordered positional arguments, defaults filled, right-nested `then`, one canonical token per
value, bare names for nullary calls as Stitch prints them) is used as is; this module only names the pieces the
learner needs and turns the format's errors into "this program cannot be learned from, because ...".
"""

from __future__ import annotations

from typing import Any

from ..core.errors import SkillComposerError
from ..program.expand import ExpansionError, fill_defaults
from ..program.model import Call
from ..program.schemas import SchemaStore
from ..program.sexpr import (
    THEN,
    SExpr,
    SexprError,
    decode_value,
    format_sexpr,
    parse_sexpr,
    program_to_sexpr_tree,
)

Term = SExpr
TERMINATOR = "END"

__all__ = [
    "TERMINATOR",
    "THEN",
    "EncodingError",
    "Term",
    "decode_token",
    "encode_program",
    "format_term",
    "is_var",
    "parse_term",
    "var_index",
]


class EncodingError(SkillComposerError, ValueError):
    """A program that cannot be written as a Stitch term (unknown function, missing argument, ...)."""


def is_var(t: Term) -> bool:
    return isinstance(t, str) and len(t) > 1 and t[0] == "#" and t[1:].isdigit()


def var_index(t: str) -> int:
    return int(t[1:])


def format_term(t: Term) -> str:
    return format_sexpr(t)


def parse_term(text: str) -> Term:
    return parse_sexpr(text)


def decode_token(token: str) -> Any:
    return decode_value(token)


def encode_program(program: list[Call], store: SchemaStore, terminator: str | None) -> tuple[Term, list[Call]]:
    """The program as a term, and the same program as primitive calls with every default filled in."""
    if not program:
        raise EncodingError("an empty program has nothing to learn from")
    for call in program:
        schema = store.get(call.function)
        if schema is not None and schema.kind != "primitive":
            raise EncodingError(f"{call.function!r} is a macro; learning needs programs with macros expanded")
    try:
        tree = program_to_sexpr_tree(program, store, terminator)
        filled = [fill_defaults(c, store.get(c.function)) for c in program]  # type: ignore[arg-type]
    except (SexprError, ExpansionError) as exc:
        raise EncodingError(str(exc)) from None
    return tree, filled


def stitch_cost(text: str) -> int:
    """Stitch's default cost of a term: 100 per symbol, 1 per application.

    A compound term with S symbols has S - 1 applications whatever its shape, so the cost is 101 S - 1."""
    n = len(text.replace("(", " ").replace(")", " ").split())
    return 100 if "(" not in text else 101 * n - 1
