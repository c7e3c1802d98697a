"""The offline roles against the core.roles protocols."""

from __future__ import annotations

import json

from planner_scenes import scene

from skillcomposer.core.roles import CoderRequest, DocExample, DocRequest, EvalRequest, Turn
from skillcomposer.planner import make_roles
from skillcomposer.program.model import Call, ParamRef, program_from_json
from skillcomposer.program.parse import parse_program
from skillcomposer.program.schemas import FunctionSchema, MacroDef, Param, SchemaStore


def test_labels_say_offline_planner():
    roles = make_roles()
    for role in (roles.coder, roles.evaluator, roles.documenter, roles.summarizer):
        assert "offline planner" in role.label


def test_coder_writes_a_program_the_loop_can_parse():
    roles = make_roles()
    reply = roles.coder.write(CoderRequest("Stack all the cubes", scene("objects"), SchemaStore()))
    assert reply.refusal is None
    parsed = parse_program(reply.text)
    assert parsed.error is None and parsed.program == program_from_json(json.loads(reply.text))
    assert [c.function for c in parsed.program].count("grasp_object") == 2
    assert "largest at the bottom" in reply.messages[-1]["content"]


def test_coder_refuses_with_the_reason():
    reply = make_roles().coder.write(CoderRequest("Pick up the torch", scene("objects"), SchemaStore()))
    assert reply.refusal and reply.refusal.startswith("I don't know an object called 'torch'")


def test_coder_it_refers_to_the_previous_turn():
    history = [Turn("pick up the apple", [Call("grasp_object", {"name": "Apple"})], "")]
    info = scene("objects")
    reply = make_roles().coder.write(CoderRequest("put it left of the can", info, SchemaStore(), history=history))
    prog = parse_program(reply.text).program
    assert prog[0] == Call("grasp_object", {"name": "Apple"}) and prog[1].args["name"] == "Can"


def test_coder_stops_when_a_retry_gives_the_same_program():
    coder = make_roles().coder
    first = coder.write(CoderRequest("Grab the green cube", scene("objects"), SchemaStore()))
    again = coder.write(CoderRequest("Grab the green cube", scene("objects"), SchemaStore(), feedback=["it failed"],
                                     attempt=2, previous_text=first.text))
    assert again.refusal and "no other plan" in again.refusal and "it failed" in again.refusal


def test_evaluator_accepts_and_says_who_checks():
    v = make_roles().evaluator.judge(EvalRequest("x", [Call("release_object", {})], scene("objects"), SchemaStore()))
    assert v.ok and "dry run" in v.feedback


def test_documenter_names_from_body_and_describes_params():
    draft = FunctionSchema("macro_0", "", (Param("a", "string", required=True),), "macro", MacroDef((
        Call("grasp_object", {"name": ParamRef("a")}),
        Call("move_to_object", {"name": "Plate", "offset_z": 0.12}),
        Call("release_object", {}))))
    doc = make_roles().documenter.document(DocRequest(draft, [DocExample("Place the peach on the plate", [])],
                                                      {"place_object_on_plate"}))
    assert doc.name != "place_object_on_plate" and doc.name.isidentifier() and doc.name == doc.name.lower()
    assert "plate" in doc.name
    assert "pick up" in doc.param_descriptions["a"]
    assert "Place the peach on the plate" in doc.description


def test_summarizer_reports_rules_and_failures():
    roles = make_roles()
    reply = roles.coder.write(CoderRequest("Grab a yellow fruit", scene("objects"), SchemaStore()))
    prog = parse_program(reply.text).program
    ok = roles.summarizer.summarize("Grab a yellow fruit", prog, {"ok": True, "calls": 1, "failed_index": None})
    assert ok.startswith("Done: pick up Banana2.") and "closest to you" in ok
    bad = roles.summarizer.summarize("Grab a yellow fruit", prog, {
        "ok": False, "failed_index": 0, "function": "grasp_object(name='Banana2')", "reason": "the grasp missed"})
    assert "Failed to pick up Banana2" in bad and "the grasp missed" in bad


def test_retry_that_cannot_widen_gaps_falls_back_to_the_plain_plan():
    coder = make_roles().coder
    req = CoderRequest("Move the dangerous item away from the human", scene("feeding"), SchemaStore())
    first = coder.write(req)
    assert first.refusal is None
    again = coder.write(CoderRequest(req.prompt, req.scene_info, req.schemas, feedback=["grasp missed"], attempt=5,
                                     previous_text=first.text))
    # whatever the wider gaps give, the answer is a program or the honest "no other plan" with the feedback
    assert again.refusal is None or ("no other plan" in again.refusal and "grasp missed" in again.refusal)


def test_the_summary_says_when_a_released_thing_did_not_stay_where_it_was_set_down():
    """The run reports no failure, but the step result puts the object elsewhere: no "Done". The planner is
    shown the scene without the Sphere, so it sets the Can down where the Sphere really stands (in the World): the
    summary must agree with where the release's step result puts the Can, and with that result moved 10 cm (the
    Can knocked away) it must say so."""
    import math

    from skillcomposer.planner.core import OfflinePlanner
    from skillcomposer.planner.roles import OfflineSummarizer, PlanMemory
    from skillcomposer.sim.world import World

    world = World("objects")
    info = world.get_info()
    blind = dict(info, objects=[o for o in info["objects"] if o["name"] != "Sphere"])
    text = "grab the can, move it 10cm forward and release it"
    interp = OfflinePlanner().interpret(text, blind)
    assert interp.program is not None and interp.set_downs[-1].name == "Can"
    run = world.run(interp.program)
    assert run.ok
    memory = PlanMemory()
    memory.remember(text, interp)
    summarizer = OfflineSummarizer(memory)
    infos = [r.info for r in run.results]
    sd = interp.set_downs[-1]
    ended = infos[sd.call]["position"]
    off = math.hypot(ended[0] - sd.at[0], ended[1] - sd.at[1])
    summary = summarizer.summarize(text, interp.program, {"ok": True, "failed_index": None, "infos": infos})
    assert summary.startswith("The program ran, but not as planned") == (off > summarizer.tolerance), summary
    knocked = [dict(x) for x in infos]
    knocked[sd.call]["position"] = [sd.at[0], sd.at[1] + 0.10, ended[2]]
    summary = summarizer.summarize(text, interp.program, {"ok": True, "failed_index": None, "infos": knocked})
    assert summary.startswith("The program ran, but not as planned: Can ended 10 cm from where I set it down"), \
        summary
    # where it stays, the summary says done
    world = World("objects")
    interp = OfflinePlanner().interpret("put the apple on the can", world.get_info())
    run = world.run(interp.program)
    memory.remember("put the apple on the can", interp)
    outcome = {"ok": run.ok, "failed_index": run.failed_index, "infos": [r.info for r in run.results]}
    assert OfflineSummarizer(memory).summarize("put the apple on the can", interp.program, outcome).startswith("Done")
