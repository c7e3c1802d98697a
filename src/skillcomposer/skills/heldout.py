"""Held-out evaluation of the learner: learn on some programs, rewrite others it has not seen with what it learned.

Compression on the training corpus cannot tell a skill that serves the next request from one that replays a single
old program; rewriting unseen programs can. The unseen programs are written as Stitch terms exactly as the learner
writes its corpus (same terminator), rewritten by Stitch's own `rewrite` with the learned abstractions in the order
they were chosen (Stitch's bodies, so a later one may call an earlier one), read back, and checked to expand to
exactly the programs they replaced.

Figures: held-out ratio (Stitch cost before / after, one-call programs included as in training), calls before ->
after, macro calls per macro, and how many held-out programs call any macro at all.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..program.model import Call
from ..program.schemas import SchemaStore
from . import stitch_backend
from .encoding import Encoded, decode_program, encode_corpus, expand_learned, written_costs
from .judge import LearnedMacro
from .learner import LearnError, LearnResult
from .terms import parse_term, stitch_cost

RUNS_PER_BATCH = 5


@dataclass
class HeldOut:
    programs: int  # held-out programs that could be encoded
    cost_before: int
    cost_after: int
    calls_before: int
    calls_after: int
    uses: dict[str, int]  # stitch name -> macro calls in the rewritten held-out programs
    programs_using: int  # held-out programs (of two or more calls) that call at least one macro
    multi_call: int  # held-out programs of two or more calls (the only ones a macro could shorten)
    written_before: int = 0  # cost as written (`encoding.written_cost`), before / after
    written_after: int = 0
    rewritten: list[list[Call] | None] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)  # programs that did not expand back exactly

    @property
    def ratio(self) -> float:
        return self.cost_before / self.cost_after if self.cost_after else 1.0

    @property
    def written_ratio(self) -> float:
        return self.written_before / self.written_after if self.written_after else 1.0

    @property
    def call_ratio(self) -> float:
        return self.calls_before / self.calls_after if self.calls_after else 1.0

    @property
    def macros_used(self) -> int:
        return sum(1 for n in self.uses.values() if n > 0)


def evaluate(result: LearnResult, corpus: list[list[Call]], store: SchemaStore) -> HeldOut:
    """Rewrite `corpus` (primitive programs the learner did not see) with `result`'s macros."""
    enc = encode_corpus(corpus, store, result.used_encoding)
    cost_before = sum(stitch_cost(t) for t in enc.texts) + enc.single_cost
    texts, rewritten = rewrite_encoded(result.macros, result.terminator, enc, store)
    by_name = {m.stitch_name: m for m in result.macros}
    uses = {m.stitch_name: 0 for m in result.macros}
    problems = []
    for i, (orig, prog) in enumerate(zip(enc.originals, rewritten)):
        if orig is None or prog is None:
            continue
        for c in prog:
            if c.function in uses:
                uses[c.function] += 1
        if expand_learned(prog, by_name) != orig:
            problems.append(f"held-out program {i} expands differently")
    multi = [p for o, p in zip(enc.originals, rewritten) if o is not None and len(o) >= 2]
    written_before, written_after = written_costs(enc.originals, rewritten)
    return HeldOut(
        programs=sum(1 for o in enc.originals if o is not None),
        cost_before=cost_before,
        cost_after=sum(stitch_cost(t) for t in texts) + enc.single_cost,
        calls_before=sum(len(o) for o in enc.originals if o is not None),
        calls_after=sum(len(p) for p in rewritten if p is not None),
        uses=uses,
        programs_using=sum(1 for p in multi if p and any(c.function in uses for c in p)),
        multi_call=len(multi),
        written_before=written_before,
        written_after=written_after,
        rewritten=rewritten,
        problems=problems,
    )


def rewrite_encoded(macros: list[LearnedMacro], terminator: str | None, enc: Encoded, store: SchemaStore
                    ) -> tuple[list[str], list[list[Call] | None]]:
    """An encoded corpus rewritten by Stitch with `macros` (in order), as text and read back as calls."""
    texts = list(enc.texts)
    if macros and texts:
        abstractions = [stitch_backend.Candidate(0, m.stitch_name, m.arity, m.stitch_body, 0, 0, 0) for m in macros]
        texts = stitch_backend.rewrite_all(texts, abstractions).programs
    prim_params = {s.name: [p.name for p in s.params] for s in store.primitives()}
    by_name = {m.stitch_name: m for m in macros}
    rewritten: list[list[Call] | None] = [list(p) if p is not None and len(p) < 2 else None for p in enc.originals]
    for pos, text in enumerate(texts):
        try:
            rewritten[enc.where[pos]] = decode_program(parse_term(text), by_name, terminator, prim_params)
        except (ValueError, TypeError, KeyError, IndexError) as exc:
            raise LearnError(f"could not read Stitch's rewrite of {text[:120]!r}: {exc}") from None
    return texts, rewritten


def runs_of(files: list[Path]) -> dict[int, list[Path]]:
    """The seed's run CSVs of one folder grouped by run number 1-5.

    A folder holds batches of five runs (none_feeding: two batches); in time order (the file names are time
    stamps), file k of a batch is run k, so "runs 1-3" takes the first three of every batch."""
    out: dict[int, list[Path]] = {}
    for i, f in enumerate(sorted(files)):
        out.setdefault(i % RUNS_PER_BATCH + 1, []).append(f)
    return out
