"""Score recorded episodes again from their traces with the current checks, without running anything.

A trace holds the initial state and attributes, the states recorded while the program ran ("trajectory") and the
final world state, which is all a check reads; so a corrected reading of a prompt can be applied to a finished
run. A trace written before trajectories were recorded is scored with none (its "at some time" questions fail). episodes.jsonl is rewritten
atomically (a new file renamed over the old), so an interrupted rescore leaves the old file whole.
"""

from __future__ import annotations

import json
import os
from dataclasses import replace
from pathlib import Path

from .episodes import Episode, EpisodeLog
from .tasks import score


def rescore_episode(out: Path, e: Episode) -> Episode:
    if not e.trace:
        raise ValueError(f"episode {e.key} has no trace to rescore from")
    trace = json.loads((out / e.trace).read_text(encoding="utf-8"))
    verdict = score(e.prompt_id, trace["initial_state"], trace["turn"]["world"], trace["initial_info"],
                    trace.get("trajectory") or [])
    return replace(e, success=bool(verdict), reason=verdict.why)


def rescore(out: Path) -> tuple[int, int]:
    """Rescore every episode in out/episodes.jsonl; returns (episodes, how many changed verdict)."""
    log = EpisodeLog(out / "episodes.jsonl")
    old = log.load()
    new = [rescore_episode(out, e) for e in old]
    tmp = log.path.with_name(log.path.name + ".rescore.tmp")
    tmp.write_text("".join(json.dumps(e.to_json(), ensure_ascii=False, sort_keys=True) + "\n" for e in new),
                   encoding="utf-8")
    os.replace(tmp, log.path)
    return len(new), sum(a.success != b.success for a, b in zip(old, new))
