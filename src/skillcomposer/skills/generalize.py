"""Prefer general macros: a constant in a chosen body that varies across the places it would rewrite becomes a variable.

Stitch ranks candidates by compression on the corpus it is given, and a constant is free at every call site while a
parameter costs a symbol there, so it often keeps an object name or a coordinate that only happened to be the same
in the programs it found first (`move_to_cube3_then_move_to_cube1`). Given the candidate the outer loop chose, each
group of equal constants in argument positions (one string value wherever it appears, e.g. the object both grasped
and moved to; one number per primitive parameter) is tried as a new variable: the corpus is rewritten with the
generalised body, and the variable is kept when it takes at least two values at the call sites (it really varies)
and the corpus cost after rewriting is at most `tolerance` worse than with the constant. Variables are numbered in
the order Stitch's rewriter expects (it panics otherwise): pre-order, children right to left, first sight first.

The same module counts where a candidate is used, for the rule that a macro without parameters must serve more
than one request.
"""

from __future__ import annotations

from dataclasses import replace

from . import stitch_backend
from .terms import Term, decode_token, format_term, is_var, parse_term, stitch_cost


def generalize(
    cand: stitch_backend.Candidate,
    texts: list[str],
    after: list[str],
    prim_params: dict[str, list[str]],
    prim_types: dict[tuple[str, str], str],
    max_arity: int,
    tolerance: float,
) -> tuple[stitch_backend.Candidate, list[str]]:
    """The candidate with varying constants made variables, and the corpus rewritten with it."""
    body = parse_term(cand.body)
    best_cost = sum(stitch_cost(t) for t in after)
    for group in _constant_groups(body, prim_params, prim_types):
        if cand.arity + 1 > max_arity:
            break
        new_body, new_var = _with_variable(body, group, cand.arity)
        trial = replace(cand, body=format_term(new_body), arity=cand.arity + 1)
        try:
            rewritten = stitch_backend.rewrite(texts, trial)
        except stitch_backend.StitchError:
            continue  # a body Stitch cannot follow: keep the constant
        cost = sum(stitch_cost(t) for t in rewritten.programs)
        if cost > best_cost * (1 + tolerance) or len(_values_at(rewritten.programs, cand.name, new_var)) < 2:
            continue
        cand, body, after, best_cost = trial, new_body, rewritten.programs, cost
    return cand, after


def callers(texts: list[str], name: str) -> list[int]:
    """Positions of the programs in `texts` that call `name`."""
    return [i for i, t in enumerate(texts) if _calls(parse_term(t), name)]


# --- pieces ------------------------------------------------------------------------------------------------


Path = tuple[int, ...]


def _constant_groups(body: Term, prim_params: dict[str, list[str]],
                     prim_types: dict[tuple[str, str], str]) -> list[list[Path]]:
    """Groups of argument positions holding the same constant: strings first (object names), then numbers."""
    strings: dict[str, list[Path]] = {}
    numbers: dict[tuple[str, str], list[Path]] = {}

    def walk(t: Term, path: Path) -> None:
        if not isinstance(t, list) or not t:
            return
        head = t[0]
        if isinstance(head, str) and head in prim_params and len(t) - 1 == len(prim_params[head]):
            for k, (pname, a) in enumerate(zip(prim_params[head], t[1:]), 1):
                if not isinstance(a, str) or is_var(a):
                    continue
                kind = prim_types.get((head, pname))
                if kind == "string" and isinstance(decode_token(a), str):
                    strings.setdefault(a, []).append(path + (k,))
                elif kind in ("number", "integer"):
                    numbers.setdefault((pname, a), []).append(path + (k,))
            return
        for k, child in enumerate(t):
            walk(child, path + (k,))

    walk(body, ())
    return list(strings.values()) + list(numbers.values())


def _with_variable(body: Term, paths: list[Path], arity: int) -> tuple[Term, int]:
    """`body` with a new variable at `paths`, all variables renumbered in Stitch's order; the new one's number."""
    marker = f"#{arity}"
    out = body
    for path in paths:
        out = _set(out, path, marker)
    order: dict[str, str] = {}

    def visit(t: Term) -> None:
        if isinstance(t, str):
            if is_var(t) and t not in order:
                order[t] = f"#{len(order)}"
            return
        for child in reversed(t):
            visit(child)

    visit(out)
    return _rename(out, order), int(order[marker][1:])


def _set(t: Term, path: Path, value: str) -> Term:
    if not path:
        return value
    assert isinstance(t, list)
    k = path[0]
    return [*t[:k], _set(t[k], path[1:], value), *t[k + 1:]]


def _rename(t: Term, order: dict[str, str]) -> Term:
    if isinstance(t, str):
        return order.get(t, t)
    return [_rename(x, order) for x in t]


def _values_at(texts: list[str], name: str, var: int) -> set[str]:
    values: set[str] = set()

    def walk(t: Term) -> None:
        if not isinstance(t, list) or not t:
            return
        if t[0] == name and len(t) > var + 1:
            a = t[var + 1]
            values.add(a if isinstance(a, str) else format_term(a))
        for child in t:
            walk(child)

    for text in texts:
        walk(parse_term(text))
    return values


def _calls(t: Term, name: str) -> bool:
    if isinstance(t, str):
        return t == name
    return any(_calls(x, name) for x in t)
