"""Our outer loop around Stitch: at each step take the ranked candidates, keep the valid ones, pick the best valid.

Per step (at most `iterations`, arity <= `max_arity`): Stitch ranks candidate abstractions of the current
(already rewritten) corpus; each candidate is judged in OUR representation after inlining the abstractions chosen
earlier (recursively; missing arguments of a partial application get fresh variables), with variables renamed
consistently so that duplicates of an earlier macro are dropped; the highest-ranked valid candidate rewrites the
corpus (Stitch's own body goes to `rewrite`, never our inlined one); repeat until `max_macros` valid macros or no
valid candidate.

Validity modes:
  - "paper": >= 2 primitive calls, `then` only as the right-nested binary sequencer, only known primitives,
    variables only in primitive argument positions. Such a macro can only ever end a program.
  - "sequence": the same, but the last `then` slot may be a continuation variable: the macro is the prefix, and
    a call site `(fn args REST)` is the macro call followed by REST.
Parameters are per position: one Stitch variable that fills unrelated arguments (Stitch ties `relative=false`
and `lift_before_release=false` because they are equal) becomes one macro parameter per position; positions stay
tied only for the same argument of the same primitive, or a string argument of the same name (the object
`name`). Constants stay constants (judging and building a macro: `judge`).

`Rules` make the loop prefer general macros (off in paper mode, so the paper's system stays as it was): a valid
candidate they refuse (a macro without parameters that serves one request only) gives way to the next valid one;
varying constants may become variables (`generalize`); with `lookahead` > 1 the best of the first few valid
candidates is the one that leaves the smallest corpus after it and the best next step. Each mode's settings live
in `learning.yaml` (`learn_with_settings`); they were chosen on held-out figures (docs/results/skills.md).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from importlib import resources
from typing import Any, Literal

import yaml

from ..core.errors import SkillComposerError
from ..program.model import Call, ParamRef
from ..program.schemas import SchemaStore
from . import stitch_backend
from .generalize import callers, generalize
from .judge import LearnedMacro, ParamTrace, _inline, _judge, body_key  # noqa: F401 - re-exported
from .terms import (
    TERMINATOR,
    THEN,
    EncodingError,
    Term,
    decode_token,
    encode_program,
    format_term,
    parse_term,
    stitch_cost,
)

Mode = Literal["paper", "sequence"]
MODES: tuple[str, ...] = ("paper", "sequence")
EXTRA_VALID = 4  # valid candidates fetched beyond the look-ahead width, for the generality rules to refuse
MAX_VALID = 256


@dataclass(frozen=True)
class Rules:
    """How strongly the learner prefers general macros (both off: Stitch's own choice, as the paper had it).

    generalize: a constant that varies across the call sites becomes a variable when the corpus cost grows by at
      most this fraction (None: never).
    min_sources: a macro without parameters must be used by programs of at least this many different requests
      (prompts; programs when none are given).
    complete_vectors: when some components of a call's vector (x/y/z, offset_x/offset_y/offset_z: parameters
      whose names differ only in a final axis letter) are parameters, the constant ones become optional
      parameters defaulting to that constant. Stitch's abstraction and so every figure stay as they are; the
      macro offered to coders and the planner accepts any point, not only the plane its examples happened to lie in.
    """

    generalize: float | None = None
    min_sources: int = 1
    complete_vectors: bool = False


PAPER_RULES = Rules()


@dataclass(frozen=True)
class Settings:
    """The learner's knobs for one mode, from `learning.yaml`."""

    max_arity: int
    lookahead: int
    rules: Rules
    refresh: float = 0.0  # replay the last full run's macros while the corpus grew by at most this fraction


def settings_for(mode: str) -> Settings:
    if mode not in MODES:
        raise ValueError(f"unknown validity mode {mode!r}; use one of {', '.join(MODES)}")
    raw = yaml.safe_load(resources.files("skillcomposer.skills").joinpath("learning.yaml").read_text("utf-8"))
    m = raw[mode]
    return Settings(int(m["max_arity"]), int(m["lookahead"]),
                    Rules(None if m["generalize"] is None else float(m["generalize"]), int(m["min_sources"]),
                          bool(m.get("complete_vectors", False))), float(m.get("refresh", 0.0)))


def learn_with_settings(corpus: list[list[Call]], store: SchemaStore, mode: Mode = "sequence",
                        max_macros: int = 10, **kw: Any) -> LearnResult:
    """`learn` with the mode's settings from `learning.yaml` (keyword arguments override them)."""
    s = settings_for(mode)
    opts: dict[str, Any] = {"max_arity": s.max_arity, "lookahead": s.lookahead, "rules": s.rules}
    opts.update(kw)
    return learn(corpus, store, mode, max_macros, **opts)


