"""The LLM-backed coder, evaluator, documenter and summarizer over a scripted chat model."""

import json

from skillcomposer.agent.coder import LLMCoder
from skillcomposer.agent.context import program_json_schema, scene_text
from skillcomposer.agent.documenter import LLMDocumenter, clean_name
from skillcomposer.agent.evaluator import LLMEvaluator
from skillcomposer.agent.jsonreply import first_json_object
from skillcomposer.agent.summarizer import LLMSummarizer
from skillcomposer.core.roles import CoderRequest, DocExample, DocRequest, EvalRequest, Turn
from skillcomposer.llm.base import LLMError
from skillcomposer.llm.fake import FakeChatModel
from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import FunctionSchema, MacroDef, Param, SchemaStore

INFO = {"objects": [{"name": "Cube1", "position": [0.1, 0.5, 0.8], "size": [0.05] * 3, "color": "green",
                     "shape": "cube", "size_class": "large", "categories": ["toy"], "resting_on": "Table"}],
        "gripper": {"position": [0, 0.4, 1.0], "open": True, "holding": None},
        "person": {"mouth": [0.0, -0.3, 1.1]}}
PROGRAM = [Call("grasp_object", {"name": "Cube1"})]


def test_coder_sends_schemas_scene_history_and_constrains_names():
    m = FakeChatModel([{"program": [{"function": "grasp_object", "args": {"name": "Cube1"}}]}])
    req = CoderRequest("Grab the green cube", INFO, SchemaStore(), history=[Turn("hello", None, "nothing ran")])
    reply = LLMCoder(m).write(req)
    assert reply.refusal is None and reply.usage.prompt_tokens == 10 and len(reply.messages) == 2
    sys_msg, user_msg = reply.messages[0]["content"], reply.messages[1]["content"]
    assert "move_to_position(" in sys_msg and "x is the user's right" in sys_msg
    assert "Cube1: large green cube (toy)" in user_msg and "mouth" in user_msg and "User: hello" in user_msg
    schema = m.calls[0]["json_schema"]
    grasp = next(v for v in schema["properties"]["program"]["items"]["anyOf"]
                 if v["properties"]["function"]["const"] == "grasp_object")
    assert grasp["properties"]["args"]["properties"]["name"] == {"enum": ["Cube1"]}
    move = next(v for v in schema["properties"]["program"]["items"]["anyOf"]
                if v["properties"]["function"]["const"] == "move_to_object")
    assert move["properties"]["args"]["properties"]["name"] == {"enum": ["Cube1", "mouth"]}
    assert m.calls[0]["tools"][0]["type"] == "function"


def test_coder_revision_shows_previous_answer_and_feedback():
    m = FakeChatModel(["{}"])
    req = CoderRequest("Grab it", INFO, SchemaStore(), feedback=["old problem", "problem A", "problem B"],
                       attempt=4, previous_text='{"program": []}')
    reply = LLMCoder(m, max_attempts=5).write(req)
    assert reply.messages[-2] == {"role": "assistant", "content": '{"program": []}'}
    last = reply.messages[-1]["content"]
    assert "attempt 3 of 5" in last and "problem A" in last and "problem B" in last and "old problem" not in last


def test_coder_refusal_is_the_question():
    m = FakeChatModel([{"program": [], "question": "Which cube?"}])
    assert LLMCoder(m).write(CoderRequest("Grab the cube", INFO, SchemaStore())).refusal == "Which cube?"


def test_evaluator_verdicts():
    ev = LLMEvaluator(FakeChatModel([{"ok": False, "feedback": "wrong cube"}, {"ok": True, "feedback": ""},
                                     "nonsense", {"ok": False}]))
    req = EvalRequest("Grab the cube", PROGRAM, INFO, SchemaStore())
    v = ev.judge(req)
    assert (v.ok, v.feedback) == (False, "wrong cube") and "grasp_object(name='Cube1')" in ev.model.calls[0][
        "messages"][1]["content"]
    assert ev.judge(req).ok is True
    unreadable = ev.judge(req)
    assert unreadable.ok is True and "unreadable" in unreadable.feedback and unreadable.raw == "nonsense"
    assert ev.judge(req).feedback  # a bare "no" still gives the coder something to act on


