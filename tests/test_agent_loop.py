from agent_fakes import GOOD, FakeWorld, prog

from skillcomposer.agent.coder import LLMCoder
from skillcomposer.agent.documenter import LLMDocumenter
from skillcomposer.agent.evaluator import LLMEvaluator
from skillcomposer.agent.loop import Checks, GenerateTestLoop
from skillcomposer.agent.summarizer import LLMSummarizer
from skillcomposer.config import LoopSettings, apply_variant
from skillcomposer.core.roles import Roles, Turn
from skillcomposer.llm.base import LLMError
from skillcomposer.llm.fake import FakeChatModel
from skillcomposer.program.schemas import SchemaStore

CHECKS = Checks()  # the real validator and expander
OK = {"ok": True, "feedback": ""}


def make(coder_script, eval_script=(), **loop):
    coder_model = FakeChatModel(list(coder_script))
    eval_model = FakeChatModel(list(eval_script))
    roles = Roles(LLMCoder(coder_model), LLMEvaluator(eval_model), LLMDocumenter(eval_model),
                  LLMSummarizer(eval_model))
    settings = LoopSettings(**{"evaluator": True, "dry_run": True, **loop})
    return GenerateTestLoop(roles, settings, CHECKS), coder_model, eval_model


def run(loop, world=None, events=None, history=None):
    world = world or FakeWorld()
    return loop.run("stack Cube1 on Cube2", world, SchemaStore(), history or [],
                    (events.append if events is not None else None)), world


def last_user(model_call):
    return model_call["messages"][-1]["content"]


def test_accepts_first_good_program_and_runs_nothing_in_the_real_world():
    loop, _, _ = make([GOOD], [OK])
    events = []
    out, world = run(loop, events=events)
    assert out.accepted and len(out.attempts) == 1
    assert [c.function for c in out.program] == ["grasp_object", "move_to_object", "release_object"]
    assert [c.function for c in out.expanded] == [c.function for c in out.program]
    assert out.expanded[0].args["lift_height"] is not None  # defaults filled by the real expander
    assert world.executed == [] and world.forks == 1  # the dry run used a fork
    assert [e.stage for e in events] == ["writing", "evaluating", "validating", "dry_run"]
    assert str(events[1]) == "evaluating (try 1 of 5)"
    assert out.usage.prompt_tokens == 20  # coder + evaluator, 10 each


def test_revises_on_evaluator_feedback():
    bad = prog(("grasp_object", {"name": "Cube2"}), ("move_to_object", {"name": "Cube1"}), ("release_object", {}))
    loop, coder, _ = make([bad, GOOD], [{"ok": False, "feedback": "you stacked them the wrong way round"}, OK])
    out, _ = run(loop)
    assert out.accepted and len(out.attempts) == 2
    assert out.attempts[0].verdict["ok"] is False
    second = coder.calls[1]["messages"]
    assert second[-2]["role"] == "assistant"  # the previous answer is shown back
    assert "wrong way round" in second[-1]["content"] and "attempt 1 of 5" in second[-1]["content"]


def test_revises_on_validator_findings():
    bad = prog(("grasp_object", {"name": "Cube9"}))
    loop, coder, _ = make([bad, GOOD], [OK, OK])
    out, _ = run(loop)
    assert out.accepted and len(out.attempts) == 2
    assert len(out.attempts[0].problems) == 1 and out.attempts[0].problems[0].startswith("call 1 (grasp_object)")
    assert "Cube9" in out.attempts[0].problems[0] and "Cube9" in last_user(coder.calls[1])


def test_revises_on_dry_run_failure():
    world = FakeWorld(fails={"Cube1": "the gripper closed on nothing"})
    other = prog(("grasp_object", {"name": "Sphere1"}), ("release_object", {}))
    loop, coder, _ = make([GOOD, other], [OK, OK])
    out, _ = run(loop, world=world)
    assert out.accepted and len(out.attempts) == 2
    dr = out.attempts[0].dry_run
    assert dr["ok"] is False and dr["failed_index"] == 0 and dr["kind"] == "grasp_missed"
    fb = last_user(coder.calls[1])
    assert "step 1, grasp_object(name='Cube1'" in fb and "failed: the gripper closed on nothing" in fb
    assert world.executed == []


