"""From episodes to the written results: table.md (Table 1 layout and details) and the macro figure."""

from __future__ import annotations

import statistics
from collections import defaultdict
from pathlib import Path

from .episodes import Episode
from .metrics import VARIANT_LABELS, VARIANTS, episode_table, summarize
from .plots import macro_figure
from .reference import Reference
from .suite import SCENES, Suite
from .table import Column, render


def _present(episodes: list[Episode]) -> tuple[list[str], list[str]]:
    variants = [v for v in VARIANTS if any(e.variant == v for e in episodes)]
    scenes = [s for s in SCENES if any(e.scene == s for e in episodes)]
    return variants, scenes


def main_table(suite: Suite, episodes: list[Episode]) -> str:
    t = episode_table(episodes)
    variants, scenes = _present(episodes)
    return render(suite, scenes, variants, [
        Column("Success Rate", t["success"], best="max"),
        Column("Program Length", t["program_length"]),
        Column("Macro Usage (%)", t["macro_usage"], best="max", learning_only=True),
        Column("Runtime (s)", t["runtime"], best="min", digits=3),
    ])


def detail_table(suite: Suite, episodes: list[Episode]) -> str:
    t = episode_table(episodes)
    variants, scenes = _present(episodes)
    return render(suite, scenes, variants, [
        Column("Accepted", t["accepted"]),
        Column("Attempts", t["attempts"]),
        Column("LLM wait (s)", t["llm_s"], digits=3),
        Column("Own work (s)", t["own_s"], digits=3),
        Column("Tokens", t["tokens"], digits=0),
    ])


