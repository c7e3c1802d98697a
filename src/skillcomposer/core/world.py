"""What the loop, the session, the benchmark runner and the faces need of a world, as a protocol.

`sim.world.World` is the implementation (MuJoCo); tests drive the session with small fakes that satisfy the same
protocol. Code above `sim/` types its worlds with this instead of probing attributes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

from ..program.model import Call
from ..program.validate import SceneFacts
from .results import CallResult, RunResult

OnStep = Callable[[], None]  # called after every physics step a call takes (camera, pacing)


class WorldLike(Protocol):
    scene: str
    # The safety record of what has run (closest approach to the head, contacts, releases near the person): the
    # benchmark writes it into each episode. Snapshots and forks carry it.
    safety: dict[str, Any]

    def get_info(self, name: str | None = None) -> dict[str, Any]:
        """The scene description the coder sees (one object's entry when `name` is given)."""
        ...

    def facts(self) -> SceneFacts:
        """What the static validator checks programs against (object names, workspace, extra targets)."""
        ...

    def state(self) -> dict[str, Any]:
        """The observable state: objects' poses, what is held, the person (JSON-ready)."""
        ...

    def run(self, program: list[Call], on_step: OnStep | None = None) -> RunResult:
        """Run primitive calls in order, stopping at the first failure (a value, never an exception)."""
        ...

    def execute(self, call: Call, on_step: OnStep | None = None) -> CallResult: ...

    def jog(self, dx: float, dy: float, dz: float) -> CallResult: ...

    def set_gripper(self, open: bool) -> CallResult: ...

    def home(self) -> CallResult: ...

    def fork(self) -> WorldLike:
        """An independent copy in the same state (the dry run's world)."""
        ...

    def snapshot(self) -> Any:
        """An opaque token `restore` takes back (the session's undo)."""
        ...

    def restore(self, snap: Any) -> None: ...

    def reset(self) -> None:
        """Back to the scene's start state."""
        ...

    def sim_time(self) -> float:
        """Simulated seconds since the scene started (the UI paces the camera by it)."""
        ...
