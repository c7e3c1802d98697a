"""A misbehaving OpenAI-compatible endpoint (a real HTTP server on 127.0.0.1) behind a real Session: the real
World, the real SkillLibrary on disk, the openai backend. Every fault must end in bounded retries (counted at the
server), one clear line for the user, nothing executed, and the world and library exactly as they were."""

import json
import os
import subprocess
import sys

import pytest
from fault_server import FAULTS, FaultServer

from skillcomposer.config import Config, LLMSettings, LoopSettings
from skillcomposer.program.model import Call, program_to_json
from skillcomposer.session import Session
from skillcomposer.sim.world import World
from skillcomposer.skills.library import SkillLibrary, schema_to_json

MAX_RETRIES = 2
# The SDK retries timeouts, dropped connections, 408/409/429 and 5xx; a reply it could read but we cannot is
# not worth asking again (the same server would say the same).
RETRIED = {"timeout", "429", "500", "503", "disconnect", "short_body"}
EXPECTED_WORDS = {
    "timeout": "did not answer within 0.5 s", "429": "HTTP 429", "500": "HTTP 500", "503": "HTTP 503",
    "disconnect": "cannot reach LLM endpoint", "short_body": "cannot reach LLM endpoint",
    "garbage": "not valid JSON", "truncated_json": "not valid JSON", "wrong_shape": "not a chat completion",
    "truncated_stream": "no choices", "empty_choices": "no choices",
}


def pick_place(a, b):
    return [Call("move_to_object", {"name": a}), Call("grasp_object", {"name": a}),
            Call("move_to_object", {"name": b, "offset_z": 0.05}), Call("release_object", {})]


@pytest.fixture(scope="module")
def world():
    return World("objects")


@pytest.fixture()
def library(tmp_path):
    lib = SkillLibrary(tmp_path / "lib.db")
    lib.add_accepted("put the green cube on the red cube", pick_place("Cube3", "Cube1"), "objects")
    lib.add_accepted("put the apple on the blue cube", pick_place("Apple", "Cube2"), "objects")
    lib.relearn()
    assert lib.macros(), "two pick-and-places make a macro"
    yield lib
    lib.close()


def library_view(lib):
    return ([(e.id, e.prompt, program_to_json(e.program)) for e in lib.corpus()],
            [schema_to_json(m) for m in lib.macros()], [(r.id, r.status) for r in lib.runs()])


def session(url, world, library):
    cfg = Config(llm=LLMSettings(backend="openai", base_url=url, model="m", timeout=0.5,
                                 max_retries=MAX_RETRIES),
                 loop=LoopSettings(max_attempts=3))
    return Session(cfg, library, world=world)


@pytest.mark.parametrize("fault", FAULTS)
def test_endpoint_fault_is_bounded_reported_and_changes_nothing(fault, world, library):
    state0, lib0 = json.dumps(world.state()), library_view(library)
    with FaultServer(fault, delay=1.5) as srv:
        s = session(srv.url, world, library)
        events = []
        res = s.handle("Put the sphere on the plate", on_event=events.append)
    posts = len(srv.posts)
    assert posts == (MAX_RETRIES + 1 if fault in RETRIED else 1), (fault, posts)
    assert not res.accepted and not res.executed and res.llm_error and res.attempts == 1
    msg = res.error
    assert "\n" not in msg and len(msg) < 400, msg
    assert srv.url in msg and "--llm offline" in msg and EXPECTED_WORDS[fault] in msg, msg
    assert [e.stage for e in events][-1] == "error"
    assert json.dumps(world.state()) == state0 and res.world == json.loads(state0)
    assert library_view(library) == lib0
    assert s.undo() is False  # nothing ran, nothing to undo
    print(f"\nLLM fault {fault}: {posts} request(s), message: {msg}")


def test_endpoint_recovers_after_the_fault(world, library):
    """The session is not poisoned: once the server answers again the next prompt runs."""
    program = {"program": [{"function": "grasp_object", "args": {"name": "Sphere"}}]}

    def answer(body):
        from http_fakes import completion

        props = body.get("response_format", {}).get("json_schema", {}).get("schema", {}).get("properties", {})
        if "program" in props:
            return completion(json.dumps(program))
        if "ok" in props:
            return completion('{"ok": true, "feedback": ""}')
        return completion('{"summary": "Holding the sphere."}')

    with FaultServer("500", answer=answer) as srv:
        s = session(srv.url, world, library)
        bad = s.handle("Pick up the sphere")
        srv.mode = "ok"
        good = s.handle("Pick up the sphere")
    try:
        assert bad.llm_error and not bad.executed
        assert good.accepted, good.error
        assert world.state()["gripper"]["holding"] == "Sphere"
    finally:
        assert s.undo()  # leave the shared world as the other tests expect it
    assert world.state()["gripper"]["holding"] is None


def test_cli_garbage_reply_is_one_line_exit_1(tmp_path):
    """The case the fault test found (a non-JSON body escaped as a raw JSONDecodeError), end to end."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SKILLCOMPOSER_", "OPENAI_"))}
    env.update(HOME=str(tmp_path), MUJOCO_GL=env.get("MUJOCO_GL", "egl"))
    with FaultServer("garbage") as srv:
        p = subprocess.run([sys.executable, "-m", "skillcomposer.cli", "run", "--llm", "openai", "--base-url",
                            srv.url, "--model", "m", "--json", "--db", str(tmp_path / "lib.db"),
                            "Grab the green cube"], capture_output=True, text=True, env=env, timeout=600,
                           check=False)
    assert "Traceback" not in p.stderr + p.stdout, p.stderr
    assert p.returncode == 1, p.stderr
    (line,) = [json.loads(x) for x in p.stdout.splitlines() if x.strip()]
    assert line["accepted"] is False and "not valid JSON" in line["error"] and "\n" not in line["error"]
    with SkillLibrary(tmp_path / "lib.db") as lib:
        assert lib.corpus() == [] and lib.macros() == []


def test_ui_tab_stays_responsive_when_the_endpoint_fails(tmp_path):
    """The page's handler (ui.App) over the same faults: the chat says what went wrong in one bubble, and the
    tab is free again at once (manual control answers, the next turn is not refused as busy)."""
    pytest.importorskip("gradio")
    from skillcomposer.ui.app import App

    cfg = Config(llm=LLMSettings(backend="openai", base_url="http://127.0.0.1:9/v1", model="m", timeout=0.5,
                                 max_retries=MAX_RETRIES), loop=LoopSettings(max_attempts=3))
    with FaultServer("disconnect") as srv, SkillLibrary(tmp_path / "lib.db") as lib:
        cfg.llm.base_url = srv.url
        app = App(cfg, lib)
        try:
            for fault in ("disconnect", "garbage", "503"):
                srv.mode = fault
                history, _ = list(app.turn("tab", "Pick up the sphere"))[-1]
                reply = history[-1]["content"]
                assert "Something went wrong" in reply and srv.url in reply, reply
                assert app.home("tab").startswith('<div class="sc-ok"')  # manual control answers: the tab is not stuck busy
            assert len(srv.posts) == 2 * (MAX_RETRIES + 1) + 1
            assert app.user("tab").session.world.state()["gripper"]["holding"] is None
            assert lib.corpus() == []
        finally:
            app.close("tab")
