"""The evaluator policy end to end through the real HTTP path: Session -> OpenAI backend -> a local fake
OpenAI-compatible server (tests/http_fakes.py) that plays a scripted coder and evaluator, with the real World,
validator and dry run. The fake answers by role, read from the system message."""

import json

import pytest
from http_fakes import FakeOpenAIServer, completion

pytest.importorskip("skillcomposer.sim.world", reason="sim.world (World) has not landed yet")

from skillcomposer.config import load_config
from skillcomposer.session import Session

RIGHT = {"program": [{"function": "grasp_object", "args": {"name": "Cube3"}}]}
WRONG = {"program": [{"function": "grasp_object", "args": {"name": "Cube9"}}]}


def scripted(coder_answer, objection):
    """A handler: the coder always gives `coder_answer`, the evaluator always objects with `objection`."""
    def handler(body):
        system = body["messages"][0]["content"]
        if system.startswith("You write programs"):
            return 200, completion(json.dumps(coder_answer))
        if system.startswith("You check robot programs"):
            return 200, completion(json.dumps({"ok": False, "feedback": objection}))
        if system.startswith("You tell a user"):
            return 200, completion(json.dumps({"summary": "The robot picked up the green cube."}))
        return 200, completion(json.dumps({"name": "skill", "description": "A skill.", "params": {}}))
    return handler


def session(url, tmp_path, **flags):
    cfg = load_config({"llm": "openai", "base_url": url, "model": "fake-model", "max_retries": 0, "timeout": 30,
                       "db": str(tmp_path / "lib.db"), "scene": "objects", **flags}, env={})
    return Session(cfg)


def role_calls(srv, prefix):
    return [r for r in srv.requests if r["messages"][0]["content"].startswith(prefix)]


@pytest.mark.parametrize("objection, attempts", [
    ("There is no object named Cube3 in the scene.", 1),  # contradicts the scene: dismissed at once
    ("The user wanted the cube put down on the plate afterwards.", 2),  # unsettled: sent back once, then runs
])
def test_a_wrongly_objecting_evaluator_does_not_block_a_right_coder(tmp_path, objection, attempts):
    with FakeOpenAIServer(scripted(RIGHT, objection)) as srv:
        s = session(srv.url, tmp_path)
        res = s.handle("Grab the green cube")
    assert res.accepted and res.executed and res.attempts == attempts <= 2
    assert res.world["objects"]["Cube3"]["held"] is True  # the program ran in the real world
    line = res.to_json()
    assert any(objection in n for n in line["notes"]), line["notes"]
    coder_reqs = role_calls(srv, "You write programs")
    assert len(coder_reqs) == attempts
    # structured output was asked for and the trace says so
    assert all(r["response_format"]["type"] == "json_schema" for r in coder_reqs)
    assert res.trace[0].modes == {"coder": "json_schema", "evaluator": "json_schema"}


def test_strict_keeps_the_papers_deadlock_for_the_benchmark(tmp_path):
    with FakeOpenAIServer(scripted(RIGHT, "There is no object named Cube3 in the scene.")) as srv:
        s = session(srv.url, tmp_path, evaluator_policy="strict", max_attempts=3)
        res = s.handle("Grab the green cube")
    assert not res.accepted and not res.executed and res.attempts == 3
    assert "no acceptable program after 3 tries" in res.error and "no object named Cube3" in res.error


def test_a_coder_repeating_a_wrong_program_ends_early_with_a_clear_error(tmp_path):
    with FakeOpenAIServer(scripted(WRONG, "unused")) as srv:
        s = session(srv.url, tmp_path)
        before = s.world.state()
        res = s.handle("Grab the green cube")
    assert not res.accepted and not res.executed and res.attempts == 2
    assert res.error.startswith("no progress: try 2 wrote the same program as try 1")
    assert "Cube9" in res.error and "\n" not in res.error
    assert len(role_calls(srv, "You write programs")) == 2
    assert res.world == before  # nothing ran
