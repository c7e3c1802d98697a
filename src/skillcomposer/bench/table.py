"""Markdown tables in the layout of the seed's Table 1: category, example prompt, system, then metric columns."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from .metrics import LEARNING_VARIANTS, VARIANT_LABELS, Stat
from .suite import Suite

Cells = dict[tuple[str, str], Stat]


@dataclass(frozen=True)
class Column:
    title: str
    cells: Cells
    best: str | None = None  # "max" | "min": bold the best system per category, as the paper does
    learning_only: bool = False  # "--" for systems without macro learning
    digits: int = 2


def render(suite: Suite, scenes: list[str], systems: list[str], columns: list[Column],
           label: Callable[[str], str] = lambda s: VARIANT_LABELS.get(s, s)) -> str:
    head = ["Prompt Category", "Example Prompt", "System"] + [c.title for c in columns]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(["---"] * 3 + [":---:"] * len(columns)) + "|"]
    for cat in (c for c in suite.categories if c.env in scenes):
        best = {col.title: _best(col, cat.name, systems) for col in columns}
        for i, system in enumerate(systems):
            row = [cat.name if i == 0 else "", f"*{cat.example}*" if i == 0 else "", label(system)]
            for col in columns:
                row.append(_cell(col, system, cat.name, best[col.title]))
            lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def _cell(col: Column, system: str, category: str, best: float | None) -> str:
    if col.learning_only and system not in LEARNING_VARIANTS:
        return "--"
    stat = col.cells.get((system, category))
    if stat is None:
        return "n/a"
    text = stat.fmt(col.digits)
    if best is not None and round(stat.mean, col.digits) == best:
        return f"**{text}**"
    return text


def _best(col: Column, category: str, systems: list[str]) -> float | None:
    if col.best is None:
        return None
    means = [round(s.mean, col.digits) for sys_ in systems
             if (s := col.cells.get((sys_, category))) is not None
             and not (col.learning_only and sys_ not in LEARNING_VARIANTS)]
    if len(means) < 2:
        return None
    return max(means) if col.best == "max" else min(means)
