"""Fakes for the agent/session unit tests (the real World, validator and expander are used where they exist)."""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Any

from skillcomposer.program.model import Call
from skillcomposer.program.validate import SceneFacts


@dataclass
class FakeCallResult:
    ok: bool
    function: str
    reason: str | None = None
    kind: str | None = None
    info: dict = field(default_factory=dict)


@dataclass
class FakeRunResult:
    ok: bool
    results: list
    failed_index: int | None = None


class FakeWorld:
    """Objects with positions and a gripper. grasp_object holds an object, move_to_object/move_to_position move
    the gripper (and what it holds), release_object drops it there; a grasp of an object in `fails` fails."""

    def __init__(self, objects=("Cube1", "Cube2", "Sphere1"), fails: dict[str, str] | None = None):
        self.objects = {n: [0.1 * i, 0.5, 0.8] for i, n in enumerate(objects)}
        self.fails = dict(fails or {})
        self.gripper = [0.0, 0.4, 1.0]
        self.holding = None
        self.executed: list[Call] = []
        self.forks = 0
        self._initial = self.snapshot()

    def get_info(self, name=None):
        return {"scene": "fake", "objects": [{"name": n, "position": p, "size": [0.05] * 3, "color": "red",
                                              "shape": "cube"} for n, p in self.objects.items()],
                "gripper": {"position": self.gripper, "open": self.holding is None, "holding": self.holding}}

    def facts(self):
        return SceneFacts(tuple(self.objects))

    def snapshot(self):
        return copy.deepcopy((self.objects, self.gripper, self.holding))

    def restore(self, snap):
        self.objects, self.gripper, self.holding = copy.deepcopy(snap)

    def reset(self):
        self.restore(self._initial)

    def fork(self):
        self.forks += 1
        w = FakeWorld(tuple(self.objects), self.fails)
        w.restore(self.snapshot())
        return w

    def run(self, program, on_step=None):
        results = []
        for i, c in enumerate(program):
            name = c.args.get("name")
            if c.function == "grasp_object":
                if name in self.fails:
                    results.append(FakeCallResult(False, c.function, self.fails[name], "grasp_missed"))
                    return FakeRunResult(False, results, i)
                self.holding = name
            elif c.function == "move_to_object":
                self.gripper = list(self.objects[name]) if name in self.objects else self.gripper
            elif c.function == "move_to_position":
                self.gripper = [c.args.get("x", 0), c.args.get("y", 0), c.args.get("z", 0)]
            elif c.function == "release_object" and self.holding:
                self.objects[self.holding] = [self.gripper[0], self.gripper[1], self.gripper[2] + 0.05]
                self.holding = None
            self.executed.append(c)
            results.append(FakeCallResult(True, c.function))
            if on_step:
                on_step()
        return FakeRunResult(True, results, None)

    def state(self):
        return {"objects": {n: {"position": p, "held": n == self.holding} for n, p in self.objects.items()},
                "gripper": {"position": self.gripper, "open": self.holding is None, "holding": self.holding}}


class FakeLibrary:
    """The SkillLibrary calls the session makes; `relearn` turns the second identical corpus program into a
    macro named by the documenter's draft."""

    def __init__(self):
        self.entries: list[tuple[str, list[Call], str]] = []
        self._macros: list = []
        self.uses: list[list[str]] = []
        self.relearned = 0

    def add_accepted(self, prompt, expanded, scene):
        self.entries.append((prompt, list(expanded), scene))

    def corpus(self):
        return list(self.entries)

    def macros(self):
        return list(self._macros)

    def record_use(self, names):
        self.uses.append(list(names))

    def relearn(self, primitives, documenter, mode="sequence"):
        from skillcomposer.program.model import ParamRef
        from skillcomposer.program.schemas import FunctionSchema, MacroDef, Param

        self.relearned += 1
        bodies = [tuple(p) for _, p, _ in self.entries]
        if len(bodies) >= 2 and bodies[-1] == bodies[-2] and not self._macros:
            body = tuple(Call(c.function, {k: (ParamRef("obj") if k == "name" and v == bodies[-1][0].args.get(
                "name") else v) for k, v in c.args.items()}) for c in bodies[-1])
            self._macros.append(FunctionSchema("fake_pick_and_place", "learned", (
                Param("obj", "string", required=True),), "macro", MacroDef(body)))


def prog(*calls: tuple[str, dict[str, Any]]) -> dict:
    return {"program": [{"function": f, "args": a} for f, a in calls]}


GOOD = prog(("grasp_object", {"name": "Cube1"}), ("move_to_object", {"name": "Cube2"}),
            ("release_object", {}))
