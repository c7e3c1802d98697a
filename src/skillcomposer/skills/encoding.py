"""A corpus as Stitch sees it, and Stitch's rewritten programs read back as calls.

What is handed to Stitch (`Encoding`, per validity mode from `learning.yaml`):
  - the terminator symbol that ends every chain (sequence mode), or none (the paper's last-call-last form);
  - queries: calls that act on nothing in the world (`get_info`) are left out of what is learned from. A skill is a
    sequence of actions; a query inside one only makes it match fewer programs, and a program that is nothing but
    queries is not learned from at all (like an empty one). The corpus keeps them: only learning ignores them.
  - canonical numbers: an integer written where the schema says `number` (`0` for `0.0`) is the same value, so it
    is written as that float; otherwise Stitch sees two symbols and a macro with one misses programs with the other.
The paper mode keeps none of these (its programs are encoded as the paper did).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from ..program.model import Call, ParamRef
from ..program.schemas import SchemaStore
from .judge import LearnedMacro
from .terms import THEN, EncodingError, Term, decode_token, encode_program, format_term, stitch_cost


@dataclass(frozen=True)
class Encoding:
    terminator: str | None
    queries: frozenset[str] = frozenset()
    canonical_numbers: bool = False


@dataclass
class Encoded:
    """A corpus as Stitch terms: the programs of two or more calls go to Stitch, one-call programs only cost."""

    originals: list[list[Call] | None]  # defaults filled, queries left out; None where nothing can be learned
    skipped: list[tuple[int, str]]
    texts: list[str]  # programs of >= 2 calls, as Stitch text
    where: list[int]  # position in `texts` -> corpus index
    single_cost: int  # Stitch cost of the one-call programs (no macro can shorten them)


def as_encoding(enc: Encoding | str | None) -> Encoding:
    return enc if isinstance(enc, Encoding) else Encoding(enc)


def prepare(program: list[Call], store: SchemaStore, enc: Encoding) -> list[Call]:
    """The program as the learner reads it: queries left out, numbers canonical (see the module's docstring)."""
    out = []
    for call in program:
        if call.function in enc.queries:
            continue
        schema = store.get(call.function) if enc.canonical_numbers else None
        if schema is not None and isinstance(call.args, dict):
            args = dict(call.args)
            for p in schema.params:
                v = args.get(p.name)
                if p.type == "number" and isinstance(v, int) and not isinstance(v, bool):
                    args[p.name] = float(v)
            call = Call(call.function, args)
        out.append(call)
    if program and not out:
        raise EncodingError("a program of queries only acts on nothing: nothing to learn from")
    return out


def encode_corpus(corpus: list[list[Call]], store: SchemaStore, encoding: Encoding | str | None) -> Encoded:
    # Every copy of a repeated program goes to Stitch: its `weights` would allow one copy each, but with weights
    # stitch-core 0.1.29 panics on its own upper-bound check (measured on our corpora).
    enc = as_encoding(encoding)
    out = Encoded([], [], [], [], 0)
    seen: dict[str, tuple[str, list[Call]] | str] = {}  # accepted corpora repeat programs; encode each once
    for i, program in enumerate(corpus):
        key = json.dumps([c.to_json() for c in program], default=repr)
        if key not in seen:
            try:
                term, filled = encode_program(prepare(program, store, enc), store, enc.terminator)
                seen[key] = (format_term(term), filled)
            except EncodingError as exc:
                seen[key] = str(exc)
        entry = seen[key]
        if isinstance(entry, str):
            out.originals.append(None)
            out.skipped.append((i, entry))
            continue
        text, filled = entry
        out.originals.append(list(filled))
        if len(filled) < 2:
            # A macro has at least two calls, so a one-call program can hold no use of a valid one: leaving it out
            # changes no valid candidate's utility or uses, only Stitch's work (and its ranks of invalid ones).
            out.single_cost += stitch_cost(text)
            continue
        out.texts.append(text)
        out.where.append(i)
    return out


def corpus_cost(texts: list[str]) -> int:
    return sum(stitch_cost(t) for t in texts)


def written_cost(program: list[Call]) -> int:
    """Stitch's cost of `program` as a program is written, whatever the encoding: its calls chained by `then` with
    the last call last (the paper's form), each call its function and the arguments it passes (a macro call: its
    parameters without a default). The sequence encoding's terminator symbol and the `then` before it are a device
    for Stitch to see whole programs, not part of any program, and cost 202 in every one, before and after."""
    symbols = sum(1 + len(c.args) for c in program) + max(0, len(program) - 1)
    return 100 if symbols == 1 else 101 * symbols - 1


def written_costs(before: list[list[Call] | None], after: list[list[Call] | None]) -> tuple[int, int]:
    """The corpus's cost as written before and after rewriting (programs that could not be learned from left out)."""
    pairs = [(b, a) for b, a in zip(before, after) if b is not None and a is not None]
    return sum(written_cost(b) for b, _ in pairs), sum(written_cost(a) for _, a in pairs)


def expand_learned(program: list[Call], macros: dict[str, LearnedMacro]) -> list[Call]:
    """Macro calls replaced by their bodies (parameters substituted); primitives unchanged."""
    out: list[Call] = []
    for call in program:
        m = macros.get(call.function)
        if m is None:
            out.append(call)
            continue
        defaults = {p.name: p.default for p in m.params if p.optional}
        for c in m.body:
            out.append(Call(c.function, {k: (call.args.get(v.name, defaults.get(v.name)) if isinstance(v, ParamRef)
                                             else v) for k, v in c.args.items()}))
    return out


def with_uses(macros: list[LearnedMacro], programs: list[list[Call] | None]) -> list[LearnedMacro]:
    out = []
    for m in macros:
        used_in = tuple(i for i, p in enumerate(programs) if p and any(c.function == m.stitch_name for c in p))
        uses = sum(1 for p in programs if p for c in p if c.function == m.stitch_name)
        out.append(LearnedMacro(m.stitch_name, m.stitch_body, m.arity, m.body, m.params, m.continuation,
                                m.rank, uses, used_in))
    return out


# --- reading the rewritten corpus back ----------------------------------------------------------------------


def decode_program(
    term: Term,
    macros: dict[str, LearnedMacro],
    term_sym: str | None,
    prim_params: dict[str, list[str]],
) -> list[Call]:
    out: list[Call] = []
    t = term
    while True:
        if term_sym is not None and t == term_sym:
            return out
        if isinstance(t, list) and t and t[0] == THEN:
            out.append(_decode_primitive(t[1], prim_params))
            t = t[2]
            continue
        head = t[0] if isinstance(t, list) else t
        args = t[1:] if isinstance(t, list) else []
        m = macros.get(head) if isinstance(head, str) else None
        if m is None:
            out.append(_decode_primitive(t, prim_params))
            return out
        values: dict[str, Any] = {}
        for p in m.params:
            if p.optional:
                continue  # Stitch's abstraction holds the constant: the call leaves the parameter at its default
            token = args[p.var]
            if not isinstance(token, str):
                raise TypeError(f"{head}: argument {p.var} is not a value")
            values[p.name] = decode_token(token)
        out.append(Call(m.stitch_name, values))
        if m.continuation is None:
            return out
        t = args[m.continuation]


def _decode_primitive(t: Term, prim_params: dict[str, list[str]]) -> Call:
    head = t[0] if isinstance(t, list) else t
    args = t[1:] if isinstance(t, list) else []
    if not isinstance(head, str) or head not in prim_params or len(args) != len(prim_params[head]):
        raise ValueError(f"expected a primitive call, got {format_term(t)[:80]}")
    values = {}
    for pname, a in zip(prim_params[head], args):
        if not isinstance(a, str):
            raise TypeError(f"{head}: argument {pname} is not a value")
        values[pname] = decode_token(a)
    return Call(head, values)
