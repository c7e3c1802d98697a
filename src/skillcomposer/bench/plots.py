"""The seed's macro figure: macro usage vs prompt index per environment (top) and learned macros vs prompt
index (bottom), averaged over runs; PNG via matplotlib's Agg backend (no display needed)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.ticker import MaxNLocator

from .episodes import Episode
from .metrics import LEARNING_VARIANTS, VARIANT_LABELS, per_prompt_curve

SCENE_TITLES = {"objects": "Objects", "feeding": "Feeding"}
# Distinct marks, so that two variants with the same curve (a deterministic coder) both stay visible.
STYLES = {"coder+stitch": {"marker": "s", "ms": 6, "ls": ":", "mfc": "none"},
          "full": {"marker": "o", "ms": 3, "ls": "-"}}


def macro_figure(episodes: list[Episode], path: Path, reference: dict[str, list[tuple[int, float]]] | None = None,
                 title: str = "") -> Path:
    """Write the 2 x N figure (N = scenes present) to `path`. `reference`: per scene, the seed's SkillComposer
    macro usage per prompt, drawn dashed for comparison."""
    scenes = [s for s in ("objects", "feeding") if any(e.scene == s for e in episodes)]
    variants = [v for v in LEARNING_VARIANTS if any(e.variant == v for e in episodes)]
    fig, axes = plt.subplots(2, max(1, len(scenes)), figsize=(5.5 * max(1, len(scenes)), 6.5), squeeze=False,
                             sharex="col")
    for col, scene in enumerate(scenes):
        top, bottom = axes[0][col], axes[1][col]
        for v in variants:
            usage = per_prompt_curve(episodes, v, scene, "macro_usage_pct")
            count = per_prompt_curve(episodes, v, scene, "macros_after")
            if usage:
                top.plot(*zip(*usage), label=VARIANT_LABELS[v], **STYLES.get(v, {}))
            if count:
                bottom.plot(*zip(*count), label=VARIANT_LABELS[v], **STYLES.get(v, {}))
        if reference and reference.get(scene):
            top.plot(*zip(*reference[scene]), ls="--", color="grey", label="seed SkillComposer (GPT runs)")
        top.set_title(f"{SCENE_TITLES.get(scene, scene)}: macro usage")
        top.set_ylabel("macro calls (% of program)")
        top.set_ylim(-5, 105)
        bottom.set_title(f"{SCENE_TITLES.get(scene, scene)}: learned macros")
        bottom.set_ylabel("macros in the library after the prompt")
        bottom.set_xlabel("prompt (benchmark number)")
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
            ax.yaxis.set_major_locator(MaxNLocator(integer=True))
            ax.legend(fontsize=8, loc="upper left")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