def per_prompt_table(suite: Suite, episodes: list[Episode]) -> str:
    variants, scenes = _present(episodes)
    rate: dict[tuple[str, int], list[float]] = defaultdict(list)
    for e in episodes:
        rate[(e.variant, e.prompt_id)].append(1.0 if e.success else 0.0)
    head = "| # | Prompt | " + " | ".join(VARIANT_LABELS[v] for v in variants) + " |"
    lines = [head, "|---|---|" + "|".join([":---:"] * len(variants)) + "|"]
    for p in suite.prompts:
        if p.env not in scenes or not any((v, p.id) in rate for v in variants):
            continue
        cells = [f"{statistics.fmean(rate[(v, p.id)]):.2f}" if rate.get((v, p.id)) else "n/a" for v in variants]
        lines.append(f"| {p.id} | {p.text} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def failure_list(episodes: list[Episode]) -> str:
    """Why each failed episode of the first run failed: the check's reason, or the system's error."""
    first = min((e.run for e in episodes), default=1)
    lines = []
    for e in sorted(episodes, key=lambda e: (VARIANTS.index(e.variant) if e.variant in VARIANTS else 9,
                                             e.prompt_id)):
        if e.run == first and not e.success:
            why = e.reason if e.accepted else f"{e.error or 'not accepted'} (check: {e.reason})"
            lines.append(f"- {VARIANT_LABELS.get(e.variant, e.variant)}, {e.prompt_id} *{e.prompt}*: "
                         f"{_clip(why)}")
    return "\n".join(lines) + "\n" if lines else "(none)\n"


def safety_summary(episodes: list[Episode]) -> str:
    """The care-recipient monitor over all feeding episodes: the worst tool speed near the head against the
    scene's cap, and contacts with the person (any contact stops the arm). Empty without monitored episodes."""
    rows = [(e, e.extra["safety"]) for e in episodes if isinstance(e.extra.get("safety"), dict)]
    if not rows:
        return ""
    worst, s = max(rows, key=lambda r: float(r[1].get("max_speed_near_head", 0.0)))
    contacts = sum(int(r.get("person_contacts", 0)) for _, r in rows)
    force = max(float(r.get("max_person_contact_force", 0.0)) for _, r in rows)
    closest = min(float(r.get("min_head_distance", 99.0)) for _, r in rows)
    over = sum(1 for _, r in rows if float(r.get("max_speed_near_head", 0.0)) > float(r.get("speed_cap_near_head", 1e9)))
    return (f"{len(rows)} monitored episodes. Max tool speed within {s.get('slow_zone')} m of the head: "
            f"{float(s.get('max_speed_near_head', 0.0)):.4f} m/s (cap {s.get('speed_cap_near_head')} m/s; "
            f"{VARIANT_LABELS.get(worst.variant, worst.variant)}, prompt {worst.prompt_id}); episodes over the cap: "
            f"{over}. Contacts with the person: {contacts} (max force {force:.1f} N). Closest approach of the "
            f"tool point to the head surface: {closest:.3f} m.\n")


def _clip(text: str, limit: int = 400) -> str:
    """Long reasons (a validator listing every call) cut for the table; the trace keeps them whole."""
    text = " ".join(text.split())
    return text if len(text) <= limit else text[:limit].rstrip() + " … (see the trace)"


def compare_table(suite: Suite, ref: Reference, episodes: list[Episode] | None) -> str:
    """Program length and macro usage, ours beside the seed's released runs; the seed's runtime for scale."""
    ours = episode_table(episodes) if episodes else {}
    scenes = list(SCENES)
    cols = []
    if ours:
        cols.append(Column("Program Length (ours)", ours["program_length"]))
    cols.append(Column("Program Length (seed)", summarize(ref.obs("program_length"))))
    if ours:
        cols.append(Column("Macro Usage % (ours)", ours["macro_usage"], learning_only=True))
    cols.append(Column("Macro Usage % (seed)", summarize(ref.obs("macro_usage")), learning_only=True))
    if ours:
        cols.append(Column("Runtime s (ours)", ours["runtime"], digits=3))
    cols.append(Column("Runtime s (seed)", summarize(ref.obs("runtime"))))
    return render(suite, scenes, list(VARIANTS), cols)


def seed_macro_curves(ref: Reference) -> dict[str, list[tuple[int, float]]]:
    acc: dict[tuple[str, int], list[float]] = defaultdict(list)
    for r in ref.rows:
        if r.system == "full" and r.macro_usage_pct is not None:
            acc[(r.env, r.prompt_id)].append(r.macro_usage_pct)
    out: dict[str, list[tuple[int, float]]] = defaultdict(list)
    for (env, pid), v in sorted(acc.items()):
        out[env].append((pid, statistics.fmean(v)))
    return dict(out)


def write_results(out: Path, suite: Suite, episodes: list[Episode], command: str, note: str = "",
                  ref: Reference | None = None) -> list[Path]:
    """table.md and macros.png in `out`; returns the paths written."""
    runs = sorted({e.run for e in episodes})
    llms = sorted({e.llm for e in episodes if e.llm}) or ["?"]
    parts = [
        "# Benchmark results\n",
        f"Command: `{command}`\n",
        f"Coder: {', '.join(llms)}; runs: {len(runs)}; episodes: {len(episodes)}. {note}".strip() + "\n",
        ("Each cell: the mean ± sample sd over the category's prompts of each prompt's mean over runs (how the "
         "seed's Table 1 is computed). Success is scored automatically by the prompt's check (`bench/objects.py`, "
         "`bench/feeding.py`); program length counts the calls of the final program (of the last one written "
         "when none was accepted); macro usage is the share of those calls that are macros, averaged over "
         "episodes with a non-empty program; runtime is the time to an accepted program (or to giving up).\n"),
        "## Table 1 layout\n",
        main_table(suite, episodes),
        "## Runtime split, attempts and tokens\n",
        detail_table(suite, episodes),
        "## Success rate per prompt\n",
        per_prompt_table(suite, episodes),
        f"## Why episodes failed (run {runs[0] if runs else 1})\n",
        failure_list(episodes),
    ]
    safety = safety_summary(episodes)
    if safety:
        parts += ["## Care-recipient safety (feeding)\n", safety]
    if ref is not None:
        parts += ["## Beside the seed's released runs\n",
                  ("The seed's success was judged by hand and is not in its files, so only program length, "
                   "macro usage and runtime stand side by side (the seed's runtimes include its hosted LLM).\n"),
                  compare_table(suite, ref, episodes)]
    out.mkdir(parents=True, exist_ok=True)
    table = out / "table.md"
    table.write_text("\n".join(parts), encoding="utf-8")
    fig = macro_figure(episodes, out / "macros.png", reference=seed_macro_curves(ref) if ref else None,
                       title=f"{', '.join(llms)}; mean over {len(runs)} run(s)")
    return [table, fig]
