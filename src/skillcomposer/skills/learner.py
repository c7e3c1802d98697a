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
Parameters are per position (judging and building a macro: `judge`); what Stitch is given: `encoding`.

`Rules` make the loop prefer general macros (off in paper mode, so the paper's system stays as it was): a valid
candidate they refuse (a macro without parameters that serves one request only) gives way to the next valid one;
varying constants may become variables (`generalize`); with `lookahead` > 1 the best of the first few valid
candidates is the one that leaves the smallest corpus after it and the best next step. Each mode's settings live
in `learning.yaml` (`learn_with_settings`); they were chosen on held-out figures (docs/results/skills.md).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Any

from ..core.errors import SkillComposerError
from ..program.model import Call
from ..program.schemas import SchemaStore
from . import stitch_backend
from .encoding import (
    Encoded,
    Encoding,
    corpus_cost,
    decode_program,
    encode_corpus,
    expand_learned,
    with_uses,
    written_costs,
)
from .generalize import callers, generalize
from .judge import Judge, LearnedMacro, ParamTrace, _inline, _judge, body_key  # noqa: F401 - re-exported
from .search import Search, look_ahead, rewrite_with
from .settings import (  # noqa: F401 - re-exported: callers import these from here
    DISTINCT,
    MODES,
    PAPER_RULES,
    Mode,
    Rules,
    Settings,
    encoding_for,
    settings_for,
)
from .terms import TERMINATOR, Term, parse_term

EXTRA_VALID = 4  # valid candidates fetched beyond the look-ahead width, for the generality rules to refuse
MAX_VALID = 256


def learn_with_settings(corpus: list[list[Call]], store: SchemaStore, mode: Mode = "sequence",
                        max_macros: int = 10, **kw: Any) -> LearnResult:
    """`learn` with the mode's settings from `learning.yaml` (keyword arguments override them)."""
    s = settings_for(mode)
    opts: dict[str, Any] = {"max_arity": s.max_arity, "lookahead": s.lookahead, "rules": s.rules,
                            "encoding": encoding_for(mode), "beam": s.beam}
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
    start: tuple[int, int] | None = None  # in a beam: (which first macro, of how many) this step's run began with


@dataclass
class LearnResult:
    mode: str
    terminator: str | None
    macros: list[LearnedMacro]
    programs: list[list[Call] | None]  # rewritten corpus: macro calls by stitch_name; None where skipped
    originals: list[list[Call] | None]  # the corpus as learned from (defaults filled); None where skipped
    skipped: list[tuple[int, str]]
    cost_before: int
    cost_after: int
    steps: list[StepLog] = field(default_factory=list)
    seconds: float = 0.0
    encoding: Encoding | None = None  # None: only the terminator (results built before encodings had options)

    @property
    def ratio(self) -> float:
        """Stitch's compression ratio: corpus cost before / after (1.0 when nothing was learned)."""
        return self.cost_before / self.cost_after if self.cost_after else 1.0

    @property
    def written(self) -> tuple[int, int]:
        """The corpus's cost as written before / after (`encoding.written_cost`: no terminator symbols)."""
        return written_costs(self.originals, self.programs)

    @property
    def written_ratio(self) -> float:
        before, after = self.written
        return before / after if after else 1.0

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

    @property
    def used_encoding(self) -> Encoding:
        return self.encoding or Encoding(self.terminator)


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
    encoding: Encoding | None = None,
    start: tuple[tuple[str, str, int], ...] = (),
    beam: int = 1,
) -> LearnResult:
    """Learn up to `max_macros` valid macros from `corpus` (primitive programs) over the primitives in `store`.

    `terminator=True` ends every program in the terminator symbol (one whole pick-and-place abstraction instead
    of a middle and a tail version); False writes the last call as the last `then` slot, as the paper did.
    None (the default) means the encoding's, else True in sequence mode and False in paper mode (as the paper).
    `encoding` (default: the terminator only) says what else Stitch is given (`encoding.Encoding`).
    Each step asks Stitch for at least `candidates` ranked candidates (more when the previous step chose a deep
    rank); when none of them is valid the list is widened (x4) up to `max_candidates`: under the paper's filter
    the first valid candidate was measured at rank 218-485.
    `beam` > 1 (a search from scratch only, not with `start`): the first macro is the one of the first `beam`
    candidates the rules take whose greedy run to the end leaves the smallest corpus (Stitch's order on ties).
    """
    if mode not in MODES:
        raise ValueError(f"unknown validity mode {mode!r}; use one of {', '.join(MODES)}")
    started = time.perf_counter()
    rules = rules or PAPER_RULES
    encoding = _encoding(mode, terminator, encoding)
    enc = encode_corpus(corpus, store, encoding)
    run = _Run(list(enc.texts), Judge.over(store, mode, encoding.terminator, exclude, rules.complete_vectors),
               Search(max_arity, candidates, max_candidates, encoding.terminator if mode == "sequence" else None),
               rules, enc.where,
               _labels(rules, sources, enc.originals), max_arity, lookahead,
               rules == PAPER_RULES and lookahead <= 1)
    _warm(run, start[:max_macros])
    if beam > 1 and not run.chosen and max_macros > 1 and iterations > 0 and run.texts:
        run = _beam(run, beam, iterations, max_macros, on_step)
    else:
        _loop(run, iterations, max_macros, on_step)
    result = _result(run, enc, encoding, mode, store)
    result.seconds = time.perf_counter() - started
    return result


