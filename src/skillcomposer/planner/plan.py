"""Clause frames -> a program of primitive calls, planned against a symbolic copy of the scene.

Each intent is one method. Placement targets are computed from the scene: object footprints, a clearance, the
table's extent and the other objects (a free-spot search), and every step updates the symbolic scene so later
steps see where earlier ones left things.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

import yaml

from ..program import bind
from ..program.model import Call
from .frames import NP, Clause, Dest
from .guards import round_in_middle, taken_by
from .lexicon import Lexicon
from .refer import Context, Question, Resolver, Unresolvable
from .scene import Obj, Scene, Vec

DEFAULT_LIFT = bind.default("grasp_object", "lift_height")
MAX_LIFT = bind.maximum("grasp_object", "lift_height")
ABOVE = bind.default("move_to_object", "offset_z")  # where move_to_object stops without an offset_z


class CannotPlan(Exception):
    """A request the planner understood but cannot (or will not) carry out; the message says why."""


def load_params(text: str | None = None) -> dict[str, float]:
    if text is None:
        text = resources.files("skillcomposer.planner").joinpath("planning.yaml").read_text()
    data = yaml.safe_load(text)
    return {k: float(v) for k, v in data.items()}


def r3(v: float) -> float:
    return round(float(v), 3) + 0.0


@dataclass
class PlanResult:
    program: list[Call]
    notes: list[str] = field(default_factory=list)
    steps: list[str] = field(default_factory=list)  # one plain line per action: what it was read as
    step_ends: list[int] = field(default_factory=list)  # steps[k] ends before program[step_ends[k]]


class Planner:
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

    # -- public --------------------------------------------------------------------------------------------
    def plan(self, clauses: list[Clause]) -> PlanResult:
        for c in clauses:
            self.current = c  # what a question or refusal says it understood
            self.clause(c)
        return PlanResult(self.calls, self.notes, self.steps, self.step_ends)

    # -- helpers -------------------------------------------------------------------------------------------
    def objs(self, c: Clause, default_it: bool = True) -> list[Obj]:
        if not c.objects:
            if default_it:
                return self.ref.resolve(NP(text="it", head=("pron", "singular")), self.ctx)
            return []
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

    def step(self, text: str) -> None:
        """Record what the calls since the previous step do, in words (for replies and summaries)."""
        self.steps.append(text)
        self.step_ends.append(len(self.calls))

    def emit(self, function: str, **args: Any) -> None:
        self.calls.append(Call(function, {k: (r3(v) if isinstance(v, float) else v) for k, v in args.items()}))

    def held(self) -> Obj | None:
        return self.scene.objects.get(self.scene.holding) if self.scene.holding else None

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

    def free_spot(self, o: Obj, preferred, accept=lambda x, y: True, clearance: float | None = None):
        return self.scene.free_spot(preferred, o.half_extents,
                                    self.p["clearance"] if clearance is None else clearance,
                                    self.p["edge_margin"], self.p["search_step"], self.p["search_radius"],
                                    ignore={o.name}, accept=accept)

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

    def duration(self, target: tuple[float, float, float]) -> dict[str, float]:
        """A slower move while holding something (the default 2 s shakes things loose)."""
        if self.scene.holding is None:
            return {}
        return {"duration": self.p["carry_duration"]}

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
        self.scene.release_onto(x, y)

    # -- dispatch ------------------------------------------------------------------------------------------
    def clause(self, c: Clause) -> None:
        if c.unsupported:
            known = self.lex.data["unsupported_verbs"]
            words = [w if w in known else self.lex.lemma(w) for w in c.unsupported]
            # "use the knife to cut it": the purpose ("cut") says more than the generic "use"
            word = next((w for w in words[::-1] if w in known and w != "use"), words[0])
            raise CannotPlan(f"I can't {known.get(word, word)}.")
        if c.unknown and not c.verb:
            raise Unresolvable(f"I don't understand '{c.unknown[0]}' in '{c.text}'.")
        verb = c.verb
        dest = c.dests[-1] if c.dests else None
        if verb is None:
            if c.dirs or c.distance is not None:
                verb = "move"
            else:
                raise Unresolvable(f"I couldn't find what to do in '{c.text}' (no action word I know).")
        if c.unknown:
            raise Unresolvable(f"I don't understand the word '{c.unknown[0]}' in '{c.text}'.")
        if verb == "drop" and is_user(dest):
            raise CannotPlan(f"I won't {c.verb_word} anything at a person. I can hand it to them instead "
                             "('give the ... to the person').")
        if c.gripper and not c.objects and verb in ("pick", "move", "place", "goto"):
            return self.gripper_motion(c)  # "hold the gripper 15 cm above the orange"
        if verb in ("feed",):
            if dest is not None and not is_user(dest) and dest.place != "gripper":
                return self.place_all(c, dest)
            return self.handover_all(c)
        if verb == "pick":
            if is_user(dest):
                return self.handover_all(c)
            if dest is not None and dest.place != "gripper":
                return self.place_all(c, dest)
            return self.pick(c)
        if verb in ("move", "place", "goto"):
            if verb == "goto" or c.gripper or (not c.objects and c.pp_first and verb == "move"):
                return self.gripper_motion(c)
            if is_user(dest):
                return self.handover_all(c)
            if dest is not None and dest.place == "together":
                return self.group(c)
            if dest is not None:
                return self.place_all(c, dest)
            if verb == "place" and c.dirs == ["down"] and c.distance is None and self.held() is not None:
                return self.release(c)  # "then put it down"
            if c.dirs or c.distance is not None:
                return self.move_by(c)
            held = self.held()
            targets = self.objs(c)
            if verb == "place" and held is not None and [o.name for o in targets] == [held.name]:
                return self.release(c)
            raise CannotPlan(f"Where should I {c.verb_word} {', '.join(o.name for o in targets)}? "
                             "Say e.g. 'on the plate', 'left of the can' or '10 cm to the right'.")
        if verb == "release":
            if c.gripper or (c.verb_word == "open" and not c.objects):
                return self.release(c)
            return self.release(c)
        if verb == "drop":
            return self.drop(c, dest)
        if verb == "stack":
            return self.stack(c, dest)
        if verb == "swap":
            return self.swap(c)
        if verb == "sort":
            if dest is not None and dest.place == "together":
                return self.group(c)
            return self.sort(c)
        if verb == "clear":
            return self.clear(c, dest)
        if verb == "wipe":
            return self.wipe(c)
        if verb == "make":
            return self.make(c, dest)
        raise Unresolvable(f"I don't know how to '{c.verb_word}'.")

    # -- intents -------------------------------------------------------------------------------------------
    def pick(self, c: Clause) -> None:
        objs = self.objs(c)
        if len(objs) > 1:
            raise CannotPlan(f"I can hold only one thing at a time, and '{c.text}' means "
                             f"{len(objs)} ({', '.join(o.name for o in objs)}). Where should they go?")
        o = objs[0]
        lift = DEFAULT_LIFT
        if c.distance is not None and ("up" in c.dirs or (not c.dirs and c.verb_word in ("lift", "lift up"))):
            lift = c.distance  # "lift the cube 10 cm"
            if lift > MAX_LIFT:
                raise CannotPlan(f"I can lift things at most {MAX_LIFT * 100:.0f} cm, not {lift * 100:.0f} cm.")
        if self.scene.holding == o.name:
            self.notes.append(f"I was already holding {o.name}.")
        self.grasp(o, lift)
        self.step(f"pick up {o.name}")

    def handover_all(self, c: Clause) -> None:
        objs = self.objs(c)
        for o in objs:
            self.handover(o)

    def handover(self, o: Obj) -> None:
        self.grasp(o)
        mouth = self.scene.mouth
        if mouth is None:
            cx, _ = self.scene.center
            p = (o.position[0], self.scene.area_y[0], self.scene.table_height + 0.25)
            self.emit("move_to_position", x=p[0], y=p[1], z=p[2])
            self.scene.move_gripper(p)
            self.notes.append(f"There is no person in this scene, so I held {o.name} out at the near edge of the "
                              "table.")
        else:
            # the simulator's "mouth" target stands off in front of the lips; the item is brought on toward the
            # mouth (from the table's side) until its near edge is at the serve point, serve_gap from the mouth:
            # aimed there, not at the edge of what counts as "at the mouth", since where it sits in the hand is
            # known only to a centimetre
            held = self.scene.objects[o.name]
            standoff = math.hypot(self.p["mouth_standoff_x"], self.p["mouth_standoff_y"])
            extra = max(0.0, standoff - self.p["serve_gap"] - max(held.half_extents))
            cx, cy = self.scene.center
            dx, dy = mouth[0] - cx, mouth[1] - cy
            n = math.hypot(dx, dy) or 1.0
            offsets = {}
            if extra > 0.005:
                offsets = {"offset_x": r3(dx / n * extra), "offset_y": r3(dy / n * extra)}
            self.emit("move_to_object", name="mouth", **offsets, **self.duration(mouth))
            self.scene.move_gripper(mouth)
        self.handed.add(o.name)
        self.step(f"hold {o.name} at the user's mouth")

    def place_all(self, c: Clause, dest: Dest) -> None:
        objs = self.objs(c)
        if len(objs) > 1 and dest.rel == "on" and dest.landmarks:
            # one surface for several: in the order given, but round things last (what comes after them could
            # land on them, and they roll off)
            objs = sorted(objs, key=lambda o: self.shape_hint(o) == "sphere")
        for o in objs:
            self.place(o, dest)

    def place(self, o: Obj, dest: Dest, drop: bool = False) -> None:
        if is_user(dest):
            return self.handover(o)
        if dest.place == "ground":
            return self.off_table(o)
        self.grasp(o)
        o = self.scene.objects[o.name]
        spot, landmark, what = self.target(o, dest)
        if drop and self.rolls(o):
            self.notes.append(f"I set {o.name} down {what} instead of dropping it: it is round, and dropped it "
                              "would roll on to where I can't tell.")
            drop = False
        if drop:
            x, y = spot
            z = self.carry_z(x, y) + 0.05
            self.emit("move_to_position", x=x, y=y, z=z)
            self.scene.move_gripper((x, y, z))
            self.emit("release_object", lift_before_release=True)
            self.scene.release_onto(x, y)
        else:
            self.carry_to(spot, landmark)
        self.step(f"put {o.name} {what}")

    def target(self, o: Obj, dest: Dest) -> tuple[tuple[float, float], Obj | None, str]:
        """Where (x, y) the held object `o` should go for `dest`, the object to aim relative to, and a phrase."""
        sc, p = self.scene, self.p
        cl = p["clearance"]
        if dest.place == "table_center":
            spot = self.free_spot(o, sc.center)
            if spot is None:
                raise CannotPlan("There is no free room near the centre of the table.")
            if math.hypot(spot[0] - sc.center[0], spot[1] - sc.center[1]) > 0.01:
                self.notes.append("The very centre of the table is taken, so I used the nearest free spot.")
            return spot, None, "in the centre of the table"
        if dest.place == "other_side":
            cx, cy = sc.center
            start = sc.start.get(o.name, o.position)
            if abs(start[0] - cx) >= 0.05:
                pref = (2 * cx - start[0], start[1])
                accept = (lambda x, y: (x - cx) * (start[0] - cx) < 0)
                self.notes.append(f"I read 'the other side' as the opposite side left/right of the table's "
                                  f"centre line (x = {cx:.2f}).")
            else:
                pref = (start[0], 2 * cy - start[1])
                accept = (lambda x, y: (y - cy) * (start[1] - cy) < 0)
                self.notes.append("I read 'the other side' as the opposite half, front/back, of the table.")
            spot = self.free_spot(o, pref, accept)
            if spot is None:
                raise CannotPlan("There is no free room on the other side of the table.")
            return spot, None, "on the other side of the table"
        if dest.place in ("table_side",):
            near_left = o.position[0] < sc.center[0]
            x = sc.x_range[0] + o.radius + p["edge_margin"] if near_left else \
                sc.x_range[1] - o.radius - p["edge_margin"]
            spot = self.free_spot(o, (x, o.position[1]))
            if spot is None:
                raise CannotPlan("There is no free room at the side of the table.")
            self.notes.append(f"I moved {o.name} to the nearest side of the table ({'left' if near_left else 'right'}).")
            return spot, None, "at the side of the table"
        if dest.place == "side":
            w = sc.x_range[1] - sc.x_range[0]
            d = sc.y_range[1] - sc.y_range[0]
            cx, cy = sc.center
            start = sc.start.get(o.name, o.position)
            pref = {"left": (sc.x_range[0] + 0.2 * w, start[1]), "right": (sc.x_range[1] - 0.2 * w, start[1]),
                    "toward_user": (start[0], sc.y_range[0] + 0.2 * d),
                    "away_user": (start[0], sc.y_range[1] - 0.2 * d)}[dest.side]
            spot = self.free_spot(o, pref)
            if spot is None:
                raise CannotPlan(f"There is no free room on the {dest.side} of the table.")
            return spot, None, f"on the {dest.side.replace('_', ' ')} side of the table"
        if dest.place == "back":
            home = sc.start.get(o.name)
            if home is None:
                raise CannotPlan(f"I don't know where {o.name} was before.")
            spot = self.free_spot(o, (home[0], home[1]))
            if spot is None:
                raise CannotPlan(f"{o.name}'s old spot is taken.")
            return spot, None, "back where it was"
        if dest.place == "table":
            src = sc.start.get(o.name, o.position)
            spot = self.free_spot(o, (src[0], src[1]))
            if spot is None:
                raise CannotPlan("There is no free room on the table.")
            return spot, None, "on the table"
        if dest.rel == "away_from" or (dest.place is None and not dest.landmarks and dest.rel == "away_from"):
            ref = sc.user_point(p["operator_distance"]) if dest.place in ("user", None) or not dest.landmarks \
                else self.landmark(dest.landmarks[0]).position
            if dest.landmarks:
                ref = self.landmark(dest.landmarks[0]).position
            start = sc.start.get(o.name, o.position)
            corners = [(x, y) for x in sc.x_range for y in sc.y_range]
            far = max(corners, key=lambda q: math.hypot(q[0] - ref[0], q[1] - ref[1]))
            d0 = math.hypot(start[0] - ref[0], start[1] - ref[1])
            spot = self.free_spot(o, far, accept=lambda x, y: math.hypot(x - ref[0], y - ref[1]) > d0 + 0.1,
                                  ) or self.free_spot(o, far)
            if spot is None:
                raise CannotPlan("There is no free room farther away.")
            self.notes.append(f"I moved {o.name} to the free spot on the table farthest from "
                              f"{'the person' if dest.place == 'user' or not dest.landmarks else 'there'}.")
            return spot, None, "away" + (" from the person" if not dest.landmarks else "")
        if dest.place == "user":
            raise CannotPlan("internal: hand-overs are not placements")
        if not dest.landmarks:
            raise CannotPlan(f"I don't know where '{dest.text}' is.")
        rel = dest.rel or "on"
        if rel == "between":
            pair = [o for np in dest.landmarks for o in self.ref.resolve(np, self.ctx, landmark=True)]
            if len(pair) != 2:  # "between the can and the apple", "between the two bananas"
                raise CannotPlan(f"'{dest.text}': between what and what?")
            a, b = pair
            mx, my = (a.position[0] + b.position[0]) / 2, (a.position[1] + b.position[1]) / 2
            ab = math.hypot(b.position[0] - a.position[0], b.position[1] - a.position[1]) or 1.0

            def between(x, y):
                t = ((x - a.position[0]) * (b.position[0] - a.position[0])
                     + (y - a.position[1]) * (b.position[1] - a.position[1])) / ab ** 2
                off = abs((x - a.position[0]) * (b.position[1] - a.position[1])
                          - (y - a.position[1]) * (b.position[0] - a.position[0])) / ab
                return 0.2 < t < 0.8 and off < max(a.radius, b.radius)
            spot = self.free_spot(o, (mx, my), between, clearance=cl / 2)
            if spot is None:
                raise CannotPlan(f"There is no room for {o.name} between {a.name} and {b.name}.")
            return spot, None, f"between {a.name} and {b.name}"
        L = self.landmark(dest.landmarks[0], surface=dest.rel in ("on", "to"))
        if L.name == o.name:
            raise CannotPlan(f"I can't put {o.name} relative to itself.")
        if rel == "to" and L.surface and not L.graspable:
            rel = "on"  # "move the strawberries to the plate": onto it
        lx, ly = L.position[0], L.position[1]
        (hxl, hyl), (hxo, hyo) = L.half_extents, o.half_extents
        if rel in ("on", "above"):
            if L.surface and not L.graspable:  # a plate or tray: spread things over it
                # what fits lies wholly inside its rim by surface_margin (a thing on the rim rolls or tips off);
                # a thing too long for that keeps its centre nearer the middle the longer it is
                inside = min(hxl, hyl) - max(hxo, hyo) - p["surface_margin"]
                if inside < 0:
                    inside = min(hxl, hyl) - 0.5 * max(hxo, hyo) - p["surface_margin"]
                spot = self.scene.free_spot((lx, ly), o.half_extents, cl / 2, p["edge_margin"], p["search_step"],
                                            max(inside, 0.0), ignore={o.name, L.name})
                if spot is None:
                    if (ball := round_in_middle(self.scene, L, o, self.shape_hint)) is not None:
                        raise CannotPlan(f"There is no room left on {L.name} for {o.name}, and {ball.name} in "
                                         "its middle is round.")
                    self.notes.append(f"{L.name} is full, so I set {o.name} on top of what is in its centre.")
                    spot = (lx, ly)
                return spot, L, f"on {L.name}"
            return (lx, ly), L, f"on top of {L.name}"
        sides = {"left_of": (-(hxl + hxo + cl), 0.0), "right_of": (hxl + hxo + cl, 0.0),
                 "in_front_of": (0.0, -(hyl + hyo + cl)), "behind": (0.0, hyl + hyo + cl)}
        if rel in ("next_to", "to"):
            start = sc.start.get(o.name, o.position)
            order = sorted(sides, key=lambda k: math.hypot(lx + sides[k][0] - start[0], ly + sides[k][1] - start[1]))
            for k in order:
                spot = self.side_spot(o, L, k, sides[k], bounded=True)
                if spot is not None:
                    if rel == "to":
                        self.notes.append(f"I read 'to {L.name}' as next to it.")
                    return spot, L, f"next to {L.name}"
            raise CannotPlan(f"There is no free room next to {L.name}.")
        if rel in sides:
            spot = self.side_spot(o, L, rel, sides[rel])
            if spot is None:
                raise CannotPlan(f"There is no free room {rel.replace('_', ' ')} {L.name} on the table.")
            return spot, L, f"{rel.replace('_', ' ')} {L.name}"
        if rel == "from":
            raise CannotPlan(f"'{dest.text}': where should it go?")
        raise CannotPlan(f"I don't know how to put something '{dest.text}'.")

    def side_spot(self, o: Obj, L: Obj, rel: str, offset: tuple[float, float], bounded: bool = False):
        """A free spot on `rel`'s side of L: past L's footprint that way, overlapping it across (beside it).
        `bounded` also keeps it within a hand's width, for "next to"."""
        lx, ly = L.position[0], L.position[1]
        (hxl, hyl), (hxo, hyo) = L.half_extents, o.half_extents
        rx, ry = hxl + hxo, hyl + hyo
        far = 0.08 + self.p["clearance"] if bounded else 10.0
        band_x, band_y = max(hxl, 0.06), max(hyl, 0.06)
        tests = {
            "left_of": lambda x, y: lx - rx - far <= x <= lx - rx and abs(y - ly) <= band_y,
            "right_of": lambda x, y: lx + rx <= x <= lx + rx + far and abs(y - ly) <= band_y,
            "in_front_of": lambda x, y: ly - ry - far <= y <= ly - ry and abs(x - lx) <= band_x,
            "behind": lambda x, y: ly + ry <= y <= ly + ry + far and abs(x - lx) <= band_x,
        }
        return self.free_spot(o, (lx + offset[0], ly + offset[1]), tests[rel])

    def off_table(self, o: Obj) -> None:
        self.grasp(o)
        o = self.scene.objects[o.name]
        sc = self.scene
        start = sc.start.get(o.name, o.position)
        right = start[0] >= sc.center[0]
        x = sc.x_range[1] + self.p["off_table_margin"] if right else sc.x_range[0] - self.p["off_table_margin"]
        lo, hi = sc.y_range[0] + 0.1, sc.y_range[1] - 0.1
        z = sc.table_height + o.height / 2 + 0.1
        zone = _drop_zone(sc, start, right)
        if zone is not None:  # the scene states where the arm reaches past the edge: drop there
            x, lo, hi = (zone[0][0] + zone[1][0]) / 2, zone[0][1] + 0.01, zone[1][1] - 0.01
            z = min(max(z, zone[0][2]), zone[1][2])
        y = min(max(start[1], lo), hi)
        y = min(max(y + 0.06 * (self.off_table_slots % 3 - 1), lo), hi)
        self.off_table_slots += 1
        if zone is None and sc.reach_known and not sc.in_area(x, y):
            raise CannotPlan(f"I can't take {o.name} off the table: the table's edge (x = "
                             f"{sc.x_range[1] if right else sc.x_range[0]:.2f} m) is beyond the arm's reach "
                             f"(x {sc.area_x[0]:.2f}..{sc.area_x[1]:.2f} m).")
        self.emit("move_to_position", x=x, y=y, z=z, **self.duration((x, y, z)))
        self.scene.move_gripper((x, y, z))
        self.emit("release_object", lift_before_release=True)
        self.scene.drop_off_table(x, y)
        self.step(f"drop {o.name} off the {'right' if right else 'left'} edge of the table")

    def move_by(self, c: Clause) -> None:
        objs = self.objs(c)
        d = c.distance
        if d is None:
            d = self.p["default_step"]
            self.notes.append(f"No distance was given, so I moved by {d * 100:.0f} cm.")
        if not c.dirs:
            raise CannotPlan(f"'{c.text}': {d * 100:g} cm in which direction?")
        v = [0.0, 0.0, 0.0]
        for name in c.dirs:
            dv = self.lex.direction_vector(name)
            v = [v[k] + dv[k] * d for k in range(3)]
        for o in objs:
            was_held = self.scene.holding == o.name
            if v[0] == 0 and v[1] == 0 and v[2] > 0 and not was_held:
                self.grasp(o, v[2])
                self.step(f"lift {o.name} by {v[2] * 100:g} cm")
                continue
            self.grasp(o)
            o = self.scene.objects[o.name]
            gx, gy, gz = self.scene.gripper
            tx, ty = gx + v[0], gy + v[1]
            if not was_held or len(objs) > 1:
                if not self.scene.on_table(tx, ty, 0.0, 0.0):
                    raise CannotPlan(
                        f"Moving {o.name} {self.describe_vector(v)} would put it off the table (the table spans "
                        f"x {self.scene.x_range[0]:.2f}..{self.scene.x_range[1]:.2f} m, "
                        f"y {self.scene.y_range[0]:.2f}..{self.scene.y_range[1]:.2f} m).")
                if not self.scene.is_free(tx, ty, o.half_extents, 0.0, ignore={o.name}):
                    if (x := taken_by(self.scene, o, tx, ty)) is not None:
                        raise Question(f"{x.name} stands where {o.name} would go {self.describe_vector(v)}. "
                                       f"Should I move {x.name} first, or put {o.name} somewhere else?")
                    self.notes.append(f"The spot {self.describe_vector(v)} of where {o.name} was is close to "
                                      "another object; it may touch it.")
            self.emit("move_to_position", x=v[0], y=v[1], z=v[2], relative=True,
                      **self.duration((gx + v[0], gy + v[1], gz + v[2])))
            self.scene.move_gripper((gx + v[0], gy + v[1], gz + v[2]))
            if not was_held or len(objs) > 1:
                self.emit("release_object")
                self.scene.release_onto(tx, ty)
                self.step(f"move {o.name} {self.describe_vector(v)}")
            else:
                self.step(f"carry {o.name} {self.describe_vector(v)} (still holding it)")

    def describe_vector(self, v) -> str:
        parts = []
        names = (("right", "left"), ("away from you", "toward you"), ("up", "down"))
        for k in range(3):
            if abs(v[k]) > 1e-9:
                parts.append(f"{abs(v[k]) * 100:g} cm {names[k][0] if v[k] > 0 else names[k][1]}")
        return " and ".join(parts) or "nowhere"

    def gripper_motion(self, c: Clause) -> None:
        dest = c.dests[-1] if c.dests else None
        sc = self.scene
        if dest is not None and (dest.landmarks or dest.place):
            if dest.place == "user":
                if sc.mouth is None:
                    raise CannotPlan("There is no person in this scene to move to.")
                self.emit("move_to_object", name="mouth", offset_z=ABOVE if c.distance is None else c.distance)
                sc.move_gripper((sc.mouth[0], sc.mouth[1], sc.mouth[2] + ABOVE))
                self.step("move the gripper to the user's mouth")
                return
            if dest.place == "table_center":
                cx, cy = sc.center
                z = sc.table_height + (c.distance if c.distance is not None else 0.2)
                self.emit("move_to_position", x=cx, y=cy, z=z)
                sc.move_gripper((cx, cy, z))
                self.step("move the gripper over the centre of the table")
                return
            if not dest.landmarks:
                raise CannotPlan(f"I can't move the gripper to '{dest.text}'.")
            L = self.landmark(dest.landmarks[0])
            self.ctx.last = [L.name]
            rel = dest.rel or "to"
            dz = c.distance if (c.distance is not None and rel in ("above", "to", "on")) else ABOVE
            if rel == "above" and c.distance is None:
                dz = max(ABOVE, L.height / 2 + 0.05)
            hx, hy = L.half_extents
            off = {"left_of": (-(hx + 0.05), 0.0), "right_of": (hx + 0.05, 0.0),
                   "in_front_of": (0.0, -(hy + 0.05)), "behind": (0.0, hy + 0.05)}.get(rel, (0.0, 0.0))
            args: dict[str, Any] = {"name": L.name}
            if off[0]:
                args["offset_x"] = off[0]
            if off[1]:
                args["offset_y"] = off[1]
            if abs(dz - ABOVE) > 1e-9:
                args["offset_z"] = dz
            self.emit("move_to_object", **args)
            sc.move_gripper((L.position[0] + off[0], L.position[1] + off[1], L.position[2] + dz))
            where = f"{dz * 100:g} cm above {L.name}" if not off[0] and not off[1] else \
                f"{rel.replace('_', ' ')} {L.name}"
            self.step(f"move the gripper {where}")
            return
        if c.objects and not c.gripper and not c.dirs:
            L = self.objs(c)[0]
            self.emit("move_to_object", name=L.name)
            sc.move_gripper((L.position[0], L.position[1], L.position[2] + ABOVE))
            self.step(f"move the gripper above {L.name}")
            return
        if not c.dirs:
            raise CannotPlan(f"'{c.text}': where should the gripper go?")
        d = c.distance
        if d is None:
            d = self.p["default_step"]
            self.notes.append(f"No distance was given, so I moved the gripper by {d * 100:.0f} cm.")
        v = [0.0, 0.0, 0.0]
        for name in c.dirs:
            dv = self.lex.direction_vector(name)
            v = [v[k] + dv[k] * d for k in range(3)]
        gx, gy, gz = sc.gripper
        held = self.held()
        floor = sc.table_height + self.p["gripper_floor"] + (held.height / 2 if held else 0.0)
        if gz + v[2] < floor:
            raise CannotPlan(f"Moving the gripper {self.describe_vector(v)} would take it into the table "
                             f"(it is {100 * (gz - sc.table_height):.0f} cm above the table top now).")
        self.emit("move_to_position", x=v[0], y=v[1], z=v[2], relative=True)
        sc.move_gripper((gx + v[0], gy + v[1], gz + v[2]))
        self.step(f"move the gripper {self.describe_vector(v)}")

    def release(self, c: Clause) -> None:
        held = self.held()
        if held is None:
            raise CannotPlan("I'm not holding anything, so there is nothing to release.")
        if c.objects:
            named = self.objs(c)
            if held is None or [o.name for o in named] != [held.name]:
                raise CannotPlan(f"I'm not holding {', '.join(o.name for o in named)}"
                                 + (f" (I'm holding {held.name})." if held else ", I'm not holding anything."))
        if held is None:
            raise CannotPlan("I'm not holding anything, so there is nothing to release.")
        x, y, _ = self.scene.gripper
        on_table = self.scene.on_table(x, y, 0.0, 0.0)
        if on_table:
            self.check_set_down(held, x, y)
        self.emit("release_object")
        if on_table:
            self.scene.release_onto(x, y)
        else:
            self.scene.drop_off_table(x, y)
        self.ctx.last = [held.name]
        self.step(f"release {held.name}")

    def drop(self, c: Clause, dest: Dest | None) -> None:
        objs = self.objs(c) if c.objects else ([self.held()] if self.held() else self.objs(c))
        for o in objs:
            if dest is None:
                if self.scene.holding != o.name:
                    self.grasp(o)
                x, y, _ = self.scene.gripper
                self.check_set_down(self.scene.objects[o.name], x, y)
                if self.rolls(o):  # dropped, a round thing rolls on to where no one can say: set it down there
                    self.emit("release_object")
                    self.notes.append(f"I set {o.name} down instead of dropping it: it is round, and dropped it "
                                      "would roll on to where I can't tell.")
                else:
                    self.emit("release_object", lift_before_release=True)
                self.scene.release_onto(x, y)
                self.step(f"drop {o.name}")
            elif dest.place == "ground":
                self.off_table(o)
            else:
                self.place(o, dest, drop=True)

    def stack(self, c: Clause, dest: Dest | None) -> None:
        objs = self.objs(c)
        base: Obj | None = None
        if dest is not None and dest.landmarks:
            base = self.landmark(dest.landmarks[0])
            objs = [o for o in objs if o.name != base.name]
        if len(objs) + (1 if base else 0) < 2:
            raise CannotPlan(f"'{c.text}': there is only {objs[0].name if objs else 'nothing'}; "
                             "nothing to stack it on.")
        objs = sorted(objs, key=lambda o: (self.shape_hint(o) == "sphere", -o.volume))  # round ones on top
        if base is None:
            base, objs = objs[0], objs[1:]
            self.notes.append(f"I stacked largest at the bottom: {base.name}, then "
                              f"{', '.join(o.name for o in objs)}.")
        for o in objs:
            if (self.shape_hint(o)) == "sphere":
                self.notes.append(f"{o.name} is round and may roll off the stack.")
        below = base
        for o in objs:
            self.grasp(o)
            held = self.scene.objects[o.name]
            bz = self.scene.objects[below.name]
            z = bz.top + held.height / 2 + self.p["drop_clearance"]
            self.emit("move_to_object", name=bz.name, offset_z=z - bz.position[2])
            self.scene.move_gripper((bz.position[0], bz.position[1], z))
            self.emit("release_object")
            self.scene.release_onto(bz.position[0], bz.position[1])
            self.step(f"put {o.name} on {bz.name}")
            below = self.scene.objects[o.name]
        self.ctx.last = [base.name] + [o.name for o in objs]

    def gap_at(self, o: Obj, x: float, y: float, other: str) -> float:
        """The gap between o's footprint if it stood at (x, y) and `other`'s footprint."""
        b = self.scene.objects[other]
        (ha, hb), (hc, hd) = o.half_extents, b.half_extents
        dx = max(0.0, abs(x - b.position[0]) - ha - hc)
        dy = max(0.0, abs(y - b.position[1]) - hb - hd)
        return math.hypot(dx, dy)

    def gap(self, a: str, b: str) -> float:
        o = self.scene.objects[a]
        return self.gap_at(o, o.position[0], o.position[1], b)

    def shape_hint(self, o: Obj) -> str | None:
        return self.ref.shape_of(o)

    def rolls(self, o: Obj) -> bool:
        return self.shape_hint(o) == "sphere"

    def check_set_down(self, o: Obj, x: float, y: float) -> None:
        """Letting go of `o` over (x, y) on the table: ask when another object certainly stands there (it would
        land on it and be knocked away, or knock it away)."""
        if self.scene.is_free(x, y, o.half_extents, 0.0, ignore={o.name}):
            return
        if (other := taken_by(self.scene, o, x, y)) is not None:
            raise Question(f"{other.name} stands where I would let go of {o.name}. Should I move {other.name} "
                           f"first, or put {o.name} somewhere else?")

    def swap(self, c: Clause) -> None:
        objs = self.objs(c)
        if len(objs) != 2:
            raise CannotPlan(f"Swapping needs exactly two objects; '{c.text}' names {len(objs)}.")
        a, b = objs
        a_home, b_home = (a.position[0], a.position[1]), (b.position[0], b.position[1])
        self.grasp(a)
        temp = self.free_spot(self.scene.objects[a.name], a_home,
                              accept=lambda x, y: math.hypot(x - b_home[0], y - b_home[1]) > a.radius + b.radius
                              and math.hypot(x - a_home[0], y - a_home[1]) > a.radius + b.radius)
        if temp is None:
            raise CannotPlan(f"There's no free spot to set {a.name} aside while swapping.")
        self.carry_to(temp)
        self.grasp(b)
        spot_b = self.scene.free_spot(a_home, b.half_extents, 0.0, 0.0, self.p["search_step"], 0.2,
                                      ignore={b.name})
        self.carry_to(spot_b or a_home)
        self.grasp(self.scene.objects[a.name])
        spot_a = self.scene.free_spot(b_home, a.half_extents, 0.0, 0.0, self.p["search_step"], 0.2,
                                      ignore={a.name})
        self.carry_to(spot_a or b_home)
        self.step(f"swap {a.name} and {b.name} (setting {a.name} aside first)")

    def sort(self, c: Clause) -> None:
        objs = self.objs(c, default_it=False) or self.scene.movable()
        key = c.sort_key or "size"
        if c.sort_key is None:
            self.notes.append("No property was given, so I sorted by size.")
        sc = self.scene
        if key in ("size", "x"):
            ordered = sorted(objs, key=lambda o: o.volume if key == "size" else o.position[0])
            self.line_up(ordered)
            self.notes.append(f"I lined them up left to right by {key if key == 'size' else 'position'}"
                              f"{', smallest first' if key == 'size' else ''}.")
            return
        prop = (lambda o: self.ref.shape_of(o) or o.type) if key == "shape" else (lambda o: o.color or "none")
        groups: dict[str, list[Obj]] = {}
        for o in sorted(objs, key=lambda o: o.position[0]):
            groups.setdefault(prop(o), []).append(o)
        names = sorted(groups)
        n = len(names)
        x0, x1 = sc.area_x
        y0, _y1 = sc.area_y
        width = (x1 - x0) / n
        for gi, g in enumerate(names):
            cx = x0 + width * (gi + 0.5)
            y = y0
            for o in groups[g]:
                o = sc.objects[o.name]
                y += o.half_extents[1]
                pref = (cx, y)
                spot = self.free_spot(o, pref, accept=lambda x, yy, cx=cx, w=width: abs(x - cx) < w / 2)
                if spot is None:
                    raise CannotPlan(f"There is no room to put {o.name} in the '{g}' group.")
                if math.hypot(o.position[0] - spot[0], o.position[1] - spot[1]) > 0.02 or \
                        abs(o.position[0] - cx) > width / 2:
                    self.grasp(o)
                    self.carry_to(spot)
                y = sc.objects[o.name].position[1] + sc.objects[o.name].half_extents[1] + self.p["clearance"]
        self.notes.append(f"I grouped them by {key} into columns from left to right: {', '.join(names)}.")
        self.step(f"sort {len(objs)} objects by {key}")

    def line_up(self, ordered: list[Obj]) -> None:
        sc = self.scene
        total = sum(2 * o.half_extents[0] for o in ordered) + self.p["clearance"] * (len(ordered) - 1)
        x = sc.center[0] - total / 2
        y = sc.center[1]
        for o in ordered:
            o = sc.objects[o.name]
            hx = o.half_extents[0]
            pref = (x + hx, y)
            spot = self.free_spot(o, pref, accept=lambda xx, yy, lo=x, hx=hx: xx - hx >= lo - 0.005)
            if spot is None:
                raise CannotPlan(f"There is no room to line up {o.name}.")
            self.grasp(o)
            self.carry_to(spot)
            x = spot[0] + hx + self.p["clearance"]
        self.step("line up " + ", ".join(o.name for o in ordered))

    def group(self, c: Clause) -> None:
        objs = self.objs(c)
        if len(objs) < 2:
            raise CannotPlan(f"'{c.text}' names only {len(objs)} object; nothing to put it next to.")
        mx = sum(o.position[0] for o in objs) / len(objs)
        my = sum(o.position[1] for o in objs) / len(objs)
        anchor = min(objs, key=lambda o: math.hypot(o.position[0] - mx, o.position[1] - my))
        self.notes.append(f"I kept {anchor.name} where it is and put the others next to it.")
        placed = [anchor.name]
        for o in sorted(objs, key=lambda o: math.hypot(o.position[0] - anchor.position[0],
                                                        o.position[1] - anchor.position[1])):
            if o.name == anchor.name:
                continue
            if min(self.gap(o.name, p) for p in placed) <= self.p["clearance"] * 2:
                placed.append(o.name)  # already beside one of the group
                continue
            self.grasp(o)
            o = self.scene.objects[o.name]
            a = self.scene.objects[anchor.name]
            spot = self.free_spot(o, (a.position[0], a.position[1]),
                                  accept=lambda x, y, o=o: min(self.gap_at(o, x, y, p) for p in placed)
                                  <= self.p["clearance"] * 2)
            if spot is None:
                raise CannotPlan(f"There is no free room next to the group for {o.name}.")
            self.carry_to(spot)
            placed.append(o.name)
        self.step("put " + ", ".join(o.name for o in objs) + " next to each other")

    def clear(self, c: Clause, dest: Dest | None) -> None:
        sc = self.scene
        objs: list[Obj]
        surface: Obj | None = None
        if c.objects:
            objs = self.objs(c)
            surfaces = [o for o in objs if o.surface and not o.graspable]
            if surfaces and len(objs) == 1:
                surface = surfaces[0]
                objs = sc.supported_by(surface.name)
        else:
            objs = [o for o in sc.movable() if not o.held and o.resting_on != "floor"]
        if not objs:
            raise CannotPlan(f"There is nothing to clear{' from ' + surface.name if surface else ''}.")
        if dest is not None and dest.place not in ("table", None) or (dest is not None and dest.landmarks):
            for o in objs:
                self.place(o, dest)
            return
        for o in objs:
            if surface is not None:
                self.place(o, Dest(None, place="table", text="on the table"))
            else:
                self.off_table(o)
        if surface is None:
            self.notes.append("I took the objects off the table by dropping them just past its nearest side edge.")

    def wipe(self, c: Clause) -> None:
        sc = self.scene
        dest = c.dests[-1] if c.dests else None
        target_user = dest is not None and dest.place == "user" or any(
            np.head[0] == "pron" and np.text in ("mouth",) for np in c.objects) or not c.objects
        if not target_user:
            raise CannotPlan("I can only wipe the user's mouth (I have no wiping motion for objects).")
        if sc.mouth is None:
            raise CannotPlan("There is no person here whose mouth I could wipe.")
        if self.held() is None:
            cloths = [o for o in sc.movable() if o.type in ("napkin", "cloth", "towel", "tissue")]
            if not cloths:
                raise CannotPlan("I need a napkin to wipe with and there is none here.")
            self.grasp(cloths[0])
            self.notes.append(f"I took {cloths[0].name} to wipe with.")
        # the "mouth" target stands off in front of the lips and turns the hand parallel to the face; from there
        # the cloth is brought on (keeping that turn, by a relative move: the lips are outside the absolute
        # workspace) until its near edge is wipe_gap from the mouth point: close enough to wipe, never touching
        # (the safety stage refuses contact and the scene caps the speed there)
        self.emit("move_to_object", name="mouth", **self.duration(sc.mouth))
        sx, sy = self.p["mouth_standoff_x"], self.p["mouth_standoff_y"]
        standoff = math.hypot(sx, sy)
        back = self.p["wipe_gap"] + max(self.held().half_extents)  # either horizontal half may face the lips
        on = max(0.0, 1.0 - back / standoff)
        self.emit("move_to_position", x=-sx * on, y=-sy * on, z=0.0, relative=True, **self.duration(sc.mouth))
        at = (sc.mouth[0] + sx * (1 - on), sc.mouth[1] + sy * (1 - on), sc.mouth[2])
        stroke = self.p["wipe_stroke"]
        for _ in range(int(self.p["wipe_strokes"])):  # side-to-side strokes across the mouth
            self.emit("move_to_position", x=stroke, y=0.0, z=0.0, relative=True)
            self.emit("move_to_position", x=-2 * stroke, y=0.0, z=0.0, relative=True)
            self.emit("move_to_position", x=stroke, y=0.0, z=0.0, relative=True)
        sc.move_gripper(at)
        self.step(f"wipe the user's mouth with {self.scene.holding}")

    def make(self, c: Clause, dest: Dest | None) -> None:
        dish_np = next((np for np in c.objects if np.head[0] == "dish"), None)
        if dish_np is None:
            raise Unresolvable(f"I don't know how to make '{' '.join(np.text for np in c.objects) or c.text}'. "
                               "Tell me which objects to put where.")
        recipe = self.lex.dish(dish_np.head[1])
        sc = self.scene
        surface_dest = dest if dest is None or dest.place != "user" else None  # "make her a sandwich": for her
        if surface_dest is None:
            plates = [o for o in sc.objects.values() if o.type == "plate" or (o.surface and o.type != "table")]
            surface_dest = Dest("on", [NP(text=plates[0].name, head=("name", plates[0].name))],
                                text=f"on {plates[0].name}") if plates else Dest(None, place="table_center")
        if "layers" in recipe:
            filling = dish_np.dish_filling or recipe.get("default_filling")
            used: set[str] = set()
            layers: list[Obj] = []
            for word in recipe["layers"]:
                word = filling if word == "$filling" else word
                cands = [o for o in sc.movable() if self.ref.is_noun(o, word) and o.name not in used]
                if not cands:
                    raise CannotPlan(f"A {dish_np.head[1]} needs {', '.join(recipe['layers'])} "
                                     f"(with {filling}); I found no {'more ' if used else ''}{word} here.")
                pick = self.ref.by_user_distance(cands)[0]
                used.add(pick.name)
                layers.append(pick)
            self.place(layers[0], surface_dest)
            for below, o in itertools.pairwise(layers):
                self.place(o, Dest("on", [NP(text=below.name, head=("name", below.name))], text=f"on {below.name}"))
            self.notes.append(f"A {dish_np.head[1]} here is {', '.join(o.name for o in layers)} stacked bottom to top.")
            return
        items = [o for o in sc.movable() if any(self.ref.in_category(o, cat) for cat in ("food",))]
        for cat in dish_np.categories:
            items = [o for o in items if self.ref.in_category(o, cat)]
        if not items:
            raise CannotPlan(f"I found nothing here for '{dish_np.text}'.")
        what = " ".join(dish_np.categories) or "food"
        self.notes.append(f"I read '{dish_np.text}' as putting the {what} items "
                          f"({', '.join(o.name for o in items)}) {surface_dest.text or 'together'}.")
        for o in items:
            self.place(o, surface_dest)


def is_user(dest: Dest | None) -> bool:
    return dest is not None and dest.place == "user" and dest.rel != "away_from"


def plan_clauses(clauses: list[Clause], lex: Lexicon, scene: Scene, params: dict[str, float],
                 ctx: Context) -> PlanResult:
    return Planner(lex, scene, params, ctx).plan(clauses)


__all__ = ["CannotPlan", "PlanResult", "Planner", "Unresolvable", "load_params", "plan_clauses"]


def _drop_zone(sc: Scene, start: Vec, right: bool) -> tuple[Vec, Vec] | None:
    """The stated floor drop zone past the table's edge on the object's side (left/right), else the nearest."""
    if not sc.drop_zones:
        return None
    side = [z for z in sc.drop_zones if (z[0][0] >= sc.x_range[1] if right else z[1][0] <= sc.x_range[0])]

    def dist(z: tuple[Vec, Vec]) -> float:
        return sum(((z[0][k] + z[1][k]) / 2 - start[k]) ** 2 for k in range(2))
    return min(side or sc.drop_zones, key=dist)
