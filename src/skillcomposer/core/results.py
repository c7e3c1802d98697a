"""Structured outcomes of primitive calls: failures are reasons, never exceptions (the simulator makes them,
the loop, session and faces read them)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

UNREACHABLE = "unreachable"
GRASP_MISSED = "grasp_missed"
NOTHING_HELD = "nothing_held"
ALREADY_HOLDING = "already_holding"
DROPPED = "dropped"
COLLISION_PERSON = "collision_person"
UNKNOWN_OBJECT = "unknown_object"
BAD_ARGS = "bad_args"
UNSTABLE = "unstable"
KINDS = (UNREACHABLE, GRASP_MISSED, NOTHING_HELD, ALREADY_HOLDING, DROPPED, COLLISION_PERSON, UNKNOWN_OBJECT,
         BAD_ARGS, UNSTABLE)


@dataclass
class CallResult:
    ok: bool
    function: str
    reason: str | None = None
    kind: str | None = None
    info: dict[str, Any] = field(default_factory=dict)

    def __str__(self) -> str:
        return f"{self.function}: ok" if self.ok else f"{self.function} failed ({self.kind}): {self.reason}"


@dataclass
class RunResult:
    ok: bool
    results: list[CallResult]
    failed_index: int | None = None


def failure(function: str, kind: str, reason: str, **info: Any) -> CallResult:
    assert kind in KINDS, kind
    return CallResult(False, function, reason, kind, dict(info))


def success(function: str, **info: Any) -> CallResult:
    return CallResult(True, function, None, None, dict(info))
