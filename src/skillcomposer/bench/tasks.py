"""All benchmark checks by prompt id, and the one entry point that scores an episode."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..sim.predicates import Check
from ..sim.trajectory import full_states
from . import feeding, objects
from .checks import Ctx, Task

TASKS: dict[int, Task] = {**objects.TASKS.tasks, **feeding.TASKS.tasks}


def score(prompt_id: int, s0: dict[str, Any], s1: dict[str, Any], info: dict[str, Any],
          trajectory: Sequence[dict[str, Any]] | None = None) -> Check:
    """Judge prompt `prompt_id` from the world: start s0, end s1, and the samples recorded in between (as
    `sim.trajectory.Recorder` keeps them; None or [] when nothing ran)."""
    task = TASKS.get(prompt_id)
    if task is None:
        return Check(False, f"no success check for prompt {prompt_id}")
    if trajectory is not None and not isinstance(trajectory, (list, tuple)):
        return Check(False, f"cannot check: the trajectory must be a list of states, got {type(trajectory).__name__}")
    return task.check(Ctx(s0, s1, info, full_states(trajectory or [], s0)))
