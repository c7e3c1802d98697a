"""The planning context: what every intent handler works on and with.

The scene as planning has left it so far, the calls emitted, the steps said, what is held and what was handed
over, and the helpers every intent shares (resolving phrases, grasping, carrying, setting down). Intent handlers
(planner/intents/) are functions of this context; placement geometry (placement.py) is computed from its scene.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from typing import Any

import yaml

from ..program import bind
from ..program.model import Call
from . import placement
from .frames import NP, Clause, Dest
from .guards import CannotPlan, taken_by
from .lexicon import Lexicon
from .refer import Context, Question, Resolver
from .scene import Obj, Scene

DEFAULT_LIFT = bind.default("grasp_object", "lift_height")
MAX_LIFT = bind.maximum("grasp_object", "lift_height")
ABOVE = bind.default("move_to_object", "offset_z")  # where move_to_object stops without an offset_z


def load_params(text: str | None = None) -> dict[str, float]:
    if text is None:
        text = resources.files("skillcomposer.planner").joinpath("planning.yaml").read_text()
    data = yaml.safe_load(text)
    return {k: float(v) for k, v in data.items()}


def r3(v: float) -> float:
    return round(float(v), 3) + 0.0


def is_user(dest: Dest | None) -> bool:
    return dest is not None and dest.place == "user" and dest.rel != "away_from"


@dataclass(frozen=True)
class SetDown:
    """program[call] (a release_object) should leave `name` with its centre over `at` (x, y)."""

    call: int
    name: str
    at: tuple[float, float]


@dataclass
class PlanResult:
    program: list[Call]
    notes: list[str] = field(default_factory=list)
    steps: list[str] = field(default_factory=list)  # one plain line per action: what it was read as
    step_ends: list[int] = field(default_factory=list)  # steps[k] ends before program[step_ends[k]]
    set_downs: list[SetDown] = field(default_factory=list)


class PlanContext:
    def __init__(self, lex: Lexicon, scene: Scene, params: dict[str, float], ctx: Context):
        self.lex = lex
        self.scene = scene
        self.p = params
        self.ctx = ctx
        self.ref = Resolver(lex, scene, params["operator_distance"])
        self.calls: list[Call] = []
        self.notes = self.ref.notes
        self.steps: list[str] = []
        self.step_ends: list[int] = []  # steps[k] covers calls[step_ends[k-1]:step_ends[k]]
        self.handed: set[str] = set()  # objects held out to the user (returned before the next grasp)
        self.off_table_slots = 0
        self.current: Clause | None = None  # the clause being planned: what a question says it understood
        self.set_downs: list[SetDown] = []  # where each release on the table should leave its object

    # -- phrases ---------------------------------------------------------------------------------------------
    def objs(self, c: Clause, default_it: bool = True) -> list[Obj]:
        if not c.objects:
            if not default_it:
                return []
            try:
                return self.ref.resolve(NP(text="it", head=("pron", "singular")), self.ctx)
            except Question:  # the user wrote no "it": ask for the object the request leaves out
                raise Question(f"Which object should I {c.verb_word}? '{c.text}' names none.") from None
        out: list[Obj] = []
        for np in c.objects:
            for o in self.ref.resolve(np, self.ctx):
                if o.name not in [x.name for x in out]:
                    out.append(o)
        self.ctx.last = [o.name for o in out]
        return out

    def landmark(self, np: NP, surface: bool = False) -> Obj:
        found = self.ref.resolve(np, self.ctx, landmark=True, surface=surface)
        return found[0]

    def landmarks_of(self, dest: Dest) -> list[Obj]:
        """The objects a destination is relative to ("left of the can": the can; "between A and B": both)."""
        if not dest.landmarks or dest.place is not None:
            return []
        if dest.rel == "away_from":
            return [self.landmark(dest.landmarks[0])]
        if dest.rel == "between":
            return [o for np in dest.landmarks for o in self.ref.resolve(np, self.ctx, landmark=True)]
        return [self.landmark(dest.landmarks[0], surface=dest.rel in ("on", "to"))]

    def shape_hint(self, o: Obj) -> str | None:
        return self.ref.shape_of(o)

    def rolls(self, o: Obj) -> bool:
        return self.shape_hint(o) == "sphere"

    def describe_vector(self, v) -> str:
        parts = []
        names = (("right", "left"), ("away from you", "toward you"), ("up", "down"))
        for k in range(3):
            if abs(v[k]) > 1e-9:
                parts.append(f"{abs(v[k]) * 100:g} cm {names[k][0] if v[k] > 0 else names[k][1]}")
        return " and ".join(parts) or "nowhere"

    # -- calls and steps -------------------------------------------------------------------------------------
    def step(self, text: str) -> None:
        """Record what the calls since the previous step do, in words (for replies and summaries)."""
        self.steps.append(text)
        self.step_ends.append(len(self.calls))

    def emit(self, function: str, **args: Any) -> None:
        self.calls.append(Call(function, {k: (r3(v) if isinstance(v, float) else v) for k, v in args.items()}))

    def held(self) -> Obj | None:
        return self.scene.objects.get(self.scene.holding) if self.scene.holding else None

    def duration(self, target: tuple[float, float, float]) -> dict[str, float]:
        """A slower move while holding something (the default 2 s shakes things loose)."""
        if self.scene.holding is None:
            return {}
        return {"duration": self.p["carry_duration"]}

    # -- hands -----------------------------------------------------------------------------------------------
    def grasp(self, o: Obj, lift: float = DEFAULT_LIFT) -> None:
        if self.scene.holding == o.name:
            return
        if not o.graspable:
            raise CannotPlan(f"{o.name} can't be picked up (it is {'a surface' if o.surface else 'fixed'}).")
        if self.scene.holding:
            self.put_back(self.held())
        if lift == DEFAULT_LIFT:
            self.emit("grasp_object", name=o.name)
        else:
            self.emit("grasp_object", name=o.name, lift_height=lift)
        self.scene.grasp(o.name, lift)

    def put_back(self, o: Obj) -> None:
        """Set down what the gripper holds before taking something else: where it came from, or near there."""
        home = self.scene.start.get(o.name, o.position)
        spot = self.free_spot(o, (home[0], home[1])) or self.free_spot(o, (home[0], home[1]), clearance=0.0)
        if spot is None:
            raise CannotPlan(f"I'm holding {o.name} and found no free spot to put it down first.")
        self.notes.append(f"I put {o.name} back where it was before taking the next object."
                          if o.name in self.handed else f"I put {o.name} down before taking the next object.")
        self.carry_to(spot)
        self.step(f"put {o.name} back down")

    def serve_standoff(self) -> tuple[float, float]:
        """Where move_to_object("mouth") stops, horizontally from the mouth point: read from get_info's serve
        point, which the simulator states; without it a hand-over's end cannot be known, so none is planned."""
        sc = self.scene
        if sc.mouth is None or sc.serve_point is None:
            raise CannotPlan("The scene states the person's mouth but not the serve point in front of it "
                             "(get_info's person.serve_point), so I can't tell where a hand-over would stop.")
        return sc.serve_point[0] - sc.mouth[0], sc.serve_point[1] - sc.mouth[1]

    def free_spot(self, o: Obj, preferred, accept=lambda x, y: True, clearance: float | None = None):
        return placement.free_spot(self.scene, self.p, o, preferred, accept, clearance)

    def carry_z(self, x: float, y: float) -> float:
        o = self.held()
        _, top = self.scene.surface_at(x, y, 0.5 * min(o.half_extents), exclude={o.name})
        # the move is a straight line from where the gripper is: whatever stands on the way must pass below the
        # carried object too, not only what is at the end (a tall box beside the path is struck otherwise)
        g = self.scene.gripper
        path = self.scene.top_along((g[0], g[1]), (x, y), max(o.half_extents) + self.p["clearance"], {o.name})
        # carried high enough to pass over its neighbours; release_object lowers it onto the support
        return max(max(top, path) + o.height / 2 + self.p["drop_clearance"],
                   self.scene.table_height + self.p["travel_height"] + o.height / 2)

    def carry_to(self, spot, landmark: Obj | None = None) -> None:
        """Move the held object over `spot` and set it down (relative to `landmark` when there is one)."""
        x, y = spot
        z = self.carry_z(x, y)
        slow = self.duration((x, y, z))
        if landmark is not None:
            self.emit("move_to_object", name=landmark.name, offset_x=x - landmark.position[0],
                      offset_y=y - landmark.position[1], offset_z=z - landmark.position[2], **slow)
        else:
            self.emit("move_to_position", x=x, y=y, z=z, **slow)
        self.scene.move_gripper((x, y, z))
        self.emit("release_object")
        self.settle(x, y)

    def settle(self, x: float, y: float) -> None:
        """The release just emitted leaves the held object at (x, y) on what is there: so the scene says, and so
        the run's step result is checked against (a summary never says "done" for a thing that ended elsewhere)."""
        name = self.scene.holding
        self.scene.release_onto(x, y)
        self.set_downs.append(SetDown(len(self.calls) - 1, name, (x, y)))

    def check_set_down(self, o: Obj, x: float, y: float) -> None:
        """Letting go of `o` over (x, y) on the table: ask when another object certainly stands there (it would
        land on it and be knocked away, or knock it away)."""
        if self.scene.is_free(x, y, o.half_extents, 0.0, ignore={o.name}):
            return
        if (other := taken_by(self.scene, o, x, y)) is not None:
            raise Question(f"{other.name} stands where I would let go of {o.name}. Should I move {other.name} "
                           f"first, or put {o.name} somewhere else?")
