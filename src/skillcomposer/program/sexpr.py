"""Programs as s-expressions, the form the Stitch learner compresses.

A call is `(function v1 v2 ...)` with every parameter in schema order, defaults filled in; a function without
parameters is its bare name (as Stitch prints it; `(name)` is accepted too). A program of several calls is
right-nested: `(then A (then B C))`, and with a terminator symbol `(then A (then B END))`.

Every value is one token that Stitch can treat as an opaque symbol (no spaces or parens, never starting with
'#' or '$'), and decodes to exactly the value it came from:

    null              None
    b:true  b:false   booleans
    i:-3              integers (1 and 1.0 stay distinct: i:1 vs n:1.0)
    n:0.5  n:-1e-05   floats, written as repr(): the shortest text that reads back to the same float, so
                      0.5 and 0.50 (the same float once parsed) are both n:0.5; nan and inf are n:nan, n:-inf
    s:Banana%201      strings, with every byte outside [A-Za-z0-9_.+-] percent-escaped from UTF-8
    j:%5B1%2C2%5D     lists and objects: compact JSON, escaped the same way
    p:name            a macro parameter (ParamRef), for macro bodies

Encoding is canonical: each value has exactly one token, and decoding refuses any other spelling, so equal
values are always the same Stitch symbol and tokens map one-to-one to values.
"""

from __future__ import annotations

import json
from typing import Any

from .errors import SkillComposerError
from .model import Call, ParamRef
from .schemas import FunctionSchema, SchemaStore

SExpr = str | list["SExpr"]
THEN = "then"
_SAFE = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.+-")
_HEX = "0123456789ABCDEF"
_RESERVED = frozenset({THEN, "null", "lam", "lambda"})


class SexprError(SkillComposerError, ValueError):
    pass


# ---------------------------------------------------------------- single values


