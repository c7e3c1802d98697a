"""Clause frames -> a program of primitive calls: each clause is checked, then dispatched by its verb.

The intent handlers (planner/intents/) are functions of the planning context (context.py), which holds the
symbolic scene every step updates, so later steps see where earlier ones left things; placement geometry is in
placement.py. This module only decides which handler a clause goes to.
"""

from __future__ import annotations

from collections.abc import Callable

from .context import DEFAULT_LIFT, MAX_LIFT, PlanContext, PlanResult, SetDown, is_user, load_params, r3
from .frames import Clause, Dest
from .guards import CannotPlan
from .intents import gripper, several
from .intents import place as put
from .lexicon import Lexicon
from .refer import Context, Question, Unresolvable
from .scene import Scene

Handler = Callable[[PlanContext, Clause, "Dest | None"], None]

__all__ = ["DEFAULT_LIFT", "MAX_LIFT", "VERBS", "CannotPlan", "PlanContext", "PlanResult", "Planner",
           "SetDown", "Unresolvable", "is_user", "load_params", "plan_clauses", "r3"]


def _on_table(d: Dest) -> bool:
    return d.place == "table" and d.rel in (None, "on", "to", "at") and not d.landmarks


def _implied(d: Dest, dest: Dest) -> bool:
    """`d` says nothing `dest` leaves out: "on the table" beside a place on the table, a bare particle naming no
    place ("move it over to ..."), or `dest` itself."""
    if d.place is None and not d.landmarks and d.side is None:
        return True
    return (_on_table(d) and dest.place not in ("ground", "user", "gripper")) or (
        (d.rel, d.place, d.side, d.text) == (dest.rel, dest.place, dest.side, dest.text))


def _place_all(pc: PlanContext, c: Clause, dest: Dest) -> None:
    """A placement uses one destination: a second place or a sideways direction the clause also states would
    be dropped without a word, so the planner asks which was meant instead (up/down go with any set-down)."""
    said = [f"'{d.text}'" for d in c.dests[:-1] if not _implied(d, dest)]
    said += [f"'{w}'" for d, w in zip(c.dirs, c.dir_words) if d not in ("up", "down")]
    if said:
        raise Question(f"I read both {', '.join(said)} and '{dest.text}' as where it should go: which one "
                       "did you mean?")
    return put.place_all(pc, c, dest)


def _feed(pc: PlanContext, c: Clause, dest: Dest | None) -> None:
    if dest is not None and not is_user(dest) and dest.place != "gripper":
        return _place_all(pc, c, dest)
    return put.handover_all(pc, c)


def _pick(pc: PlanContext, c: Clause, dest: Dest | None) -> None:
    if not (c.objects or c.gripper) and dest is not None and dest.rel is None and not dest.landmarks \
            and dest.place not in (None, "gripper"):
        # "pick up the table", "lift the person": the place is what was to be picked up, not where the held
        # object should go (read as a destination, the implicit "it" would carry the last object there)
        raise CannotPlan(f"'{c.text}' names nothing I can pick up: '{dest.text}' is not one of the objects.")
    if is_user(dest):
        return put.handover_all(pc, c)
    if dest is not None and dest.place != "gripper":
        return _place_all(pc, c, dest)
    return put.pick(pc, c)


def _move(pc: PlanContext, c: Clause, dest: Dest | None) -> None:
    """move / place / go: the gripper itself, a hand-over, a grouping, a placement, a set-down or a shift."""
    verb = c.verb if c.verb is not None else "move"
    if verb == "goto" or c.gripper or (not c.objects and c.pp_first and verb == "move"):
        return gripper.gripper_motion(pc, c)
    if is_user(dest):
        return put.handover_all(pc, c)
    if dest is not None and dest.place == "together":
        return several.group(pc, c)
    if dest is not None and _on_table(dest) and any(d not in ("up", "down") for d in c.dirs):
        dest = None  # "move the cube left on the table": the shift, on the table it stands on
    if dest is not None:
        return _place_all(pc, c, dest)
    if verb == "place" and c.dirs == ["down"] and c.distance is None and pc.held() is not None:
        return put.release(pc, c)  # "then put it down"
    if c.dirs or c.distance is not None:
        return put.move_by(pc, c)
    held = pc.held()
    targets = pc.objs(c)
    if verb == "place" and held is not None and [o.name for o in targets] == [held.name]:
        return put.release(pc, c)
    raise CannotPlan(f"Where should I {c.verb_word} {', '.join(o.name for o in targets)}? "
                     "Say e.g. 'on the plate', 'left of the can' or '10 cm to the right'.")


def _sort(pc: PlanContext, c: Clause, dest: Dest | None) -> None:
    if dest is not None and dest.place == "together":
        return several.group(pc, c)
    return several.sort(pc, c)


VERBS: dict[str, Handler] = {
    "feed": _feed,
    "pick": _pick,
    "move": _move,
    "place": _move,
    "goto": _move,
    "release": lambda pc, c, dest: put.release(pc, c),
    "drop": lambda pc, c, dest: put.drop(pc, c, dest),
    "stack": lambda pc, c, dest: several.stack(pc, c, dest),
    "swap": lambda pc, c, dest: several.swap(pc, c),
    "sort": _sort,
    "clear": lambda pc, c, dest: several.clear(pc, c, dest),
    "wipe": lambda pc, c, dest: gripper.wipe(pc, c),
    "make": lambda pc, c, dest: several.make(pc, c, dest),
}


def _verb(pc: PlanContext, c: Clause) -> str:
    """The clause's verb class, or why there is none to act on (unsupported, unknown or missing words)."""
    if c.unsupported:
        known = pc.lex.data["unsupported_verbs"]
        words = [w if w in known else pc.lex.lemma(w) for w in c.unsupported]
        # "use the knife to cut it": the purpose ("cut") says more than the generic "use"
        word = next((w for w in words[::-1] if w in known and w != "use"), words[0])
        raise CannotPlan(f"I can't {known.get(word, word)}.")
    if c.unknown and not c.verb:
        raise Unresolvable(f"I don't understand '{c.unknown[0]}' in '{c.text}'.")
    verb = c.verb
    if verb is None:
        if not (c.dirs or c.distance is not None):
            raise Unresolvable(f"I couldn't find what to do in '{c.text}' (no action word I know).")
        verb = "move"
    if c.unknown:
        raise Unresolvable(f"I don't understand the word '{c.unknown[0]}' in '{c.text}'.")
    return verb


class Planner(PlanContext):
    """Plans clauses in order against one planning context."""

    def plan(self, clauses: list[Clause]) -> PlanResult:
        for c in clauses:
            self.current = c  # what a question or refusal says it understood
            self.clause(c)
        return PlanResult(self.calls, self.notes, self.steps, self.step_ends, self.set_downs)

    def clause(self, c: Clause) -> None:
        verb = _verb(self, c)
        dest = c.dests[-1] if c.dests else None
        if verb == "drop" and is_user(dest):
            raise CannotPlan(f"I won't {c.verb_word} anything at a person. I can hand it to them instead "
                             "('give the ... to the person').")
        if c.gripper and not c.objects and verb in ("pick", "move", "place", "goto"):
            return gripper.gripper_motion(self, c)  # "hold the gripper 15 cm above the orange"
        handler = VERBS.get(verb)
        if handler is None:
            raise Unresolvable(f"I don't know how to '{c.verb_word}'.")
        handler(self, c, dest)


def plan_clauses(clauses: list[Clause], lex: Lexicon, scene: Scene, params: dict[str, float],
                 ctx: Context) -> PlanResult:
    return Planner(lex, scene, params, ctx).plan(clauses)