class LearnError(SkillComposerError, RuntimeError):
    """Learning could not run (Stitch failed, or a result did not decode); the corpus itself is untouched."""


@dataclass(frozen=True)
class StepLog:
    iteration: int
    candidates: int
    chosen_rank: int | None
    rejected: dict[str, int]


@dataclass
class LearnResult:
    mode: str
    terminator: str | None
    macros: list[LearnedMacro]
    programs: list[list[Call] | None]  # rewritten corpus: macro calls by stitch_name; None where skipped
    originals: list[list[Call] | None]  # the corpus with defaults filled; None where skipped
    skipped: list[tuple[int, str]]
    cost_before: int
    cost_after: int
    steps: list[StepLog] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def ratio(self) -> float:
        """Stitch's compression ratio: corpus cost before / after (1.0 when nothing was learned)."""
        return self.cost_before / self.cost_after if self.cost_after else 1.0

    @property
    def calls_before(self) -> int:
        return sum(len(p) for p in self.originals if p is not None)

    @property
    def calls_after(self) -> int:
        return sum(len(p) for p in self.programs if p is not None)

    @property
    def call_ratio(self) -> float:
        return self.calls_before / self.calls_after if self.calls_after else 1.0

    def macro(self, stitch_name: str) -> LearnedMacro | None:
        return next((m for m in self.macros if m.stitch_name == stitch_name), None)


def learn(
    corpus: list[list[Call]],
    store: SchemaStore,
    mode: Mode = "sequence",
    max_macros: int = 10,
    *,
    iterations: int = 20,
    max_arity: int = 5,
    candidates: int = 12,
    max_candidates: int = 1600,
    terminator: str | bool | None = None,
    exclude: frozenset[str] | set[str] = frozenset(),
    on_step: Any = None,
    lookahead: int = 1,
    rules: Rules | None = None,
    sources: list[str] | None = None,
) -> LearnResult:
    """Learn up to `max_macros` valid macros from `corpus` (primitive programs) over the primitives in `store`.

    `terminator=True` ends every program in the terminator symbol (one whole pick-and-place abstraction instead
    of a middle and a tail version); False writes the last call as the last `then` slot, as the paper did.
    None (the default) means True in sequence mode and False in paper mode (faithful to the paper).
    Each step asks Stitch for at least `candidates` ranked candidates (more when the previous step chose a deep
    rank); when none of them is valid the list is widened (x4) up to `max_candidates`: under the paper's filter
    the first valid candidate was measured at rank 218-485.
    """
    if mode not in MODES:
        raise ValueError(f"unknown validity mode {mode!r}; use one of {', '.join(MODES)}")
    started = time.perf_counter()
    rules = rules or PAPER_RULES
    if terminator is None:
        terminator = mode == "sequence"
    term_sym = TERMINATOR if terminator is True else (terminator or None)
    enc = encode_corpus(corpus, store, term_sym)
    originals, skipped, texts, where, single_cost = enc.originals, enc.skipped, list(enc.texts), enc.where, \
        enc.single_cost
    cost_before = cost_after = _corpus_cost(texts) + single_cost

    prim_arity = {s.name: len(s.params) for s in store.primitives()}
    prim_params = {s.name: [p.name for p in s.params] for s in store.primitives()}
    prim_types = {(s.name, p.name): p.type for s in store.primitives() for p in s.params}
    ctx = _Judge(mode, term_sym, prim_arity, prim_params, prim_types, exclude, rules.complete_vectors)
    chosen: list[LearnedMacro] = []
    inlined: dict[str, tuple[int, Term]] = {}  # stitch name -> (arity, body with only primitives)
    steps: list[StepLog] = []
    search = _Search(max_arity, candidates, max_candidates)
    stitch_only = rules == PAPER_RULES and lookahead <= 1
    for it in range(iterations):
        if len(chosen) >= max_macros or not texts:
            break
        want = max(1, lookahead) + EXTRA_VALID
        fill = False
        while True:
            step, valid, rejected = search.valid(texts, ctx, chosen, inlined, want, fill)
            if stitch_only:
                valid = valid[:1]  # Stitch's own choice, as before: stop when even it is not compressive
            ready = []
            for cand, macro in valid:
                got = _prepare(cand, macro, texts, step, ctx, chosen, inlined, rules, where, sources, max_arity)
                if isinstance(got, str):
                    rejected[got] = rejected.get(got, 0) + 1
                    continue
                ready.append(got)
                if len(ready) >= max(1, lookahead):
                    break
            # every valid candidate seen was refused by the rules: look further down Stitch's list
            if ready or stitch_only or (fill and len(valid) < want) or want >= MAX_VALID:
                break
            want, fill = want * 4, True
        pick = None
        if len(ready) > 1 and len(chosen) + 1 < max_macros:
            pick = _look_ahead(texts, ready, search, ctx, chosen, inlined)
        elif ready:
            pick = ready[0]
        steps.append(StepLog(it, len(step.candidates), pick[0].rank if pick else None, rejected))
        if on_step is not None:
            on_step(steps[-1])
        if pick is None:
            break  # no valid candidate that Stitch would use: nothing more to gain
        cand, macro, texts = pick
        chosen.append(macro)
        inlined[cand.name] = (cand.arity, _inline(parse_term(cand.body), inlined, [cand.arity]))
    cost_after = _corpus_cost(texts) + single_cost

    programs: list[list[Call] | None] = [list(p) if p is not None and len(p) < 2 else None for p in originals]
    by_name = {m.stitch_name: m for m in chosen}
    decoded: dict[str, list[Call]] = {}
    for pos, text in enumerate(texts):
        if text not in decoded:
            try:
                decoded[text] = decode_program(parse_term(text), by_name, term_sym, prim_params)
            except (ValueError, TypeError, KeyError, IndexError) as exc:
                raise LearnError(f"could not read Stitch's rewritten program {text[:120]!r}: {exc}") from None
        programs[where[pos]] = list(decoded[text])
    chosen = _with_uses(chosen, programs)
    return LearnResult(
        mode=mode,
        terminator=term_sym,
        macros=chosen,
        programs=programs,
        originals=originals,
        skipped=skipped,
        cost_before=cost_before,
        cost_after=cost_after,
        steps=steps,
        seconds=time.perf_counter() - started,
    )

