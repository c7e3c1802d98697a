"""Incremental relearning: after a few new programs, reuse the last full run's abstractions instead of searching.

A full learning run costs one Stitch search per macro; rewriting a corpus with known abstractions costs one
`rewrite`. After every accepted prompt the corpus grows by one program, which rarely changes what the best ten
macros are, so the library keeps the abstractions of its last full run (`Memo`, in its meta table) and, while the
corpus has grown by at most `refresh` (a fraction, `learning.yaml`) since then, with the same mode and the same
excluded bodies, replays them on the whole corpus (`replay`): same macros, the new programs rewritten with them.
Past that growth a run searches again, but not from scratch while the corpus has grown by at most `research`
since the last search from scratch: the memo's first macros (`keep`) are kept as the first choices and only the
later steps are searched (`warm_start`), on a corpus those first macros have already shortened. Replaying judges
every abstraction again, so it can only give macros the full run could have chosen; they are verified by
expansion like any others.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from ..program.model import Call
from ..program.schemas import SchemaStore
from . import stitch_backend
from .encoding import corpus_cost, encode_corpus, with_uses
from .heldout import rewrite_encoded
from .judge import Judge, LearnedMacro, _inline
from .learner import LearnError, LearnResult, encoding_for, settings_for
from .terms import parse_term


@dataclass(frozen=True)
class Memo:
    mode: str
    corpus_size: int
    exclude: tuple[str, ...]
    abstractions: tuple[tuple[str, str, int], ...]  # (stitch name, Stitch body, arity), in the order chosen
    max_macros: int = 10
    searched_size: int = 0  # corpus size at the last search from scratch (0: `corpus_size`)

    def to_json(self) -> str:
        return json.dumps({"mode": self.mode, "corpus_size": self.corpus_size, "exclude": list(self.exclude),
                           "abstractions": [list(a) for a in self.abstractions], "max_macros": self.max_macros,
                           "searched_size": self.searched_size or self.corpus_size})

    @staticmethod
    def from_json(text: str | None) -> Memo | None:
        try:
            d = json.loads(text or "")
            return Memo(str(d["mode"]), int(d["corpus_size"]), tuple(d["exclude"]),
                        tuple((str(n), str(b), int(a)) for n, b, a in d["abstractions"]), int(d["max_macros"]),
                        int(d.get("searched_size", d["corpus_size"])))
        except (ValueError, KeyError, TypeError):
            return None  # no memo, or one this build cannot read: the next run is a full one


def memo_of(result: LearnResult, corpus_size: int, exclude: set[str] | frozenset[str], max_macros: int,
            searched_size: int = 0) -> Memo:
    """`searched_size`: the corpus size at the last search from scratch, when this run kept macros of it."""
    return Memo(result.mode, corpus_size, tuple(sorted(exclude)),
                tuple((m.stitch_name, m.stitch_body, m.arity) for m in result.macros), max_macros,
                searched_size or corpus_size)


def warm_start(memo: Memo | None, mode: str, corpus_size: int, exclude: set[str] | frozenset[str],
               max_macros: int) -> tuple[tuple[str, str, int], ...]:
    """The memo's first macros to keep when a search is due (`keep` of learning.yaml), or () to search from scratch:
    no usable memo, or the corpus grew by more than `research` since the last search from scratch."""
    if memo is None or memo.mode != mode or set(memo.exclude) != set(exclude) or memo.max_macros != max_macros:
        return ()
    s = settings_for(mode)
    searched = memo.searched_size or memo.corpus_size
    if s.keep <= 0 or corpus_size < memo.corpus_size or corpus_size > searched * (1 + s.research):
        return ()
    return memo.abstractions[:int(s.keep * len(memo.abstractions))]


def reusable(memo: Memo | None, mode: str, corpus_size: int, exclude: set[str] | frozenset[str],
             max_macros: int, any_growth: bool = False) -> bool:
    """Whether `memo` may be replayed on a corpus of `corpus_size`; `any_growth`: however much it grew since (the
    replay stands in while a full run is under way in the background)."""
    if memo is None or not memo.abstractions or memo.mode != mode or set(memo.exclude) != set(exclude) \
            or memo.max_macros != max_macros:
        return False
    refresh = settings_for(mode).refresh
    if refresh <= 0 or corpus_size < memo.corpus_size:
        return False
    return any_growth or corpus_size <= memo.corpus_size * (1 + refresh)


def replay(memo: Memo, corpus: list[list[Call]], store: SchemaStore, exclude: set[str] | frozenset[str] = frozenset()
           ) -> LearnResult:
    """The learning result of rewriting `corpus` with the memo's abstractions (no search)."""
    encoding = encoding_for(memo.mode)
    enc = encode_corpus(corpus, store, encoding)
    ctx = Judge.over(store, memo.mode, encoding.terminator, exclude, settings_for(memo.mode).rules.complete_vectors)
    chosen: list[LearnedMacro] = []
    inlined: dict[str, Any] = {}
    for name, body, arity in memo.abstractions:
        cand = stitch_backend.Candidate(len(chosen), name, arity, body, 0, 0, 0)
        macro, reason = ctx.judge(cand, inlined, chosen)
        if macro is None:
            raise LearnError(f"a remembered abstraction no longer holds ({reason}); relearn from scratch")
        chosen.append(macro)
        inlined[name] = (arity, _inline(parse_term(body), inlined, [arity]))
    texts, programs = rewrite_encoded(chosen, encoding.terminator, enc, store)
    return LearnResult(mode=memo.mode, terminator=encoding.terminator, macros=with_uses(chosen, programs),
                       programs=programs, originals=enc.originals, skipped=enc.skipped,
                       cost_before=corpus_cost(enc.texts) + enc.single_cost,
                       cost_after=corpus_cost(texts) + enc.single_cost, encoding=encoding)