def test_revises_on_unreadable_answer():
    loop, _, _ = make(["I would pick up the cube", GOOD], [OK])
    out, _ = run(loop)
    assert out.accepted and out.attempts[0].parse_error
    assert "could not be read as a program" in out.attempts[0].feedback


def test_gives_up_after_five_and_nothing_executes():
    bad = prog(("grasp_object", {"name": "Ghost"}))
    loop, coder, _ = make([bad] * 5, [OK] * 5, evaluator_policy="strict")  # the paper's loop uses every try
    world = FakeWorld()
    out, _ = run(loop, world=world)
    assert not out.accepted and out.program is None and len(out.attempts) == 5
    assert "no acceptable program after 5 tries" in out.error and "Ghost" in out.error
    assert world.executed == [] and len(coder.calls) == 5


def test_refusal_stops_at_once():
    loop, coder, ev = make([{"program": [], "question": "Which cube do you mean?"}])
    out, _ = run(loop)
    assert not out.accepted and out.refusal == "Which cube do you mean?"
    assert len(out.attempts) == 1 and len(coder.calls) == 1 and ev.calls == []


def test_llm_error_stops_with_its_message():
    err = LLMError("cannot reach LLM endpoint http://x/v1: start the server", endpoint="http://x/v1")
    loop, _, _ = make([err])
    events = []
    out, world = run(loop, events=events)
    assert not out.accepted and out.llm_error and out.error.startswith("cannot reach")
    assert events[-1].stage == "error" and world.forks == 0


def test_variants_switch_stages():
    stages = {}
    for variant in ("coder", "coder+eval", "coder+stitch", "full"):
        settings = apply_variant(LoopSettings(), variant)
        loop, _, ev = make([GOOD], [OK] if settings.evaluator else [], evaluator=settings.evaluator)
        events = []
        out, _ = run(loop, events=events)
        assert out.accepted
        stages[variant] = [e.stage for e in events]
        assert (len(ev.calls) == 1) == settings.evaluator
    assert stages["coder"] == stages["coder+stitch"] == ["writing", "validating", "dry_run"]
    assert stages["coder+eval"] == stages["full"] == ["writing", "evaluating", "validating", "dry_run"]


def test_dry_run_off_skips_the_fork():
    world = FakeWorld(fails={"Cube1": "missed"})
    loop, _, _ = make([GOOD], [OK], dry_run=False)
    out, _ = run(loop, world=world)
    assert out.accepted and world.forks == 0 and out.attempts[0].dry_run is None


def test_trace_has_messages_text_and_timings():
    loop, _, _ = make([GOOD], [OK])
    out, _ = run(loop, history=[Turn("pick up the sphere", None, "nothing ran")])
    t = out.attempts[0].to_json()
    assert t["raw_text"] and t["program"][0]["function"] == "grasp_object"
    assert t["tokens"] == {"prompt": 20, "completion": 10}
    assert t["llm_seconds"] >= 0 and t["own_seconds"] >= 0
    user = t["messages"][1]["content"]
    assert "pick up the sphere" in user and "Cube1" in user  # history and scene reach the coder
    assert "grasp_object(" in t["messages"][0]["content"]  # function schemas too


def test_tool_call_answers_are_programs_too():
    from skillcomposer.llm.base import ChatReply

    calls = [{"id": "1", "type": "function", "function": {"name": "grasp_object", "arguments": '{"name": "Cube9"}'}}]
    good = [{"id": "2", "type": "function", "function": {"name": "grasp_object", "arguments": '{"name": "Cube1"}'}}]
    loop, coder, _ = make([ChatReply("", tool_calls=calls), ChatReply("", tool_calls=good)], [OK, OK])
    out, _ = run(loop)
    assert out.accepted and len(out.attempts) == 2 and out.program[0].args["name"] == "Cube1"
    assert "Cube9" in coder.calls[1]["messages"][-2]["content"]  # the previous tool calls are shown back