@dataclass(frozen=True)
class _Judge:
    mode: str
    term_sym: str | None
    prim_arity: dict[str, int]
    prim_params: dict[str, list[str]]
    prim_types: dict[tuple[str, str], str]
    exclude: frozenset[str] | set[str]
    complete: bool = False

    def judge(self, cand: stitch_backend.Candidate, inlined: dict[str, tuple[int, Term]],
              chosen: list[LearnedMacro]) -> tuple[LearnedMacro | None, str]:
        return _judge(cand, inlined, self.mode, self.term_sym, self.prim_arity, self.prim_params, self.prim_types,
                      chosen, self.exclude, self.complete)


class _Search:
    """Stitch's ranked candidates for a corpus, widened until enough valid ones are found (cached per corpus)."""

    def __init__(self, max_arity: int, candidates: int, max_candidates: int):
        self.max_arity, self.candidates, self.max_candidates = max_arity, candidates, max_candidates
        self.last_rank = 0
        self._cache: dict[tuple[int, int], tuple[int, stitch_backend.Step]] = {}

    def valid(self, texts: list[str], ctx: _Judge, chosen: list[LearnedMacro],
              inlined: dict[str, tuple[int, Term]], want: int, fill: bool = False):
        # A wider list makes Stitch's search slower; consecutive steps pick at similar ranks, so start near there.
        k = max(self.candidates, self.last_rank + 8)
        while True:
            step = self._step(texts, k, len(chosen))
            rejected: dict[str, int] = {}
            valid: list[tuple[stitch_backend.Candidate, LearnedMacro]] = []
            for cand in step.candidates:
                macro, reason = ctx.judge(cand, inlined, chosen)
                if macro is not None:
                    valid.append((cand, macro))
                    if len(valid) >= want:
                        break
                else:
                    rejected[reason] = rejected.get(reason, 0) + 1
            enough = len(valid) >= want if fill else bool(valid)
            if enough or len(step.candidates) < k or k >= self.max_candidates:
                break
            k = min(k * 4, self.max_candidates)
        if valid:
            self.last_rank = valid[0][0].rank
        return step, valid, rejected

    def _step(self, texts: list[str], k: int, previous: int) -> stitch_backend.Step:
        key = (hash(tuple(texts)), previous)
        hit = self._cache.get(key)
        if hit is not None and hit[0] >= k:
            return hit[1]
        step = stitch_backend.candidates(texts, max_arity=self.max_arity, k=k, previous_abstractions=previous)
        self._cache[key] = (k, step)
        return step


def _rewrite_with(texts: list[str], cand: stitch_backend.Candidate, step: stitch_backend.Step) -> list[str] | None:
    if cand.rank == 0 and step.best_rewritten is not None:
        return step.best_rewritten  # Stitch already rewrote the corpus with its own best
    rewritten = stitch_backend.rewrite(texts, cand)
    return rewritten.programs if rewritten.final_cost < rewritten.original_cost else None


