"""Fakes for the UI's unit tests (named as fakes): a session, a library and a frame source without physics.

`PandaFakeWorld` is a real MuJoCo model (the menagerie Panda) that moves its joints instead of running the
primitives; it lets UI tests render real frames before, or without, the simulator's World.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass, replace
from typing import Any

from skillcomposer.agent.events import LoopEvent
from skillcomposer.config import Config
from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import FunctionSchema, MacroDef, Param, SchemaStore
from skillcomposer.session import TurnResult


@dataclass
class FakeResult:
    ok: bool = True
    reason: str | None = None


class FakeWorld:
    """State is a dict; `run` calls on_step a few times per call; jog/grip/home change the gripper."""

    def __init__(self, scene: str = "objects"):
        self.scene = scene
        self.lock = threading.RLock()
        self.gripper = [0.0, 0.3, 1.0]
        self.open = True
        self.cubes = {"Cube1": [0.0, 0.3, 0.8], "Cube2": [0.1, 0.3, 0.8]}
        self.steps = 0

    def state(self) -> dict[str, Any]:
        return {"objects": {k: {"position": list(v)} for k, v in self.cubes.items()},
                "gripper": {"position": list(self.gripper), "open": self.open, "holding": None}}

    def sim_time(self) -> float:
        return 0.0  # the fake's clock stands still, so the page never paces it

    def snapshot(self) -> Any:
        return (list(self.gripper), self.open, {k: list(v) for k, v in self.cubes.items()})

    def restore(self, snap: Any) -> None:
        g, o, c = snap
        self.gripper, self.open, self.cubes = list(g), o, {k: list(v) for k, v in c.items()}

    def run(self, program: list[Call], on_step=None) -> Any:
        for _ in program:
            for _ in range(3):
                self.steps += 1
                if on_step:
                    on_step()
        self.cubes["Cube2"] = [0.0, 0.3, 0.85]
        return FakeResult()

    def jog(self, dx: float, dy: float, dz: float) -> FakeResult:
        if abs(self.gripper[2] + dz) > 2.0:
            return FakeResult(False, "unreachable")
        self.gripper = [self.gripper[0] + dx, self.gripper[1] + dy, self.gripper[2] + dz]
        return FakeResult()

    def set_gripper(self, open: bool) -> FakeResult:
        self.open = open
        return FakeResult()

    def home(self) -> FakeResult:
        self.gripper = [0.0, 0.3, 1.0]
        return FakeResult()

    def reset(self) -> None:
        self.__init__(self.scene)


def fake_macro(name: str = "stack_on", description: str = "Put one object on another.") -> FunctionSchema:
    body = (Call("grasp_object", {"name": ParamRef("a")}), Call("move_to_object", {"name": ParamRef("b")}),
            Call("release_object", {}))
    return FunctionSchema(name, description, (Param("a", "string", "object to move"),
                                              Param("b", "string", "object to put it on")),
                          "macro", MacroDef(body))


class FakeLibrary:
    def __init__(self):
        self._macros: list[FunctionSchema] = []
        self.uses: dict[str, int] = {}
        self.lock = threading.Lock()

    def macros(self) -> list[FunctionSchema]:
        with self.lock:
            return list(self._macros)

    def usage_counts(self) -> dict[str, int]:
        with self.lock:
            return dict(self.uses)

    def add(self, m: FunctionSchema) -> None:
        with self.lock:
            self._macros.append(m)

    def rename(self, old: str, new: str) -> None:
        with self.lock:
            if any(m.name == new for m in self._macros):
                raise ValueError(f"the name {new!r} is taken")
            for i, m in enumerate(self._macros):
                if m.name == old:
                    self._macros[i] = replace(m, name=new)
                    self.uses[new] = self.uses.pop(old, 0)
                    return
        raise ValueError(f"no skill called {old!r}")

    def set_description(self, name: str, text: str) -> None:
        with self.lock:
            for i, m in enumerate(self._macros):
                if m.name == name:
                    self._macros[i] = replace(m, description=text)
                    return
        raise ValueError(f"no skill called {name!r}")

    def delete(self, name: str) -> None:
        with self.lock:
            before = len(self._macros)
            self._macros = [m for m in self._macros if m.name != name]
            if len(self._macros) == before:
                raise ValueError(f"no skill called {name!r}")


class FakeSession:
    """Emits the stages, runs a two-call program on the world, learns `stack_on` on the second prompt."""

    def __init__(self, config: Config, library: FakeLibrary, world: Any = None, label: str = "fake planner"):
        self.config = config
        self.library = library
        self.world = world if world is not None else FakeWorld(config.scene)
        self.scene = config.scene
        self.history: list[Any] = []
        self.label = label
        self._undo: list[Any] = []
        self.turns = 0
        self.gate: threading.Event | None = None  # when set, handle() waits on it while "executing"

    @property
    def store(self) -> SchemaStore:
        return SchemaStore().with_macros(self.library.macros())

    def handle(self, prompt: str, on_event=None, on_step=None) -> TurnResult:
        emit = on_event or (lambda e: None)
        self.turns += 1
        if "which" in prompt:
            emit(LoopEvent("writing", 1, 5))
            return TurnResult(prompt, False, 1, refusal="Which cube do you mean?", summary="Which cube do you mean?")
        if "fail" in prompt:
            emit(LoopEvent("writing", 1, 5))
            emit(LoopEvent("error", detail="no program was accepted after 5 tries"))
            return TurnResult(prompt, False, 5, error="no program was accepted after 5 tries",
                              summary="no program was accepted after 5 tries")
        emit(LoopEvent("writing", 1, 5))
        emit(LoopEvent("evaluating", 1, 5))
        emit(LoopEvent("validating", 1, 5))
        emit(LoopEvent("dry_run", 1, 5))
        program = [Call("grasp_object", {"name": "Cube2"}), Call("move_to_object", {"name": "Cube1"}),
                   Call("release_object", {})]
        names = {m.name for m in self.library.macros()}
        if "stack_on" in names:
            program = [Call("stack_on", {"a": "Cube2", "b": "Cube1"})]
        self._undo.append(self.world.snapshot())
        emit(LoopEvent("executing", detail="3 primitive calls"))
        if self.gate is not None:
            self.gate.wait(10)
        run = self.world.run(program, on_step=on_step)
        learned = []
        if self.turns >= 2 and "stack_on" not in names:
            emit(LoopEvent("learning"))
            self.library.add(fake_macro())
            learned = ["stack_on"]
        res = TurnResult(prompt, run.ok, 1, program=program, expanded=program, summary="I stacked Cube2 on Cube1.",
                         learned=learned, executed=True, timings={"total_s": 0.5})
        emit(LoopEvent("done", detail=res.summary))
        return res

    def undo(self) -> bool:
        if not self._undo:
            return False
        self.world.restore(self._undo.pop())
        return True

    def reset(self, scene: str | None = None) -> None:
        if scene is not None and scene != self.scene:
            if scene not in ("objects", "feeding", "bananas"):
                raise ValueError(f"unknown scene {scene!r}")
            self.world = FakeWorld(scene)
            self.scene = scene
        else:
            self.world.reset()
        self._undo.clear()


class FakeStreamer:
    """A frame source: counts camera operations, publishes a new 'JPEG' on demand."""

    def __init__(self, world: Any):
        self.world = world
        self.frame_count = 0
        self._jpeg: bytes | None = None
        self.ops: list[tuple] = []
        self.camera: Any = "front"
        self.closed = False
        self.publish()

    def publish(self, data: bytes | None = None) -> None:
        self.frame_count += 1
        self._jpeg = data or b"\xff\xd8fake%d" % self.frame_count

    def latest_jpeg(self) -> bytes | None:
        return self._jpeg

    def orbit(self, d_az: float, d_el: float) -> None:
        self.ops.append(("orbit", d_az, d_el))

    def zoom(self, f: float) -> None:
        self.ops.append(("zoom", f))

    def reset_camera(self) -> None:
        self.ops.append(("reset",))

    def set_camera(self, cam: Any, home: bool = False) -> None:
        self.camera = cam
        self.ops.append(("set", cam))

    def set_world(self, world: Any) -> None:
        self.world = world
        self.ops.append(("world", getattr(world, "scene", None)))

    def close(self) -> None:
        self.closed = True


class PandaFakeWorld(FakeWorld):
    """A FakeWorld with a real MuJoCo Panda whose joints swing while a program 'runs' (for rendering)."""

    def __init__(self, scene: str = "objects"):
        super().__init__(scene)
        import mujoco

        from skillcomposer.sim.assets import panda_dir

        self._mj = mujoco
        self.model = mujoco.MjModel.from_xml_path(str(panda_dir() / "scene.xml"))
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)

    def run(self, program: list[Call], on_step=None) -> Any:
        mj, m, d = self._mj, self.model, self.data
        for _ in program:
            for k in range(60):  # 2 s of sim time per call at 30 callbacks per second
                with self.lock:
                    for _ in range(int(1 / 30 / m.opt.timestep)):
                        t = d.time
                        d.ctrl[:7] = [0.6 * math.sin(t), 0.3 * math.sin(0.7 * t), 0, -1.8, 0, 1.9, 0.7]
                        mj.mj_step(m, d)
                if on_step:
                    on_step()
        return FakeResult()
