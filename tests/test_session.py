import pytest
from agent_fakes import GOOD, FakeLibrary, FakeWorld, prog

from skillcomposer.agent.coder import LLMCoder
from skillcomposer.agent.documenter import LLMDocumenter
from skillcomposer.agent.evaluator import LLMEvaluator
from skillcomposer.agent.summarizer import LLMSummarizer
from skillcomposer.config import Config, ConfigError, LoopSettings
from skillcomposer.core.roles import Roles
from skillcomposer.llm.base import LLMError
from skillcomposer.llm.fake import FakeChatModel
from skillcomposer.session import Session

OK = {"ok": True, "feedback": ""}


def session(coder_script, *, evaluator=True, learning=True, dry_run=True, world=None, summaries=None,
            library=None, verdicts=None):
    coder = FakeChatModel(list(coder_script))
    ev = FakeChatModel(list(verdicts or [OK] * 20))
    summ = FakeChatModel(list(summaries or [{"summary": "Done."}] * 10))
    doc = FakeChatModel([{"name": "pick and place", "description": "Pick an object and put it on another.",
                          "params": {}}] * 5)
    roles = Roles(LLMCoder(coder), LLMEvaluator(ev), LLMDocumenter(doc), LLMSummarizer(summ))
    cfg = Config(loop=LoopSettings(evaluator=evaluator, learning=learning, dry_run=dry_run))
    s = Session(cfg, library if library is not None else FakeLibrary(), roles=roles,
                world=world or FakeWorld(), world_factory=lambda scene, seed: FakeWorld())
    return s, coder


def test_handle_runs_accepted_program_in_the_world_and_learns():
    s, _ = session([GOOD])
    events, steps = [], []
    res = s.handle("put Cube1 on Cube2", on_event=events.append, on_step=lambda: steps.append(1))
    assert res.accepted and res.executed and res.error is None and res.attempts == 1
    assert [c.function for c in s.world.executed] == ["grasp_object", "move_to_object", "release_object"]
    assert steps  # frames for the UI
    assert res.world["objects"]["Cube1"]["position"] == pytest.approx([0.1, 0.5, 0.85])  # on Cube2
    assert res.summary == "Done."
    assert [e.stage for e in events] == ["writing", "evaluating", "validating", "dry_run", "executing",
                                         "learning", "done"]
    assert len(s.library.entries) == 1 and s.library.entries[0][2] == "objects"
    line = res.to_json()
    assert set(line) >= {"prompt", "accepted", "attempts", "program", "expanded", "skills_used", "summary",
                         "error", "timings", "world"}
    assert line["expanded"][0]["args"]["lift_height"] is not None
    t = line["timings"]
    assert t["total_s"] >= t["to_accept_s"] >= 0 and {"llm_wait_s", "own_s", "execute_s"} <= set(t)
    assert s.history[-1].prompt == "put Cube1 on Cube2" and s.history[-1].program == res.program


def test_learned_macro_is_offered_and_its_use_recorded():
    s, coder = session([GOOD, GOOD, prog(("fake_pick_and_place", {"obj": "Cube1"}))])
    s.handle("put Cube1 on Cube2")
    res2 = s.handle("put Cube1 on Cube2 again")
    assert res2.learned == ["fake_pick_and_place"]
    assert "fake_pick_and_place" in s.store
    res3 = s.handle("and once more")
    assert res3.accepted and res3.skills_used == ["fake_pick_and_place"]
    assert [c.function for c in res3.expanded] == ["grasp_object", "move_to_object", "release_object"]
    assert s.library.uses == [["fake_pick_and_place"]]
    assert "Learned skills" in coder.calls[2]["messages"][1]["content"]  # the coder saw the macro
    assert "fake_pick_and_place(obj)" in coder.calls[2]["messages"][1]["content"]


def test_learning_off_adds_nothing_and_hides_macros():
    lib = FakeLibrary()
    s, _ = session([GOOD], learning=False, library=lib)
    res = s.handle("put Cube1 on Cube2")
    assert res.accepted and lib.entries == [] and lib.relearned == 0
    assert s.store.macros() == []


def test_rejected_prompt_executes_nothing_and_is_not_learned():
    bad = prog(("grasp_object", {"name": "Ghost"}))
    world = FakeWorld()
    before = world.state()
    s, _ = session([bad] * 5, world=world)
    res = s.handle("grab the ghost")
    assert not res.accepted and not res.executed and res.attempts == 2  # the lenient default stops a repeat
    assert res.error.startswith("no progress") and "Ghost" in res.error
    assert world.executed == [] and res.world == before and s.library.entries == []
    assert s.undo() is False  # nothing ran, nothing to undo


