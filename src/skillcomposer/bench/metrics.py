"""Table 1's statistics: per prompt, the mean over runs; per category, mean and sample sd over its prompts.

This is how the seed's numbers come out of its released runs (checked: every program length, macro usage and
runtime cell of the paper's Table 1 is reproduced from `../shared/reference/runs` this way), so ours and theirs
are computed alike. A value of None (e.g. macro usage of an empty program) is left out of its prompt's mean.
"""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass

from .episodes import Episode

VARIANTS = ("coder", "coder+eval", "coder+stitch", "full")
LEARNING_VARIANTS = ("coder+stitch", "full")
VARIANT_LABELS = {
    "coder": "Coder",
    "coder+eval": "Coder + Eval",
    "coder+stitch": "Coder + Stitch",
    "full": "SkillComposer",
}


@dataclass(frozen=True)
class Obs:
    """One measured value: a system on a prompt in one run."""

    system: str
    category: str
    prompt_id: int
    value: float | None


@dataclass(frozen=True)
class Stat:
    mean: float
    sd: float
    n: int  # prompts that contributed

    def fmt(self, digits: int = 2) -> str:
        return f"{self.mean:.{digits}f} ± {self.sd:.{digits}f}"


def summarize(obs: Iterable[Obs]) -> dict[tuple[str, str], Stat]:
    """{(system, category): Stat} over per-prompt means."""
    per_prompt: dict[tuple[str, str, int], list[float]] = defaultdict(list)
    for o in obs:
        key = (o.system, o.category, o.prompt_id)
        per_prompt.setdefault(key, [])
        if o.value is not None and not (isinstance(o.value, float) and math.isnan(o.value)):
            per_prompt[key].append(float(o.value))
    by_cell: dict[tuple[str, str], list[float]] = defaultdict(list)
    for (system, category, _), values in per_prompt.items():
        if values:
            by_cell[(system, category)].append(statistics.fmean(values))
    return {k: Stat(statistics.fmean(v), statistics.stdev(v) if len(v) > 1 else 0.0, len(v))
            for k, v in by_cell.items()}


# The per-episode metrics the tables report, by name.
EPISODE_METRICS = {
    "success": lambda e: 1.0 if e.success else 0.0,
    "program_length": lambda e: float(e.program_length),
    "macro_usage": lambda e: e.macro_usage_pct,
    "runtime": lambda e: e.runtime_s,
    "llm_s": lambda e: e.llm_s,
    "own_s": lambda e: e.own_s,
    "attempts": lambda e: float(e.attempts),
    "tokens": lambda e: float(e.prompt_tokens + e.completion_tokens),
    "accepted": lambda e: 1.0 if e.accepted else 0.0,
}


def episode_obs(episodes: Iterable[Episode], metric: str) -> list[Obs]:
    get = EPISODE_METRICS[metric]
    return [Obs(e.variant, e.category, e.prompt_id, get(e)) for e in episodes]


def episode_table(episodes: list[Episode]) -> dict[str, dict[tuple[str, str], Stat]]:
    """{metric: {(variant, category): Stat}} for every metric in EPISODE_METRICS."""
    return {m: summarize(episode_obs(episodes, m)) for m in EPISODE_METRICS}


def per_prompt_curve(episodes: Iterable[Episode], variant: str, scene: str, attr: str) -> list[tuple[int, float]]:
    """[(prompt_id, mean over runs)] of one episode attribute/property, in prompt order (for the figures)."""
    acc: dict[int, list[float]] = defaultdict(list)
    for e in episodes:
        if e.variant == variant and e.scene == scene:
            v = getattr(e, attr)
            if v is not None:
                acc[e.prompt_id].append(float(v))
    return [(pid, statistics.fmean(vs)) for pid, vs in sorted(acc.items()) if vs]
