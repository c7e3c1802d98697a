"""The held-out part of the skills table: learn on some runs, rewrite the others (`heldout.evaluate`).

Splits: the seed's primitive-only corpora (as in `report`) by run, runs 1-3 learn and 4-5 test and the reverse,
per scene and both together; our own offline benchmark (`bench_corpus`, both scenes) by seed the same way, and by
prompt (odd prompt ids learn on seeds 1-3, even ids are tested on seeds 4-5: requests the learner never saw).
`rule_rows` repeats the first split of every corpus under alternative rules and encodings, the figures the
sequence mode's settings in `learning.yaml` were chosen on (every alternative uses the chosen encoding unless it
says otherwise).
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..program.schemas import SchemaStore, load_primitives
from .corpus import Entry, read_many
from .encoding import Encoding
from .heldout import evaluate, runs_of
from .learner import TERMINATOR, Rules, learn_with_settings, settings_for, verify
from .report import ENVS

_CHOSEN = settings_for("sequence").rules

SPLITS = (((1, 2, 3), (4, 5)), ((4, 5), (1, 2, 3)))
_LAST = {"max_arity": 7, "beam": 1}  # the sequence mode's settings before the beam (docs/results/skills.md)
ALTERNATIVES: dict[str, dict[str, Any]] = {
    "Stitch's choice, arity 5": {"max_arity": 5, "beam": 1, "rules": Rules()},
    "Stitch's choice, arity 7": {"max_arity": 7, "beam": 1, "rules": Rules()},
    "arity 7, no-parameter macros serve >= 2 requests": {"max_arity": 7, "beam": 1, "rules": Rules(min_sources=2)},
    "arity 7, constants that vary become parameters (10%)": {"max_arity": 7, "beam": 1,
                                                             "rules": Rules(generalize=0.1)},
    "arity 7, both, 3-candidate look-ahead": {"max_arity": 7, "beam": 1, "lookahead": 3,
                                              "rules": Rules(generalize=0.1, min_sources=2)},
    "arity 7 as chosen before (no beam)": dict(_LAST),
    "arity 7 as chosen before, requests told apart by prompt text": {**_LAST,
                                                                     "rules": replace(_CHOSEN, distinct="prompt")},
    "arity 7 as chosen before, 2-candidate look-ahead": {**_LAST, "lookahead": 2},
    "arity 7 as chosen before, programs encoded as written (queries kept, integers as integers)":
        {**_LAST, "encoding": Encoding(TERMINATOR)},
    "as chosen, without the beam (arity 8)": {"beam": 1},
    "as chosen, arity 7 (beam of 3)": {"max_arity": 7},
    "as chosen, beam of 5": {"beam": 5},
    "as chosen, arity 10": {"max_arity": 10},
    "as chosen, arity 12": {"max_arity": 12},
}


@dataclass
class HeldOutRow:
    corpus: str
    split: str  # e.g. "runs 1-3 -> 4-5"
    rules: str
    train_programs: int
    test_programs: int
    train_ratio: float
    ratio: float
    train_written: float  # the same two ratios counted as the programs are written (`encoding.written_cost`)
    written: float
    calls: str
    macros: int
    macros_used: int
    programs_using: int
    multi_call: int
    without_params: int
    verified: bool
    cpu_s: float


@dataclass
class Split:
    corpus: str
    split: str
    train: list[Entry]
    test: list[Entry]
    store: SchemaStore


def seed_splits(reference: Path) -> list[Split]:
    prims = SchemaStore(load_primitives(str(reference / "primitive_schemas.json")))
    envs = {"objects": ["objects"], "feeding": ["feeding"], "both": list(ENVS)}
    out = []
    for name, members in envs.items():
        for train, test in SPLITS:
            out.append(Split(name, f"runs {_runs(train)} -> {_runs(test)}",
                             read_many(_seed_files(reference, members, train)).entries,
                             read_many(_seed_files(reference, members, test)).entries, prims))
    return out


def bench_splits() -> list[Split]:
    from .bench_corpus import bench_corpus

    by_seed = {s: [e for env in ENVS for e in bench_corpus(env, (s,)).entries] for s in range(1, 6)}
    out = []
    for train, test in SPLITS:
        out.append(Split("benchmark", f"seeds {_runs(train)} -> {_runs(test)}",
                         [e for s in train for e in by_seed[s]], [e for s in test for e in by_seed[s]],
                         SchemaStore()))
    odd = [e for s in (1, 2, 3) for e in by_seed[s] if _prompt_id(e) % 2 == 1]
    even = [e for s in (4, 5) for e in by_seed[s] if _prompt_id(e) % 2 == 0]
    out.append(Split("benchmark", "odd prompts, seeds 1-3 -> even prompts, seeds 4-5", odd, even, SchemaStore()))
    return out


def evaluate_split(sp: Split, mode: str = "sequence", label: str = "chosen (learning.yaml)",
                   **overrides: Any) -> HeldOutRow:
    t = time.process_time()
    result = learn_with_settings([e.program for e in sp.train], sp.store, mode,  # type: ignore[arg-type]
                                 sources=[e.prompt for e in sp.train], **overrides)
    cpu = time.process_time() - t
    ho = evaluate(result, [e.program for e in sp.test], sp.store)
    return HeldOutRow(
        corpus=sp.corpus, split=sp.split, rules=label, train_programs=len(sp.train), test_programs=ho.programs,
        train_ratio=result.ratio, ratio=ho.ratio, train_written=result.written_ratio, written=ho.written_ratio,
        calls=f"{ho.calls_before} -> {ho.calls_after}",
        macros=len(result.macros), macros_used=ho.macros_used, programs_using=ho.programs_using,
        multi_call=ho.multi_call, without_params=sum(1 for m in result.macros if not m.params),
        verified=not ho.problems and not verify(result), cpu_s=cpu)


def rule_rows(splits: list[Split], progress: Any = None) -> list[HeldOutRow]:
    """The first split of every corpus under each alternative of ALTERNATIVES."""
    firsts = {sp.corpus + sp.split: sp for sp in splits if "1-3 ->" in sp.split or "odd" in sp.split}
    rows = []
    for label, kw in ALTERNATIVES.items():
        for sp in firsts.values():
            if progress is not None:
                progress(f"rules '{label}': {sp.corpus} {sp.split}")
            rows.append(evaluate_split(sp, label=label, **kw))
    return rows


def markdown(rows: list[HeldOutRow], rules: list[HeldOutRow]) -> str:
    head = ("| corpus | split | programs (learn / test) | training ratio | held-out ratio | training as written "
            "| held-out as written | held-out calls "
            "| macros used on held-out | held-out programs using one | macros without parameters | "
            "expands back exactly | CPU |")
    rule = "|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---|---:|"
    lines = ["## Held-out evaluation", "",
             ("Learn in sequence mode (settings of `skills/learning.yaml`) on one part of a corpus, then rewrite "
              "the other part with the learned macros (Stitch's `rewrite` with the learned abstractions, in "
              "order) and check that every rewritten program expands back exactly. Ratio = Stitch cost before / "
              "after (as written: the cost of the programs as written, without the encoding's terminator "
              "symbols, see the first table); programs using one = held-out programs of two or more calls that "
              "call a macro. Run k is "
              "file k of each batch of five runs in a folder; the benchmark corpus is the offline planner's "
              "programs for the 40 prompts from each scene's start state, one world seed per run."),
             "", head, rule]
    lines += [_line(r) for r in rows]
    if rules:
        lines += ["", "### Choosing the rules", "",
                  ("The same held-out evaluation (first split of each corpus) under the alternatives tried (each with "
                   "the chosen encoding, queries left out and numbers canonical, unless it says otherwise):"), "",
                  head.replace("| corpus |", "| rules | corpus |"), rule.replace("|---|", "|---|---|", 1)]
        lines += [f"| {r.rules} " + _line(r) for r in rules]
    return "\n".join(lines) + "\n"


def _line(r: HeldOutRow) -> str:
    return (f"| {r.corpus} | {r.split} | {r.train_programs} / {r.test_programs} | {r.train_ratio:.2f}x | "
            f"{r.ratio:.2f}x | {r.train_written:.2f}x | {r.written:.2f}x | {r.calls} | {r.macros_used} of "
            f"{r.macros} | {r.programs_using} of {r.multi_call} | "
            f"{r.without_params} | {'yes' if r.verified else 'NO'} | {r.cpu_s:.1f} s |")


def _runs(runs: tuple[int, ...]) -> str:
    return f"{runs[0]}-{runs[-1]}" if len(runs) > 1 else str(runs[0])


def _seed_files(reference: Path, envs: list[str], runs: tuple[int, ...]) -> list[Path]:
    out: list[Path] = []
    for env in envs:
        for folder in (f"none_{env}", f"eval_{env}"):
            grouped = runs_of(list((reference / "runs" / folder).glob("eval_*.csv")))
            out += [f for k in runs for f in grouped.get(k, [])]
    return out


def _prompt_id(e: Entry) -> int:
    m = re.search(r"prompt (\d+)", e.source)
    return int(m.group(1)) if m else 0
