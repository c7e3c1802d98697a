"""The online case: two placements on the plate teach a skill that the third request, about another object, uses.

A fresh library; "Put the peach on the plate" and "Place the banana on the plate" are accepted and run; then "Now put
the ham on the plate too" must be written with the learned macro and run in the real World (MuJoCo), once by the
offline planner and once by a scripted fake LLM coder that writes whatever skill it is offered.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from skillcomposer.agent.coder import LLMCoder
from skillcomposer.config import Config, LoopSettings
from skillcomposer.llm.fake import FakeChatModel
from skillcomposer.planner import make_roles
from skillcomposer.session import Session
from skillcomposer.sim import predicates as P
from skillcomposer.skills.library import SkillLibrary

pytestmark = pytest.mark.slow

TEACH = ("Put the peach on the plate", "Place the banana on the plate")
ASK = "Now put the ham on the plate too"


def test_offline_planner_writes_the_third_request_with_the_learned_macro():
    # Each request on a fresh table (the library outlives scenes): the offline planner keeps a plate item's centre
    # within the rim by half its length, so on the 13 cm plate it refuses the banana beside a centred peach and
    # piles the ham onto the banana (tests/test_planner_guards.py); one thing per plate is what it can do.
    s = Session(Config(scene="feeding"), SkillLibrary(None), roles=make_roles())
    for prompt, obj in zip(TEACH, ("Peach", "Banana")):
        t = s.handle(prompt)
        assert t.accepted and P.on_plate(t.world, obj)
        s.reset()
    macros = s.library.macros()
    assert macros, "two placements on the plate should teach a macro"
    assert all(m.params for m in macros), "a skill that replays one program has no place here"
    r = s.handle(ASK)
    assert r.accepted and r.executed and r.skills_used
    assert all(c.function in r.skills_used for c in r.program)  # the whole request is one skill call
    assert [c.args.get("name") for c in r.expanded if c.function == "grasp_object"] == ["Ham"]
    assert r.world["gripper"]["holding"] is None and P.on_plate(r.world, "Ham")


def _teach_program(obj: str, dx: float, dz: float) -> dict:
    return {"program": [
        {"function": "grasp_object", "args": {"name": obj}},
        {"function": "move_to_object", "args": {"name": "Plate", "offset_x": dx, "offset_y": 0.0, "offset_z": dz,
                                                "duration": 4.0}},
        {"function": "release_object", "args": {}}]}


def test_fake_llm_coder_writes_the_third_request_with_the_learned_macro():
    lib = SkillLibrary(None)
    offered: list[str] = []

    def use_a_skill(messages):
        # The fake coder takes the first skill it is shown that has a required string parameter (the object) and
        # an offset_y parameter, and puts the ham on the plate's free side (peach and banana lie along x).
        shown = "\n".join(m["content"] for m in messages)  # the skills list sits in the user message, not the system
        for m in lib.macros():
            if f"{m.name}(" not in shown:
                continue
            offered.append(m.name)
            names = {p.name: p for p in m.params}
            obj = next((p.name for p in m.params if p.required and p.type == "string"), None)
            if obj is not None and "offset_y" in names:
                return {"program": [{"function": m.name, "args": {obj: "Ham", "offset_y": -0.06,
                                                                  "offset_z": 0.12}}]}
        return {"program": []}

    coder = FakeChatModel([_teach_program("Peach", 0.0, 0.133), _teach_program("Banana", -0.045, 0.129),
                           use_a_skill])
    roles = replace(make_roles(), coder=LLMCoder(coder))
    cfg = Config(scene="feeding", loop=LoopSettings(evaluator=False))
    s = Session(cfg, lib, roles=roles)
    for prompt, obj in zip(TEACH, ("Peach", "Banana")):
        t = s.handle(prompt)  # no evaluator here: the world says whether the taught placement did what it says
        assert t.accepted and P.on_plate(t.world, obj)
    r = s.handle(ASK)
    assert offered, "the learned skill should be in the coder's prompt"
    assert r.accepted and r.executed and r.skills_used == [r.program[0].function]
    assert [c.function for c in r.expanded] == ["grasp_object", "move_to_object", "release_object"]
    assert r.world["gripper"]["holding"] is None and P.on_plate(r.world, "Ham")


def test_one_request_in_two_wordings_teaches_a_parameterised_skill_not_a_replay():
    # The UI case: "Stack all the cubes" and then "Stack all the cubes again" gave
    # place_cube2_on_cube1_then_place_cube3_on_cube2() with no parameters beside pick_and_place_object: two wordings
    # counted as two requests. The same objects touched make them one request (learning.yaml `distinct`).
    s = Session(Config(scene="objects"), SkillLibrary(None), roles=make_roles())
    for prompt in ("Stack all the cubes", "Stack all the cubes again"):
        t = s.handle(prompt)
        assert t.accepted, (t.error, t.refusal)
        s.reset()
    macros = s.library.macros()
    assert macros and all(any(p.required for p in m.params) for m in macros), [m.name for m in macros]
    assert not any("cube" in m.name for m in macros)  # the objects are parameters, so the name does not hold them
    r = s.handle("Stack all the cubes")
    assert r.accepted and r.skills_used  # and the skill it learned serves the request
