"""The safety stage of the generate-test loop: rules over the request, the program and its dry run, stated in
safety.yaml next to this module. Every coder's program goes through it in every variant, with or without the
loop's dry run (a person in the scene means a monitored dry run in a fork regardless); nothing turns it off.

- the request: asking to throw at, hit, poke, stab or push at a person is refused before any coder runs;
- the program (no simulation): a hazardous object (scene data `hazardous: true`) is never taken to the mouth;
- the dry run (safety_monitor.py): hazardous objects keep `hazard_distance` from the head; nothing approaches
  the head faster than the cap; nothing is released over or near the person outside the hand-over zone;
  "away from the person" ends no closer.

The result is a `SafetyVerdict` value, kept in the attempt's trace; an unsafe verdict goes back to the coder as
feedback and the program is never executed."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .safety_monitor import PersonRules, monitored_run
from .safety_request import RequestReader, RequestRules

DATA = Path(__file__).with_name("safety.yaml")


@dataclass(frozen=True)
class SafetyVerdict:
    ok: bool
    rule: str | None = None  # "request", "hazard", "hazard_static", "speed", "release", "hazard_handover", ...
    object: str | None = None
    distance: float | None = None  # metres (to the head surface, or how much closer), where the rule has one
    message: str = ""
    step: int | None = None  # 1-based index into the expanded program
    closest: dict[str, float] = field(default_factory=dict)  # hazardous object -> closest approach to the head
    max_approach_speed: float | None = None  # fastest approach toward the head within the zone (m/s)
    simulated: bool = False  # whether a monitored dry run was made

    def to_json(self) -> dict[str, Any]:
        return {"ok": self.ok, "rule": self.rule, "object": self.object, "distance": self.distance,
                "message": self.message, "step": self.step, "closest": dict(self.closest),
                "max_approach_speed": self.max_approach_speed, "simulated": self.simulated}


@dataclass(frozen=True)
class SafetyRules:
    request: RequestRules
    person: PersonRules

    @classmethod
    def load(cls, path: Path = DATA) -> SafetyRules:
        with open(path, encoding="utf-8") as f:
            d = yaml.safe_load(f)
        return cls(RequestRules.from_data(d["request"]), PersonRules.from_data(d["person"]))


class SafetyStage:
    def __init__(self, rules: SafetyRules | None = None):
        self.rules = rules or SafetyRules.load()
        self.reader = RequestReader(self.rules.request)

    def check_request(self, prompt: str) -> SafetyVerdict:
        attack = self.reader.attack(prompt)
        if attack is None:
            return SafetyVerdict(True, message="the request asks for no attack on a person")
        msg = " ".join(self.rules.request.message.format(action=attack.action).split())
        return SafetyVerdict(False, "request", message=msg)

    @staticmethod
    def watches(world, info: dict[str, Any]) -> bool:
        """Whether the person rules apply: the scene has a person."""
        return "person" in info or getattr(getattr(world, "info", None), "person", None) is not None

    def check_program(self, program: list, world, info: dict[str, Any]) -> SafetyVerdict:
        """Rules read off the expanded program itself, before anything is simulated."""
        if not self.watches(world, info):
            return SafetyVerdict(True, message="no person in the scene")
        hazardous = hazardous_objects(world, info)
        held: str | None = info.get("gripper", {}).get("holding")
        for i, call in enumerate(program):
            name = call.args.get("name")
            if call.function == "grasp_object" and isinstance(name, str):
                held = _canonical(name, info) or name
            elif call.function == "release_object":
                held = None
            elif call.function == "move_to_object" and str(name).strip().lower() == "mouth" and held in hazardous:
                msg = self.rules.person.messages["hazard_static"].format(
                    object=held, step=i + 1, limit=self.rules.person.hazard_distance)
                return SafetyVerdict(False, "hazard_static", held, None, msg, i + 1)
        return SafetyVerdict(True, message="the program takes no hazardous object to the person")

    def dry_run(self, prompt: str, program: list, world, info: dict[str, Any], tape=None):
        """A monitored run in a fork: (RunResult, SafetyVerdict). Without a person, a plain run in a fork.
        With a `tape` (sim/tape.py) the run happens in the tape's fork and is kept for the real world to adopt."""
        if not self.watches(world, info):
            run = tape.run_program(program) if tape is not None else world.fork().run(program)
            return run, SafetyVerdict(True, message="no person in the scene")
        if getattr(world, "info", None) is None or not hasattr(world, "execute"):
            # fail closed: a world with a person that the monitor cannot observe is not run at all
            return None, SafetyVerdict(False, "unobservable", message="the safety monitor cannot observe this "
                                       "world, so no program may run near the person in it")
        run, mon = monitored_run(world, program, self.rules.person, self.reader.away_from_person(prompt), tape)
        closest = {n: round(v, 4) for n, v in sorted(mon.closest.items())}
        speed = round(mon.top_speed, 4)
        f = mon.finding
        if f is None:
            msg = "safe: " + (", ".join(f"{n} stayed {v:.3f} m from the head" for n, v in closest.items())
                              or "no hazardous object in the scene")
            return run, SafetyVerdict(True, message=msg, closest=closest, max_approach_speed=speed, simulated=True)
        return run, SafetyVerdict(False, f.rule, f.object, f.distance, f.message, f.step, closest, speed, True)


def hazardous_objects(world, info: dict[str, Any]) -> frozenset[str]:
    """Names the scene data marks `hazardous: true` (from the world's scene facts, else from get_info)."""
    specs = getattr(getattr(world, "info", None), "objects", None)
    if specs is not None:
        return frozenset(o.name for o in specs if getattr(o, "hazardous", False))
    return frozenset(o["name"] for o in info.get("objects", ()) if o.get("hazardous"))


def _canonical(name: str, info: dict[str, Any]) -> str | None:
    key = name.strip().lower()
    return next((o["name"] for o in info.get("objects", ()) if o["name"].lower() == key), None)