def draft():
    body = (Call("grasp_object", {"name": ParamRef("a")}), Call("move_to_object", {"name": ParamRef("b")}),
            Call("release_object", {}))
    return FunctionSchema("macro_0", "draft", (Param("a", "string", required=True),
                                                Param("b", "string", required=True)), "macro", MacroDef(body))


def test_documenter_cleans_names_and_falls_back():
    doc = LLMDocumenter(FakeChatModel([
        {"name": "Place Object On-Top", "description": "Put a on b.", "params": {"a": "the object", "z": "x"}},
        {"name": "taken_name", "description": "", "params": {}},
        "garbage"]))
    req = DocRequest(draft(), [DocExample("put Cube1 on Cube2", [])], {"taken_name"})
    d = doc.document(req)
    assert (d.name, d.description, d.param_descriptions) == ("place_object_on_top", "Put a on b.",
                                                             {"a": "the object"})
    assert "<a>" in doc.model.calls[0]["messages"][1]["content"]
    d2 = doc.document(req)
    assert (d2.name, d2.description) == ("macro_0", "draft")
    assert doc.document(req).name == "macro_0"
    assert clean_name("9lives", set()) is None and clean_name("  pick-up  ", set()) == "pick_up"


def test_summarizer_and_its_fallbacks():
    s = LLMSummarizer(FakeChatModel([{"summary": "  Picked up\nthe cube. "}, "junk",
                                     LLMError("down", endpoint="e")]))
    assert s.summarize("Grab", PROGRAM, {"ok": True}) == "Picked up the cube."
    assert s.summarize("Grab", PROGRAM, {"ok": True}).startswith("Ran 1 call")
    failed = s.summarize("Grab", PROGRAM, {"ok": False, "failed_index": 0, "function": "grasp_object(...)",
                                           "reason": "missed"})
    assert failed == "Stopped at step 1 (grasp_object(...)): missed."


def test_first_json_object_reads_prose_and_fences_without_cutting():
    assert first_json_object('Sure! ```json\n{"ok": true}\n```') == {"ok": True}
    assert first_json_object('{"a": 1} and {"b": 2}') == {"a": 1}  # the first complete object
    assert first_json_object("no json here") is None
    assert first_json_object('[1, 2] then {"x": {"y": 1}}') == {"x": {"y": 1}}


def test_schema_without_scene_leaves_names_free_and_scene_text_is_compact():
    schema = program_json_schema(SchemaStore())
    items = schema["properties"]["program"]["items"]["anyOf"]
    grasp = next(v for v in items if v["properties"]["function"]["const"] == "grasp_object")
    assert grasp["properties"]["args"]["properties"]["name"] == {"type": "string"}
    json.dumps(schema)  # JSON-able as sent
    text = scene_text(INFO)
    assert "Gripper at 0,0.4,1, open, holding nothing" in text
    assert "The user's mouth (target name 'mouth') is at 0,-0.3,1.1" in text


def _macro(name: str, description: str, target: str) -> FunctionSchema:
    body = (Call("grasp_object", {"name": ParamRef("name")}), Call("move_to_object", {"name": target}),
            Call("release_object", {}))
    return FunctionSchema(name, description, (Param("name", "string", required=True),), "macro", MacroDef(body))


