"""Checks that make the planner ask or refuse instead of running a program that would not do what was meant."""

from __future__ import annotations

import math
from collections.abc import Callable

from ..core.errors import SkillComposerError
from .scene import Obj, Scene


class CannotPlan(SkillComposerError):
    """A request the planner understood but cannot (or will not) carry out; the message says why."""


def join_words(parts: list[str]) -> str:
    """"a", "a and b", "a, b and c": how the planner's refusals and summaries list things."""
    if len(parts) <= 1:
        return "".join(parts)
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def taken_by(scene: Scene, o: Obj, x: float, y: float) -> Obj | None:
    """The object certainly standing where `o` would go: centres closer than the two objects' thinnest half-sizes
    (box footprints of diagonal or curved things are mostly air, so a footprint overlap alone is no proof)."""
    for other in scene.objects.values():
        if other.name == o.name or other.held or other.surface and not other.graspable:
            continue
        if math.hypot(other.position[0] - x, other.position[1] - y) < min(o.size[:2]) / 2 + min(other.size[:2]) / 2:
            return other
    return None


def round_in_middle(scene: Scene, surface: Obj, o: Obj, shape_of: Callable[[Obj], str | None]) -> Obj | None:
    """Something round in the middle of `surface`: what is put there on top of it rolls off, not piles up."""
    x, y = surface.position[0], surface.position[1]
    for s in scene.supported_by(surface.name):
        if s.name != o.name and math.hypot(s.position[0] - x, s.position[1] - y) < s.radius \
                and shape_of(s) == "sphere":
            return s
    return None
