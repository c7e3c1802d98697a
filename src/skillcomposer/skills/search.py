"""Stitch's ranked candidates for one step of the outer loop, widened until enough valid ones are found.

A wider candidate list makes Stitch's search slower, and consecutive steps pick at similar ranks, so each step
starts near the rank the previous one chose and widens (x4) only when none (or, when filling, too few) of the
candidates is valid. Lists are cached per corpus, so the look-ahead and a refill do not search twice. With a
terminator (sequence mode) each step is given the corpus's grammar (stitch_backend.sequence_grammar), which keeps
Stitch from searching bodies the judge would refuse.
"""

from __future__ import annotations

from . import stitch_backend
from .encoding import corpus_cost
from .judge import Judge, LearnedMacro, _inline
from .terms import Term, parse_term


class Search:
    def __init__(self, max_arity: int, candidates: int, max_candidates: int, terminator: str | None = None):
        self.max_arity, self.candidates, self.max_candidates = max_arity, candidates, max_candidates
        self.terminator = terminator
        self.last_rank = 0
        self._cache: dict[tuple[int, int], tuple[int, stitch_backend.Step]] = {}

    def valid(self, texts: list[str], ctx: Judge, chosen: list[LearnedMacro],
              inlined: dict[str, tuple[int, Term]], want: int, fill: bool = False):
        k = max(self.candidates, self.last_rank + 8)
        key = (hash(tuple(texts)), len(chosen))
        hit = self._cache.get(key)
        if hit is not None and hit[0] < k:
            k = hit[0]  # this corpus's list is searched already: read it first, widen only if it has too few
        while True:
            step = self._step(key, texts, k, chosen, ctx)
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

    def _step(self, key: tuple[int, int], texts: list[str], k: int, chosen: list[LearnedMacro], ctx: Judge
              ) -> stitch_backend.Step:
        """Stitch's list of at least `k` for `texts` after `chosen` (`key`: their cache key), searched once."""
        previous = len(chosen)
        hit = self._cache.get(key)
        if hit is not None and hit[0] >= k:
            return hit[1]
        grammar = None
        if self.terminator:
            grammar = stitch_backend.sequence_grammar(
                ctx.prim_arity, {m.stitch_name: (m.arity, m.continuation) for m in chosen})
        try:
            step = stitch_backend.candidates(texts, max_arity=self.max_arity, k=k, previous_abstractions=previous,
                                             grammar=grammar)
        except stitch_backend.StitchError:
            if grammar is None:
                raise
            # Stitch refused the grammar (a symbol it lacks, a node in two roles): the same valid candidates, slower
            step = stitch_backend.candidates(texts, max_arity=self.max_arity, k=k, previous_abstractions=previous)
        self._cache[key] = (k, step)
        return step


def rewrite_with(texts: list[str], cand: stitch_backend.Candidate, step: stitch_backend.Step) -> list[str] | None:
    if cand.rank == 0 and step.best_rewritten is not None:
        return step.best_rewritten  # Stitch already rewrote the corpus with its own best
    rewritten = stitch_backend.rewrite(texts, cand)
    return rewritten.programs if rewritten.final_cost < rewritten.original_cost else None


def look_ahead(texts, ready, search: Search, ctx: Judge, chosen, inlined):
    """Of the prepared candidates, the one whose corpus is smallest after it and the best valid one after it."""
    best = None
    for cand, macro, after in ready:
        inl = dict(inlined)
        inl[cand.name] = (cand.arity, _inline(parse_term(cand.body), inlined, [cand.arity]))
        rank = search.last_rank
        _, nxt, _ = search.valid(after, ctx, chosen + [macro], inl, 1)
        search.last_rank = rank
        cost = corpus_cost(after) - (nxt[0][0].utility if nxt else 0)
        if best is None or cost < best[0]:
            best = (cost, (cand, macro, after))
    return best[1] if best else None