def encode_value(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "b:true" if v else "b:false"
    if isinstance(v, int):
        if v.bit_length() > 1000:  # str(int) itself has a digit limit
            raise SexprError("integer too large to encode")
        return f"i:{v}"
    if isinstance(v, float):
        return f"n:{v!r}"
    if isinstance(v, str):
        return "s:" + _escape(v)
    if isinstance(v, ParamRef):
        return "p:" + _escape(v.name)
    if isinstance(v, (list, dict)):
        try:
            text = json.dumps(v, ensure_ascii=False, separators=(",", ":"), allow_nan=True)
        except (TypeError, ValueError) as e:
            raise SexprError(f"cannot encode {type(v).__name__} value: {e}") from None
        return "j:" + _escape(text)
    raise SexprError(f"cannot encode a {type(v).__name__} as a program value")


def decode_value(token: str) -> Any:
    if not isinstance(token, str):
        raise SexprError(f"a value must be a single token, got an expression {format_sexpr_safe(token)}")
    if token == "null":
        return None
    prefix, sep, body = token.partition(":")
    if not sep:
        raise SexprError(f"{token[:60]!r} is not a value token (expected e.g. s:Cube1, n:0.5, i:3, b:true, null)")
    if prefix == "b" and body in ("true", "false"):
        return body == "true"
    if prefix == "i":
        try:
            value = int(body)
        except ValueError:
            raise SexprError(f"bad integer token {token[:60]!r}") from None
        if str(value) != body:
            raise SexprError(f"non-canonical integer token {token[:60]!r} (write i:{value})")
        return value
    if prefix == "n":
        try:
            value = float(body)
        except ValueError:
            raise SexprError(f"bad number token {token[:60]!r}") from None
        if repr(value) != body:
            raise SexprError(f"non-canonical number token {token[:60]!r} (write n:{value!r})")
        return value
    if prefix == "s":
        return _unescape(body, token)
    if prefix == "p":
        return ParamRef(_unescape(body, token))
    if prefix == "j":
        text = _unescape(body, token)
        try:
            value = json.loads(text)
        except ValueError as e:
            raise SexprError(f"bad JSON in token {token[:60]!r}: {e}") from None
        if not isinstance(value, (list, dict)) or encode_value(value) != token:
            raise SexprError(f"non-canonical JSON token {token[:60]!r}")
        return value
    raise SexprError(f"unknown value token {token[:60]!r}")


def _escape(text: str) -> str:
    out = []
    for ch in text:
        if ch in _SAFE:
            out.append(ch)
        else:
            out.extend(f"%{b:02X}" for b in ch.encode("utf-8", "surrogatepass"))
    return "".join(out)


def _unescape(body: str, token: str) -> str:
    raw = bytearray()
    i = 0
    while i < len(body):
        ch = body[i]
        if ch == "%":
            pair = body[i + 1:i + 3]
            if len(pair) != 2 or any(c not in _HEX for c in pair):
                raise SexprError(f"bad escape in token {token[:60]!r} (expected %XX with uppercase hex)")
            raw.append(int(pair, 16))
            i += 3
        elif ch in _SAFE:
            raw.append(ord(ch))
            i += 1
        else:
            raise SexprError(f"character {ch!r} must be escaped in token {token[:60]!r}")
    try:
        text = raw.decode("utf-8", "surrogatepass")
    except UnicodeDecodeError:
        raise SexprError(f"token {token[:60]!r} does not hold UTF-8 text") from None
    if _escape(text) != body:
        raise SexprError(f"non-canonical escape in token {token[:60]!r} (write {_escape(text)!r})")
    return text


# ---------------------------------------------------------------- generic s-expressions


def parse_sexpr(text: str) -> SExpr:
    """One s-expression: a token, or a nested list of tokens. Iterative, so deep nesting is fine."""
    if not isinstance(text, str):
        raise SexprError(f"expected s-expression text, got {type(text).__name__}")
    stack: list[list[SExpr]] = [[]]
    opened: list[int] = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace():
            i += 1
        elif ch == "(":
            stack.append([])
            opened.append(i)
            i += 1
        elif ch == ")":
            if len(stack) == 1:
                raise SexprError(f"unexpected ')' at position {i}")
            done = stack.pop()
            start = opened.pop()
            if not done:
                raise SexprError(f"empty list '()' at position {start}")
            stack[-1].append(done)
            i += 1
        else:
            j = i
            while j < n and not text[j].isspace() and text[j] not in "()":
                j += 1
            stack[-1].append(text[i:j])
            i = j
    if len(stack) > 1:
        raise SexprError(f"unclosed '(' at position {opened[-1]}")
    top = stack[0]
    if len(top) != 1:
        raise SexprError("empty s-expression" if not top else f"expected one s-expression, found {len(top)}")
    return top[0]


def format_sexpr(expr: SExpr) -> str:
    """Inverse of parse_sexpr. Iterative for the same reason."""
    out: list[str] = []
    todo: list[Any] = [expr]
    while todo:
        item = todo.pop()
        if item is _CLOSE:
            out.append(")")
        elif item is _SPACE:
            out.append(" ")
        elif isinstance(item, str):
            if not item or any(c.isspace() or c in "()" for c in item):
                raise SexprError(f"{item!r} cannot be a token (empty, or holds a space or paren)")
            out.append(item)
        elif isinstance(item, list):
            if not item:
                raise SexprError("an s-expression list cannot be empty")
            out.append("(")
            todo.append(_CLOSE)
            for k, child in enumerate(reversed(item)):
                todo.append(child)
                if k < len(item) - 1:
                    todo.append(_SPACE)
        else:
            raise SexprError(f"not an s-expression: {type(item).__name__}")
    return "".join(out)


_CLOSE, _SPACE = object(), object()


def format_sexpr_safe(expr: Any) -> str:
    try:
        return format_sexpr(expr)[:60]
    except SexprError:
        return repr(expr)[:60]


# ---------------------------------------------------------------- programs


def call_to_sexpr(call: Call, store: SchemaStore) -> SExpr:
    schema = _schema(call.function, store)
    unknown = [k for k in call.args if schema.param(k) is None]
    if unknown:
        raise SexprError(f"{call.function}: unknown argument(s) {', '.join(map(repr, unknown))}")
    tokens = []
    for p in schema.params:
        if p.name in call.args:
            tokens.append(encode_value(call.args[p.name]))
        elif p.has_default:
            tokens.append(encode_value(p.default))
        else:
            raise SexprError(f"{call.function}: argument {p.name!r} is missing and has no default")
    return [call.function, *tokens] if tokens else call.function


def program_to_sexpr_tree(program: list[Call], store: SchemaStore, terminator: str | None = None) -> SExpr:
    if terminator is not None:
        _check_symbol(terminator, store, "terminator", must_be_new=True)
    items = [call_to_sexpr(c, store) for c in program]
    if terminator is not None:
        items.append(terminator)
    if not items:
        raise SexprError("an empty program has no s-expression (give a terminator to encode it)")
    tree = items[-1]
    for item in reversed(items[:-1]):
        tree = [THEN, item, tree]
    return tree


def program_to_sexpr(program: list[Call], store: SchemaStore, terminator: str | None = None) -> str:
    return format_sexpr(program_to_sexpr_tree(program, store, terminator))


def sexpr_to_program(text: str | SExpr, store: SchemaStore, terminator: str | None = None) -> list[Call]:
    """Decode `program_to_sexpr` output (or Stitch's rewriting of it, with macros in `store`).

    `(then A B)` may nest either way; a `terminator` symbol, if given, may only end the sequence.
    """
    tree = parse_sexpr(text) if isinstance(text, str) else text
    out: list[Call] = []
    todo: list[SExpr] = [tree]
    while todo:
        node = todo.pop()
        if isinstance(node, list) and node and node[0] == THEN:
            if len(node) != 3:
                raise SexprError(f"'then' takes two parts, got {len(node) - 1}: {format_sexpr_safe(node)}")
            todo.append(node[2])
            todo.append(node[1])
        elif terminator is not None and node == terminator:
            if todo:
                raise SexprError(f"the terminator {terminator!r} may only end the program")
        else:
            out.append(_call_from_sexpr(node, store))
    return out


def _call_from_sexpr(node: SExpr, store: SchemaStore) -> Call:
    if isinstance(node, str):
        name, tokens = node, []
    elif isinstance(node, list) and node and isinstance(node[0], str):
        name, tokens = node[0], node[1:]
    else:
        raise SexprError(f"expected a call, got {format_sexpr_safe(node)}")
    if ":" in name or name == "null":
        raise SexprError(f"expected a call, got the value {name[:60]!r}")
    schema = _schema(name, store)
    if len(tokens) > len(schema.params):
        raise SexprError(f"{name} takes {len(schema.params)} argument(s), got {len(tokens)}")
    args: dict[str, Any] = {}
    for k, p in enumerate(schema.params):
        if k < len(tokens):
            if not isinstance(tokens[k], str):
                raise SexprError(f"{name}: argument {p.name!r} is an expression, not a value: "
                                 f"{format_sexpr_safe(tokens[k])}")
            args[p.name] = decode_value(tokens[k])
        elif p.has_default:
            args[p.name] = p.default
        else:
            raise SexprError(f"{name}: missing argument {p.name!r}")
    return Call(name, args)


def _schema(name: str, store: SchemaStore) -> FunctionSchema:
    schema = store.get(name)
    if schema is None:
        raise SexprError(f"unknown function {name[:60]!r}")
    _check_symbol(name, store, "function name", must_be_new=False)
    return schema


def _check_symbol(name: str, store: SchemaStore, what: str, must_be_new: bool) -> None:
    if (not isinstance(name, str) or not name or name[0] in "#$" or ":" in name or name in _RESERVED
            or any(c.isspace() or c in "()" for c in name)):
        raise SexprError(f"{what} {name!r} cannot be an s-expression symbol")
    if must_be_new and name in store:
        raise SexprError(f"{what} {name!r} is also a function name")
