"""A participant's way through a study, on fake sessions (no physics): the steps in counterbalanced order, the
log of each task, the predicate deciding success, one library per condition, questionnaire checks."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from test_study_study import GOOD

from skillcomposer.config import Config
from skillcomposer.study.runner import ParticipantRun, check_answers, questionnaire_items
from skillcomposer.study.store import StudyStore
from skillcomposer.study.study import parse_study


class FakeWorld:
    def __init__(self, scene):
        import threading

        self.scene = scene
        self.lock = threading.RLock()
        self.plate = False

    def state(self):
        return {"scene": self.scene, "plate": self.plate}

    def get_info(self):
        return {"objects": []}


class FakeSession:
    def __init__(self, config, library):
        self.config, self.library, self.world = config, library, FakeWorld(config.scene)


def fake_score(prompt_id, s0, s1, info, calls):
    return SimpleNamespace(ok=bool(s1["plate"]), why="on plate" if s1["plate"] else "not on plate")


@pytest.fixture
def run(tmp_path, monkeypatch):
    import skillcomposer.study.runner as sr

    monkeypatch.setattr(sr, "score", fake_score)  # the runner's own binding of bench.tasks.score
    store = StudyStore(tmp_path / "study.db")
    libs = []
    r = ParticipantRun(parse_study(GOOD), store, "P2", Config(), FakeSession, lambda p, c: libs.append((p, c)) or libs[-1])
    r.libs = libs
    return r


def res(prompt, accepted=True):
    return SimpleNamespace(prompt=prompt, program=None, expanded=None, accepted=accepted, executed=False,
                           error=None if accepted else "failed", refusal=None, summary="s", failed_step=None)


def test_steps_follow_the_latin_square(run):
    assert run.order == ["B", "A"]  # participant 2 gets the second row
    kinds = [(s.kind, s.condition, s.task.id if s.task else None, s.practice) for s in run.steps]
    assert kinds == [("task", "B", "practice", True), ("task", "B", "peach", False), ("questionnaire", "B", None, False),
                     ("task", "A", "peach", False), ("questionnaire", "A", None, False), ("end", None, None, False)]
    assert run.condition_label() == "Practice" and "B" not in run.progress()


def test_tasks_are_logged_and_scored(run):
    s = run.start_task()
    assert s.config.scene == "bananas" and s.config.loop.variant == "full"
    run.prompt_sent()
    run.record_turn(res("Grab a banana"))
    assert run.finish_task("done") == (True, None)  # no check: done is success
    s = run.start_task()
    assert s.config.scene == "feeding" and s.library is run.libs[0]  # practice and task share condition B's library
    assert run.libs == [("P2", "B")]
    run.prompt_sent()
    run.record_turn(res("Put the peach on the plate", accepted=False))
    s.world.plate = True
    assert run.finish_task("done") == (True, "on plate")
    assert run.step.kind == "questionnaire"
    with pytest.raises(RuntimeError, match="not a task"):
        run.start_task()
    run.submit_answers({**{f"sus{i}": 3 for i in range(1, 11)}, "easy": 7})
    s = run.start_task()
    assert s.config.loop.variant == "coder" and s.library == ("P2", "A")  # a new library for condition A
    assert run.finish_task("done") == (False, "not on plate")  # pressing Done does not make a failure a success
    rows = run.store.tasks("P2")
    assert [(r["condition"], r["task"], r["n_prompts"], r["success"], r["check_ok"]) for r in rows] == [
        ("B", "practice", 1, 1, None), ("B", "peach", 1, 1, 1), ("A", "peach", 0, 0, 0)]
    assert rows[2]["started"] is None


def test_giving_up_is_never_a_success(run):
    run.start_task()
    run.finish_task("done")
    s = run.start_task()
    s.world.plate = True
    assert run.finish_task("gave_up") == (False, "on plate")
    assert run.store.tasks()[-1]["ending"] == "gave_up"


def test_questionnaire_answers_are_checked(run):
    study = run.study
    assert questionnaire_items(study) == [f"sus{i}" for i in range(1, 11)] + ["easy"]
    full = {**{f"sus{i}": 2 for i in range(1, 11)}, "easy": "5"}
    assert check_answers(study, full)["easy"] == 5
    with pytest.raises(ValueError, match="has no answer yet"):
        check_answers(study, {**full, "sus3": None})
    with pytest.raises(ValueError, match="1-5 scale"):
        check_answers(study, {**full, "sus3": 6})
    with pytest.raises(ValueError, match="1-7 scale"):
        check_answers(study, {**full, "easy": 8})


def test_a_returning_participant_resumes(run, tmp_path):
    run.start_task()
    run.finish_task("done")
    run.start_task()
    run.finish_task("gave_up")
    again = ParticipantRun(run.study, run.store, "P2", Config(), FakeSession, lambda p, c: None)
    assert again.order == run.order and again.index == 2 and again.step.kind == "questionnaire"
    again.submit_answers({**{f"sus{i}": 3 for i in range(1, 11)}, "easy": 7})
    third = ParticipantRun(run.study, run.store, "P2", Config(), FakeSession, lambda p, c: None)
    assert (third.step.kind, third.step.condition) == ("task", "A")