def _look_ahead(texts, ready, search: _Search, ctx: _Judge, chosen, inlined):
    """Of the prepared candidates, the one whose corpus is smallest after it and the best valid one after it."""
    best = None
    for cand, macro, after in ready:
        inl = dict(inlined)
        inl[cand.name] = (cand.arity, _inline(parse_term(cand.body), inlined, [cand.arity]))
        rank = search.last_rank
        _, nxt, _ = search.valid(after, ctx, chosen + [macro], inl, 1)
        search.last_rank = rank
        cost = _corpus_cost(after) - (nxt[0][0].utility if nxt else 0)
        if best is None or cost < best[0]:
            best = (cost, (cand, macro, after))
    return best[1] if best else None


def _prepare(cand, macro, texts, step, ctx: _Judge, chosen, inlined, rules: Rules, where: list[int],
             sources: list[str] | None, max_arity: int):
    """(candidate, macro, rewritten corpus) after the generality rules, or the reason it is not taken."""
    after = _rewrite_with(texts, cand, step)
    if after is None:
        return "not compressive when rewritten"
    if rules.generalize is not None:
        general, general_after = generalize(cand, texts, after, ctx.prim_params, ctx.prim_types, max_arity,
                                            rules.generalize)
        if general is not cand:
            gm, _ = ctx.judge(general, inlined, chosen)
            if gm is not None:
                cand, macro, after = general, gm, general_after
    if rules.min_sources > 1 and not macro.params:
        users = callers(after, cand.name)
        labels = {sources[where[i]] if sources is not None else str(where[i]) for i in users}
        if len(labels) < rules.min_sources:
            return "no parameters and serves too few requests"
    return cand, macro, after


@dataclass
class Encoded:
    """A corpus as Stitch terms: the programs of two or more calls go to Stitch, one-call programs only cost."""

    originals: list[list[Call] | None]  # defaults filled; None where the program cannot be encoded
    skipped: list[tuple[int, str]]
    texts: list[str]  # programs of >= 2 calls, as Stitch text
    where: list[int]  # position in `texts` -> corpus index
    single_cost: int  # Stitch cost of the one-call programs (no macro can shorten them)


def encode_corpus(corpus: list[list[Call]], store: SchemaStore, term_sym: str | None) -> Encoded:
    # Every copy of a repeated program goes to Stitch: its `weights` would allow one copy each, but with weights
    # stitch-core 0.1.29 panics on its own upper-bound check (measured on our corpora).
    originals: list[list[Call] | None] = []
    skipped: list[tuple[int, str]] = []
    texts: list[str] = []
    where: list[int] = []
    single_cost = 0
    seen: dict[str, tuple[str, list[Call]] | str] = {}  # accepted corpora repeat programs; encode each once
    for i, program in enumerate(corpus):
        key = json.dumps([c.to_json() for c in program], default=repr)
        if key not in seen:
            try:
                term, filled = encode_program(program, store, term_sym)
                seen[key] = (format_term(term), filled)
            except EncodingError as exc:
                seen[key] = str(exc)
        entry = seen[key]
        if isinstance(entry, str):
            originals.append(None)
            skipped.append((i, entry))
            continue
        text, filled = entry
        originals.append(list(filled))
        if len(filled) < 2:
            # A macro has at least two calls, so a one-call program can hold no use of a valid one: leaving it out
            # changes no valid candidate's utility or uses, only Stitch's work (and its ranks of invalid ones).
            single_cost += stitch_cost(text)
            continue
        texts.append(text)
        where.append(i)
    return Encoded(originals, skipped, texts, where, single_cost)


def _corpus_cost(texts: list[str]) -> int:
    return sum(stitch_cost(t) for t in texts)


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


def verify(result: LearnResult) -> list[str]:
    """Every rewritten program must expand back to exactly the primitives it replaced; returns the mismatches."""
    by_name = {m.stitch_name: m for m in result.macros}
    problems = []
    for i, (orig, prog) in enumerate(zip(result.originals, result.programs)):
        if orig is None:
            continue
        if prog is None:
            problems.append(f"program {i}: missing after rewriting")
            continue
        expanded = expand_learned(prog, by_name)
        if expanded != orig:
            problems.append(f"program {i}: expands to {len(expanded)} calls that differ from the original")
    return problems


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


def _with_uses(macros: list[LearnedMacro], programs: list[list[Call] | None]) -> list[LearnedMacro]:
    out = []
    for m in macros:
        used_in = tuple(i for i, p in enumerate(programs) if p and any(c.function == m.stitch_name for c in p))
        uses = sum(1 for p in programs if p for c in p if c.function == m.stitch_name)
        out.append(LearnedMacro(m.stitch_name, m.stitch_body, m.arity, m.body, m.params, m.continuation,
                                m.rank, uses, used_in))
    return out
