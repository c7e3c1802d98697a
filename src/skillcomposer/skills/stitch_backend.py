"""The one module that talks to stitch_core: ranked candidates for one compression step, and rewriting.

How the ranked candidates are obtained, and why this way. stitch-core 0.1.29's `compress(inv_candidates=K)` computes
the top K candidates of a step but hands only the best one back to Python; the whole list exists only as lines the
Rust side prints to the process's standard output (file descriptor 1, bypassing `sys.stdout`) when `silent=False`:
``i: utility: U | final_cost: C | R.RRx | uses: N | body: [fn_k arity=A: BODY]``. The alternatives were worse:
Stitch has no flag to exclude a candidate (so "ask again without the best one" cannot be done), a TDFA restricting
metavariable positions is undocumented and would replace our own validity filter rather than feed it, and running
Stitch in a child process per step costs more start-up time than a whole step at 40 programs. So we redirect fd 1
into an anonymous temporary file for the duration of one `compress` call (under a lock, because fd 1 is shared by
the whole process), restore it, and read back only lines of exactly that shape. Everything else Stitch prints is
discarded. The bodies are Stitch's own text, so they can be handed straight back to `rewrite` (which panics on
bodies whose variables are not numbered in Stitch's discovery order).

Why the search chooses holes by least cost, and renumbers. Which hole of a partial abstraction Stitch fills next
changes only the order of its branch-and-bound search, not what it finds: with `hole_choice="min-cost"` a step
returns the same ranked utilities and the same bodies up to the numbering of their variables as Stitch's default
(depth-first), measured on the seed's three corpora at arity 7 and 8 (40 candidates each), in 40-60% of the CPU
time (the first step of a search from scratch on both corpora 2.1 -> 1.3 s). `rewrite` re-finds a body with the
default order and asserts it got the same text, so every body is renumbered into depth-first order
(`depth_first_numbering`) before anyone sees it, and the arguments of the calls in Stitch's own rewrite of the
corpus with its best body are reordered to match.

Why a sequence-mode step is given a grammar. Our judge takes only bodies whose variables stand for argument values
or for the rest of the program, but Stitch on its own also abstracts whole calls (`(then #1 (then #2 ...))`), and
on programs that repeat a few calls many times such patterns match in so many places that they were nearly all of
a step's work: the first step on the seed's objects corpus at arity 8 spent 3.0 s, 0.07 s without them, with the
same ranked utilities for every candidate the judge can take. Stitch's typed DFA (its `tdfa_*` options; the JSON
maps a state and a head symbol to the states of the arguments) marks every node as a chain position (S), a call
(C) or an argument (A), and only A and S may become variables, only S the root of a body (`sequence_grammar`).
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import threading
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace

import stitch_core

from ..core.errors import SkillComposerError
from .terms import THEN, Term, format_term, is_var, parse_term, stitch_cost, var_index

# The process has one fd 1; two threads swapping it at once would lose or mix each other's candidate lists.
_FD1_LOCK = threading.Lock()

# The two no_curried flags remove most higher-order junk (abstractions over partial applications) and made one
# measured run 75x faster; hole_choice: see the module's docstring. Stitch's per-program weights are not offered:
# with min-cost holes and weights its utility bound check panicked on a seed corpus.
DEFAULT_FLAGS: dict[str, bool | int | str] = {"no_curried_metavars": True, "no_curried_bodies": True,
                                              "hole_choice": "min-cost"}


class StitchError(SkillComposerError, RuntimeError):
    """Stitch rejected its input or panicked; the message says which call and why."""


@dataclass(frozen=True)
class Candidate:
    rank: int
    name: str  # e.g. "fn_3"
    arity: int
    body: str  # Stitch's own s-expression, variables #0..#arity-1
    utility: int
    final_cost: int
    uses: int


@dataclass(frozen=True)
class Step:
    """One compression step: the ranked candidates, and the corpus rewritten with the best one (Stitch's choice)."""

    candidates: list[Candidate]
    best_rewritten: list[str] | None  # None when Stitch found no compressive abstraction
    original_cost: int


@dataclass(frozen=True)
class Rewrite:
    programs: list[str]
    original_cost: int
    final_cost: int


def candidates(
    programs: list[str],
    *,
    max_arity: int,
    k: int,
    previous_abstractions: int,
    flags: dict[str, bool | int | str] | None = None,
    grammar: dict[str, dict[str, list[str]]] | None = None,
) -> Step:
    """Run one Stitch step over `programs` and return its top `k` candidates, best first, each body numbered as
    `rewrite` needs it. With `grammar` (`sequence_grammar`) variables and roots are only where it allows them; a
    corpus with a symbol the grammar lacks makes Stitch fail (StitchError)."""
    if not programs:
        return Step([], None, 0)
    kwargs = dict(DEFAULT_FLAGS if flags is None else flags)
    kwargs.update(inv_candidates=int(k), previous_abstractions=int(previous_abstractions))
    with _FD1_LOCK, tempfile.TemporaryFile(mode="w+b") as sink, _grammar_file(grammar) as path:
        if path is not None:
            kwargs.update(tdfa_json_path=path, tdfa_root="S", valid_metavars='["A","S"]', valid_roots='["S"]',
                          tdfa_non_eta_long_states="{}")
        sys.stdout.flush()
        saved = os.dup(1)
        try:
            os.dup2(sink.fileno(), 1)
            try:
                result = stitch_core.compress(programs, iterations=1, max_arity=max_arity, silent=False, **kwargs)
            finally:
                os.dup2(saved, 1)
        except (KeyboardInterrupt, SystemExit):
            raise
        except BaseException as exc:  # noqa: BLE001 - the Rust side raises a BaseException subclass on panics
            raise StitchError(f"stitch compress failed: {_short(exc)}") from None
        finally:
            os.close(saved)
        sink.seek(0)
        text = sink.read().decode("utf-8", errors="replace")
    found = [c for c in (_parse_line(line) for line in text.splitlines()) if c is not None][:k]
    orders = [_depth_first_order(c.body) for c in found]
    renumbered = [replace(c, body=_renumbered(c.body, o)) for c, o in zip(found, orders)]
    best = result.rewritten if result.abstractions else None
    if best is not None and found and orders[0]:
        # Stitch's calls of its best pass the arguments in the search's numbering: put them in the new one
        name, order = found[0].name, orders[0]
        moved = [_args_moved(parse_term(p), name, order) if name in p else p for p in best]
        # a call of another shape than the body's (never seen): the caller rewrites with the renumbered body
        best = None if any(m is None for m in moved) else [m if isinstance(m, str) else format_term(m) for m in moved]
    return Step(renumbered, best, int(result.json.get("original_cost", 0)))


def sequence_grammar(primitives: Iterable[str], abstractions: dict[str, tuple[int, int | None]]
                     ) -> dict[str, dict[str, list[str]]]:
    """Stitch's typed DFA for a sequence-mode corpus over `primitives` in which `abstractions` (Stitch name ->
    arity, the variable that continues the chain or None) are called (see the module's docstring).

    A chain position (S) holds `(then CALL REST)`, the terminator or a call of an abstraction, whose continuation
    is a chain position and whose other arguments are values (A): the judge takes no other bodies."""
    chains = {name: ["S" if i == cont else "A" for i in range(arity)]
              for name, (arity, cont) in abstractions.items() if arity > 0}
    # a call's one state serves all its arguments: Stitch repeats a shorter list
    return {"S": {THEN: ["C", "S"], **chains}, "C": {name: ["A"] for name in primitives}, "A": {}}


@contextmanager
def _grammar_file(grammar: dict[str, dict[str, list[str]]] | None) -> Iterator[str | None]:
    """Stitch reads its DFA from a file: a temporary one for the length of one step."""
    if grammar is None:
        yield None
        return
    with tempfile.NamedTemporaryFile("w", suffix=".json", encoding="utf-8") as f:
        json.dump(grammar, f)
        f.flush()
        # the binding passes options to Stitch as one command line split at spaces: a path with one cannot be read
        yield None if any(c.isspace() for c in f.name) else f.name


def depth_first_numbering(body: str) -> str:
    """`body` with its variables numbered as Stitch's depth-first search numbers them, which `rewrite` needs."""
    return _renumbered(body, _depth_first_order(body))


def _depth_first_order(body: str) -> list[int]:
    """Where each variable of `body` goes (old index -> new), or [] when it is numbered so already.

    Stitch's depth-first search keeps its holes on a stack and expands the last one first, so it meets the
    variables of an application's arguments last to first: a variable's number is the order of its first visit in
    a preorder walk that takes arguments right to left (the function after them)."""
    if "#" not in body:
        return []
    seen: list[int] = []
    stack = [parse_term(body)]
    while stack:
        node = stack.pop()
        if isinstance(node, list):
            stack.extend(node)  # popped last to first: the arguments right to left, the head last
        elif is_var(node) and var_index(node) not in seen:
            seen.append(var_index(node))
    if not seen or sorted(seen) != list(range(len(seen))):
        return []  # no variables (a '#' inside a name), or not Stitch's #0..#n-1: left as Stitch wrote it
    order = [0] * len(seen)
    for new, old in enumerate(seen):
        order[old] = new
    return [] if order == list(range(len(order))) else order


def _renumbered(body: str, order: list[int]) -> str:
    def walk(node: Term) -> Term:
        if isinstance(node, list):
            return [walk(n) for n in node]
        return f"#{order[var_index(node)]}" if is_var(node) else node
    return format_term(walk(parse_term(body))) if order else body


def _args_moved(node: Term, name: str, order: list[int]) -> Term | None:
    """Every call `(name a0 a1 ...)` in `node` with argument i moved to position order[i]; None if `name` is
    called with another number of arguments."""
    if not isinstance(node, list):
        return node
    parts = [_args_moved(n, name, order) for n in node]
    if any(p is None for p in parts):
        return None
    node = parts
    if node[0] != name:
        return node
    if len(node) != len(order) + 1:
        return None
    args: list[Term | None] = [None] * len(order)
    for old, arg in enumerate(node[1:]):
        args[order[old]] = arg
    return [name, *args]


def rewrite(programs: list[str], candidate: Candidate) -> Rewrite:
    """Rewrite `programs` with one abstraction (Stitch's own body, as found by `candidates`)."""
    return rewrite_all(programs, [candidate])


def rewrite_all(programs: list[str], abstractions: list[Candidate]) -> Rewrite:
    """Rewrite `programs` with several abstractions in order (a later body may call an earlier one).

    Stitch rewrites each program on its own, so only the programs a body can match are handed to it, each distinct
    one once (a corpus of accepted programs repeats many: the seed's both, 204 programs, 147 distinct; and a body
    matches only where all its symbols are); the costs are the whole corpus's."""
    distinct = list(dict.fromkeys(programs))
    needs = [_symbols(a.body) for a in abstractions]
    touched = [p for p in distinct if any(all(sym in p for sym in need) for need in needs)]
    objs = [stitch_core.Abstraction(a.name, a.body, a.arity) for a in abstractions]
    try:
        result = stitch_core.rewrite(touched, objs) if touched else None
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as exc:  # noqa: BLE001 - as above: panics are BaseExceptions
        names = ", ".join(a.name for a in abstractions)
        raise StitchError(f"stitch rewrite with {names} failed: {_short(exc)}") from None
    if result is not None and len(touched) == len(programs):
        return Rewrite(list(result.rewritten), int(result.json["original_cost"]), int(result.json["final_cost"]))
    by_text = dict(zip(touched, result.rewritten)) if result is not None else {}
    out = [by_text.get(p, p) for p in programs]
    return Rewrite(out, sum(stitch_cost(p) for p in programs), sum(stitch_cost(p) for p in out))


def _symbols(body: str) -> set[str]:
    """The symbols a match of `body` must hold (its variables aside); a program without one of them as text is not
    matched (a symbol may also be found inside a longer one: then the program is only rewritten needlessly)."""
    return {t for t in body.replace("(", " ").replace(")", " ").split() if not is_var(t)}


def _parse_line(line: str) -> Candidate | None:
    """One candidate line, or None for any other output. Stitch prints `[fn_k arity=A: BODY]` last on the line."""
    head, sep, rest = line.partition(": utility: ")
    if not sep or not head.strip().isdigit():
        return None
    fields = rest.split(" | ")
    if len(fields) < 5 or not fields[4].startswith("body: [") or not line.endswith("]"):
        return None
    try:
        utility = int(fields[0])
        final_cost = int(fields[1].removeprefix("final_cost: "))
        uses = int(fields[3].removeprefix("uses: "))
    except ValueError:
        return None
    body_field = rest.split(" | body: [", 1)[1][:-1]
    name_arity, sep, body = body_field.partition(": ")
    name, _, arity_text = name_arity.partition(" arity=")
    if not sep or not arity_text.isdigit():
        return None
    return Candidate(int(head.strip()), name, int(arity_text), body, utility, final_cost, uses)


def _short(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    first = text[0] if text else type(exc).__name__
    return first[:300]
