"""All benchmark checks by prompt id, and the one entry point that scores an episode."""

from __future__ import annotations

from typing import Any

from ..program.model import Call
from ..sim.predicates import Check
from . import feeding, objects
from .checks import Ctx, Task

TASKS: dict[int, Task] = {**objects.TASKS.tasks, **feeding.TASKS.tasks}


def score(prompt_id: int, s0: dict[str, Any], s1: dict[str, Any], info: dict[str, Any],
          calls: list[Call] | None = None) -> Check:
    task = TASKS.get(prompt_id)
    if task is None:
        return Check(False, f"no success check for prompt {prompt_id}")
    return task.check(Ctx(s0, s1, info, list(calls or [])))
