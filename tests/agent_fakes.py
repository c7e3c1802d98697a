"""Fakes for the agent/session unit tests (the real World, validator and expander are used where they exist)."""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Any

from skillcomposer.program.model import Call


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
    """Objects with positions; grasp/move "succeed" unless the object is in `fails` (reason given)."""

    def __init__(self, objects=("Cube1", "Cube2", "Sphere1"), fails: dict[str, str] | None = None):
        self.objects = {n: [0.1 * i, 0.5, 0.8] for i, n in enumerate(objects)}
        self.fails = dict(fails or {})
        self.executed: list[Call] = []
        self.forks = 0

    def get_info(self, name=None):
        return {"scene": "fake", "objects": [{"name": n, "position": p, "size": [0.05] * 3, "color": "red",
                                              "shape": "cube"} for n, p in self.objects.items()],
                "gripper": {"position": [0, 0.4, 1.0], "open": True, "holding": None}}

    def facts(self):
        return {"object_names": tuple(self.objects)}

    def fork(self):
        self.forks += 1
        w = FakeWorld.__new__(FakeWorld)
        w.objects = copy.deepcopy(self.objects)
        w.fails = dict(self.fails)
        w.executed = []
        w.forks = 0
        return w

    def run(self, program, on_step=None):
        results = []
        for i, c in enumerate(program):
            name = c.args.get("name")
            if name in self.fails and c.function == "grasp_object":
                results.append(FakeCallResult(False, c.function, self.fails[name], "grasp_missed"))
                return FakeRunResult(False, results, i)
            self.executed.append(c)
            if c.function == "move_to_position" and "held" in self.__dict__:
                pass
            results.append(FakeCallResult(True, c.function))
            if on_step:
                on_step()
        return FakeRunResult(True, results, None)

    def state(self):
        return {"objects": {n: {"position": p, "held": False} for n, p in self.objects.items()},
                "gripper": {"position": [0, 0.4, 1.0], "open": True, "holding": None}}


@dataclass
class FakeProblem:
    index: int
    function: str
    message: str

    def __str__(self):
        return f"call {self.index + 1} ({self.function}): {self.message}"


def fake_validate(program, store, facts=None):
    """Unknown functions and unknown object names, like the real validator's two commonest findings."""
    names = set((facts or {}).get("object_names", ()))
    out = []
    for i, c in enumerate(program):
        if c.function not in store:
            out.append(FakeProblem(i, c.function, f"unknown function {c.function!r}"))
        elif "name" in c.args and names and c.args["name"] not in names and c.args["name"] != "mouth":
            out.append(FakeProblem(i, c.function, f"unknown object {c.args['name']!r}"))
    return out


def fake_expand(program, store):
    out = []
    for c in program:
        s = store.get(c.function)
        if s is not None and s.kind == "macro":
            for b in s.macro.body:
                args = {k: (c.args.get(v.name) if hasattr(v, "name") and not isinstance(v, str) else v)
                        for k, v in b.args.items()}
                out.append(Call(b.function, args))
        else:
            out.append(c)
    return out


def prog(*calls: tuple[str, dict[str, Any]]) -> dict:
    return {"program": [{"function": f, "args": a} for f, a in calls]}


GOOD = prog(("grasp_object", {"name": "Cube1"}), ("move_to_object", {"name": "Cube2"}),
            ("release_object", {}))
