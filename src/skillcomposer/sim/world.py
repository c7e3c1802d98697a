"""The simulated world a program runs in: the body (sim/body.py: physics, grip, stepping) plus the calls and the
observations the faces, the loop and the checks use.

The primitives (sim/primitives.py) act on the Body below this class; they never import World, so the calls
point down: world -> primitives -> body.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from skillcomposer.core.results import UNSTABLE, CallResult, RunResult, failure
from skillcomposer.program.model import Call
from skillcomposer.program.validate import SceneFacts
from skillcomposer.sim import observe, primitives
from skillcomposer.sim.body import Body, Interrupt, Snapshot, Unstable, fresh_safety

__all__ = ["Interrupt", "Snapshot", "Unstable", "World"]


class World(Body):
    def state(self) -> dict[str, Any]:
        with self.lock:
            return observe.state(self)

    def person_holding(self) -> list[str]:
        """What the person holds after hand-overs (Feeding; always empty elsewhere)."""
        return observe.person_holding(self)

    def get_info(self, name: str | None = None) -> dict[str, Any]:
        with self.lock:
            return observe.get_info(self, name)

    def sim_time(self) -> float:
        """Simulated seconds since the scene started (core.world.WorldLike)."""
        return float(self.data.time)

    def facts(self) -> SceneFacts:
        extra = ("mouth",) if self.rig.mouth_site is not None else ()
        return SceneFacts(object_names=tuple(o.name for o in self.info.objects),
                          workspace_lo=self.info.workspace_lo, workspace_hi=self.info.workspace_hi,
                          extra_targets=extra)

    # ---- calls -----------------------------------------------------------------------------------------
    def execute(self, call: Call, on_step: Callable[[], None] | None = None) -> CallResult:
        return self._guarded(call.function, lambda: primitives.dispatch(self, call, on_step))

    def run(self, program: list[Call], on_step: Callable[[], None] | None = None) -> RunResult:
        results: list[CallResult] = []
        for i, call in enumerate(program):
            res = self.execute(call, on_step)
            results.append(res)
            if not res.ok:
                return RunResult(False, results, i)
        return RunResult(True, results, None)

    def jog(self, dx: float, dy: float, dz: float) -> CallResult:
        return self._guarded("jog", lambda: primitives.jog(self, dx, dy, dz))

    def set_gripper(self, open: bool) -> CallResult:
        return self._guarded("set_gripper", lambda: primitives.set_gripper(self, bool(open)))

    def home(self) -> CallResult:
        return self._guarded("home", lambda: primitives.home(self))

    def _guarded(self, function: str, body: Callable[[], CallResult]) -> CallResult:
        before = self.snapshot()
        self._call_safety = fresh_safety(self.info)
        try:
            res = body()
        except Unstable as e:
            self.restore(before)
            return failure(function, UNSTABLE, f"the physics became unstable ({e}); the world was restored "
                                               "to its state before this call")
        if self.info.person is not None:
            res.info["safety"] = dict(self._call_safety)
        return res