# ---- the evaluator policy (agent/objections.py) --------------------------------------------------------------

WRONG = {"ok": False, "feedback": "There is no object named Cube1 in the scene."}
PICKY = {"ok": False, "feedback": "It should stack them more gently."}  # a premise no check can settle


def test_lenient_dismisses_an_objection_the_validator_disproved():
    loop, coder, _ = make([GOOD], [WRONG])
    out, world = run(loop)
    assert out.accepted and len(out.attempts) == 1 and len(coder.calls) == 1
    assert out.attempts[0].objection["decision"] == "dismissed"
    assert out.notes and "There is no object named Cube1" in out.notes[0] and "dismissed" in out.notes[0]
    assert world.executed == []  # the loop only dry-runs; execution is the session's


def test_strict_keeps_the_papers_blocking_evaluator():
    loop, coder, _ = make([GOOD, GOOD, GOOD], [WRONG] * 3, evaluator_policy="strict", max_attempts=3)
    out, _ = run(loop)
    assert not out.accepted and len(out.attempts) == 3 and len(coder.calls) == 3
    assert "no acceptable program after 3 tries" in out.error and "Cube1" in out.error
    assert all(a.objection["decision"] == "blocked" and a.problems == [] for a in out.attempts)


def test_lenient_sends_an_unsettled_objection_back_once_then_runs_the_same_program():
    loop, coder, ev = make([GOOD, GOOD], [PICKY])
    out, _ = run(loop)
    assert out.accepted and len(out.attempts) == 2
    assert out.attempts[0].objection["decision"] == "sent_back"
    assert "more gently" in last_user(coder.calls[1])
    assert len(ev.calls) == 1  # the identical program is not judged again
    assert out.attempts[1].objection["decision"] == "overruled" and "more gently" in out.notes[0]


def test_lenient_second_objection_to_a_new_checked_program_does_not_block():
    other = prog(("grasp_object", {"name": "Cube1"}), ("move_to_object", {"name": "Sphere1"}), ("release_object", {}))
    loop, _, _ = make([GOOD, other], [PICKY, PICKY])
    out, _ = run(loop)
    assert out.accepted and len(out.attempts) == 2 and out.program[1].args["name"] == "Sphere1"
    assert [a.objection["decision"] for a in out.attempts] == ["sent_back", "overruled"]


def test_lenient_objection_with_failing_checks_sends_both_findings_back():
    bad = prog(("grasp_object", {"name": "Ghost"}))
    loop, coder, _ = make([bad, GOOD], [PICKY, OK])
    out, _ = run(loop)
    assert out.accepted and len(out.attempts) == 2
    fb = last_user(coder.calls[1])
    assert "Ghost" in fb and "more gently" in fb


def test_lenient_stops_a_coder_that_repeats_a_failing_program():
    bad = prog(("grasp_object", {"name": "Ghost"}))
    events = []
    loop, coder, _ = make([bad, bad, bad], [OK, OK, OK])
    out, _ = run(loop, events=events)
    assert not out.accepted and len(out.attempts) == 2 and len(coder.calls) == 2
    assert out.error.startswith("no progress: try 2 wrote the same program as try 1") and "Ghost" in out.error
    assert out.attempts[-1].stop == out.error and events[-1].stage == "error"


def test_lenient_stops_a_repeated_unreadable_answer_too():
    loop, coder, _ = make(["I would pick up the cube", "I would  pick up the cube"])
    out, _ = run(loop)
    assert not out.accepted and len(coder.calls) == 2 and out.error.startswith("no progress")


def test_trace_says_which_output_mode_each_role_used():
    loop, _, _ = make([GOOD], [OK])
    out, _ = run(loop)
    assert out.attempts[0].to_json()["modes"] == {"coder": "json_schema", "evaluator": "json_schema"}