def _encoding(mode: str, terminator: str | bool | None, encoding: Encoding | None) -> Encoding:
    if terminator is None:
        if encoding is not None:
            return encoding
        terminator = mode == "sequence"
    sym = TERMINATOR if terminator is True else (terminator or None)
    return Encoding(sym, encoding.queries, encoding.canonical_numbers) if encoding is not None else Encoding(sym)


@dataclass
class _Run:
    """One learning run: the corpus as rewritten so far, the macros chosen, and what choosing needs."""

    texts: list[str]
    ctx: Judge
    search: Search
    rules: Rules
    where: list[int]
    labels: list[str]  # per corpus index: which request a program serves (`Rules.distinct`)
    max_arity: int
    lookahead: int
    stitch_only: bool
    chosen: list[LearnedMacro] = field(default_factory=list)
    inlined: dict[str, tuple[int, Term]] = field(default_factory=dict)  # stitch name -> (arity, primitive body)
    steps: list[StepLog] = field(default_factory=list)


def _labels(rules: Rules, sources: list[str] | None, originals: list[list[Call] | None]) -> list[str]:
    if rules.distinct == "objects":
        return ["|".join(sorted({v for c in p for v in c.args.values() if isinstance(v, str)})) if p else ""
                for p in originals]
    return [sources[i] if sources is not None else str(i) for i in range(len(originals))]


def _warm(run: _Run, start: tuple[tuple[str, str, int], ...]) -> None:
    """The corpus rewritten with `start` (judged like any candidate), as if the search had chosen them."""
    cands = [stitch_backend.Candidate(i, n, a, b, 0, 0, 0) for i, (n, b, a) in enumerate(start)]
    for cand in cands:
        macro, reason = run.ctx.judge(cand, run.inlined, run.chosen)
        if macro is None:
            raise LearnError(f"a starting abstraction does not hold ({reason})")
        run.chosen.append(macro)
        run.inlined[cand.name] = (cand.arity, _inline(parse_term(cand.body), run.inlined, [cand.arity]))
    if cands and run.texts:
        run.texts = stitch_backend.rewrite_all(run.texts, cands).programs


def _loop(run: _Run, iterations: int, max_macros: int, on_step: Any) -> None:
    for it in range(len(run.chosen), iterations):
        if len(run.chosen) >= max_macros or not run.texts:
            break
        more = _step(run, it, max_macros)
        if on_step is not None:
            on_step(run.steps[-1])
        if not more:
            break  # no valid candidate that Stitch would use: nothing more to gain


def _beam(run: _Run, width: int, iterations: int, max_macros: int, on_step: Any) -> _Run:
    """The greedy run from each of the first `width` valid first macros; the one leaving the smallest corpus.

    A greedy step takes the candidate that saves most now, and the first macro decides what the later nine can
    still find; judged on the whole run, a later candidate was the better start on the seed's feeding runs 1-3
    (2.52x against 2.47x) and the benchmark's seeds 1-3 (docs/results/skills.md, "Choosing the rules")."""
    ready, step, rejected = _ready(run, width)
    if len(ready) < 2:
        _loop(run, iterations, max_macros, on_step)
        return run
    best: tuple[int, _Run] | None = None
    for i, pick in enumerate(ready):
        branch = replace(run, chosen=[], inlined={}, steps=[],
                         search=Search(run.search.max_arity, run.search.candidates, run.search.max_candidates,
                                       run.search.terminator))
        branch.search.last_rank = run.search.last_rank
        branch.steps.append(StepLog(0, len(step.candidates), pick[0].rank, rejected))
        _take(branch, pick)
        tell = None
        if on_step is not None:  # a progress display says which of the runs a step belongs to
            def tell(s: StepLog, start: tuple[int, int] = (i + 1, len(ready))) -> None:
                on_step(replace(s, start=start))
            tell(branch.steps[0])
        _loop(branch, iterations, max_macros, tell)
        cost = corpus_cost(branch.texts)
        if best is None or cost < best[0]:
            best = (cost, branch)
    return best[1] if best else run


