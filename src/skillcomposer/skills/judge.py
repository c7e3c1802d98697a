"""Judging one of Stitch's candidates in our representation, and the macro it becomes.

The candidate's body is inlined (earlier abstractions replaced by their primitive bodies, recursively; missing
arguments of a partial application get fresh variables) and must then be a chain of at least two primitive calls
with variables only in argument positions (and, in sequence mode, a continuation in the last `then` slot).
Parameters are per position: one Stitch variable that fills unrelated arguments becomes one macro parameter per
position; positions stay tied only for the same argument of the same primitive, or a string argument of the same
name (the object `name`). With `complete`, vector components next to a parameter become optional parameters.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from ..program.model import Call, ParamRef
from . import stitch_backend
from .terms import THEN, Term, decode_token, is_var, parse_term, var_index


@dataclass(frozen=True)
class ParamTrace:
    """A macro parameter: which Stitch variable feeds it and which primitive argument positions it fills."""

    name: str
    var: int  # -1: no Stitch variable feeds it (a completed vector component); callers may leave it out
    slots: tuple[tuple[int, str], ...]  # (index of the call in the body, primitive parameter name)
    default: Any = None  # the constant it replaced, when var == -1

    @property
    def optional(self) -> bool:
        return self.var < 0


@dataclass(frozen=True)
class LearnedMacro:
    stitch_name: str  # "fn_k": also the function name used in `LearnResult.programs`
    stitch_body: str
    arity: int
    body: tuple[Call, ...]  # primitives only; arguments are constants or ParamRef(param.name)
    params: tuple[ParamTrace, ...]
    continuation: int | None  # Stitch variable of the rest of the program (sequence mode), else None
    rank: int  # Stitch's rank of the candidate when it was chosen
    uses: int = 0
    used_in: tuple[int, ...] = ()  # corpus indices of programs that call it

    @property
    def key(self) -> str:
        return body_key(self.body)


def body_key(body: tuple[Call, ...] | list[Call]) -> str:
    """Canonical form of a macro body; parameter names are derived from the body, so equal bodies give equal keys.

    Whether the macro was found with a continuation does not matter: to a caller the same body is the same skill.
    """
    return json.dumps([c.to_json() for c in body], sort_keys=True, separators=(",", ":"))


def _judge(
    cand: stitch_backend.Candidate,
    inlined: dict[str, tuple[int, Term]],
    mode: str,
    term_sym: str | None,
    prim_arity: dict[str, int],
    prim_params: dict[str, list[str]],
    prim_types: dict[tuple[str, str], str],
    chosen: list[LearnedMacro],
    exclude: frozenset[str] | set[str],
    complete: bool = False,
) -> tuple[LearnedMacro | None, str]:
    try:
        body = _inline(parse_term(cand.body), inlined, [cand.arity])
    except ValueError:
        return None, "unreadable body"
    calls: list[Term] = []
    t = body
    continuation: int | None = None
    while True:
        if isinstance(t, list) and t and t[0] == THEN:
            if len(t) != 3:
                return None, "then with other than two parts"
            calls.append(t[1])
            t = t[2]
            continue
        if term_sym is not None and t == term_sym:
            break
        if is_var(t):
            if mode != "sequence":
                return None, "variable in a sequence position"
            continuation = var_index(t)
            break
        calls.append(t)  # the last call of a chain without a terminator
        break
    if len(calls) < 2:
        return None, "fewer than two calls"
    value_vars: dict[int, list[tuple[int, str]]] = {}
    for ci, c in enumerate(calls):
        head = c[0] if isinstance(c, list) else c
        args = c[1:] if isinstance(c, list) else []
        if not isinstance(head, str) or head not in prim_arity:
            return None, "calls something other than a primitive"
        if len(args) != prim_arity[head]:
            return None, "wrong number of arguments"
        for pname, a in zip(prim_params[head], args):
            if not isinstance(a, str):
                return None, "non-value in an argument position"
            if is_var(a):
                value_vars.setdefault(var_index(a), []).append((ci, pname))
    if continuation is not None and continuation in value_vars:
        return None, "continuation variable also used as an argument"
    macro = _build_macro(cand, calls, continuation, prim_params, prim_types, complete)
    if any(m.key == macro.key for m in chosen):
        return None, "duplicate of an earlier macro"
    if macro.key in exclude:
        return None, "excluded (deleted by the user)"
    return macro, ""


def _build_macro(
    cand: stitch_backend.Candidate,
    calls: list[Term],
    continuation: int | None,
    prim_params: dict[str, list[str]],
    prim_types: dict[tuple[str, str], str],
    complete: bool = False,
) -> LearnedMacro:
    # Stitch gives one variable to all positions whose values happened to be equal. Positions stay tied only when
    # they mean the same thing: the same argument of the same primitive (x of two move_to_position calls), or a
    # string argument of the same name (the object `name` that move_to_object and grasp_object both take).
    # Anything else gets a parameter per position (grasp's lift_height is not release's lift_height; relative is
    # not lift_before_release). Named in source order: name, name_2, offset_z, ...
    names: dict[tuple[int, str, str], str] = {}
    slots: dict[tuple[int, str, str], list[tuple[int, str]]] = {}
    body: list[Call] = []
    for ci, c in enumerate(calls):
        head = c[0] if isinstance(c, list) else c
        args = c[1:] if isinstance(c, list) else []
        values: dict[str, Any] = {}
        for pname, a in zip(prim_params[head], args):
            if not is_var(a):
                values[pname] = decode_token(a)
                continue
            shared = prim_types.get((head, pname)) == "string"
            group = (var_index(a), pname, "" if shared else head)
            if group not in names:
                name, n = pname, 2
                while name in names.values():
                    name, n = f"{pname}_{n}", n + 1
                names[group] = name
            slots.setdefault(group, []).append((ci, pname))
            values[pname] = ParamRef(names[group])
        body.append(Call(head, values))
    params = tuple(ParamTrace(names[g], g[0], tuple(slots[g])) for g in names)
    if complete:
        body, extra = _complete_vectors(body, set(names.values()), prim_types)
        params += extra
    return LearnedMacro(cand.name, cand.body, cand.arity, tuple(body), params, continuation, cand.rank)


def _axis_prefix(pname: str) -> str | None:
    if pname[-1:] in ("x", "y", "z") and (len(pname) == 1 or pname[-2] == "_"):
        return pname[:-1]
    return None


def _complete_vectors(body: list[Call], taken: set[str], prim_types: dict[tuple[str, str], str]
                      ) -> tuple[list[Call], tuple[ParamTrace, ...]]:
    out: list[Call] = []
    extra: list[ParamTrace] = []
    for ci, call in enumerate(body):
        groups: dict[str, list[str]] = {}
        for pname in call.args:
            prefix = _axis_prefix(pname)
            if prefix is not None and prim_types.get((call.function, pname)) in ("number", "integer"):
                groups.setdefault(prefix, []).append(pname)
        args = dict(call.args)
        for members in groups.values():
            if not any(isinstance(args[m], ParamRef) for m in members):
                continue
            for m in members:
                value = args[m]
                if isinstance(value, ParamRef) or not isinstance(value, (int, float)) or isinstance(value, bool):
                    continue
                name, n = m, 2
                while name in taken:
                    name, n = f"{m}_{n}", n + 1
                taken.add(name)
                args[m] = ParamRef(name)
                extra.append(ParamTrace(name, -1, ((ci, m),), value))
        out.append(Call(call.function, args))
    return out, tuple(extra)


def _inline(t: Term, inlined: dict[str, tuple[int, Term]], fresh: list[int]) -> Term:
    """Replace calls of earlier abstractions by their (already inlined) bodies.

    `fresh[0]` is the next unused variable number: a partial application gets fresh variables for the arguments
    it lacks, so it is judged as the function of them it denotes.
    """
    if isinstance(t, str):
        if t in inlined:
            return _inline([t], inlined, fresh)
        return t
    if not t:
        raise ValueError("empty application")
    head = t[0]
    args = [_inline(a, inlined, fresh) for a in t[1:]]
    if isinstance(head, str) and head in inlined:
        arity, body = inlined[head]
        while len(args) < arity:
            args.append(f"#{fresh[0]}")
            fresh[0] += 1
        out = _substitute(body, args[:arity])
        return [out, *args[arity:]] if len(args) > arity else out
    return [_inline(head, inlined, fresh), *args] if isinstance(head, list) else [head, *args]


def _substitute(body: Term, args: list[Term]) -> Term:
    if isinstance(body, str):
        return args[var_index(body)] if is_var(body) else body
    return [_substitute(x, args) for x in body]


@dataclass(frozen=True)
class Judge:
    """What judging needs to know of one learning run: the mode, the primitives, and the bodies not to learn."""

    mode: str
    term_sym: str | None
    prim_arity: dict[str, int]
    prim_params: dict[str, list[str]]
    prim_types: dict[tuple[str, str], str]
    exclude: frozenset[str] | set[str]
    complete: bool = False

    @staticmethod
    def over(store: Any, mode: str, term_sym: str | None, exclude: frozenset[str] | set[str],
             complete: bool) -> Judge:
        prims = store.primitives()
        return Judge(mode, term_sym, {s.name: len(s.params) for s in prims},
                     {s.name: [p.name for p in s.params] for s in prims},
                     {(s.name, p.name): p.type for s in prims for p in s.params}, exclude, complete)

    def judge(self, cand: stitch_backend.Candidate, inlined: dict[str, tuple[int, Term]],
              chosen: list[LearnedMacro]) -> tuple[LearnedMacro | None, str]:
        return _judge(cand, inlined, self.mode, self.term_sym, self.prim_arity, self.prim_params, self.prim_types,
                      chosen, self.exclude, self.complete)
