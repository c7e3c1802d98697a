"""Offline sessions through Session: the planner's programs run in the World, and learned macros get reused."""

from __future__ import annotations

import pytest

from skillcomposer.config import Config
from skillcomposer.planner import make_roles
from skillcomposer.session import Session
from skillcomposer.sim import predicates as P
from skillcomposer.skills.library import SkillLibrary

pytestmark = pytest.mark.slow


def test_refusal_runs_nothing():
    s = Session(Config(scene="objects"), SkillLibrary(None), roles=make_roles())
    before = s.world.state()
    r = s.handle("Pick up the torch")
    assert not r.accepted and not r.executed
    assert r.refusal and "I don't know an object called 'torch'" in r.refusal
    assert s.world.state() == before


def test_learned_macro_is_reused_offline():
    s = Session(Config(scene="feeding"), SkillLibrary(None), roles=make_roles())
    # Each request on a fresh table (the library outlives scenes): on the 13 cm plate the planner refuses the banana
    # beside a centred peach (tests/test_planner_guards.py), and with a strawberry already there "a strawberry" would
    # take that one (the closest to the person) again.
    for prompt, obj in (("Place the peach on the plate", "Peach"), ("Put the banana on the plate", "Banana")):
        t = s.handle(prompt)
        assert t.accepted and P.on_plate(t.world, obj)
        s.reset()
    assert s.library.macros(), "two placements on the plate should teach a macro"
    r = s.handle("Put a strawberry onto the plate")
    assert r.accepted and r.skills_used
    held = r.world["gripper"]["holding"]
    placed = [c.args.get("name") for c in r.expanded if c.function == "grasp_object"]
    assert held is None and P.on_plate(r.world, placed[0])
    assert "closest to the person" in r.summary  # the stated ambiguity rule reaches the user


def test_learned_macro_is_reused_offline_in_objects():
    s = Session(Config(scene="objects"), SkillLibrary(None), roles=make_roles())
    for prompt in ("Move the orange 10 cm to the right", "Move the apple 10 cm to the right"):
        assert s.handle(prompt).accepted
    assert s.library.macros(), "two pick-and-places by the same offset should teach a macro"
    before = s.world.state()
    r = s.handle("Move the can 10 cm to the right")
    assert r.accepted and r.skills_used
    assert all(c.function in r.skills_used for c in r.program)  # the whole request became one skill call
    assert [c.function for c in r.expanded] == ["grasp_object", "move_to_position", "release_object"]
    assert P.moved_by(before, r.world, "Can", (0.1, 0.0, 0.0))


@pytest.mark.parametrize("prompt", ["Grasp the napkin and wipe the user's mouth", "wipe her mouth with the napkin"])
def test_wiping_brings_the_napkin_to_the_lips_and_strokes_past_the_safety_stage(prompt):
    from skillcomposer.bench.tasks import score
    from skillcomposer.sim.trajectory import recording

    s = Session(Config(scene="feeding"), SkillLibrary(None), roles=make_roles())
    s0, info = s.world.state(), s.world.get_info()
    with recording(s.world) as rec:
        t = s.handle(prompt)
    assert t.accepted and t.executed and not t.refusal, t.summary
    verdict = score(35, s0, t.world, info, rec.samples)  # prompt 35's check: at the lips, back and forth
    assert verdict, verdict.reason
    assert not (t.world.get("person") or {}).get("touching")