def _step(run: _Run, it: int, max_macros: int) -> bool:
    """One step of the outer loop; False when there was nothing valid left to choose."""
    ready, step, rejected = _ready(run)
    pick = None
    if len(ready) > 1 and len(run.chosen) + 1 < max_macros:
        pick = look_ahead(run.texts, ready, run.search, run.ctx, run.chosen, run.inlined)
    elif ready:
        pick = ready[0]
    run.steps.append(StepLog(it, len(step.candidates), pick[0].rank if pick else None, rejected))
    if pick is None:
        return False
    _take(run, pick)
    return True


def _take(run: _Run, pick) -> None:
    cand, macro, run.texts = pick
    run.chosen.append(macro)
    run.inlined[cand.name] = (cand.arity, _inline(parse_term(cand.body), run.inlined, [cand.arity]))


def _ready(run: _Run, width: int | None = None):
    """The first valid candidates the rules take (up to `width`, default the look-ahead width), Stitch's step, and
    the refusals."""
    width = width or max(1, run.lookahead)
    want, fill = width + EXTRA_VALID, False
    while True:
        step, valid, rejected = run.search.valid(run.texts, run.ctx, run.chosen, run.inlined, want, fill)
        if run.stitch_only:
            valid = valid[:1]  # Stitch's own choice, as before: stop when even it is not compressive
        ready = []
        for cand, macro in valid:
            got = _prepare(run, cand, macro, step)
            if isinstance(got, str):
                rejected[got] = rejected.get(got, 0) + 1
                continue
            ready.append(got)
            if len(ready) >= width:
                break
        # every valid candidate seen was refused by the rules: look further down Stitch's list
        if ready or run.stitch_only or (fill and len(valid) < want) or want >= MAX_VALID:
            return ready, step, rejected
        want, fill = want * 4, True


def _prepare(run: _Run, cand, macro, step):
    """(candidate, macro, rewritten corpus) after the generality rules, or the reason it is not taken."""
    after = rewrite_with(run.texts, cand, step)
    if after is None:
        return "not compressive when rewritten"
    rules, ctx = run.rules, run.ctx
    if rules.generalize is not None:
        general, general_after = generalize(cand, run.texts, after, ctx.prim_params, ctx.prim_types,
                                            run.max_arity, rules.generalize)
        if general is not cand:
            gm, _ = ctx.judge(general, run.inlined, run.chosen)
            if gm is not None:
                cand, macro, after = general, gm, general_after
    if rules.min_sources > 1 and not macro.params:
        labels = {run.labels[run.where[i]] for i in callers(after, cand.name)}
        if len(labels) < rules.min_sources:
            return "no parameters and serves too few requests"
    return cand, macro, after


def _result(run: _Run, enc: Encoded, encoding: Encoding, mode: str, store: SchemaStore) -> LearnResult:
    prim_params = {s.name: [p.name for p in s.params] for s in store.primitives()}
    programs: list[list[Call] | None] = [list(p) if p is not None and len(p) < 2 else None for p in enc.originals]
    by_name = {m.stitch_name: m for m in run.chosen}
    decoded: dict[str, list[Call]] = {}
    for pos, text in enumerate(run.texts):
        if text not in decoded:
            try:
                decoded[text] = decode_program(parse_term(text), by_name, encoding.terminator, prim_params)
            except (ValueError, TypeError, KeyError, IndexError) as exc:
                raise LearnError(f"could not read Stitch's rewritten program {text[:120]!r}: {exc}") from None
        programs[enc.where[pos]] = list(decoded[text])
    cost_before = corpus_cost(enc.texts) + enc.single_cost
    return LearnResult(mode=mode, terminator=encoding.terminator, macros=with_uses(run.chosen, programs),
                       programs=programs, originals=enc.originals, skipped=enc.skipped, cost_before=cost_before,
                       cost_after=corpus_cost(run.texts) + enc.single_cost, steps=run.steps, encoding=encoding)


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