def test_coder_sees_only_the_most_relevant_macros_when_the_library_exceeds_the_budget():
    from skillcomposer.skills.retrieval import RetrievalConfig

    fillers = [_macro(f"stack_thing_{i}", f"Stack a thing on Cube{i}", f"Cube{i}") for i in range(11)]
    plate = _macro("place_object_on_plate", "Pick an object up and put it on the plate", "Plate")
    store = SchemaStore().with_macros(fillers + [plate])
    m = FakeChatModel(["{}"])
    LLMCoder(m, retrieval=RetrievalConfig(budget=3)).write(CoderRequest("Put the peach on the plate", INFO, store))
    shown = [t["function"]["name"] for t in m.calls[0]["tools"]]
    assert "place_object_on_plate" in shown
    assert len([n for n in shown if n not in SchemaStore()]) == 3
    assert "place_object_on_plate(" in m.calls[0]["messages"][1]["content"]  # skills follow the stable part


def test_coder_sees_every_macro_when_they_fit():
    store = SchemaStore().with_macros([_macro(f"m{i}", "x", "Cube1") for i in range(4)])
    m = FakeChatModel(["{}"])
    LLMCoder(m).write(CoderRequest("anything", INFO, store))
    assert len(m.calls[0]["tools"]) == len(store)


def test_the_stable_prefix_is_byte_identical_across_calls():
    """The system message (role, frame, primitives) does not change with the request, scene, conversation, try
    or library, and a revision repeats the first call's messages as its prefix: a server's prefix cache keeps
    them."""
    other_info = {"objects": [{"name": "Banana7", "position": [0.3, 0.1, 0.8], "size": [0.1, 0.03, 0.03]}]}
    library = SchemaStore().with_macros([_macro("place_object_on_plate", "Put it on the plate.", "Plate")])
    m = FakeChatModel(["{}"] * 4)
    coder = LLMCoder(m)
    coder.write(CoderRequest("Grab the green cube", INFO, SchemaStore()))
    coder.write(CoderRequest("Put the banana on the plate", other_info, library,
                             history=[Turn("hello", PROGRAM, "picked it up")]))
    coder.write(CoderRequest("Grab the green cube", INFO, SchemaStore(), feedback=["no such thing"], attempt=2,
                             previous_text='{"program": []}'))
    first, with_library, revision = (c["messages"] for c in m.calls[:3])
    assert first[0] == with_library[0] == revision[0]
    assert revision[:2] == first  # the revision only appends
    assert "place_object_on_plate(" not in with_library[0]["content"]
    assert "place_object_on_plate(" in with_library[1]["content"]

    ev_model = FakeChatModel([{"ok": True, "feedback": ""}] * 2)
    ev = LLMEvaluator(ev_model)
    ev.judge(EvalRequest("Grab the green cube", PROGRAM, INFO, SchemaStore()))
    ev.judge(EvalRequest("Put the banana on the plate", [Call("move_to_position", {"x": 0.1, "y": 0, "z": 1})],
                         other_info, library))
    a, b = (c["messages"] for c in ev_model.calls)
    assert a[0] == b[0]
    # the evaluator hears only of the functions the program calls
    assert "grasp_object(" in a[1]["content"] and "move_to_position(" not in a[1]["content"]
    assert "move_to_position(" in b[1]["content"] and "grasp_object(" not in b[1]["content"]


def test_the_coders_schema_admits_shown_skills_with_their_own_argument_names():
    store = SchemaStore().with_macros([_macro("place_object_on_plate", "Put it on the plate.", "Plate")])
    m = FakeChatModel(["{}"])
    LLMCoder(m).write(CoderRequest("Put the cube on the plate", INFO, store))
    variants = {v["properties"]["function"]["const"]: v["properties"]["args"]
                for v in m.calls[0]["json_schema"]["properties"]["program"]["items"]["anyOf"]}
    assert set(variants) == {s.name for s in store}
    macro = variants["place_object_on_plate"]
    assert macro["required"] == ["name"] and macro["additionalProperties"] is False
    # the parameter feeds grasp_object's name: held to the scene's object names like the primitive's
    assert macro["properties"] == {"name": {"enum": ["Cube1"]}}
    assert variants["release_object"]["additionalProperties"] is False