def test_refusal_is_reported_as_the_reply():
    s, _ = session([{"program": [], "question": "Which cube?"}])
    res = s.handle("grab the cube")
    assert not res.accepted and res.refusal == "Which cube?" and res.summary == "Which cube?"
    assert res.attempts == 1 and s.world.executed == []


def test_real_world_failure_reports_where_and_is_not_learned():
    world = FakeWorld(fails={"Cube1": "the gripper closed on nothing"})
    s, _ = session([GOOD], dry_run=False, world=world)
    res = s.handle("put Cube1 on Cube2")
    assert not res.accepted and res.executed and res.failed_step == 0
    assert "failed in the real world at step 1, grasp_object(name='Cube1'" in res.error
    assert "the gripper closed on nothing" in res.error
    assert s.library.entries == []


def test_undo_restores_the_snapshot_before_the_program():
    s, _ = session([GOOD])
    before = s.world.state()
    s.handle("put Cube1 on Cube2")
    assert s.world.state() != before
    assert s.undo() is True
    assert s.world.state() == before and s.history == []
    assert s.undo() is False


def test_reset_same_and_new_scene():
    s, _ = session([GOOD])
    before = s.world.state()
    s.handle("put Cube1 on Cube2")
    s.reset()
    assert s.world.state() == before and s.history == [] and s.undo() is False
    old = s.world
    s.reset("feeding")
    assert s.scene == "feeding" and s.world is not old
    with pytest.raises(ConfigError, match="unknown scene 'kitchen'"):
        s.reset("kitchen")


def test_llm_error_leaves_world_unchanged():
    world = FakeWorld()
    before = world.state()
    s, _ = session([LLMError("cannot reach LLM endpoint http://h/v1: start it", endpoint="http://h/v1")],
                   world=world)
    res = s.handle("put Cube1 on Cube2")
    assert not res.accepted and res.llm_error and res.error.startswith("cannot reach LLM endpoint")
    assert world.state() == before and world.executed == [] and world.forks == 0


def test_summarizer_garbage_falls_back_to_a_plain_sentence():
    s, _ = session([GOOD], summaries=["<<<not json>>>"])
    res = s.handle("put Cube1 on Cube2")
    assert res.accepted and res.summary.startswith("Ran 3 calls")


def test_empty_prompt():
    s, coder = session([])
    res = s.handle("   ")
    assert not res.accepted and "empty" in res.error and coder.calls == []


def test_sessions_share_nothing():
    a, _ = session([GOOD])
    b, _ = session([GOOD])
    a.handle("put Cube1 on Cube2")
    assert b.world.executed == [] and b.history == [] and a.primitives is not b.primitives


# ---- with the real World and SkillLibrary (the chat model is still scripted) ---------------------------------

def test_real_world_and_library_learn_and_undo(tmp_path):
    from skillcomposer.sim import predicates
    from skillcomposer.skills.library import SkillLibrary

    def pick_place(a, b):
        return prog(("grasp_object", {"name": a}), ("move_to_object", {"name": b}), ("release_object", {}))

    coder = FakeChatModel([pick_place("Cube3", "Cube1"), pick_place("Apple", "Cube2")])
    other = FakeChatModel([OK, OK, "{}", "{}", "{}", "{}", "{}", "{}"])
    roles = Roles(LLMCoder(coder), LLMEvaluator(other), LLMDocumenter(other), LLMSummarizer(other))
    lib = SkillLibrary(tmp_path / "lib.db")
    s = Session(Config(), lib, roles=roles)
    start = s.world.state()
    r1 = s.handle("put the small green cube on the red cube")
    assert r1.accepted, r1.error
    assert predicates.on(s.world.state(), "Cube3", "Cube1")
    r2 = s.handle("put the apple on the blue cube")
    assert r2.accepted and r2.learned, (r2.error, r2.notes)  # two pick-and-places make a macro
    assert [e.prompt for e in lib.corpus()] == ["put the small green cube on the red cube",
                                                "put the apple on the blue cube"]
    assert s.store.macros() and SkillLibrary(tmp_path / "lib.db").macros()  # persisted
    assert s.undo() and s.undo()
    assert s.world.state() == start


def test_an_objection_the_program_ran_despite_is_in_the_reply():
    wrong = {"ok": False, "feedback": "Cube1 does not exist."}
    s, _ = session([GOOD], verdicts=[wrong])
    res = s.handle("put Cube1 on Cube2")
    assert res.accepted and res.executed and res.attempts == 1
    line = res.to_json()
    assert len(line["notes"]) == 1 and "Cube1 does not exist" in line["notes"][0]
