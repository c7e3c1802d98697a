"""Stage events the loop and the session report while a prompt is handled (the UI shows them as they come)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

STAGES = ("writing", "evaluating", "validating", "dry_run", "executing", "learning", "done", "error")
_LABELS = {
    "writing": "writing the program",
    "evaluating": "evaluating",
    "validating": "validating",
    "dry_run": "dry run",
    "executing": "executing",
    "learning": "learning skills",
    "done": "done",
    "error": "error",
}


@dataclass(frozen=True)
class LoopEvent:
    stage: str  # one of STAGES
    attempt: int | None = None
    of: int | None = None
    detail: str = ""

    def __str__(self) -> str:
        text = _LABELS.get(self.stage, self.stage)
        if self.attempt is not None and self.of is not None:
            text += f" (try {self.attempt} of {self.of})"
        return f"{text}: {self.detail}" if self.detail else text


OnEvent = Callable[[LoopEvent], None]


def no_events(_: LoopEvent) -> None:
    pass
